//! `handrig pareto` keeps exactly the designs that no ok design dominates on Q_grasp and Q_hold:
//! checked against an independent O(n²) brute force, on synthetic designs full of ties and on
//! the shipped sweep, where the paper's hand is placed against the front.

mod common;

use common::{crate_file, fresh_dir, handrig, read_parquet, write_part, Cell, Lcg, SyntheticRow};
use std::collections::BTreeSet;
use std::path::Path;

/// a dominates b (both to be maximised): no worse anywhere, better somewhere. Written out
/// independently of the library's.
fn beats(a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for k in 0..a.len() {
        if a[k] < b[k] {
            return false;
        }
        if a[k] > b[k] {
            better = true;
        }
    }
    better
}

/// The brute-force front: every point that no other point beats.
fn brute_front(points: &[(u64, Vec<f64>)]) -> BTreeSet<u64> {
    let mut front = BTreeSet::new();
    for (id, p) in points {
        if !points.iter().any(|(_, q)| beats(q, p)) {
            front.insert(*id);
        }
    }
    front
}

fn front_ids(path: &Path) -> BTreeSet<u64> {
    let (cols, rows, _) = read_parquet(path);
    assert_eq!(cols[0], "design_id");
    rows.iter()
        .map(|r| match r[0] {
            Cell::Id(id) => id,
            _ => panic!("design_id is an integer"),
        })
        .collect()
}

/// 400 designs on a coarse grid of values (many ties and duplicates), a fifth of them not ok.
fn synthetic(seed: u64) -> Vec<SyntheticRow> {
    let mut rng = Lcg(seed);
    (0..400)
        .map(|id| {
            let coarse = |x: f64| (x * 20.0).round() / 20.0;
            let (g, h) = (coarse(rng.next()), coarse(1.2 * rng.next()));
            let status = if rng.next() < 0.2 {
                "no_grasp_out_of_reach"
            } else {
                "ok"
            };
            (id, vec![rng.next(), rng.next()], g, h, status)
        })
        .collect()
}

#[test]
fn the_front_of_tied_designs_is_the_brute_force_front() {
    let dir = fresh_dir("pareto-synthetic");
    for seed in [1, 2, 3] {
        let rows = synthetic(seed);
        let part = dir.join(format!("part-{seed}.parquet"));
        write_part(&part, &["x", "y"], &rows);
        let out = dir.join(format!("front-{seed}"));
        let (code, stdout, err) = handrig(&[
            "pareto",
            part.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-figures",
        ]);
        assert_eq!(code, 0, "{err}");
        let ok: Vec<(u64, Vec<f64>)> = (rows.iter().filter(|r| r.4 == "ok"))
            .map(|r| (r.0, vec![r.2, r.3]))
            .collect();
        let want = brute_front(&ok);
        let got = front_ids(&out.join("front.parquet"));
        assert_eq!(got, want, "seed {seed}");
        // Every ok design left out is dominated by a member of the front.
        for (id, p) in ok.iter().filter(|(id, _)| !got.contains(id)) {
            let by_front = ok.iter().any(|(f, q)| got.contains(f) && beats(q, p));
            assert!(
                by_front,
                "seed {seed}: design {id} is left out but no front member beats it"
            );
        }
        // The designs that are not ok are excluded and counted.
        let not_ok = rows.len() - ok.len();
        let line = format!("front: {} of {} ok designs", want.len(), ok.len());
        assert!(stdout.contains(&line), "{stdout}");
        assert!(
            stdout.contains(&format!(
                "excluded: {not_ok} not ok: {not_ok} no_grasp_out_of_reach"
            )),
            "{stdout}"
        );
    }
}

#[test]
fn the_library_front_matches_the_brute_force_in_up_to_four_objectives() {
    let mut rng = Lcg(7);
    for dims in 1..=4 {
        for _ in 0..50 {
            let n = 1 + (rng.next() * 60.0) as usize;
            let points: Vec<Vec<f64>> = (0..n)
                .map(|_| (0..dims).map(|_| (rng.next() * 5.0).floor()).collect())
                .collect();
            let got: BTreeSet<u64> = handrig::sweep::pareto::non_dominated(&points)
                .into_iter()
                .map(|i| i as u64)
                .collect();
            let indexed: Vec<(u64, Vec<f64>)> = points
                .iter()
                .cloned()
                .enumerate()
                .map(|(i, p)| (i as u64, p))
                .collect();
            assert_eq!(got, brute_front(&indexed), "{dims} objectives: {points:?}");
        }
    }
}

#[test]
fn the_shipped_sweep_places_the_paper_hand_against_its_front() {
    let dir = fresh_dir("pareto-shipped");
    let out = dir.join("out");
    let (code, stdout, err) = handrig(&[
        "sweep",
        &crate_file("sweeps/two_phalanx_ratio_split.toml"),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--pareto",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let (cols, rows, _) = read_parquet(&out.join("part-1-of-1.parquet"));
    let col = |name: &str| cols.iter().position(|c| c == name).unwrap();
    let (g, h, s) = (col("q_grasp"), col("q_hold"), col("status"));
    let ok: Vec<(u64, Vec<f64>)> = (rows.iter())
        .filter(|r| r[s] == Cell::Text(Some("ok".into())))
        .map(|r| match r[0] {
            Cell::Id(id) => (id, vec![r[g].f64().unwrap(), r[h].f64().unwrap()]),
            _ => unreachable!(),
        })
        .collect();
    let want = brute_front(&ok);
    assert_eq!(front_ids(&out.join("pareto/front.parquet")), want);
    // The paper's hand, l_1/L = 0.5 and r_2 = 5 mm, is design 39 of the sweep: those that beat
    // it, counted from the part itself.
    let paper = &ok
        .iter()
        .find(|(id, _)| *id == 39)
        .expect("design 39 grasps")
        .1;
    let dominators = ok.iter().filter(|(_, q)| beats(q, paper)).count();
    let summary: serde_json::Value =
        serde_json::from_str(stdout.lines().last().unwrap()).expect("the front's JSON line");
    let p = &summary["paper_hand"];
    assert_eq!(p["design_id"], 39);
    assert_eq!(p["dominated_by"], dominators);
    assert_eq!(p["on_front"], dominators == 0);
    assert!((p["q_grasp"].as_f64().unwrap() - paper[0]).abs() < 1e-12);
    assert!((p["q_hold"].as_f64().unwrap() - paper[1]).abs() < 1e-12);
    assert_eq!(summary["excluded_not_ok"], rows.len() - ok.len());
    // The front of two shards' parts, read from their folder, is the same.
    let shards = dir.join("shards");
    for k in ["1/2", "2/2"] {
        let sweep = crate_file("sweeps/two_phalanx_ratio_split.toml");
        let args = [
            "sweep",
            &sweep,
            "--out",
            shards.to_str().unwrap(),
            "--quiet",
            "--shard",
            k,
        ];
        let (code, _, err) = handrig(&args);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = handrig(&["pareto", shards.to_str().unwrap(), "--no-figures"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(front_ids(&shards.join("pareto/front.parquet")), want);
    for f in ["front", "map-q_grasp", "map-q_hold"] {
        let png = image::open(out.join(format!("pareto/{f}.png"))).expect("a PNG");
        assert_eq!((png.width(), png.height()), (1000, 700));
        let svg = std::fs::read_to_string(out.join(format!("pareto/{f}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{f}.svg");
    }
}
