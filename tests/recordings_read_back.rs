//! A pull recording reads back with the mcap crate: every channel with its JSON schema, the
//! expected message counts, monotonic log times, a summary with a metadata record; two runs of
//! the same scenario record identical messages; an existing recording is never overwritten
//! unless `--force` is given.

mod common;

use handrig::record::mcap::{
    read_recording, CARRIAGE, CONTACTS, DRIVE, EVENTS, JOINTS, LOAD_CELL, SCENARIO_ATTACHMENT,
    STATIC_CURVE,
};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn short_scenario(dir: &Path) -> PathBuf {
    common::short_scenario(dir, 6.0)
}

fn pull(scenario: &Path, out: &Path, extra: &[&str]) -> Value {
    let o = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .arg("pull")
        .arg(scenario)
        .args(["--direction", "90", "--json", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = common::fresh_dir(&format!("rec-{name}"));
    let _ = std::fs::remove_dir(&d);
    d
}

#[test]
fn a_recording_has_every_channel_schema_and_message() {
    let dir = tmp("read");
    let scen = short_scenario(&dir);
    let v = pull(&scen, &dir, &[]);
    let run = &v["runs"][0];
    let path = PathBuf::from(run["recording"].as_str().unwrap());
    assert_eq!(path, dir.join("two_phalanx-w90.mcap"));
    let rec = read_recording(&path).unwrap();
    assert!(rec.has_summary, "summary and index");
    for topic in [
        LOAD_CELL,
        CONTACTS,
        JOINTS,
        DRIVE,
        CARRIAGE,
        EVENTS,
        STATIC_CURVE,
    ] {
        let (name, enc) = rec
            .schemas
            .get(topic)
            .unwrap_or_else(|| panic!("no schema for {topic}"));
        assert_eq!(enc, "jsonschema", "{topic}");
        assert!(name.starts_with("handrig."));
        let msgs = &rec.topics[topic];
        assert!(!msgs.is_empty(), "{topic} is empty");
        assert!(
            msgs.windows(2).all(|w| w[1].0 >= w[0].0),
            "{topic}: log times not monotonic"
        );
    }
    // One message per DAQ sample on each rig channel: 100 Hz over 6 mm at 1.76 mm/s.
    let n = rec.topics[LOAD_CELL].len();
    let expected = (6.0 / 1.76 * 100.0) as usize;
    assert!(
        (n as i64 - expected as i64).abs() <= 2,
        "{n} samples, expected about {expected}"
    );
    for topic in [CONTACTS, JOINTS, DRIVE, CARRIAGE] {
        assert_eq!(rec.topics[topic].len(), n, "{topic}");
    }
    // The default hand: the constant cable tension F_a = 22 N, no return springs.
    for (_, m) in &rec.topics[DRIVE] {
        for side in ["left", "right"] {
            assert_eq!(m[format!("{side}_tension_n")], 22.0, "{m}");
            let springs = m[format!("{side}_spring_nmm")].as_array().unwrap();
            assert_eq!(springs.len(), 2, "{m}");
            assert!(springs.iter().all(|t| t == 0.0), "{m}");
        }
    }
    // The static curve for the same direction and travel, every 0.25 mm plus its events.
    let st = &rec.topics[STATIC_CURVE];
    assert!(st.len() >= 25, "static points: {}", st.len());
    assert!((st.last().unwrap().1["u_mm"].as_f64().unwrap() - 6.0).abs() < 1e-6);
    assert!(st.iter().any(|(_, p)| p["kind"] == "event"));
    // The peak's contact loss is an event.
    let ev = &rec.topics[EVENTS];
    assert!(ev.iter().any(|(_, e)| e["changes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c == "L1 lost")));
    // Load-cell messages carry what the schema says; u grows at the pull speed.
    let (t, last) = rec.topics[LOAD_CELL].last().unwrap();
    for k in ["t_s", "u_mm", "v_mm", "force_u_n", "force_v_n"] {
        assert!(last[k].is_f64(), "{k}");
    }
    assert!((last["u_mm"].as_f64().unwrap() - 1.76 * last["t_s"].as_f64().unwrap()).abs() < 0.02);
    assert_eq!(*t, (last["t_s"].as_f64().unwrap() * 1e9).round() as u64);
    // The prismatic joint holds the object on the carriage along W = 90° (y) while the fingers
    // pull it back, and leaves it free across W (x): the object's y stays the carriage's.
    let car = &rec.topics[CARRIAGE];
    let num = |m: &Value, k: &str| m[k].as_f64().unwrap();
    for (_, m) in car {
        let lag = num(m, "object_y_mm") - num(m, "carriage_y_mm");
        assert!(lag.abs() < 0.01, "object {lag} mm off the carriage along W");
    }
    let (a, b) = (&car[0].1, &car[car.len() - 1].1);
    let travel = num(b, "carriage_y_mm") - num(a, "carriage_y_mm");
    assert!(travel > 5.0, "the carriage pulled only {travel} mm");
    let md = &rec.metadata;
    assert_eq!(md["complete"], "true");
    assert_eq!(md["scenario"], "two_phalanx");
    assert!(md["scenario_text"].contains("max_travel_mm = 6.0"));
    // The scenario file itself, as an attachment, byte for byte.
    let attached = &rec.attachments[SCENARIO_ATTACHMENT];
    assert_eq!(
        attached.as_slice(),
        std::fs::read(&scen).unwrap().as_slice()
    );
    assert_eq!(md["handrig_version"], env!("CARGO_PKG_VERSION"));
    assert!(
        md["rapier_version"].starts_with("0.36"),
        "{}",
        md["rapier_version"]
    );
    assert_eq!(md["direction_deg"], "90");
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn the_same_scenario_records_the_same_messages() {
    // Frictionless rolling discs (the default) and Coulomb friction.
    for (k, extra) in [&[][..], &["--contact-model", "coulomb"][..]]
        .iter()
        .enumerate()
    {
        let dir = tmp(&format!("det{k}"));
        let scen = short_scenario(&dir);
        let a = pull(&scen, &dir.join("a"), extra);
        let b = pull(&scen, &dir.join("b"), extra);
        let ra = read_recording(Path::new(a["runs"][0]["recording"].as_str().unwrap())).unwrap();
        let rb = read_recording(Path::new(b["runs"][0]["recording"].as_str().unwrap())).unwrap();
        assert_eq!(ra.topics, rb.topics, "{extra:?}: message data differ");
        assert_eq!(ra.binary, rb.binary, "{extra:?}: 3D scene messages differ");
        assert_eq!(ra.metadata, rb.metadata);
        assert_eq!(a["runs"][0]["rig"], b["runs"][0]["rig"]);
    }
}

#[test]
fn an_existing_recording_is_never_overwritten() {
    let dir = tmp("keep");
    let scen = short_scenario(&dir);
    let first = pull(&scen, &dir, &[]);
    let p1 = PathBuf::from(first["runs"][0]["recording"].as_str().unwrap());
    let before = std::fs::read(&p1).unwrap();
    std::fs::write(&p1, b"a recording the user cares about").unwrap();
    let second = pull(&scen, &dir, &[]);
    let p2 = PathBuf::from(second["runs"][0]["recording"].as_str().unwrap());
    assert_eq!(p2, dir.join("two_phalanx-w90.1.mcap"));
    assert_eq!(
        std::fs::read(&p1).unwrap(),
        b"a recording the user cares about"
    );
    assert_eq!(
        std::fs::read(&p2).unwrap(),
        before,
        "same content under the new name"
    );
    let forced = pull(&scen, &dir, &["--force"]);
    assert_eq!(
        PathBuf::from(forced["runs"][0]["recording"].as_str().unwrap()),
        p1
    );
    assert_eq!(std::fs::read(&p1).unwrap(), before);
}
