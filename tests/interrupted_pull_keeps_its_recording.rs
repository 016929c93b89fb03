//! Ctrl-C (SIGINT) or SIGTERM during a pull: the MCAP recording is finished with the data so far,
//! marked incomplete, and handrig exits non-zero (130).

mod common;

use foxglove::messages::{FrameTransforms, SceneUpdate};
use foxglove::Decode;
use handrig::record::mcap::{read_recording, LOAD_CELL, SCENE, SCENE_CONTACTS, TRANSFORMS};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn interrupt_with(signal: &str) {
    let dir = common::fresh_dir(&format!("sig-{signal}"));
    // A slow pull (0.05 mm/s): minutes of wall time if left alone.
    let text = include_str!("../scenarios/two_phalanx.toml").replace(
        "speed_mm_per_s = 1.76",
        "speed_mm_per_s = 0.05\n[rig]\ncontact_model = \"frictionless\"",
    );
    let scen = dir.join("slow.toml");
    std::fs::write(&scen, text).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .arg("pull")
        .arg(&scen)
        .args(["--direction", "90", "--out"])
        .arg(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the recording is being written, then let the pull run a little.
    let t0 = Instant::now();
    while !std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .any(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
    {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "no recording started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(700));
    let status = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{signal}: {err}");
    assert!(
        err.contains("interrupted") && err.contains("incomplete"),
        "{err}"
    );
    let path: PathBuf = dir.join("two_phalanx-w90.mcap");
    let rec = read_recording(&path).expect("a complete, readable MCAP file");
    assert!(rec.has_summary);
    assert_eq!(rec.metadata["complete"], "false");
    assert_eq!(rec.metadata["interrupted"], "true");
    let lc = &rec.topics[LOAD_CELL];
    assert!(lc.len() > 10, "{} load-cell samples kept", lc.len());
    assert!(lc.windows(2).all(|w| w[1].0 > w[0].0));
    // The 3D scene up to the interruption: its geometry, and frames and contacts per sample,
    // each a whole Foxglove message.
    assert_eq!(rec.binary[SCENE].len(), 1);
    SceneUpdate::decode(rec.binary[SCENE][0].1.as_slice()).expect("the fixed geometry");
    for topic in [TRANSFORMS, SCENE_CONTACTS] {
        let msgs = &rec.binary[topic];
        assert_eq!(msgs.len(), lc.len(), "{topic}: one message per sample");
        assert!(msgs.windows(2).all(|w| w[1].0 > w[0].0), "{topic}");
    }
    for (_, b) in &rec.binary[TRANSFORMS] {
        let m = FrameTransforms::decode(b.as_slice()).expect("whole transforms");
        assert_eq!(m.transforms.len(), 7);
    }
    for (_, b) in &rec.binary[SCENE_CONTACTS] {
        SceneUpdate::decode(b.as_slice()).expect("whole contacts");
    }
    let leftovers = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .count();
    assert_eq!(leftovers, 0);
}

#[test]
fn ctrl_c_finishes_the_recording_so_far() {
    interrupt_with("INT");
}

#[test]
fn sigterm_finishes_the_recording_so_far() {
    interrupt_with("TERM");
}
