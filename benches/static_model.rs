//! Benchmarks of the static model (issue targets on the 2-core machine):
//! (a) one finger-configuration solve, (b) the full Table 3 for both paper hands (< 50 ms), and
//! the same table of the real-finger scenarios (what springs, stops and an elastic cable cost),
//! (c) the weakest-direction search over 1°..179° (< 1 s), (d) the stages of one design of a
//! sweep (issue 12): the grasp search, the radius search, the hold curves in Table 3's three
//! directions.

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use handrig::progress::Silent;
use handrig::statics::analysis::grasp_and_hold;
use handrig::statics::grasp::{find_grasp, radius_search};
use handrig::statics::hold::hold_summary;
use handrig::statics::HoldOptions;
use handrig::statics::{Policy, StaticModel};
use handrig::Scenario;
use handrig::Vec2;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn scenario(name: &str) -> Scenario {
    Scenario::from_file(Path::new(&format!("scenarios/{name}.toml"))).unwrap()
}

fn table3(s: &Scenario) -> (f64, f64) {
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let g = find_grasp(&model).unwrap();
    let r = radius_search(&s.hand, s.object_radius_m, s.analysis.radius_step_m);
    let dirs: Vec<f64> = s
        .pull
        .directions_deg
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let h = hold_summary(&model, &g, &dirs, &HoldOptions::for_scenario(s));
    (r.q_grasp, h.q_hold)
}

fn benches(c: &mut Criterion) {
    let two = scenario("two_phalanx");
    let three = scenario("three_phalanx");

    // (a) one finger-configuration solve
    for s in [&two, &three] {
        let model = StaticModel::new(&s.hand, s.object_radius_m);
        let g = find_grasp(&model).unwrap();
        let p = g.state.position + Vec2::new(3e-3, 4e-3);
        let hint = g.state;
        c.bench_function(&format!("a_finger_solve_cold/{}", s.name), |b| {
            b.iter(|| {
                model
                    .finger()
                    .solve(black_box(p), None, Policy::MostClosed)
                    .unwrap()
            })
        });
        c.bench_function(&format!("a_hand_solve_warm/{}", s.name), |b| {
            b.iter(|| {
                model
                    .solve(black_box(p), Some(&hint), Policy::Continue)
                    .unwrap()
            })
        });
    }

    // (b) the full Table 3 for both hands
    c.bench_function("b_table3_both_hands", |b| {
        b.iter(|| (table3(black_box(&two)), table3(black_box(&three))))
    });

    // (b') the same table of the real fingers: springs, a stop, an elastic cable
    for name in [
        "two_phalanx_return_springs",
        "two_phalanx_flexion_stop",
        "two_phalanx_elastic_cable",
    ] {
        let s = scenario(name);
        c.bench_function(&format!("b_table3_real_fingers/{name}"), |b| {
            b.iter(|| table3(black_box(&s)))
        });
    }
    c.bench_function("b_table3_real_fingers/two_phalanx", |b| {
        b.iter(|| table3(black_box(&two)))
    });

    // (c) weakest-direction search, 1°..179° plus refinement
    let mut group = c.benchmark_group("c_weakest_direction");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    for s in [&two, &three] {
        // The search `handrig static` runs: its grid bounded by the scenario directions' F_h.
        let found = grasp_and_hold(s, &s.pull.directions_deg);
        group.bench_function(s.name.as_str(), |b| {
            b.iter(|| found.weakest(s, false, &Silent).unwrap())
        });
    }
    group.finish();

    // (d) the stages of one design: grasp search, radius search (it searches the start radius's
    // grasp again), hold curves at 30°, 60°, 90°
    let mut group = c.benchmark_group("d_stages");
    group.sample_size(20);
    for s in [&two, &three] {
        let model = StaticModel::new(&s.hand, s.object_radius_m);
        let g = find_grasp(&model).unwrap();
        let opts = HoldOptions::for_scenario(s);
        let dirs: Vec<f64> = [30.0f64, 60.0, 90.0]
            .iter()
            .map(|d| d.to_radians())
            .collect();
        group.bench_function(format!("grasp_search/{}", s.name), |b| {
            b.iter(|| find_grasp(black_box(&model)).unwrap())
        });
        group.bench_function(format!("radius_search/{}", s.name), |b| {
            b.iter(|| radius_search(&s.hand, black_box(s.object_radius_m), 1e-3))
        });
        group.bench_function(format!("hold_curves/{}", s.name), |b| {
            b.iter(|| hold_summary(&model, &g, black_box(&dirs), &opts))
        });
    }
    group.finish();
}

criterion_group!(static_model, benches);
criterion_main!(static_model);
