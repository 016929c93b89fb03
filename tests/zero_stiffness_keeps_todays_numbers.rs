//! Real fingers must not move the paper's idealised finger: with no springs (or springs of zero
//! stiffness, whatever their rest angle), the default stops and a constant tension, `static
//! --json` gives every number it gave before springs, stops and cables existed, bit for bit.
//! The references in `tests/golden/` were written by the last version without them
//! (commit 87b80b9); the weakest-direction search is left out (`--no-weakest`), because the
//! proximal stop changes the three-phalanx hand's answer there (see
//! `the_weakest_direction_is_a_limit.rs`).

mod common;

use serde_json::Value;

/// Every value of `reference` is in `new` at the same path, equal to the bit; `new` may have
/// more keys. `skip` lists keys whose values may differ (the file name).
fn contains(reference: &Value, new: &Value, path: &str, skip: &[&str], diffs: &mut Vec<String>) {
    match (reference, new) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, va) in a {
                if skip.contains(&k.as_str()) {
                    continue;
                }
                match b.get(k) {
                    Some(vb) => contains(va, vb, &format!("{path}.{k}"), skip, diffs),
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
                contains(va, vb, &format!("{path}[{i}]"), skip, diffs);
            }
        }
        (Value::Number(a), Value::Number(b))
            if a.as_f64().map(f64::to_bits) != b.as_f64().map(f64::to_bits) =>
        {
            diffs.push(format!("{path}: {a}, now {b}"))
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
        for (label, path) in [
            ("as shipped", file.clone()),
            ("with zero springs", with_explicit_defaults(&file, &dir)),
        ] {
            let mut diffs = Vec::new();
            contains(&reference, &static_json(&path), "", &["file"], &mut diffs);
            assert!(
                diffs.is_empty(),
                "{name} {label}: {} values differ from {golden}:\n{}",
                diffs.len(),
                diffs[..diffs.len().min(20)].join("\n")
            );
        }
    }
}
