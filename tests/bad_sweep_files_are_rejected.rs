//! A bad sweep file is an error located at its file, line and key, with the value and the rule
//! it breaks, and exit code 2; nothing is evaluated.

mod common;

use common::{crate_file, fresh_dir, handrig};

/// Run a sweep file `body` (after its `base` line, line 1) and return its stderr; the exit code
/// must be 2.
fn rejected(tag: &str, body: &str) -> (String, String) {
    let dir = fresh_dir(&format!("bad-sweep-{tag}"));
    let file = dir.join("sweep.toml");
    let text = format!(
        "base = {:?}\n{body}",
        crate_file("scenarios/two_phalanx.toml")
    );
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let (code, _, err) = handrig(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{tag}: {err}");
    assert!(!out.exists(), "{tag}: nothing is written");
    (file.display().to_string(), err)
}

fn assert_located(tag: &str, body: &str, at: &str, rule: &str) {
    let (file, err) = rejected(tag, body);
    let want = format!("{file}:{at}");
    assert!(err.contains(&want), "{tag}: wanted `{want}` in\n{err}");
    assert!(err.contains(rule), "{tag}: wanted `{rule}` in\n{err}");
}

#[test]
fn unknown_keys_are_located() {
    assert_located(
        "unknown-top",
        "colour = 1\n",
        "2:1: `colour`",
        "unknown field `colour`",
    );
    assert_located(
        "unknown-in-vary",
        "[[vary]]\nkey = \"hand.thickness_mm\"\nvalues = [8.0]\nstep = 2\n",
        "5:1:",
        "unknown field `step`",
    );
}

#[test]
fn a_key_that_is_not_in_the_scenario_format_is_located() {
    assert_located(
        "no-such-key",
        "[[vary]]\nkey = \"hand.finger_colour\"\nvalues = [1.0]\n",
        "3:7: `vary[0].key` = \"hand.finger_colour\"",
        "is not a key of the scenario format that a sweep can vary",
    );
    assert_located(
        "index-out-of-range",
        "[[vary]]\nkey = \"hand.pulley_radii_mm[2]\"\nvalues = [1.0]\n",
        "3:7: `vary[0].key`",
        "index 2 is out of range: the base hand has 2 phalanges",
    );
    assert_located(
        "rig-key",
        "[[vary]]\nkey = \"rig.time_step_ms\"\nvalues = [1.0]\n",
        "3:7:",
        "[rig] keys do not change its numbers",
    );
}

#[test]
fn ranges_with_from_above_to_or_zero_steps_are_located() {
    assert_located(
        "from-above-to",
        "[[vary]]\nkey = \"hand.thickness_mm\"\nrange = { from = 9.0, to = 8.0, steps = 3 }\n",
        "4:9: `vary[0].range`",
        "from must not exceed to: 9 > 8",
    );
    assert_located(
        "zero-steps",
        "[[vary]]\nkey = \"hand.thickness_mm\"\nrange = { from = 8.0, to = 9.0, steps = 0 }\n",
        "4:41: `vary[0].range.steps` = 0",
        "must be at least 2",
    );
    assert_located(
        "two-kinds",
        "[[vary]]\nkey = \"hand.thickness_mm\"\nvalues = [8.0]\nrange = { from = 8.0, to = 9.0, steps = 2 }\n",
        "3:7: `vary[0]`",
        "exactly one of",
    );
}

#[test]
fn a_fixed_total_smaller_than_its_parts_is_located() {
    assert_located(
        "total-too-small",
        "[[fixed_total]]\nkeys = [\"hand.phalanx_lengths_mm[0]\", \"hand.phalanx_lengths_mm[1]\"]\ntotal = 100.0\n\
         [[vary]]\nkey = \"hand.phalanx_lengths_mm[0]\"\nvalues = [60.0, 120.0]\n",
        "4:9: `fixed_total[0].total` = 100.0",
        "is smaller than its parts",
    );
}

#[test]
fn more_designs_than_the_limit_need_yes() {
    let body = "[[vary]]\nkey = \"hand.thickness_mm\"\nrange = { from = 5.0, to = 9.0, steps = 4000 }\n\
                [[vary]]\nkey = \"object.radius_mm\"\nrange = { from = 50.0, to = 70.0, steps = 4000 }\n";
    assert_located(
        "too-many",
        body,
        "2:1: `vary`",
        "the sweep has 16000000 designs (4000 × 4000), more than the limit of 10000000",
    );
}

#[test]
fn an_invalid_base_scenario_is_reported_with_its_own_location() {
    let dir = fresh_dir("bad-sweep-base");
    let base = dir.join("base.toml");
    let scenario = common::two_phalanx_with("thickness_mm = 8.5", "thickness_mm = -8.5");
    std::fs::write(&base, scenario).unwrap();
    let file = dir.join("sweep.toml");
    std::fs::write(&file, "base = \"base.toml\"\n").unwrap();
    let (code, _, err) = handrig(&["sweep", file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("sweep.toml:1: `base`: the base scenario is invalid"),
        "{err}"
    );
    assert!(
        err.contains("base.toml:7:16: `hand.thickness_mm` = -8.5"),
        "{err}"
    );
}

/// A sampled key and a `[sampling]` table with `method`, `samples` and `seed` (lines 2-8).
fn sampled(method: &str, samples: &str, seed: &str) -> String {
    format!(
        "[[vary]]\nkey = \"hand.thickness_mm\"\nsample = {{ from = 8.0, to = 9.0 }}\n\
         [sampling]\nmethod = {method:?}\nsamples = {samples}\nseed = {seed}\n"
    )
}

#[test]
fn an_unknown_sampling_method_lists_the_known_ones() {
    assert_located(
        "unknown-method",
        &sampled("halton", "4", "1"),
        "6:10: `sampling.method` = \"halton\"",
        "must be one of \"latin_hypercube\", \"sobol\"",
    );
}

#[test]
fn a_sobol_sweep_beyond_the_sequence_or_its_seed_is_located() {
    assert_located(
        "sobol-too-long",
        &sampled("sobol", "65537", "1"),
        "7:11: `sampling.samples` = 65537",
        "must be at most 65536 (2^16) with method = \"sobol\"",
    );
    assert_located(
        "sobol-seed",
        &sampled("sobol", "64", "4294967296"),
        "8:8: `sampling.seed` = 4294967296",
        "must be at most 4294967295 with method = \"sobol\"",
    );
    // Both at once: every problem is reported.
    let (_, err) = rejected("sobol-both", &sampled("sobol", "65537", "-1"));
    assert!(
        err.contains("`sampling.samples`") && err.contains("`sampling.seed` = -1: must be >= 0"),
        "{err}"
    );
    // The Latin hypercube has neither bound.
    let dir = fresh_dir("sobol-lhs-long");
    let file = dir.join("sweep.toml");
    let text = format!(
        "base = {:?}\n{}",
        crate_file("scenarios/two_phalanx.toml"),
        sampled("latin_hypercube", "65537", "4294967296")
    );
    std::fs::write(&file, text).unwrap();
    let (code, out, err) = handrig(&["sweep", file.to_str().unwrap(), "--show-design", "65536"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("thickness_mm = "), "{out}");
}

#[test]
fn a_value_of_the_wrong_kind_for_its_key_is_located_with_the_allowed_values() {
    let actuations = "\"constant_tension\", \"elastic_cable\", \"locked\"";
    assert_located(
        "actuation-number",
        "[[vary]]\nkey = \"hand.actuation\"\nvalues = [1.0]\n",
        "4:11: `vary[0].values[0]` = 1.0",
        &format!("must be one of {actuations} (the values of `hand.actuation`)"),
    );
    assert_located(
        "actuation-unknown",
        "[[vary]]\nkey = \"hand.actuation\"\nvalues = [\"locked\", \"spring\"]\n",
        "4:21: `vary[0].values[1]` = \"spring\"",
        &format!("must be one of {actuations}"),
    );
    assert_located(
        "corner-number",
        "[[vary]]\nkey = \"hand.fingertip_corner\"\nvalues = [true, 0]\n",
        "4:17: `vary[0].values[1]` = 0",
        "must be true or false (the values of `hand.fingertip_corner`)",
    );
    assert_located(
        "thickness-text",
        "[[vary]]\nkey = \"hand.thickness_mm\"\nvalues = [8.0, \"thick\"]\n",
        "4:16: `vary[0].values[1]` = \"thick\"",
        "must be a number (the values of `hand.thickness_mm`)",
    );
}

#[test]
fn a_range_or_sample_of_a_name_or_flag_is_located() {
    assert_located(
        "actuation-range",
        "[[vary]]\nkey = \"hand.actuation\"\nrange = { from = 0.0, to = 1.0, steps = 2 }\n",
        "4:9: `vary[0].range`",
        "`hand.actuation` is not a number: list its values with `values = [...]` (one of \"constant_tension\"",
    );
    assert_located(
        "corner-sample",
        "[[vary]]\nkey = \"hand.fingertip_corner\"\nsample = { from = 0.0, to = 1.0 }\n\
         [sampling]\nmethod = \"sobol\"\nsamples = 4\nseed = 1\n",
        "4:10: `vary[0].sample`",
        "`hand.fingertip_corner` is not a number: list its values with `values = [...]` (true or false)",
    );
    assert_located(
        "actuation-in-a-total",
        "[[fixed_total]]\nkeys = [\"hand.actuation\", \"hand.thickness_mm\"]\ntotal = 10.0\n",
        "3:9: `fixed_total[0].keys[0]` = \"hand.actuation\"",
        "is not a number: the parts of a fixed total are numeric keys",
    );
}

#[test]
fn an_elastic_cable_needs_a_stiffness_and_a_stiffness_an_elastic_cable() {
    // The base, two_phalanx.toml, has constant tension and no cable stiffness.
    assert_located(
        "elastic-without-stiffness",
        "[[vary]]\nkey = \"hand.actuation\"\nvalues = [\"constant_tension\", \"elastic_cable\"]\n",
        "4:31: `vary[0].values[1]` = \"elastic_cable\"",
        "needs `hand.cable_stiffness_n_per_mm`: the base scenario has none; add it to the base or vary it",
    );
    assert_located(
        "stiffness-without-elastic",
        "[[vary]]\nkey = \"hand.cable_stiffness_n_per_mm\"\nvalues = [5.0]\n",
        "3:7: `vary[0].key`",
        "is used only with actuation = \"elastic_cable\"",
    );
    // Both varied: valid, and the designs without the elastic cable drop the stiffness.
    let dir = fresh_dir("elastic-with-stiffness");
    let file = dir.join("sweep.toml");
    let body = "[[vary]]\nkey = \"hand.actuation\"\nvalues = [\"elastic_cable\", \"locked\"]\n\
                [[vary]]\nkey = \"hand.cable_stiffness_n_per_mm\"\nvalues = [5.0]\n";
    let text = format!(
        "base = {:?}\n{body}",
        crate_file("scenarios/two_phalanx.toml")
    );
    std::fs::write(&file, text).unwrap();
    let show = |id: &str| handrig(&["sweep", file.to_str().unwrap(), "--show-design", id]);
    let (code, elastic, err) = show("0");
    assert_eq!(code, 0, "{err}");
    assert!(
        elastic.contains("actuation = \"elastic_cable\"")
            && elastic.contains("cable_stiffness_n_per_mm = 5.0"),
        "{elastic}"
    );
    let (code, locked, err) = show("1");
    assert_eq!(code, 0, "{err}");
    assert!(
        locked.contains("actuation = \"locked\"") && !locked.contains("cable_stiffness"),
        "{locked}"
    );
}
