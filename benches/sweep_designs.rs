//! Design sweeps per second (issue 12 "Speed"): the designs of both paper hands' families,
//! evaluated as `handrig sweep` does (Q_grasp with r_min and r_max on the 1 mm grid, the refined
//! F_h in Table 3's three directions, Q_hold), in parallel over the machine's cores (rayon).
//! Criterion's throughput is the designs per second. Targets on the 2-core machine: 1000/s for
//! the two-phalanx family, 200/s for the three-phalanx family.
//!
//! - two-phalanx: `sweeps/two_phalanx_ratio_split.toml`, l_1/L × r_2 (81 designs, every one);
//! - three-phalanx: r_2 × r_3 on a grid of twelfths of r_1 around Eq. 20's ratios (the 100 designs
//!   of the three-phalanx ratio sweep), every fourth design, 25 per iteration.

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use handrig::sweep::Sweep;
use rayon::prelude::*;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

/// The three-phalanx family: R_2 = 3/12 .. 12/12, R_3 = 1/12 .. 10/12 (r_1 = 10 mm).
const THREE_PHALANX_RATIOS: &str = r#"
base = "scenarios/three_phalanx.toml"
directions_deg = [30.0, 60.0, 90.0]
[[vary]]
key = "hand.pulley_radii_mm[1]"
range = { from = 2.5, to = 10.0, steps = 10 }
[[vary]]
key = "hand.pulley_radii_mm[2]"
range = { from = 0.8333333333333334, to = 8.333333333333334, steps = 10 }
"#;

/// Evaluate `ids` of `sweep` in parallel; the number of designs that grasp.
fn evaluate(sweep: &Sweep, ids: &[u64]) -> usize {
    ids.par_iter()
        .map(|&id| sweep.evaluate(id))
        .filter(|r| r.status.as_str() == "ok")
        .count()
}

fn benches(c: &mut Criterion) {
    let two = Sweep::from_file(Path::new("sweeps/two_phalanx_ratio_split.toml"), 1 << 20).unwrap();
    let three = Sweep::from_str_named(
        THREE_PHALANX_RATIOS,
        "three_phalanx_ratios",
        Path::new("."),
        1 << 20,
    )
    .unwrap();
    let all = |s: &Sweep| (0..s.design_count() as u64).collect::<Vec<u64>>();
    let families = [
        ("two_phalanx_ratio_split", &two, all(&two)),
        (
            "three_phalanx_ratios_every_4th",
            &three,
            all(&three).into_iter().step_by(4).collect(),
        ),
    ];
    let mut group = c.benchmark_group("sweep_designs");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    for (name, sweep, ids) in &families {
        group.throughput(Throughput::Elements(ids.len() as u64));
        group.bench_function(*name, |b| b.iter(|| evaluate(black_box(sweep), ids)));
    }
    group.finish();
}

criterion_group!(sweep_designs, benches);
criterion_main!(sweep_designs);
