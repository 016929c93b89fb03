//! `handrig figures` writes every figure as PNG and SVG, non-trivial and of the expected size;
//! Fig. 7's stable grasp and saddle agree with the static model's own solutions to 0.5 mm; the
//! trajectories drawn are the hold curves' own paths.

mod common;

use handrig::figures::{figure_data, write_figures, FigureRequest, HEIGHT, WIDTH};
use handrig::statics::field::{field_axis_saddle, field_minimum, pinch_equilibrium};
use handrig::statics::grasp::find_grasp;
use handrig::statics::StaticModel;
use handrig::Scenario;
use std::path::Path;
use std::process::Command;

#[test]
fn every_figure_is_written_and_not_blank() {
    let dir = common::fresh_dir("figs");
    let measured = dir.join("measured.csv");
    std::fs::write(
        &measured,
        "y_mm,force_n\n74.0,0.0\n77.0,1.5\n90.0,1.0\n130.0,0.2\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args(["figures", "--grid", "60", "--out"])
        .arg(&dir)
        .arg("--measured")
        .arg(&measured)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stems = [
        "fig5", "fig6", "fig7", "fig8-W30", "fig8-W60", "fig8-W90", "fig9", "fh-vs-w",
    ];
    for stem in stems {
        let png = dir.join(format!("two_phalanx-{stem}.png"));
        let img = image::open(&png)
            .unwrap_or_else(|e| panic!("{}: {e}", png.display()))
            .to_rgb8();
        assert_eq!((img.width(), img.height()), (WIDTH, HEIGHT), "{stem}");
        let white = img.pixels().filter(|p| p.0 == [255, 255, 255]).count();
        let total = (img.width() * img.height()) as usize;
        assert!(
            white < total * 97 / 100,
            "{stem}: {} % white",
            100 * white / total
        );
        let colours: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
        assert!(colours.len() > 20, "{stem}: only {} colours", colours.len());
        let svg = std::fs::read_to_string(dir.join(format!("two_phalanx-{stem}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("</svg>") && svg.len() > 5_000,
            "{stem}.svg"
        );
    }
    let svg6 = std::fs::read_to_string(dir.join("two_phalanx-fig6.svg")).unwrap();
    assert!(svg6.contains("measured measured") && svg6.contains("virtual rig"));
}

#[test]
fn the_work_field_shows_the_models_grasp_and_pinch() {
    for file in ["scenarios/two_phalanx.toml", "scenarios/three_phalanx.toml"] {
        let s = Scenario::from_file(Path::new(file)).unwrap();
        let req = FigureRequest {
            field_nx: 201,
            field_ny: 201,
            rig: false,
            ..FigureRequest::default()
        };
        let d = figure_data(&s, &req).unwrap();
        let model = StaticModel::new(&s.hand, s.object_radius_m);
        let g = find_grasp(&model).unwrap();
        let pinch = pinch_equilibrium(&model, &g).expect("a pinch grasp (saddle)");
        let (mx, my) = field_minimum(&d.field).unwrap();
        let (sx, sy) = field_axis_saddle(&d.field).unwrap();
        let dist =
            |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt() * 1e3;
        let dg = dist((mx, my), (g.state.position.x, g.state.position.y));
        let ds = dist((sx, sy), (pinch.position.x, pinch.position.y));
        assert!(
            dg < 0.5,
            "{file}: field minimum {:.2} mm from the stable grasp",
            dg
        );
        assert!(
            ds < 0.5,
            "{file}: field saddle {:.2} mm from the pinch equilibrium",
            ds
        );
        // The marks drawn are the model's own solutions.
        assert!((d.grasp_mm.1 - g.state.position.y * 1e3).abs() < 1e-9);
        let (px, py) = d.saddle_mm.unwrap();
        assert!((py - pinch.position.y * 1e3).abs() < 1e-9 && px.abs() < 1e-9);
        // The trajectories drawn start at the grasp and move by u along each pull direction.
        assert_eq!(d.trajectories.len(), s.pull.directions_deg.len());
        for ((_, path), (c, deg)) in d
            .trajectories
            .iter()
            .zip(d.curves.iter().zip(&s.pull.directions_deg))
        {
            let (gx, gy) = (g.state.position.x * 1e3, g.state.position.y * 1e3);
            assert!((path[0].0 - gx).abs() < 1e-9 && (path[0].1 - gy).abs() < 1e-9);
            let (sin, cos) = deg.to_radians().sin_cos();
            for (q, p) in path.iter().zip(&c.points) {
                let along = (q.0 - gx) * cos + (q.1 - gy) * sin;
                assert!((along - p.u_m * 1e3).abs() < 1e-6, "{file} W = {deg}°");
            }
        }
        // The work is zero at the grasp and positive around it (Eq. 12: moving it costs work).
        let finite: Vec<f64> = d
            .field
            .work_j
            .iter()
            .copied()
            .filter(|w| w.is_finite())
            .collect();
        assert!(finite.len() > 201 * 201 / 3);
        let min = finite.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(min > -1e-6 && min < 1e-3, "{file}: field minimum {min} J");
    }
    let _ = write_figures; // the drawing itself is covered by every_figure_is_written_and_not_blank
}
