//! `handrig static` prints a Table-3-like table for humans, exactly one JSON object with the
//! documented keys for machines, and CSV curves on request.

mod common;

use common::handrig_ok as handrig;
use serde_json::Value;

#[test]
fn json_output_is_one_object_with_the_documented_keys() {
    let (ok, out, err) = handrig(&["static", "scenarios/two_phalanx.toml", "--json"]);
    assert!(ok, "{err}");
    // No progress bar (or anything else) on stderr when it is not a terminal.
    assert!(err.is_empty(), "stderr: {err}");
    assert_eq!(out.trim().lines().count(), 1, "exactly one JSON line");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["scenario"], "two_phalanx");
    let g = &v["grasp"];
    assert_eq!(g["radius_mm"], 65.0);
    assert_eq!(g["equilibrium"]["contacts"], "L12/R12");
    assert!((g["equilibrium"]["y_mm"].as_f64().unwrap() - 74.2).abs() < 0.05);
    assert!(g["equilibrium"]["x_mm"].as_f64().unwrap().abs() < 1e-9);
    assert_eq!(g["r_min_mm"], 12.0);
    assert_eq!(g["r_max_mm"], 85.0);
    assert!((g["q_grasp"].as_f64().unwrap() - 0.60).abs() < 0.005);
    let h = &v["hold"];
    let d = h["directions"].as_array().unwrap();
    assert_eq!(d.len(), 3);
    assert_eq!(d[0]["angle_deg"], 30.0);
    for key in ["f_h_n", "f_h_refined_n", "u_peak_mm", "u_end_mm"] {
        assert!(d[0][key].is_f64(), "{key}");
    }
    assert!((d[0]["u_peak_mm"].as_f64().unwrap() - 41.8).abs() < 0.05);
    assert!((d[0]["u_end_mm"].as_f64().unwrap() - 50.4).abs() < 0.05);
    assert!((h["q_hold"].as_f64().unwrap() - 0.77).abs() <= 0.01);
    assert!(h["q_hold_refined"].is_f64());
    let w = &h["weakest"];
    let angle = w["angle_deg"].as_f64().unwrap();
    assert!(angle > 0.0 && angle < 180.0);
    // The weakest direction is no stronger than any of the three directions of Table 3.
    let f_w = w["f_h_refined_n"].as_f64().unwrap();
    for c in d {
        assert!(f_w <= c["f_h_refined_n"].as_f64().unwrap() + 1e-12);
    }
    assert!((w["q_hold"].as_f64().unwrap() - f_w / 1.375).abs() < 1e-9);
}

#[test]
fn directions_can_be_chosen_on_the_command_line() {
    let (ok, out, err) = handrig(&["static", "--json", "--no-weakest", "--directions", "45,135"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let d = v["hold"]["directions"].as_array().unwrap();
    assert_eq!(d.len(), 2);
    let (a, b) = (
        d[0]["f_h_refined_n"].as_f64().unwrap(),
        d[1]["f_h_refined_n"].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-7, "mirror directions differ: {a} vs {b}");
    let (ok, _, err) = handrig(&["static", "--directions", "0"]);
    assert!(!ok && err.contains("--directions"), "{err}");
}

#[test]
fn the_table_shows_the_paper_rows_and_csv_curves_are_written() {
    let dir = common::fresh_dir("csv");
    let (ok, out, err) = handrig(&[
        "static",
        "scenarios/three_phalanx.toml",
        "--no-weakest",
        "--csv",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    for row in [
        "Q_grasp (%)         62",
        "min r_obj (mm)      18",
        "max r_obj (mm)      93",
        "Q_hold (-)          0.98",
    ] {
        assert!(out.contains(row), "missing `{row}` in\n{out}");
    }
    let csv = std::fs::read_to_string(dir.join("three_phalanx-w90.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..8],
        ["u_mm", "v_mm", "force_n", "x_mm", "y_mm", "palm_n", "kind", "contacts"]
    );
    // θ and F per phalanx and finger, then per finger the tension, spring and stop torques.
    assert_eq!(header.len(), 8 + 4 * 3 + 2 * (1 + 2 * 3));
    assert_eq!(header[20], "tension_l_n");
    assert!(header.contains(&"spring_r3_nmm") && header.contains(&"stop_r3_nmm"));
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    // Samples 1 mm apart to the curve's end (the 90° curve's sideways instability near 88 mm),
    // the events between.
    assert!(rows.len() > 85, "{} rows", rows.len());
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert_eq!(rows[0][6], "start");
    assert_eq!(rows.last().unwrap()[6], "end");
    let u: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(u.windows(2).all(|w| w[1] >= w[0]), "u is monotonic");
}
