//! Benchmarks of the figures (issue target: the work field on a 200 x 200 grid in under 2 s on
//! the 2-core machine, in parallel): the field for both paper hands, and all figures' data and
//! drawing for the two-phalanx hand.

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use handrig::figures::{figure_data, write_figures, FigureRequest};
use handrig::progress::Silent;
use handrig::statics::field::{work_field, Grid};
use handrig::statics::grasp::find_grasp;
use handrig::statics::StaticModel;
use handrig::Scenario;
use std::path::Path;
use std::time::Duration;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("work_field_200x200");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    for name in ["two_phalanx", "three_phalanx"] {
        let s = Scenario::from_file(Path::new(&format!("scenarios/{name}.toml"))).unwrap();
        let model = StaticModel::new(&s.hand, s.object_radius_m);
        let grasp = find_grasp(&model).unwrap();
        let grid = Grid::for_model(&model, 200, 200);
        g.bench_function(name, |b| {
            b.iter(|| work_field(&model, &grasp, &grid, &Silent))
        });
    }
    g.finish();
    let mut g = c.benchmark_group("figures");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    let s = Scenario::builtin_default();
    let out = std::env::temp_dir().join(format!("handrig-bench-figs-{}", std::process::id()));
    let req = FigureRequest {
        rig: false,
        ..FigureRequest::default()
    };
    g.bench_function("data_two_phalanx_no_rig", |b| {
        b.iter(|| figure_data(&s, &req).unwrap())
    });
    let data = figure_data(&s, &req).unwrap();
    g.bench_function("draw_png_svg_two_phalanx", |b| {
        b.iter(|| write_figures(&data, &out).unwrap())
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(figures, benches);
criterion_main!(figures);
