//! The scenario parser and validator never panic: thousands of generated and mutated files
//! (proptest) give either a valid scenario or an error with a located problem; a corpus of
//! interesting cases in `tests/corpus/` gives exactly the expected verdict; `handrig check` reports
//! every problem of a file.
//!
//! CI runs 1500 cases per property with a fixed seed (`PROPTEST_RNG_SEED` in `.ci/run`); a longer
//! run with a random seed: `PROPTEST_CASES=100000 cargo test --release --test
//! scenario_files_never_crash_the_parser`.

use handrig::statics::grasp::find_grasp;
use handrig::statics::StaticModel;
use handrig::Scenario;
use proptest::prelude::*;
use std::process::Command;

const BASE: &str = include_str!("../scenarios/three_phalanx.toml");

/// Parse and validate, asserting the contract: no panic; a valid scenario, or problems that
/// each name a line inside the file and a key.
fn verdict(text: &str) -> Result<Scenario, Vec<String>> {
    let r = std::panic::catch_unwind(|| Scenario::from_str_named(text, "fuzz.toml"));
    let r = r.unwrap_or_else(|_| panic!("panicked on:\n{text}"));
    match r {
        Ok(s) => {
            assert!(s.hand.phalanges() >= 1 && s.hand.phalanges() <= 16);
            assert!(s.object_radius_m > 0.0 && s.object_radius_m.is_finite());
            Ok(s)
        }
        Err(e) => {
            let lines = text.lines().count().max(1) + 1;
            let msg = e.to_string();
            assert!(msg.starts_with("fuzz.toml:"), "{msg}");
            assert!(!e.problems().is_empty(), "an error without problems: {msg}");
            for p in e.problems() {
                assert!(
                    p.line >= 1 && p.line <= lines,
                    "line {} of {lines}: {msg}",
                    p.line
                );
                assert!(!p.rule.is_empty());
            }
            Err(e.problems().iter().map(|p| p.key.clone()).collect())
        }
    }
}

fn value_token() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|x| format!("{x:?}")),
        (-1000i64..1000).prop_map(|x| x.to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("0.0".to_string()),
        Just("1e308".to_string()),
        Just("-5.0".to_string()),
        Just("\"22\"".to_string()),
        Just("true".to_string()),
        Just("[]".to_string()),
        Just("[80.0, 80.0]".to_string()),
        Just("[1.0, nan, 3.0]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("\"frictionless\"".to_string()),
        "[a-z_]{0,8}".prop_map(|s| s),
        prop::collection::vec(0.001f64..300.0, 0..20).prop_map(|v| format!("{v:?}")),
    ]
}

#[derive(Debug, Clone)]
enum Mutation {
    ReplaceValue(usize, String),
    DeleteLine(usize),
    DuplicateLine(usize),
    InsertBytes(usize, Vec<u8>),
    Truncate(usize),
    RenameKey(usize, String),
    AppendSection(String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), value_token()).prop_map(|(i, v)| Mutation::ReplaceValue(i, v)),
        1 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..6)).prop_map(|(i, b)| Mutation::InsertBytes(i, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        1 => (any::<usize>(), "[a-z_]{1,12}").prop_map(|(i, k)| Mutation::RenameKey(i, k)),
        1 => prop_oneof![
            Just("[rig]\ntime_step_ms = 0.5\nsample_rate_hz = 10000.0".to_string()),
            Just("[rig]\ncontact_model = \"frictionless\"\nsubsteps = 65".to_string()),
            Just("[analysis]\nweakest_step_deg = 90.0".to_string()),
            Just("[analysis]\nradius_step_mm = -1.0".to_string()),
            Just("[extra]\nx = 1".to_string()),
        ].prop_map(Mutation::AppendSection),
    ]
}

fn apply(text: &str, muts: &[Mutation]) -> Vec<u8> {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut bytes: Option<Vec<u8>> = None;
    for m in muts {
        let n = lines.len().max(1);
        match m {
            Mutation::ReplaceValue(i, v) => {
                let i = i % n;
                if let Some((k, _)) = lines[i].clone().split_once('=') {
                    lines[i] = format!("{k}= {v}");
                }
            }
            Mutation::DeleteLine(i) => {
                if !lines.is_empty() {
                    lines.remove(i % n);
                }
            }
            Mutation::DuplicateLine(i) => {
                if !lines.is_empty() {
                    let l = lines[i % n].clone();
                    lines.insert(i % n, l);
                }
            }
            Mutation::RenameKey(i, key) => {
                let i = i % n;
                if let Some((_, v)) = lines[i].clone().split_once('=') {
                    lines[i] = format!("{key} ={v}");
                }
            }
            Mutation::AppendSection(s) => lines.push(s.clone()),
            Mutation::InsertBytes(..) | Mutation::Truncate(_) => {}
        }
    }
    let mut b = lines.join("\n").into_bytes();
    for m in muts {
        match m {
            Mutation::InsertBytes(i, ins) => {
                let at = i % (b.len() + 1);
                b.splice(at..at, ins.iter().copied());
            }
            Mutation::Truncate(i) => {
                let at = i % (b.len() + 1);
                b.truncate(at);
            }
            _ => {}
        }
        bytes = Some(b.clone());
    }
    bytes.unwrap_or(b)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(1500),
        ..ProptestConfig::default()
    })]

    #[test]
    fn mutated_scenarios_give_a_scenario_or_an_error(muts in prop::collection::vec(mutation(), 1..5)) {
        let bytes = apply(BASE, &muts);
        // Scenario files are read as UTF-8 text; anything else is an I/O-level error.
        if let Ok(text) = String::from_utf8(bytes) {
            if let Ok(s) = verdict(&text) {
                // A valid few-phalanx hand is solvable without panicking.
                if s.hand.phalanges() <= 3 {
                    let model = StaticModel::new(&s.hand, s.object_radius_m);
                    let _ = find_grasp(&model);
                }
            }
        }
    }

    #[test]
    fn generated_hands_are_validated(
        n in 0usize..20,
        m in 0usize..20,
        b in -50.0f64..250.0,
        t in -5.0f64..30.0,
        fa in -10.0f64..100.0,
        l in 0.0f64..150.0,
        r in -10.0f64..400.0,
        w in -10.0f64..200.0,
    ) {
        let lengths = vec![l; n];
        let radii: Vec<f64> = (0..m).map(|k| 10.0 / (k + 1) as f64).collect();
        let text = format!(
            "name = \"gen\"\n[hand]\nhalf_palm_width_mm = {b:?}\nthickness_mm = {t:?}\ncable_tension_n = {fa:?}\nphalanx_lengths_mm = {lengths:?}\npulley_radii_mm = {radii:?}\n[object]\nradius_mm = {r:?}\n[pull]\ndirections_deg = [{w:?}]\nspeed_mm_per_s = 1.76\n"
        );
        match verdict(&text) {
            Ok(s) => {
                prop_assert!(n == m && (1..=16).contains(&n));
                prop_assert!(b > 0.0 && t > 0.0 && fa > 0.0 && l > 0.0 && r > 0.0 && w > 0.0 && w < 180.0);
                prop_assert!(b < s.hand.finger_length_m() * 1e3);
            }
            Err(keys) => prop_assert!(!keys.is_empty()),
        }
    }
}

#[test]
fn the_corpus_of_interesting_cases_gives_the_expected_verdicts() {
    let mut n = 0;
    for entry in std::fs::read_dir("tests/corpus").unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        let expect = text
            .lines()
            .next()
            .unwrap_or("")
            .trim_start_matches("# expect:")
            .trim()
            .to_string();
        let result = Scenario::from_file(&path);
        if expect == "ok" {
            assert!(result.is_ok(), "{}: {:?}", path.display(), result.err());
        } else {
            let err = result
                .err()
                .unwrap_or_else(|| panic!("{}: accepted", path.display()));
            let msg = err.to_string();
            assert!(msg.contains(&path.display().to_string()), "{msg}");
            let keys: Vec<&str> = err.problems().iter().map(|p| p.key.as_str()).collect();
            for want in expect.trim_start_matches("error").split_whitespace() {
                assert!(
                    keys.contains(&want),
                    "{}: expected a problem with `{want}`, got {keys:?}: {msg}",
                    path.display()
                );
            }
        }
        n += 1;
    }
    assert!(n >= 8);
}

#[test]
fn check_reports_every_problem_of_every_file() {
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args([
            "check",
            "scenarios/two_phalanx.toml",
            "tests/corpus/nan_everywhere.toml",
            "tests/corpus/bad_rig_section.toml",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stdout.contains("scenarios/two_phalanx.toml: ok"),
        "{stdout}"
    );
    assert!(
        stderr.contains("tests/corpus/nan_everywhere.toml: 3 problem(s)"),
        "{stderr}"
    );
    assert!(
        stderr
            .contains("tests/corpus/bad_rig_section.toml:15:17: `rig.contact_model` = \"sticky\""),
        "{stderr}"
    );
    assert!(
        stderr.contains("`rig.substeps` = 0: must be an integer from 1 to 64"),
        "{stderr}"
    );
    let ok = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args([
            "check",
            "scenarios/two_phalanx.toml",
            "scenarios/three_phalanx.toml",
        ])
        .output()
        .unwrap();
    assert!(ok.status.success());
}
