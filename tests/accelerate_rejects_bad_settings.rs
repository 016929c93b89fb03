//! Bad EURON holding-test settings are rejected with located errors (file, line, key, value,
//! rule), exit code 2 and no results: a zero or negative object mass, a non-positive jerk, loss
//! distance or acceleration bound, an unknown key.

mod common;

fn rejects(name: &str, text: &str, key: &str, value: &str, rule: &str) {
    let dir = common::fresh_dir(&format!("accel-bad-{name}"));
    let path = common::write_scenario(&dir, name, text);
    let (code, out, err) = common::handrig(&["accelerate", path.to_str().unwrap(), "--no-record"]);
    assert_eq!(code, 2, "{name}: exit code; stderr: {err}");
    assert!(out.is_empty(), "{name}: printed results: {out}");
    assert!(!err.contains("panicked"), "{name}: {err}");
    let file = path.display().to_string();
    let located = err
        .lines()
        .map(|l| l.trim_start_matches("error: "))
        .any(|l| {
            l.starts_with(&format!("{file}:"))
                && l.contains(&format!("`{key}` = {value}"))
                && l.contains(rule)
        });
    assert!(
        located,
        "{name}: no line `{file}:L:C: `{key}` = {value}: {rule}` in: {err}"
    );
}

fn with_object_mass(mass: &str) -> String {
    common::two_phalanx_with(
        "radius_mm = 65.0",
        &format!("radius_mm = 65.0\nmass_g = {mass}"),
    )
}

fn with_accelerate(section: &str) -> String {
    format!("{}\n[accelerate]\n{section}\n", common::TWO_PHALANX)
}

#[test]
fn a_zero_or_negative_mass_is_located() {
    rejects(
        "zero_mass",
        &with_object_mass("0.0"),
        "object.mass_g",
        "0.0",
        "greater than zero",
    );
    rejects(
        "neg_mass",
        &with_object_mass("-5.0"),
        "object.mass_g",
        "-5.0",
        "greater than zero",
    );
    rejects(
        "nan_mass",
        &with_object_mass("nan"),
        "object.mass_g",
        "nan",
        "finite",
    );
}

#[test]
fn bad_ramp_settings_are_located() {
    rejects(
        "zero_jerk",
        &with_accelerate("jerk_m_per_s3 = 0.0"),
        "accelerate.jerk_m_per_s3",
        "0.0",
        "greater than zero",
    );
    rejects(
        "neg_jerk",
        &with_accelerate("jerk_m_per_s3 = -1.0"),
        "accelerate.jerk_m_per_s3",
        "-1.0",
        "greater than zero",
    );
    rejects(
        "neg_loss",
        &with_accelerate("loss_distance_mm = -3.0"),
        "accelerate.loss_distance_mm",
        "-3.0",
        "greater than zero",
    );
    rejects(
        "zero_amax",
        &with_accelerate("max_acceleration_m_per_s2 = 0.0"),
        "accelerate.max_acceleration_m_per_s2",
        "0.0",
        "greater than zero",
    );
}

#[test]
fn an_unknown_key_and_a_bad_jerk_flag_are_refused() {
    let dir = common::fresh_dir("accel-bad-key");
    let path = common::write_scenario(&dir, "typo", &with_accelerate("jerk_mm_per_s3 = 1.0"));
    let (code, _, err) = common::handrig(&["accelerate", path.to_str().unwrap(), "--no-record"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("jerk_mm_per_s3") && err.contains("unknown field"),
        "{err}"
    );
    let (code, out, err) = common::handrig(&["accelerate", "--jerk", "0", "--no-record"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty() && err.contains("--jerk"), "{err}");
}
