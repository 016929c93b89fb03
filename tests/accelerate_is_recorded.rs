//! `handrig accelerate` end to end: `--json` prints the runs with the keys the issue names, an
//! MCAP and an `.rrd` are written per direction and never overwritten, the MCAP carries the
//! palm's motion (`/rig/palm`, and world → palm in `/rig/transforms`, moving along −W), and the
//! same scenario gives identical recorded messages twice.

mod common;

use foxglove::messages::FrameTransforms;
use foxglove::Decode;
use handrig::record::mcap::{read_recording, Recording, LOAD_CELL, PALM_MOTION, TRANSFORMS};
use std::path::{Path, PathBuf};

fn accelerate(out: &Path, extra: &[&str]) -> serde_json::Value {
    let args: Vec<&str> = [
        "accelerate",
        "scenarios/two_phalanx_accelerate.toml",
        "--direction",
        "90",
        "--jerk",
        "1",
        "--quiet",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]
    .into_iter()
    .chain(extra.iter().copied())
    .collect();
    let (ok, stdout, err) = common::handrig_ok(&args);
    assert!(ok, "{err}");
    serde_json::from_str(&stdout).expect("one JSON object")
}

fn mcap_of(out: &Path) -> PathBuf {
    out.join("two_phalanx_accelerate-accel-w90.mcap")
}

#[test]
fn the_json_names_the_loss_and_the_recordings_carry_the_palm() {
    let dir = common::fresh_dir("accel-json");
    let j = accelerate(&dir, &[]);
    let run = &j["runs"][0];
    for key in [
        "angle_deg",
        "a_loss_m_per_s2",
        "object_mass_kg",
        "f_equivalent_n",
        "static_f_h_n",
    ] {
        assert!(run[key].is_number(), "{key} missing: {run}");
    }
    assert_eq!(run["object_mass_kg"], 0.5, "[object] mass_g = 500");
    let m_a = run["a_loss_m_per_s2"].as_f64().unwrap() * 0.5;
    assert!((run["f_equivalent_n"].as_f64().unwrap() - m_a).abs() < 1e-12);
    assert!(dir.join("two_phalanx_accelerate-accel-w90.mcap").is_file());
    if cfg!(feature = "rerun") {
        assert!(dir.join("two_phalanx_accelerate-accel-w90.rrd").is_file());
    }
    let rec = read_recording(&mcap_of(&dir)).unwrap();
    assert_eq!(rec.metadata["complete"], "true");
    assert_eq!(rec.metadata["test"], "accelerate");
    let palm = &rec.topics[PALM_MOTION];
    assert_eq!(palm.len(), rec.topics[LOAD_CELL].len());
    let last = &palm.last().unwrap().1;
    let a = last["acceleration_m_per_s2"].as_f64().unwrap();
    assert!((a - run["a_loss_m_per_s2"].as_f64().unwrap()).abs() < 1e-9);
    // The palm moves along −W (W = 90°: down), by J t³ / 6.
    let t = last["t_s"].as_f64().unwrap();
    let y = last["y_mm"].as_f64().unwrap();
    assert!(
        (y + 1e3 * t.powi(3) / 6.0).abs() < 1e-6 * t.powi(3) * 1e3,
        "palm y {y} mm at {t} s"
    );
    palm_in_transforms(&rec, y);
    // Never overwritten: a second run takes the next free name.
    accelerate(&dir, &["--no-rerun"]);
    assert!(dir
        .join("two_phalanx_accelerate-accel-w90.1.mcap")
        .is_file());
}

/// The last world → palm transform is where `/rig/palm` says, and the phalanges are in the palm.
fn palm_in_transforms(rec: &Recording, palm_y_mm: f64) {
    let (_, bytes) = rec.binary[TRANSFORMS].last().unwrap();
    let tf = FrameTransforms::decode(bytes.as_slice()).unwrap();
    let palm = tf
        .transforms
        .iter()
        .find(|t| t.child_frame_id == "palm")
        .unwrap();
    assert_eq!(palm.parent_frame_id, "world");
    let py = palm.translation.as_ref().unwrap().y * 1e3;
    assert!(
        (py - palm_y_mm).abs() < 1e-3 * palm_y_mm.abs().max(1.0),
        "{py} vs {palm_y_mm}"
    );
    let r1 = tf
        .transforms
        .iter()
        .find(|t| t.child_frame_id == "phalanx_R1")
        .unwrap();
    assert_eq!(r1.parent_frame_id, "palm");
    let x = r1.translation.as_ref().unwrap().x;
    assert!(
        (x - 0.030).abs() < 1e-4,
        "R1's joint at +B in the palm: {x}"
    );
}

#[test]
fn the_same_scenario_records_the_same_messages_twice() {
    let (a, b) = (
        common::fresh_dir("accel-det-a"),
        common::fresh_dir("accel-det-b"),
    );
    accelerate(&a, &["--no-rerun"]);
    accelerate(&b, &["--no-rerun"]);
    let (ra, rb) = (
        read_recording(&mcap_of(&a)).unwrap(),
        read_recording(&mcap_of(&b)).unwrap(),
    );
    assert!(ra.topics[LOAD_CELL].len() > 100);
    assert_eq!(ra.topics, rb.topics, "JSON messages differ");
    assert_eq!(ra.binary, rb.binary, "Foxglove messages differ");
}
