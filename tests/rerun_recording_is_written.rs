//! Every pull also writes a Rerun recording (`.rrd`, the `rerun` feature): finished and published
//! under its final name, with the rig's entities and the plots' series; `--spawn` without a viewer
//! says how to install the matching one. (CI runs the real viewer's loader, `rerun rrd verify`,
//! on the recordings this test leaves in `$HANDRIG_RRD_OUT`.)
#![cfg(feature = "rerun")]

mod common;

use std::path::PathBuf;
use std::process::Command;

fn out_dir() -> PathBuf {
    match std::env::var_os("HANDRIG_RRD_OUT") {
        Some(d) => PathBuf::from(d),
        None => common::own_dir("rrd"),
    }
}

#[test]
fn a_pull_writes_a_finished_rerun_recording() {
    let dir = out_dir();
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scen = common::short_scenario(&dir, 8.0);
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .arg("pull")
        .arg(&scen)
        .args(["--direction", "90", "--json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rrd = PathBuf::from(
        v["runs"][0]["rerun_recording"]
            .as_str()
            .expect("an .rrd path"),
    );
    assert_eq!(rrd, dir.join("two_phalanx-w90.rrd"));
    let bytes = std::fs::read(&rrd).unwrap();
    assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
    assert_eq!(&bytes[..4], b"RRF2", "RRD magic");
    let leftovers = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .count();
    assert_eq!(leftovers, 0);
}

#[test]
fn spawn_without_a_viewer_says_how_to_install_one() {
    let dir = common::fresh_dir("spawn");
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args(["pull", "--direction", "90", "--spawn", "--out"])
        .arg(&dir)
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("pip install rerun-sdk==0.36.3"), "{err}");
    assert!(
        err.contains("cargo install rerun-cli --version 0.36.3"),
        "{err}"
    );
}
