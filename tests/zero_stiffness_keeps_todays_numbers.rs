//! Real fingers must not move the paper's idealised finger: with no springs (or springs of zero
//! stiffness, whatever their rest angle), the default stops and a constant tension, `static
//! --json` gives the numbers it gave before springs, stops and cables existed.
//! - The two spellings of the idealised finger (no keys, or every key at its idealised value)
//!   agree bit for bit.
//! - Both agree with the references in `tests/golden/`, written by the last version without
//!   real fingers (commit 87b80b9), to [`EVENT_SLACK`]. They agreed bit for bit until the
//!   contact changes were located by the feasibility margins instead of bisection (both to
//!   1e-9 m, so the events moved by up to 0.9 nm and the peaks at them by up to 0.35 µN).
//!
//! The weakest-direction search is left out (`--no-weakest`), because the proximal stop changes
//! the three-phalanx hand's answer there (see `the_weakest_direction_is_a_limit.rs`).

mod common;

use serde_json::Value;

/// How far a number may be from the references (in its unit, mm or N): twice the event
/// tolerance of 1e-9 m, in mm, which also bounds the forces at the events (about 400 N/m times
/// 1e-9 m) with room to spare. Counts, names and contact labels must be equal.
const EVENT_SLACK: f64 = 2e-6;

/// Every value of `reference` is in `new` at the same path, within `slack` (0: equal to the
/// bit); `new` may have more keys. `skip` lists keys whose values may differ (the file name).
fn contains(
    reference: &Value,
    new: &Value,
    (path, skip, slack): (&str, &[&str], f64),
    diffs: &mut Vec<String>,
) {
    match (reference, new) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, va) in a {
                if skip.contains(&k.as_str()) {
                    continue;
                }
                match b.get(k) {
                    Some(vb) => contains(va, vb, (&format!("{path}.{k}"), skip, slack), diffs),
                    None => diffs.push(format!("{path}.{k} is missing")),
                }
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                diffs.push(format!("{path}: {} entries, now {}", a.len(), b.len()));
                return;
            }
            for (i, (va, vb)) in a.iter().zip(b).enumerate() {
                contains(va, vb, (&format!("{path}[{i}]"), skip, slack), diffs);
            }
        }
        (Value::Number(a), Value::Number(b))
            if a.as_f64().map(f64::to_bits) != b.as_f64().map(f64::to_bits) =>
        {
            let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            if (x - y).abs() > slack || x.is_nan() != y.is_nan() {
                diffs.push(format!("{path}: {a}, now {b}"))
            }
        }
        (Value::Number(_), Value::Number(_)) => {}
        (a, b) if a != b => diffs.push(format!("{path}: {a}, now {b}")),
        _ => {}
    }
}

fn static_json(file: &str) -> Value {
    let (code, out, err) = common::handrig(&["static", file, "--json", "--quiet", "--no-weakest"]);
    assert_eq!(code, 0, "{file}: {err}");
    serde_json::from_str(&out).unwrap()
}

/// The scenario with every real-finger key written out at its idealised value: zero springs
/// with rest angles inside the stops, the default stops, a constant tension.
fn with_explicit_defaults(file: &str, dir: &std::path::Path) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    let n = text
        .lines()
        .find(|l| l.starts_with("phalanx_lengths_mm"))
        .map(|l| l.matches(',').count() + 1)
        .unwrap();
    let zeros = vec!["0.0"; n].join(", ");
    let rest: Vec<String> = (0..n).map(|j| format!("{}.0", 5 * (j + 1))).collect();
    let limits: Vec<&str> = (0..n)
        .map(|j| {
            if j == 0 {
                "[0.0, 170.0]"
            } else {
                "[-10.0, 170.0]"
            }
        })
        .collect();
    let keys = format!(
        "joint_stiffness_nmm_per_rad = [{zeros}]\njoint_rest_angles_deg = [{}]\njoint_limits_deg = [{}]\nactuation = \"constant_tension\"\n",
        rest.join(", "),
        limits.join(", ")
    );
    let text = text.replacen("[hand]\n", &format!("[hand]\n{keys}"), 1);
    let path = dir.join(std::path::Path::new(file).file_name().unwrap());
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn the_idealised_finger_gives_the_numbers_it_gave_before_real_fingers() {
    let dir = common::fresh_dir("zero_stiffness");
    for name in [
        "two_phalanx",
        "three_phalanx",
        "three_phalanx_table2_rounded",
    ] {
        let golden = format!("tests/golden/{name}-static-before-real-fingers.json");
        let reference: Value =
            serde_json::from_str(&std::fs::read_to_string(&golden).unwrap()).unwrap();
        let file = format!("scenarios/{name}.toml");
        let as_shipped = static_json(&file);
        let spelled_out = static_json(&with_explicit_defaults(&file, &dir));
        for (what, reference, new, slack) in [
            (
                "zero springs against no springs",
                &as_shipped,
                &spelled_out,
                0.0,
            ),
            (
                "as shipped against the golden file",
                &reference,
                &as_shipped,
                EVENT_SLACK,
            ),
            (
                "zero springs against the golden file",
                &reference,
                &spelled_out,
                EVENT_SLACK,
            ),
        ] {
            let mut diffs = Vec::new();
            contains(reference, new, ("", &["file"], slack), &mut diffs);
            assert!(
                diffs.is_empty(),
                "{name}, {what} ({golden}): {} values differ by more than {slack}:\n{}",
                diffs.len(),
                diffs[..diffs.len().min(20)].join("\n")
            );
        }
    }
}
