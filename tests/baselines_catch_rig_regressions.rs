//! A user's CI gate on the rig itself: `handrig pull --baseline DIR` compares each new rig curve
//! with last time's recording, `handrig compare DIR_A DIR_B` compares folders by file name, both
//! write JUnit XML, and `handrig pull` exits 1 when the rig differs from the static model.

mod common;

use common::{fresh_dir, handrig, short_scenario, two_phalanx_with, write_scenario};
use serde_json::Value;

fn pull(scenario: &str, out: &str, extra: &[&str]) -> (i32, Value, String) {
    let mut args = vec![
        "pull",
        scenario,
        "--direction",
        "90",
        "--no-rerun",
        "--json",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    let (code, stdout, stderr) = handrig(&args);
    let v = serde_json::from_str(&stdout).unwrap_or(Value::Null);
    (code, v, stderr)
}

#[test]
fn a_rig_curve_is_compared_with_its_baseline() {
    let d = fresh_dir("baseline");
    let scen = short_scenario(&d, 8.0);
    let scen = scen.to_str().unwrap();
    let (a, b) = (d.join("a"), d.join("b"));
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let (code, _, err) = pull(scen, a, &[]);
    assert_eq!(code, 0, "{err}");
    // The same scenario again, against the first run: deterministic, so it agrees.
    let junit = d.join("pull.xml");
    let plots = d.join("plots");
    let (j, p) = (junit.to_str().unwrap(), plots.to_str().unwrap());
    let (code, v, err) = pull(scen, b, &["--baseline", a, "--junit", j, "--plot", p]);
    assert_eq!(code, 0, "{err}");
    let png = std::fs::read(plots.join("two_phalanx-w90-compare.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 10_000,
        "a drawn PNG"
    );
    let base = &v["runs"][0]["baseline"];
    assert_eq!(base["agree"], true, "{base}");
    assert_eq!(base["missing"], false);
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(
        xml.contains("<testsuite") && xml.contains("failures=\"0\""),
        "{xml}"
    );
    assert!(xml.contains("rig vs static") && xml.contains("two_phalanx-w90.mcap"));
    // Folders compared by name: the same, then one curve missing.
    let (code, out, _) = handrig(&["compare", a, b]);
    assert_eq!(code, 0, "{out}");
    std::fs::rename(d.join("b/two_phalanx-w90.mcap"), d.join("b/renamed.mcap")).unwrap();
    let (code, out, _) = handrig(&["compare", a, b, "--json"]);
    assert_eq!(code, 1, "{out}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["agree"], false);
    let missing: Vec<&str> = v["curves"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|c| c["missing"].as_str())
        .collect();
    // Sorted by name: renamed.mcap is only in the test folder, the original only in the reference.
    assert_eq!(missing, ["reference", "test"], "{v}");
}

#[test]
fn a_changed_rig_fails_against_its_baseline() {
    let d = fresh_dir("baseline-changed");
    let scen = short_scenario(&d, 8.0);
    let a = d.join("a");
    let (code, _, err) = pull(scen.to_str().unwrap(), a.to_str().unwrap(), &[]);
    assert_eq!(code, 0, "{err}");
    // A cable 1 % stronger: every force 1 % higher, far beyond the rig-against-rig tolerance.
    let text = two_phalanx_with("cable_tension_n = 22.0", "cable_tension_n = 22.22").replace(
        "speed_mm_per_s = 1.76",
        "speed_mm_per_s = 1.76\nmax_travel_mm = 8.0",
    );
    let stronger = write_scenario(&d, "stronger", &text);
    let b = d.join("b");
    let (code, v, err) = pull(
        stronger.to_str().unwrap(),
        b.to_str().unwrap(),
        &["--baseline", a.to_str().unwrap()],
    );
    assert_eq!(code, 1, "{err}");
    let base = &v["runs"][0]["baseline"];
    assert_eq!(base["agree"], false);
    let failed = common::failed_features(&base["checks"]);
    assert!(failed.iter().any(|f| f == "peak_force"), "{failed:?}");
    // No baseline recording of this scenario at all: that fails too, and says so.
    let empty = fresh_dir("baseline-empty");
    let (code, v, _) = pull(
        scen.to_str().unwrap(),
        d.join("c").to_str().unwrap(),
        &["--baseline", empty.to_str().unwrap()],
    );
    assert_eq!(code, 1);
    assert_eq!(v["runs"][0]["baseline"]["missing"], true);
}

#[test]
fn pull_exits_1_when_the_rig_differs_from_the_static_model() {
    let d = fresh_dir("pull-differs");
    let scen = short_scenario(&d, 8.0);
    let (code, stdout, err) = handrig(&[
        "pull",
        scen.to_str().unwrap(),
        "--direction",
        "90",
        "--no-record",
        "--peak-rel",
        "1e-7",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(stdout.contains("NO"), "{stdout}");
    assert!(
        stdout.contains("check failed: peak force (N), relative"),
        "{stdout}"
    );
}

#[test]
fn two_empty_folders_are_an_error_not_agreement() {
    let (a, b) = (fresh_dir("empty-a"), fresh_dir("empty-b"));
    let (code, _, err) = handrig(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no curves"), "{err}");
}
