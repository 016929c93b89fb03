//! For both paper hands F_h keeps falling as the pull turns towards the palm, so the weakest
//! direction over (0°, 180°) is not a grid point but the limit W → 0⁺ (and, mirrored, 180°⁻).
//! The search reports that infimum, computed from the model, with `at_boundary`.

mod common;

use handrig::progress::Silent;
use handrig::statics::{find_grasp, hold_curve, weakest_direction, weakest_grid_rad, HoldOptions};
use handrig::{Scenario, StaticModel};
use std::path::Path;

#[test]
fn the_infimum_is_the_limit_along_the_palm() {
    for file in ["scenarios/two_phalanx.toml", "scenarios/three_phalanx.toml"] {
        let s = Scenario::from_file(Path::new(file)).unwrap();
        let model = StaticModel::new(&s.hand, s.object_radius_m);
        let g = find_grasp(&model).unwrap();
        let opts = HoldOptions::for_scenario(&s);
        let grid = weakest_grid_rad(&s.analysis);
        let w = weakest_direction(&model, &g, &grid, 1e-6, &opts, &Silent).unwrap();
        assert!(w.at_boundary, "{file}: F_h falls towards the palm");
        let b = w.boundary.as_ref().unwrap();
        assert_eq!(b.angle_rad, 0.0);
        assert!(b.monotone);
        // Below every direction inside, and below the refined interior minimum.
        assert!(w.grid.iter().all(|&(_, f)| w.infimum_n < f), "{file}");
        assert!(w.infimum_n < w.f_h_refined_n);
        // The limit, approached from inside: F_h at W = 1e-7 rad is within 1e-5 N of it.
        let near = hold_curve(&model, &g, 1e-7, &opts).f_h_refined_n;
        assert!(
            (near - w.infimum_n).abs() < 1e-5,
            "{file}: {near} vs {}",
            w.infimum_n
        );
        // The mirror image: pulled the other way along the palm, the same force (Eq. 4).
        let mirrored = hold_curve(&model, &g, std::f64::consts::PI, &opts).f_h_refined_n;
        assert!(
            (mirrored - w.infimum_n).abs() < 1e-9 * w.infimum_n.max(1.0),
            "{file}"
        );
        assert!((w.q_hold_infimum - w.infimum_n / s.hand.force_scale_n()).abs() < 1e-15);
    }
}

#[test]
fn the_json_reports_the_infimum_beside_the_grid_minimum() {
    let (code, out, err) = common::handrig(&["static", "scenarios/two_phalanx.toml", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let w = &v["hold"]["weakest"];
    assert_eq!(w["angle_deg"], 1.0, "the grid minimum stays");
    assert_eq!(w["at_boundary"], true);
    let inf = w["infimum_f_h_n"].as_f64().unwrap();
    assert!((inf - 0.9698).abs() < 5e-4, "{inf}");
    assert!(inf < w["f_h_refined_n"].as_f64().unwrap());
    assert_eq!(w["limit"]["angle_deg"], 0.0);
    assert_eq!(w["limit"]["approach"].as_array().unwrap().len(), 4);
    assert!(w["limit"]["peak"]["contacts"].is_string());
}
