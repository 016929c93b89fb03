//! `[sampling] method = "sobol"`: the sampled keys are the coordinates of a seeded, Owen-scrambled
//! Sobol sequence. The same seed gives the same designs bit for bit and another seed others; every
//! sample lies in its box; and the points have the low discrepancy of a Sobol sequence, checked
//! from first principles: each prefix of 2^k points puts exactly one point in each 1/2^k stratum
//! of every key (and in each elementary box of area 2^-k of the first two keys), which a Latin
//! hypercube's prefixes do not, and the star discrepancy is far below a pseudo-random sample's.

mod common;

use common::crate_file;
use handrig::sweep::{Input, Sweep, DESIGN_LIMIT};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use std::path::Path;

/// The sampled keys and their boxes: dyadic, so that `(x - from) / (to - from)` recovers the
/// unit coordinate exactly and the strata below are counted without rounding.
const BOXES: [(&str, f64, f64); 5] = [
    ("hand.joint_stiffness_nmm_per_rad[0]", 0.0, 64.0),
    ("hand.joint_stiffness_nmm_per_rad[1]", 0.0, 64.0),
    ("hand.joint_rest_angles_deg[0]", -32.0, 32.0),
    ("hand.joint_rest_angles_deg[1]", -32.0, 32.0),
    ("hand.cable_tension_n", 16.0, 32.0),
];

/// A sweep of the dyadic boxes over the two-phalanx hand, sampled by `method`.
fn sweep(method: &str, samples: u64, seed: u64, extra: &str) -> Sweep {
    let mut text = format!(
        "base = {:?}\ndirections_deg = [90.0]\n{extra}",
        crate_file("scenarios/two_phalanx.toml")
    );
    for (key, from, to) in BOXES {
        text += &format!("[[vary]]\nkey = {key:?}\nsample = {{ from = {from:?}, to = {to:?} }}\n");
    }
    text += &format!("[sampling]\nmethod = {method:?}\nsamples = {samples}\nseed = {seed}\n");
    Sweep::from_str_named(&text, "sobol-test.toml", Path::new("."), DESIGN_LIMIT)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn number(x: &Input) -> f64 {
    match x {
        Input::Number(x) => *x,
        other => panic!("a number, not {other:?}"),
    }
}

/// The unit coordinates of every design: `[design][key]`.
fn unit_points(s: &Sweep) -> Vec<Vec<f64>> {
    let n = u64::try_from(s.design_count()).unwrap();
    (0..n)
        .map(|id| {
            let inputs = s.inputs(id);
            BOXES
                .iter()
                .zip(&inputs)
                .map(|((_, from, to), x)| (number(x) - from) / (to - from))
                .collect()
        })
        .collect()
}

/// Whether the first `2^k` points put exactly one point in each 1/2^k stratum of key `d`.
fn stratified(points: &[Vec<f64>], k: u32, d: usize) -> bool {
    let n = 1usize << k;
    let mut hits = vec![0u32; n];
    for p in &points[..n] {
        hits[(p[d] * n as f64) as usize] += 1;
    }
    hits.iter().all(|&h| h == 1)
}

#[test]
fn the_same_seed_gives_the_same_designs_and_another_seed_others() {
    let a = sweep("sobol", 64, 7, "");
    let b = sweep("sobol", 64, 7, "");
    let bits = |s: &Sweep| -> Vec<Vec<u64>> {
        (0..64)
            .map(|id| s.inputs(id).iter().map(|x| number(x).to_bits()).collect())
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.scenario_text(17), b.scenario_text(17));
    let c = sweep("sobol", 64, 8, "");
    let (pa, pc) = (bits(&a), bits(&c));
    let same = pa.iter().zip(&pc).filter(|(x, y)| x == y).count();
    assert_eq!(same, 0, "another seed, other points");
    // Nor is it the Latin hypercube of the same seed.
    assert_ne!(bits(&a), bits(&sweep("latin_hypercube", 64, 7, "")));
    // A longer sweep of the same seed starts with the same points: the design order is stable.
    let longer = sweep("sobol", 256, 7, "");
    assert_eq!(bits(&longer)[..64], pa[..]);
}

#[test]
fn every_sample_lies_in_its_box_and_every_product_point_sees_the_same_samples() {
    let extra = "[[vary]]\nkey = \"hand.pulley_radii_mm[1]\"\nvalues = [4.0, 5.0, 6.0]\n\
                 [[vary]]\nkey = \"object.radius_mm\"\nsample = { from = 61.3, to = 68.9 }\n";
    let s = sweep("sobol", 100, 3, extra);
    assert_eq!(s.design_count(), 300);
    let cols = s.input_columns();
    let radius = cols.iter().position(|c| c == "object.radius_mm").unwrap();
    for id in 0..300u64 {
        let inputs = s.inputs(id);
        // The listed key varies slowest: design_id = p × 100 + s.
        assert_eq!(number(&inputs[0]), [4.0, 5.0, 6.0][(id / 100) as usize]);
        assert_eq!(s.inputs(id % 100)[1..], inputs[1..], "design {id}");
        let r = number(&inputs[radius]);
        assert!((61.3..=68.9).contains(&r), "design {id}: {r}");
        // The file's order: the listed radius, the sampled radius, then the boxes.
        assert_eq!(radius, 1);
        for (x, (key, from, to)) in inputs[2..].iter().zip(BOXES) {
            let x = number(x);
            assert!((from..=to).contains(&x), "design {id}, {key}: {x}");
        }
    }
}

#[test]
fn each_prefix_of_2k_points_has_one_point_per_stratum_of_every_key() {
    for seed in [0, 1, 12345] {
        let p = unit_points(&sweep("sobol", 256, seed, ""));
        for k in 0..=8 {
            for d in 0..BOXES.len() {
                assert!(stratified(&p, k, d), "seed {seed}, 2^{k} points, key {d}");
            }
            // The first two keys form a (0, k, 2)-net: one point in every elementary box of
            // 2^-a × 2^-(k-a).
            let n = 1usize << k;
            for a in 0..=k {
                let (nx, ny) = (1usize << a, 1usize << (k - a));
                let mut hits = vec![0u32; n];
                for q in &p[..n] {
                    let (i, j) = ((q[0] * nx as f64) as usize, (q[1] * ny as f64) as usize);
                    hits[i * ny + j] += 1;
                }
                assert!(hits.iter().all(|&h| h == 1), "seed {seed}, 2^{k}, a = {a}");
            }
        }
    }
    // The check can fail: a Latin hypercube of 256 points is stratified as a whole, not in its
    // prefixes.
    let lhs = unit_points(&sweep("latin_hypercube", 256, 1, ""));
    assert!((0..BOXES.len()).all(|d| stratified(&lhs, 8, d)));
    assert!((0..BOXES.len()).all(|d| !stratified(&lhs, 4, d)));
}

/// The star discrepancy of 2-D points in the unit square, exactly: the largest gap between the
/// share of points in an anchored box [0, x) × [0, y) and its area, over boxes whose corners lie
/// on the points' coordinates (open and closed, so both one-sided limits count).
fn star_discrepancy(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let mut xs: Vec<f64> = points.iter().map(|p| p.0).chain([1.0]).collect();
    let mut ys: Vec<f64> = points.iter().map(|p| p.1).chain([1.0]).collect();
    xs.sort_by(f64::total_cmp);
    ys.sort_by(f64::total_cmp);
    let mut worst: f64 = 0.0;
    for &x in &xs {
        for &y in &ys {
            let open = points.iter().filter(|p| p.0 < x && p.1 < y).count() as f64;
            let closed = points.iter().filter(|p| p.0 <= x && p.1 <= y).count() as f64;
            worst = worst.max(x * y - open / n).max(closed / n - x * y);
        }
    }
    worst
}

#[test]
fn the_star_discrepancy_is_far_below_a_pseudo_random_samples() {
    let n = 256;
    let p = unit_points(&sweep("sobol", n, 5, ""));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    for (a, b) in [(0, 1), (2, 4), (1, 3)] {
        let sobol: Vec<(f64, f64)> = p.iter().map(|q| (q[a], q[b])).collect();
        let random: Vec<(f64, f64)> = (0..n).map(|_| (unit(), unit())).collect();
        let (ds, dr) = (star_discrepancy(&sobol), star_discrepancy(&random));
        eprintln!("keys {a}, {b}: Sobol D* {ds}, random D* {dr}");
        // A (0, 8, 2)-net of 256 points has D* below (log2(256) + 3) / 256 ~ 0.043 and Owen's
        // scramble keeps it small elsewhere; 256 uniform points have D* ~ 0.05 to 0.1.
        assert!(
            ds < 0.5 * dr,
            "keys {a}, {b}: Sobol D* {ds} against random {dr}"
        );
        assert!(ds < 11.0 / 256.0, "keys {a}, {b}: Sobol D* {ds}");
    }
}
