//! Benchmark of the virtual rig (issue target: the full 90° pull of the two-phalanx hand with
//! 100 Hz MCAP logging in at most 0.15 s wall, at the accuracy of the regression tests).
//! Each iteration is the whole `handrig pull --direction 90`: static grasp and curve, the rig's
//! grasp and pull, and the MCAP recording, published under its final name.
//!
//! After the criterion groups, a table of accuracy against the time step is printed.

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use handrig::curve::Tolerances;
use handrig::pulltest::{run_pull_test, PullRequest, RerunOutput};
use handrig::ContactModel;
use handrig::Scenario;
use std::time::Duration;

fn config(model: ContactModel, dt_ms: Option<f64>, substeps: Option<usize>) -> Scenario {
    let mut s = Scenario::builtin_default();
    s.rig.contact_model = model;
    s.rig.time_step_s = dt_ms.map(|d| d * 1e-3);
    s.rig.substeps = substeps;
    s
}

fn request(out: Option<std::path::PathBuf>) -> PullRequest {
    PullRequest {
        directions_deg: Some(vec![90.0]),
        out_dir: out,
        force: true,
        tolerances: Tolerances::default(),
        rerun: RerunOutput::None,
        ..PullRequest::default()
    }
}

fn benches(c: &mut Criterion) {
    let out = std::env::temp_dir().join(format!("handrig-bench-{}", std::process::id()));
    let mut g = c.benchmark_group("pull_90deg_two_phalanx_mcap");
    g.sample_size(10).measurement_time(Duration::from_secs(6));
    for (name, s) in [
        (
            "rolling_discs_default_10ms_x3",
            config(ContactModel::RollingDiscs, None, None),
        ),
        (
            "rolling_discs_5ms_x4",
            config(ContactModel::RollingDiscs, Some(5.0), Some(4)),
        ),
        (
            "frictionless_default_3.5ms_x4",
            config(ContactModel::Frictionless, None, None),
        ),
    ] {
        let req = request(Some(out.clone()));
        let check = run_pull_test(&s, &req).unwrap();
        let r = &check.runs[0];
        eprintln!(
            "{name}: F_h {:.4} N vs static {:.4} N ({:+.3} %), rms {:.3} %, agree {}, {} steps, {:.1} s simulated",
            r.rig.f_h_n,
            r.static_curve.f_h_refined_n,
            100.0 * r.comparison.peak_rel,
            100.0 * r.comparison.rms_rel,
            r.comparison.pass,
            r.rig.steps,
            r.rig.sim_s
        );
        g.bench_function(name, |b| b.iter(|| run_pull_test(&s, &req).unwrap()));
    }
    g.finish();
    // What recording costs: the default pull without recording, with MCAP, with MCAP and .rrd.
    let mut g = c.benchmark_group("recording_overhead_90deg_two_phalanx");
    g.sample_size(10).measurement_time(Duration::from_secs(6));
    let s = config(ContactModel::RollingDiscs, None, None);
    for (name, out_dir, rerun) in [
        ("no_recording", None, RerunOutput::None),
        ("mcap", Some(out.clone()), RerunOutput::None),
        ("mcap_and_rrd", Some(out.clone()), RerunOutput::File),
    ] {
        let req = PullRequest {
            rerun,
            ..request(out_dir)
        };
        g.bench_function(name, |b| b.iter(|| run_pull_test(&s, &req).unwrap()));
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&out);
}

/// Accuracy and cost against the time step (no recording), printed as a table.
fn timestep_table(_c: &mut Criterion) {
    eprintln!(
        "\nmodel          dt(ms) sub   F_h err   rms    agree  steps   wall(s)  us/step  realtime"
    );
    for model in [ContactModel::RollingDiscs, ContactModel::Frictionless] {
        for (dt, sub) in [(2.0, 4), (3.5, 4), (5.0, 4), (5.0, 2), (8.0, 4), (10.0, 3)] {
            let s = config(model, Some(dt), Some(sub));
            let mut walls = Vec::new();
            let mut last = None;
            for _ in 0..3 {
                match run_pull_test(&s, &request(None)) {
                    Ok(r) => {
                        walls.push(r.runs[0].rig.wall_s);
                        last = Some(r);
                    }
                    Err(e) => {
                        eprintln!("{model:<14} {dt:>5} {sub:>4}   {e}");
                        break;
                    }
                }
            }
            let Some(r) = last else { continue };
            walls.sort_by(f64::total_cmp);
            let wall = walls[walls.len() / 2];
            let run = &r.runs[0];
            eprintln!(
                "{:<14} {dt:>5} {sub:>4}  {:+7.3}%  {:5.3}%  {:>5}  {:>6}  {:7.3}  {:7.2}  {:7.0}",
                model,
                100.0 * run.comparison.peak_rel,
                100.0 * run.comparison.rms_rel,
                run.comparison.pass,
                run.rig.steps,
                wall,
                1e6 * wall / run.rig.steps as f64,
                run.rig.sim_s / wall
            );
        }
    }
}

criterion_group!(rig, benches, timestep_table);
criterion_main!(rig);
