//! Bad input to `handrig pareto` (and `sweep --pareto`) is an error that names the file or the
//! column, with exit code 2, never a panic.

mod common;

use common::{crate_file, fresh_dir, handrig, write_part, SyntheticRow};
use std::path::{Path, PathBuf};

fn part(dir: &Path, name: &str) -> PathBuf {
    let rows: Vec<SyntheticRow> = (0..5)
        .map(|i| {
            (
                i,
                vec![i as f64],
                0.1 * i as f64,
                1.0 - 0.1 * i as f64,
                "ok",
            )
        })
        .collect();
    let p = dir.join(name);
    write_part(&p, &["x"], &rows);
    p
}

/// Run `handrig ARGS`; it must fail with exit code 2, without a panic; returns stderr.
fn rejected(args: &[&str]) -> String {
    let (code, _, err) = handrig(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    err
}

#[test]
fn unknown_columns_are_named_with_the_parts_and_the_columns_there_are() {
    let dir = fresh_dir("pareto-bad-columns");
    let p = part(&dir, "part-1-of-1.parquet");
    let p = p.to_str().unwrap();
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let err = rejected(&[
        "pareto",
        p,
        "--out",
        out,
        "--objective",
        "min:finger_length_mm",
    ]);
    assert!(
        err.contains("--objective `finger_length_mm`: no such column in"),
        "{err}"
    );
    assert!(
        err.contains(p) && err.contains("q_grasp, f_h_refined_n_w90, q_hold"),
        "{err}"
    );
    let err = rejected(&[
        "pareto", p, "--out", out, "--map-x", "x", "--map-y", "r_2_mm",
    ]);
    assert!(err.contains("--map-y `r_2_mm`: no such column"), "{err}");
    let err = rejected(&["pareto", p, "--out", out, "--map-x", "x"]);
    assert!(err.contains("--map-x and --map-y go together"), "{err}");
    let err = rejected(&["pareto", p, "--out", out, "--objective", "q_grasp"]);
    assert!(
        err.contains("--objective `q_grasp`: write max:COLUMN or min:COLUMN"),
        "{err}"
    );
    let err = rejected(&["pareto", p, "--out", out, "--objective", "least:x"]);
    assert!(err.contains("--objective `least:x`"), "{err}");
}

#[test]
fn missing_unreadable_and_foreign_files_are_named() {
    let dir = fresh_dir("pareto-bad-files");
    let missing = dir.join("part-9-of-9.parquet");
    let err = rejected(&["pareto", missing.to_str().unwrap()]);
    assert!(
        err.contains(&format!("{}: cannot open", missing.display())),
        "{err}"
    );
    let text = dir.join("part-1-of-2.parquet");
    std::fs::write(&text, "design_id,q_grasp\n0,0.5\n").unwrap();
    let err = rejected(&["pareto", text.to_str().unwrap()]);
    assert!(
        err.contains(&format!("{}: not a readable Parquet file", text.display())),
        "{err}"
    );
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let err = rejected(&["pareto", empty.to_str().unwrap()]);
    assert!(
        err.contains("no part-*.parquet file in this folder"),
        "{err}"
    );
    // A Parquet file that is not a sweep's part: its columns are listed.
    let foreign = dir.join("curve.parquet");
    write_foreign(&foreign);
    let err = rejected(&["pareto", foreign.to_str().unwrap()]);
    let want = format!(
        "{}: not a sweep part: it has no `design_id` column (columns: force_n)",
        foreign.display()
    );
    assert!(err.contains(&want), "{err}");
    // Parts of different layouts (another sweep's inputs).
    let other = dir.join("other.parquet");
    write_part(&other, &[], &[]);
    let good = part(&dir, "good.parquet");
    let err = rejected(&["pareto", good.to_str().unwrap(), other.to_str().unwrap()]);
    assert!(
        err.contains(&format!(
            "{}: its columns differ from those of",
            other.display()
        )),
        "{err}"
    );
    // The same designs twice: the whole run and a shard.
    let again = part(&dir, "again.parquet");
    let err = rejected(&["pareto", good.to_str().unwrap(), again.to_str().unwrap()]);
    assert!(
        err.contains(&format!(
            "{}: design 0 is in an earlier part too",
            again.display()
        )),
        "{err}"
    );
}

#[test]
fn a_shard_s_front_is_refused_before_anything_runs() {
    let dir = fresh_dir("pareto-bad-shard");
    let out = dir.join("out");
    let err = rejected(&[
        "sweep",
        &crate_file("sweeps/two_phalanx_ratio_split.toml"),
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "1/4",
        "--pareto",
    ]);
    assert!(err.contains("--pareto with --shard 1/4"), "{err}");
    assert!(!out.exists(), "nothing is evaluated");
}

/// A Parquet file of one Float64 column `force_n`.
fn write_foreign(path: &Path) {
    use arrow::array::{ArrayRef, Float64Array};
    use std::sync::Arc;
    let col: ArrayRef = Arc::new(Float64Array::from(vec![1.0, 2.0]));
    let batch = arrow::record_batch::RecordBatch::try_from_iter([("force_n", col)]).unwrap();
    let mut w = parquet::arrow::ArrowWriter::try_new(
        std::fs::File::create(path).unwrap(),
        batch.schema(),
        None,
    )
    .unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
}

#[test]
fn parts_of_two_sweep_files_are_refused() {
    let dir = fresh_dir("pareto-two-sweeps");
    let mut parts = Vec::new();
    for (name, values) in [("a", "[5.0, 6.0]"), ("b", "[7.0, 8.0]")] {
        let sweep = dir.join(format!("{name}.toml"));
        let text = format!(
            "base = {:?}\ndirections_deg = [90.0]\n[[vary]]\nkey = \"hand.pulley_radii_mm[1]\"\nvalues = {values}\n",
            crate_file("scenarios/two_phalanx.toml")
        );
        std::fs::write(&sweep, text).unwrap();
        let out = dir.join(name);
        let (code, _, err) = handrig(&[
            "sweep",
            sweep.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(code, 0, "{err}");
        parts.push(out.join("part-1-of-1.parquet").display().to_string());
    }
    let err = rejected(&["pareto", &parts[0], &parts[1]]);
    assert!(
        err.contains(&format!("{}: written by another sweep file", parts[1])),
        "{err}"
    );
}

#[test]
fn a_name_or_flag_column_is_carried_to_the_front_but_is_no_objective_or_axis() {
    let dir = fresh_dir("pareto-labels");
    let sweep = dir.join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = {:?}\ndirections_deg = [90.0]\n\
             [[vary]]\nkey = \"hand.actuation\"\nvalues = [\"constant_tension\", \"locked\"]\n\
             [[vary]]\nkey = \"hand.fingertip_corner\"\nvalues = [false, true]\n\
             [[vary]]\nkey = \"hand.pulley_radii_mm[1]\"\nvalues = [4.0, 5.0]\n",
            crate_file("scenarios/two_phalanx_elastic_cable.toml")
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let (code, _, err) = handrig(&["sweep", sweep.to_str().unwrap(), "--out", out, "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let front = format!("{out}/pareto");
    for (flag, column, kind) in [
        ("--objective", "max:hand.actuation", "text"),
        (
            "--objective",
            "min:hand.fingertip_corner + q_grasp",
            "boolean",
        ),
    ] {
        let err = rejected(&["pareto", out, "--out", &front, flag, column]);
        assert!(
            err.contains(&format!(
                "a {kind} column, carried through but not a number"
            )) && err.contains("the numeric columns are hand.pulley_radii_mm[1], r_min_mm"),
            "{column}: {err}"
        );
    }
    let err = rejected(&[
        "pareto",
        out,
        "--out",
        &front,
        "--map-x",
        "hand.actuation",
        "--map-y",
        "q_hold",
    ]);
    assert!(
        err.contains("--map-x `hand.actuation`: a text column"),
        "{err}"
    );
    // The front keeps the part's columns, their types and the rows' values.
    let (code, _, err) = handrig(&["pareto", out, "--out", &front, "--csv"]);
    assert_eq!(code, 0, "{err}");
    let (part_cols, part_rows, _) =
        common::read_parquet(Path::new(&format!("{out}/part-1-of-1.parquet")));
    let (cols, rows, _) = common::read_parquet(Path::new(&format!("{front}/front.parquet")));
    assert_eq!(cols[..cols.len() - 1], part_cols[..part_cols.len() - 2]);
    assert!(!rows.is_empty());
    for r in &rows {
        let common::Cell::Id(id) = r[0] else {
            panic!("{r:?}")
        };
        let p = &part_rows[id as usize];
        assert_eq!(r[..cols.len() - 1], p[..cols.len() - 1], "design {id}");
        assert!(
            matches!(r[1], common::Cell::Text(Some(_)))
                && matches!(r[2], common::Cell::Bool(Some(_)))
        );
    }
    let csv = std::fs::read_to_string(format!("{front}/front.csv")).unwrap();
    assert!(csv.lines().nth(1).unwrap().contains(",locked,"), "{csv}");
}
