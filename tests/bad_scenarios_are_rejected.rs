//! A broken scenario file makes `handrig static` exit non-zero with a message that names the
//! file, the key and the rule, and never panics.

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::two_phalanx_with as replace;

fn write(name: &str, text: &str) -> PathBuf {
    let dir = common::own_dir("bad");
    common::write_scenario(&dir, name, text)
}

/// Run `handrig static` on `text` and check the error names the file, the key and the rule.
fn rejects(name: &str, text: &str, key: &str, rule: &str) {
    let path = write(name, text);
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args(["static", "--no-weakest"])
        .arg(&path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{name}: accepted");
    assert_eq!(
        out.status.code(),
        Some(2),
        "{name}: exit code, stderr: {err}"
    );
    assert!(!err.contains("panicked"), "{name}: panicked: {err}");
    assert!(
        out.stdout.is_empty(),
        "{name}: printed results: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    let file = path.display().to_string();
    assert!(
        err.contains(&file),
        "{name}: message does not name the file: {err}"
    );
    assert!(
        err.contains(&format!("`{key}`")),
        "{name}: message does not name `{key}`: {err}"
    );
    assert!(
        err.contains(rule),
        "{name}: message does not state the rule `{rule}`: {err}"
    );
}

#[test]
fn a_missing_key_is_named() {
    rejects(
        "missing",
        &replace("thickness_mm = 8.5 ", ""),
        "hand.thickness_mm",
        "missing field",
    );
    rejects(
        "missing_table",
        &replace("[object]\nradius_mm = 65.0\n", ""),
        "object",
        "missing field",
    );
}

#[test]
fn an_unknown_key_is_named() {
    rejects(
        "unknown",
        &replace("[object]\n", "[object]\ncolour = \"red\"\n"),
        "object.colour",
        "unknown field",
    );
}

#[test]
fn a_wrong_type_is_named() {
    rejects(
        "wrong_type",
        &replace("cable_tension_n = 22.0", "cable_tension_n = \"22\""),
        "hand.cable_tension_n",
        "invalid type",
    );
}

#[test]
fn a_hand_without_phalanges_is_rejected() {
    let t = replace("[80.0, 80.0]", "[]").replacen("[10.0, 5.0]", "[]", 1);
    rejects("n0", &t, "hand.phalanx_lengths_mm", "at least one phalanx");
}

#[test]
fn negative_or_zero_lengths_and_radii_are_rejected() {
    rejects(
        "neg_len",
        &replace("[80.0, 80.0]", "[80.0, -80.0]"),
        "hand.phalanx_lengths_mm[1]",
        "greater than zero",
    );
    rejects(
        "zero_len",
        &replace("[80.0, 80.0]", "[0.0, 80.0]"),
        "hand.phalanx_lengths_mm[0]",
        "greater than zero",
    );
    rejects(
        "neg_pulley",
        &replace("[10.0, 5.0]", "[10.0, -5.0]"),
        "hand.pulley_radii_mm[1]",
        "greater than zero",
    );
    rejects(
        "zero_radius",
        &replace("radius_mm = 65.0", "radius_mm = 0.0"),
        "object.radius_mm",
        "greater than zero",
    );
    rejects(
        "neg_width",
        &replace("half_palm_width_mm = 30.0", "half_palm_width_mm = -30.0"),
        "hand.half_palm_width_mm",
        "greater than zero",
    );
    rejects(
        "zero_tension",
        &replace("cable_tension_n = 22.0", "cable_tension_n = 0.0"),
        "hand.cable_tension_n",
        "greater than zero",
    );
}

#[test]
fn not_a_number_is_rejected() {
    rejects(
        "nan",
        &replace("thickness_mm = 8.5", "thickness_mm = nan"),
        "hand.thickness_mm",
        "finite",
    );
    rejects(
        "inf",
        &replace("radius_mm = 65.0", "radius_mm = inf"),
        "object.radius_mm",
        "finite",
    );
}

#[test]
fn lists_of_different_lengths_are_rejected() {
    rejects(
        "mismatch",
        &replace("[10.0, 5.0]", "[10.0, 5.0, 2.5]"),
        "hand.pulley_radii_mm",
        "one radius per phalanx",
    );
}

#[test]
fn an_object_larger_than_the_hand_can_span_is_rejected() {
    rejects(
        "too_big",
        &replace("radius_mm = 65.0", "radius_mm = 130.0"),
        "object.radius_mm",
        "larger than the hand can span",
    );
}

#[test]
fn directions_outside_the_half_plane_are_rejected() {
    rejects(
        "direction",
        &replace("[30.0, 60.0, 90.0]", "[30.0, 180.0]"),
        "pull.directions_deg[1]",
        "between 0 and 180",
    );
}

#[test]
fn a_syntax_error_is_located() {
    let path = write(
        "syntax",
        &replace("name = \"two_phalanx\"", "name = \"two_phalanx"),
    );
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .arg("static")
        .arg(&path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains(&format!("{}:3:", path.display())), "{err}");
}

#[test]
fn a_missing_file_is_named() {
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args(["static", "no/such/scenario.toml"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.contains("no/such/scenario.toml") && err.contains("cannot read"),
        "{err}"
    );
}

#[test]
fn every_problem_is_reported_not_only_the_first() {
    let t = replace("thickness_mm = 8.5", "thickness_mm = -1.0").replacen(
        "radius_mm = 65.0",
        "radius_mm = 0.0",
        1,
    );
    let err = handrig::Scenario::from_str_named(&t, "x.toml").unwrap_err();
    let keys: Vec<&str> = err.problems().iter().map(|p| p.key.as_str()).collect();
    assert_eq!(keys, ["hand.thickness_mm", "object.radius_mm"]);
    assert_eq!(err.problems()[0].line, 7);
}

/// The real-finger keys of `[hand]`, added after the pulley radii.
fn with_joint_keys(keys: &str) -> String {
    replace(
        "pulley_radii_mm = [10.0, 5.0]",
        &format!("pulley_radii_mm = [10.0, 5.0]\n{keys}"),
    )
}

#[test]
fn bad_springs_stops_and_cables_are_named() {
    rejects(
        "negative_stiffness",
        &with_joint_keys("joint_stiffness_nmm_per_rad = [40.0, -1.0]"),
        "hand.joint_stiffness_nmm_per_rad[1]",
        "must be >= 0",
    );
    rejects(
        "stiffness_length",
        &with_joint_keys("joint_stiffness_nmm_per_rad = [40.0]"),
        "hand.joint_stiffness_nmm_per_rad",
        "one value per joint: 1 values for 2 phalanges",
    );
    rejects(
        "rest_outside_stops",
        &with_joint_keys(
            "joint_limits_deg = [[0.0, 120.0], [-10.0, 90.0]]\njoint_rest_angles_deg = [0.0, 100.0]",
        ),
        "hand.joint_rest_angles_deg[1]",
        "must lie between joint 2's stops [-10.000, 90.000] degrees",
    );
    rejects(
        "min_above_max",
        &with_joint_keys("joint_limits_deg = [[0.0, 170.0], [50.0, 20.0]]"),
        "hand.joint_limits_deg[1]",
        "min must be less than max: 50 >= 20 degrees",
    );
    rejects(
        "limits_length",
        &with_joint_keys("joint_limits_deg = [[0.0, 170.0]]"),
        "hand.joint_limits_deg",
        "one [min, max] pair per joint",
    );
    rejects(
        "limits_not_a_pair",
        &with_joint_keys("joint_limits_deg = [[0.0, 170.0], [5.0]]"),
        "hand.joint_limits_deg[1]",
        "must be a pair [min, max]",
    );
    rejects(
        "unknown_actuation",
        &with_joint_keys("actuation = \"hydraulic\""),
        "hand.actuation",
        "must be one of \"constant_tension\", \"elastic_cable\", \"locked\"",
    );
    rejects(
        "elastic_without_stiffness",
        &with_joint_keys("actuation = \"elastic_cable\""),
        "hand.cable_stiffness_n_per_mm",
        "is required with actuation = \"elastic_cable\"",
    );
    rejects(
        "stiffness_without_elastic",
        &with_joint_keys("cable_stiffness_n_per_mm = 5.0"),
        "hand.cable_stiffness_n_per_mm",
        "is used only with actuation = \"elastic_cable\"",
    );
    rejects(
        "zero_cable_stiffness",
        &with_joint_keys("actuation = \"elastic_cable\"\ncable_stiffness_n_per_mm = 0.0"),
        "hand.cable_stiffness_n_per_mm",
        "must be greater than zero",
    );
}

#[test]
fn springs_that_overpower_the_cable_say_so_with_the_numbers() {
    // Not a file error but a typed outcome: the static model reports it, the pull refuses.
    let path = write(
        "overpowering",
        &with_joint_keys("joint_stiffness_nmm_per_rad = [2000.0, 1000.0]"),
    );
    let (code, out, err) = common::handrig(&["static", "--no-weakest", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("the fingers do not reach the object") && out.contains("θ_1 = 6.30°"),
        "{out}"
    );
    let (code, _, err) = common::handrig(&["pull", "--no-record", path.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("the fingers do not reach the object"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_friction_coefficient_must_be_at_least_zero_and_used_with_coulomb() {
    let base = common::TWO_PHALANX.to_string();
    rejects(
        "negative_mu",
        &format!("{base}\n[rig]\ncontact_model = \"coulomb\"\nfriction_coefficient = -0.1\n"),
        "rig.friction_coefficient",
        "must be a friction coefficient from 0 to 2",
    );
    rejects(
        "negative_palm_mu",
        &format!("{base}\n[rig]\ncontact_model = \"coulomb\"\npalm_friction_coefficient = -1.0\n"),
        "rig.palm_friction_coefficient",
        "must be a friction coefficient from 0 to 2",
    );
    rejects(
        "mu_without_coulomb",
        &format!("{base}\n[rig]\ncontact_model = \"frictionless\"\nfriction_coefficient = 0.3\n"),
        "rig.friction_coefficient",
        "is used only with contact_model = \"coulomb\"",
    );
}
