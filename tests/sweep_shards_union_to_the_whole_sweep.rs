//! `--shard K/N` splits a sweep into N parts, run as separate processes, whose union is the
//! unsharded run row for row and bit for bit; the index can come from the cluster's
//! environment; `--resume` skips finished parts.

mod common;

use common::{crate_file, fresh_dir, read_parquet, Cell};
use std::process::Command;

const BODY: &str = r#"
directions_deg = [90.0]
[[vary]]
key = "hand.pulley_radii_mm[1]"
values = [4.0, 5.0, 6.0]
[[vary]]
key = "hand.cable_tension_n"
sample = { from = 15.0, to = 30.0 }
[[vary]]
key = "hand.thickness_mm"      # the last design of each pulley radius is invalid
values = [8.5, -2.0]
[sampling]
method = "METHOD"
samples = 2
seed = 11
"#;

fn sweep_cmd(sweep: &str, out: &str, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_handrig"));
    c.args(["sweep", sweep, "--out", out, "--quiet"])
        .args(extra);
    c.env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX");
    c
}

#[test]
fn four_shards_in_four_processes_union_to_the_unsharded_run() {
    shards_union_to_the_unsharded_run("latin_hypercube");
}

#[test]
fn the_shards_of_a_sobol_sweep_union_to_the_unsharded_run() {
    shards_union_to_the_unsharded_run("sobol");
}

fn shards_union_to_the_unsharded_run(method: &str) {
    let dir = fresh_dir(&format!("sweep-shards-{method}"));
    let sweep = dir.join("sweep.toml");
    let text = format!(
        "base = {:?}\n{}",
        crate_file("scenarios/two_phalanx.toml"),
        BODY.replace("METHOD", method)
    );
    std::fs::write(&sweep, text).unwrap();
    let (sweep, out) = (sweep.to_str().unwrap(), dir.join("out"));
    let out = out.to_str().unwrap();
    let mut children = vec![sweep_cmd(sweep, &format!("{out}/whole"), &[])
        .spawn()
        .unwrap()];
    for k in 1..=3 {
        let shard = format!("{k}/4");
        children.push(sweep_cmd(sweep, out, &["--shard", &shard]).spawn().unwrap());
    }
    // The fourth from a Slurm array's 0-based task id.
    let mut slurm = sweep_cmd(sweep, out, &["--shard", "4"]);
    children.push(slurm.env("SLURM_ARRAY_TASK_ID", "3").spawn().unwrap());
    for mut c in children {
        assert!(c.wait().unwrap().success());
    }
    let (cols, whole, _) = read_parquet(&dir.join("out/whole/part-1-of-1.parquet"));
    assert_eq!(whole.len(), 12);
    let mut union = Vec::new();
    for k in 1..=4 {
        let (c, rows, meta) = read_parquet(&dir.join(format!("out/part-{k}-of-4.parquet")));
        assert_eq!(c, cols);
        assert_eq!(meta["handrig.shard"], format!("{k}/4"));
        assert_eq!(rows.len(), 3);
        for r in &rows {
            assert!(matches!(r[0], Cell::Id(id) if id % 4 == k - 1), "{r:?}");
        }
        union.extend(rows);
    }
    union.sort_by_key(|r| match r[0] {
        Cell::Id(id) => id,
        _ => unreachable!(),
    });
    assert_eq!(union, whole);
    // design_id = p × 2 + s: the sampled tensions lie in their box, one per half, and every
    // point of the product sees the same two.
    let tension = |r: &Vec<Cell>| r[2].f64().unwrap();
    assert!(whole.iter().all(|r| (15.0..30.0).contains(&tension(r))));
    let (a, b) = (tension(&whole[0]), tension(&whole[1]));
    assert!((a < 22.5) != (b < 22.5), "{a} {b}");
    for pair in whole.chunks(2) {
        assert_eq!((tension(&pair[0]), tension(&pair[1])), (a, b));
    }

    // --resume skips a finished part and leaves it as it was.
    let part = dir.join("out/part-2-of-4.parquet");
    let before = std::fs::metadata(&part).unwrap().modified().unwrap();
    let o = sweep_cmd(sweep, out, &["--shard", "2/4", "--resume", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("\"skipped\":true"));
    assert_eq!(
        std::fs::metadata(&part).unwrap().modified().unwrap(),
        before
    );
    // No temporary file is left behind.
    let names: Vec<String> = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
}
