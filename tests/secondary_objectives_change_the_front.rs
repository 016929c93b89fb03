//! A secondary objective (`--objective min:COLUMN`, a sum `min:a+b`, a whole list key such as
//! `min:hand.phalanx_lengths_mm`) joins Q_grasp and Q_hold: the front is then the brute-force
//! front of the three objectives, it keeps every design of the two-objective front (no ties
//! here) and gains the designs that trade Q for a better third objective.

mod common;

use common::{crate_file, fresh_dir, handrig, read_parquet, write_part, Cell, Lcg, SyntheticRow};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

fn beats(a: &[f64], b: &[f64]) -> bool {
    (0..a.len()).all(|k| a[k] >= b[k]) && (0..a.len()).any(|k| a[k] > b[k])
}

fn brute_front(points: &[(u64, Vec<f64>)]) -> BTreeSet<u64> {
    (points.iter())
        .filter(|(_, p)| !points.iter().any(|(_, q)| beats(q, p)))
        .map(|(id, _)| *id)
        .collect()
}

/// The front's rows: design id -> the values of `cols`.
fn front(path: &Path, cols: &[&str]) -> BTreeMap<u64, Vec<Option<f64>>> {
    let (names, rows, _) = read_parquet(path);
    let at: Vec<usize> = (cols.iter())
        .map(|c| {
            names
                .iter()
                .position(|n| n == c)
                .unwrap_or_else(|| panic!("no {c} in {names:?}"))
        })
        .collect();
    rows.iter()
        .map(|r| match r[0] {
            Cell::Id(id) => (id, at.iter().map(|&i| r[i].f64()).collect()),
            _ => unreachable!(),
        })
        .collect()
}

fn pareto(part: &Path, out: &Path, objectives: &[&str]) -> BTreeMap<u64, Vec<Option<f64>>> {
    let mut args = vec![
        "pareto",
        part.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-figures",
    ];
    for o in objectives {
        args.extend(["--objective", o]);
    }
    let (code, _, err) = handrig(&args);
    assert_eq!(code, 0, "{err}");
    front(&out.join("front.parquet"), &["x", "y"])
}

fn synthetic() -> Vec<SyntheticRow> {
    let mut rng = Lcg(42);
    (0..300)
        .map(|id| {
            let (g, h, x, y) = (rng.next(), rng.next(), rng.next(), rng.next());
            (
                id,
                vec![x, y],
                g,
                h,
                if id % 7 == 3 {
                    "no_grasp_no_equilibrium"
                } else {
                    "ok"
                },
            )
        })
        .collect()
}

#[test]
fn a_third_objective_gives_the_three_objective_front() {
    let dir = fresh_dir("pareto-secondary");
    let rows = synthetic();
    let part = dir.join("part-1-of-1.parquet");
    write_part(&part, &["x", "y"], &rows);
    let ok: Vec<&SyntheticRow> = rows.iter().filter(|r| r.4 == "ok").collect();
    let with = |f: &dyn Fn(&SyntheticRow) -> Vec<f64>| -> BTreeSet<u64> {
        brute_front(&ok.iter().map(|r| (r.0, f(r))).collect::<Vec<_>>())
    };
    let two = pareto(&part, &dir.join("two"), &[]);
    let min_x = pareto(&part, &dir.join("min-x"), &["min:x"]);
    let max_x = pareto(&part, &dir.join("max-x"), &["max:x"]);
    let keys = |m: &BTreeMap<u64, _>| m.keys().copied().collect::<BTreeSet<u64>>();
    assert_eq!(keys(&two), with(&|r| vec![r.2, r.3]));
    assert_eq!(keys(&min_x), with(&|r| vec![r.2, r.3, -r.1[0]]));
    assert_eq!(keys(&max_x), with(&|r| vec![r.2, r.3, r.1[0]]));
    assert!(
        keys(&two).is_subset(&keys(&min_x)),
        "a third objective keeps the front"
    );
    assert!(
        keys(&min_x).len() > keys(&two).len(),
        "and adds designs that trade Q for x"
    );
    assert_ne!(keys(&min_x), keys(&max_x), "the sense matters");
    // A sum of columns: its own column in front.parquet, named as written out.
    let sum_dir = dir.join("sum");
    pareto(&part, &sum_dir, &["min:x+y"]);
    let sums = front(&sum_dir.join("front.parquet"), &["x", "y", "x + y"]);
    assert_eq!(keys(&sums), with(&|r| vec![r.2, r.3, -(r.1[0] + r.1[1])]));
    for v in sums.values() {
        assert_eq!(v[2], Some(v[0].unwrap() + v[1].unwrap()));
    }
}

#[test]
fn the_total_finger_length_sums_the_varied_and_the_base_lengths() {
    let dir = fresh_dir("pareto-length");
    let sweep = dir.join("sweep.toml");
    let text = format!(
        "base = {:?}\ndirections_deg = [90.0]\n[[vary]]\nkey = \"hand.phalanx_lengths_mm[0]\"\nvalues = [60.0, 70.0, 80.0, 90.0, 100.0]\n[[vary]]\nkey = \"hand.pulley_radii_mm[1]\"\nvalues = [5.0, 6.0]\n",
        crate_file("scenarios/two_phalanx.toml")
    );
    std::fs::write(&sweep, text).unwrap();
    let out = dir.join("out");
    let (code, _, err) = handrig(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--pareto",
        "--no-figures",
        "--objective",
        "min:hand.phalanx_lengths_mm",
    ]);
    assert_eq!(code, 0, "{err}");
    let (cols, rows, _) = read_parquet(&out.join("part-1-of-1.parquet"));
    let col = |name: &str| cols.iter().position(|c| c == name).unwrap();
    let ok: Vec<(u64, Vec<f64>)> = (rows.iter())
        .filter(|r| r[col("status")] == Cell::Text(Some("ok".into())))
        .map(|r| {
            let v = |c: &str| r[col(c)].f64().unwrap();
            let total = v("hand.phalanx_lengths_mm[0]") + 80.0; // l_2 is the base's 80 mm
            match r[0] {
                Cell::Id(id) => (id, vec![v("q_grasp"), v("q_hold"), -total]),
                _ => unreachable!(),
            }
        })
        .collect();
    assert!(ok.len() >= 4, "enough designs grasp: {}", ok.len());
    let got = front(
        &out.join("pareto/front.parquet"),
        &["hand.phalanx_lengths_mm[0]", "sum(hand.phalanx_lengths_mm)"],
    );
    assert_eq!(
        got.keys().copied().collect::<BTreeSet<_>>(),
        brute_front(&ok)
    );
    for v in got.values() {
        assert_eq!(v[1], Some(v[0].unwrap() + 80.0));
    }
}
