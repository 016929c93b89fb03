//! A simulation that blows up stops with a message naming the scenario, the time and the
//! quantity, exits non-zero, and keeps the recording so far, marked incomplete.

mod common;

use handrig::record::mcap::{read_recording, STATIC_CURVE};
use std::process::Command;

#[test]
fn a_runaway_simulation_is_stopped_and_its_recording_kept() {
    let dir = common::fresh_dir("blowup");
    // A cable tension no finger could take: the phalanges run away.
    let text = include_str!("../scenarios/two_phalanx.toml")
        .replace("cable_tension_n = 22.0", "cable_tension_n = 1.0e5");
    let scen = dir.join("runaway.toml");
    std::fs::write(&scen, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .arg("pull")
        .arg(&scen)
        .args(["--direction", "90", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for part in [
        "scenario `two_phalanx`",
        "blew up",
        "t = ",
        "speed",
        "incomplete",
    ] {
        assert!(err.contains(part), "`{part}` missing from: {err}");
    }
    let path = dir.join("two_phalanx-w90.mcap");
    let rec = read_recording(&path).expect("the recording so far is a valid MCAP file");
    assert_eq!(rec.metadata["complete"], "false");
    assert!(rec.metadata["error"].contains("blew up"));
    assert!(!rec.topics[STATIC_CURVE].is_empty());
}

#[test]
fn a_time_step_longer_than_the_sample_period_is_refused() {
    let text = include_str!("../scenarios/two_phalanx.toml").replace(
        "speed_mm_per_s = 1.76",
        "speed_mm_per_s = 1.76\n[rig]\ntime_step_ms = 20.0",
    );
    let err = handrig::Scenario::from_str_named(&text, "x.toml").unwrap_err();
    assert_eq!(err.problems()[0].key, "rig.time_step_ms");
    assert!(
        err.to_string().contains("shorter than the time step"),
        "{err}"
    );
}
