//! Helpers shared by the test files: running the binary, fresh temporary folders, and the
//! built-in scenario with changed keys. (Each test file compiles this module on its own, so not
//! every helper is used by every file.)
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The shipped two-phalanx scenario, the base of every changed scenario.
pub const TWO_PHALANX: &str = include_str!("../../scenarios/two_phalanx.toml");

/// Run `handrig ARGS`: (exit code, −1 if killed; stdout; stderr).
pub fn handrig(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args(args)
        .output()
        .expect("the handrig binary runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// [`handrig`] with success as a flag.
pub fn handrig_ok(args: &[&str]) -> (bool, String, String) {
    let (code, out, err) = handrig(args);
    (code == 0, out, err)
}

/// An empty folder of this test process, `handrig-<tag>-<pid>` in the temporary folder.
pub fn fresh_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("handrig-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a temporary folder");
    d
}

/// The two-phalanx scenario with `from` replaced by `to` (which must be in it).
pub fn two_phalanx_with(from: &str, to: &str) -> String {
    assert!(TWO_PHALANX.contains(from), "base scenario has no `{from}`");
    TWO_PHALANX.replacen(from, to, 1)
}

/// Write scenario `text` as `dir/name.toml`.
pub fn write_scenario(dir: &Path, name: &str, text: &str) -> PathBuf {
    std::fs::create_dir_all(dir).expect("the folder");
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).expect("the scenario file");
    p
}

/// The two-phalanx scenario cut short at `max_travel_mm`, written as `dir/short.toml`: a quick
/// pull for recording tests.
pub fn short_scenario(dir: &Path, max_travel_mm: f64) -> PathBuf {
    let text = two_phalanx_with(
        "speed_mm_per_s = 1.76",
        &format!("speed_mm_per_s = 1.76\nmax_travel_mm = {max_travel_mm:?}"),
    );
    write_scenario(dir, "short", &text)
}

/// The features of the failed checks in a JSON list of checks (`handrig compare --json`'s
/// `checks`, or a pull's `deviation.checks` and `baseline.checks`).
pub fn failed_features(checks: &serde_json::Value) -> Vec<String> {
    checks
        .as_array()
        .expect("a list of checks")
        .iter()
        .filter(|c| c["pass"] == false)
        .filter_map(|c| c["feature"].as_str().map(str::to_string))
        .collect()
}
