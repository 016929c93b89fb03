//! A sweep killed inside its part (a pre-empted cluster task) goes on with `--resume` from the
//! chunks it had finished, and the part comes out byte for byte as an uninterrupted run writes
//! it; checkpoints of another sweep file are refused, and without `--resume` the part starts
//! afresh.

mod common;

use common::{crate_file, fresh_dir, handrig_ok};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// 100 three-phalanx designs (about 3 s on 2 cores) in chunks of 5.
const CHUNK: &str = "5";

fn sweep_args<'a>(sweep: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "sweep",
        sweep,
        "--out",
        out,
        "--csv",
        "--chunk-designs",
        CHUNK,
        "--quiet",
    ]
}

/// The finished chunk files of `part-1-of-1` in `out`.
fn chunks(out: &Path) -> usize {
    std::fs::read_dir(out.join(".part-1-of-1.chunks")).map_or(0, |d| {
        d.filter_map(Result::ok)
            .filter(|e| e.file_name().to_string_lossy().ends_with("-5.parquet"))
            .count()
    })
}

/// Start the sweep and kill it (SIGKILL: nothing of it runs after) once it has finished
/// `at_least` chunks; false if it finished the whole part first.
fn run_and_kill(sweep: &str, out: &Path, at_least: usize) -> bool {
    let out_s = out.to_str().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args(sweep_args(sweep, out_s))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while chunks(out) < at_least {
        if child.try_wait().unwrap().is_some() || start.elapsed() > Duration::from_secs(120) {
            return false;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    !out.join("part-1-of-1.parquet").exists()
}

fn resumed_designs(json: &str) -> u64 {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    v["resumed_designs"].as_u64().unwrap()
}

#[test]
fn a_killed_sweep_resumes_inside_its_part_and_writes_the_same_bytes() {
    let dir = fresh_dir("sweep-resume");
    let sweep = crate_file("sweeps/three_phalanx_ratios.toml");
    let whole = dir.join("whole");
    let (ok, _, err) = handrig_ok(&sweep_args(&sweep, whole.to_str().unwrap()));
    assert!(ok, "{err}");
    assert!(
        !whole.join(".part-1-of-1.chunks").exists(),
        "checkpoints left behind"
    );

    let cut = dir.join("cut");
    assert!(
        run_and_kill(&sweep, &cut, 3),
        "the sweep finished before it could be killed"
    );
    let mut args = sweep_args(&sweep, cut.to_str().unwrap());
    args.extend(["--resume", "--json"]);
    let (ok, json, err) = handrig_ok(&args);
    assert!(ok, "{err}");
    let resumed = resumed_designs(&json);
    assert!((15..100).contains(&resumed), "{resumed} designs resumed");
    for name in ["part-1-of-1.parquet", "part-1-of-1.csv"] {
        let (a, b) = (
            std::fs::read(whole.join(name)).unwrap(),
            std::fs::read(cut.join(name)).unwrap(),
        );
        assert!(
            a == b,
            "{name}: the resumed part differs from the whole run's"
        );
    }
    // Nothing of the interrupted run is left: no checkpoints, no half-written files.
    let left: Vec<String> = std::fs::read_dir(&cut)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn checkpoints_of_another_sweep_are_refused_and_ignored_without_resume() {
    let dir = fresh_dir("sweep-resume-other");
    let text = std::fs::read_to_string(crate_file("sweeps/three_phalanx_ratios.toml")).unwrap();
    let base = crate_file("scenarios/three_phalanx.toml");
    let text = text
        .lines()
        .map(|l| match l.starts_with("base") {
            true => format!("base = {base:?}"),
            false => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    let first = dir.join("first.toml");
    std::fs::write(&first, &text).unwrap();
    let out = dir.join("out");
    assert!(
        run_and_kill(first.to_str().unwrap(), &out, 1),
        "the sweep finished before it could be killed"
    );
    // The same designs, another file (a comment more): its sha256 differs.
    let second = dir.join("second.toml");
    std::fs::write(&second, format!("# edited\n{text}\n")).unwrap();
    let mut args = sweep_args(second.to_str().unwrap(), out.to_str().unwrap());
    args.push("--resume");
    let (ok, _, err) = handrig_ok(&args);
    assert!(!ok, "resumed from another sweep's checkpoints");
    assert!(
        err.contains("chunk-0-5.parquet") && err.contains("another sweep file"),
        "{err}"
    );
    // Without --resume the part starts afresh and is complete.
    args.pop();
    args.push("--json");
    let (ok, json, err) = handrig_ok(&args);
    assert!(ok, "{err}");
    assert_eq!(resumed_designs(&json), 0);
    assert!(out.join("part-1-of-1.parquet").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
