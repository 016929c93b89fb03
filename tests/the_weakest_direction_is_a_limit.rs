//! For both paper hands F_h keeps falling as the pull turns towards the palm, so the weakest
//! direction over (0°, 180°) is not a grid point but the limit W → 0⁺ (and, mirrored, 180°⁻).
//! The search reports that infimum, computed from the model, with `at_boundary`.

mod common;

use handrig::progress::Silent;
use handrig::statics::{
    find_grasp, hold_curve, weakest_direction, weakest_grid_rad, Grasp, HoldOptions,
    WeakestDirection,
};
use handrig::{analyse, Hand, Scenario, StaticModel, StaticRequest};
use std::path::Path;

fn weakest(hand: &Hand, s: &Scenario) -> (StaticModel, Grasp, WeakestDirection) {
    let model = StaticModel::new(hand, s.object_radius_m);
    let g = find_grasp(&model).unwrap();
    let opts = HoldOptions::for_scenario(s);
    let grid = weakest_grid_rad(&s.analysis);
    // Every grid curve to its end (no bound), so that every grid value is there to check.
    let w = weakest_direction(&model, &g, &grid, 1e-6, &opts, None, &Silent).unwrap();
    (model, g, w)
}

/// The limit W → 0⁺ is the infimum: below every direction inside, approached by F_h at
/// W = 1e-7 rad, and equal to the mirror direction's.
fn assert_limit_is_infimum(file: &str, model: &StaticModel, g: &Grasp, w: &WeakestDirection) {
    let s = Scenario::from_file(Path::new(file)).unwrap();
    let opts = HoldOptions::for_scenario(&s);
    assert!(w.at_boundary, "{file}: F_h falls towards the palm");
    let b = w.boundary.as_ref().unwrap();
    assert_eq!(b.angle_rad, 0.0);
    assert!(b.monotone);
    assert_eq!(
        w.infimum_angle_rad, 0.0,
        "{file}: the limit is where the infimum is"
    );
    assert!(
        w.grid.iter().all(|&(_, f)| w.infimum_n < f.unwrap()),
        "{file}"
    );
    assert!(w.infimum_n < w.f_h_refined_n);
    let near = hold_curve(model, g, 1e-7, &opts).f_h_refined_n;
    assert!(
        (near - w.infimum_n).abs() < 1e-5,
        "{file}: {near} vs {}",
        w.infimum_n
    );
    // The mirror image: pulled the other way along the palm, the same force (Eq. 4), to the
    // precision of a peak at the curve's end (located to event_tol_m, 1 nm: a few 1e-9 N here).
    let mirrored = hold_curve(model, g, std::f64::consts::PI, &opts).f_h_refined_n;
    assert!(
        (mirrored - w.infimum_n).abs() < 1e-7 * w.infimum_n.max(1.0),
        "{file}: {mirrored} N against {} N",
        w.infimum_n
    );
    assert!((w.q_hold_infimum - w.infimum_n / s.hand.force_scale_n()).abs() < 1e-15);
}

#[test]
fn the_infimum_is_the_limit_along_the_palm() {
    let file = "scenarios/two_phalanx.toml";
    let s = Scenario::from_file(Path::new(file)).unwrap();
    let (model, g, w) = weakest(&s.hand, &s);
    assert_limit_is_infimum(file, &model, &g, &w);
}

/// The three-phalanx hand pulled along the palm presses its proximal phalanx flat onto the palm:
/// the proximal stop (θ_1 ≥ 0, the rig's rule too) holds it there. Without that stop the model
/// lets the phalanx sink through the palm, and the weakest direction is the limit W → 0⁺; with
/// it, F_h rises again below about 0.7° and the infimum is inside.
#[test]
fn the_proximal_stop_changes_the_three_phalanx_weakest_direction() {
    let file = "scenarios/three_phalanx.toml";
    let s = Scenario::from_file(Path::new(file)).unwrap();
    let (_, _, w) = weakest(&s.hand, &s);
    assert!(!w.at_boundary, "the stop holds F_h up along the palm");
    let b = w.boundary.as_ref().unwrap();
    assert!(!b.monotone);
    assert!(
        b.peak_contacts.to_string().contains("stops R1min"),
        "{}",
        b.peak_contacts
    );
    assert!(w.angle_rad > 0.0 && w.angle_rad < 1f64.to_radians());
    assert!(w.grid.iter().all(|&(_, f)| w.infimum_n <= f.unwrap()));
    assert!(w.infimum_n < b.f_h_refined_n);
    // The infimum is the smallest F_h the search computed, inside (0°, 1°): the refined minimum
    // or, where F_h(W) is not unimodal on the way to the palm, a direction of the approach.
    assert!(w.infimum_n <= w.f_h_refined_n);
    assert!(b.approach.iter().all(|&(_, f)| w.infimum_n <= f));
    let found = std::iter::once((w.angle_rad, w.f_h_refined_n)).chain(b.approach.iter().copied());
    assert!(
        found
            .into_iter()
            .any(|(a, f)| a == w.infimum_angle_rad && f == w.infimum_n),
        "the infimum {} N at {} rad is a computed direction",
        w.infimum_n,
        w.infimum_angle_rad
    );
    assert!(w.infimum_angle_rad > 0.0 && w.infimum_angle_rad < 1f64.to_radians());

    // The same hand with the proximal joint free to turn below the palm (no stop in reach).
    let mut unstopped = s.hand.clone();
    unstopped.joints[0].min_rad = -90f64.to_radians();
    let (model, g, free) = weakest(&unstopped, &s);
    assert_limit_is_infimum(file, &model, &g, &free);
    // A different answer in a different place: the limit W → 0⁺ without the stop (1.14182 N),
    // inside with it (1.13835 N at W = 0.1°, the approach's point below the refined minimum,
    // 1.14190 N at 0.724°). The values are not compared: near the palm F_h(W) is rough (README,
    // "The weakest direction": a 0.01° scan finds 1.13790 N at 0.26°), more than the two differ.
    assert!(free.at_boundary);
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

/// The grid takes F_h past 90° from the mirror direction (the grasp is its own mirror image):
/// each such value is the one of the curve actually pulled there, for both hands.
#[test]
fn the_grid_past_ninety_degrees_is_the_mirror_of_the_curves_below() {
    for file in ["scenarios/two_phalanx.toml", "scenarios/three_phalanx.toml"] {
        let s = Scenario::from_file(Path::new(file)).unwrap();
        let (model, g, w) = weakest(&s.hand, &s);
        assert!(g.state.is_mirror_symmetric(), "{file}");
        let opts = HoldOptions::for_scenario(&s);
        for deg in [91.0, 120.0, 150.0, 179.0] {
            let &(wr, f) = w
                .grid
                .iter()
                .find(|(wr, _)| (wr.to_degrees() - deg).abs() < 1e-9)
                .unwrap();
            let f = f.unwrap();
            let pulled = hold_curve(&model, &g, wr, &opts).f_h_refined_n;
            assert!(
                (pulled - f).abs() <= 1e-9 * pulled,
                "{file} W = {deg}°: grid {f}, pulled there {pulled}"
            );
        }
        // Off the symmetry line the state is not its own mirror image, and nothing is mirrored.
        let mut off = g.state;
        off.position.x += 1e-6;
        assert!(!off.is_mirror_symmetric());
    }
}

/// `handrig static` stops a grid curve once its force passes the smallest F_h of the scenario's
/// directions (such a direction cannot be the weakest). The weakest direction comes out bit for
/// bit as with every grid curve followed to its end, each value kept is the whole curve's, and
/// every direction left out has an F_h above the bound, for both paper hands and the Table 2 hand
/// (`analyse` with and without `full_grid`, as `handrig static --full-grid` and without).
#[test]
fn a_bounded_grid_finds_the_same_weakest_direction() {
    for file in [
        "scenarios/two_phalanx.toml",
        "scenarios/three_phalanx.toml",
        "scenarios/three_phalanx_table2_rounded.toml",
    ] {
        let s = Scenario::from_file(Path::new(file)).unwrap();
        let search = |full_grid| {
            let req = StaticRequest {
                full_grid,
                ..StaticRequest::default()
            };
            analyse(&s, &req).weakest.unwrap()
        };
        let (full, bounded) = (search(true), search(false));
        // The bound: the smallest refined F_h of the scenario's directions.
        let bound = analyse(
            &s,
            &StaticRequest {
                weakest: false,
                ..StaticRequest::default()
            },
        )
        .hold
        .and_then(|h| h.weakest_bound_n());
        assert_eq!(full.grid_bound_n, None);
        assert_eq!(bounded.grid_bound_n, bound, "{file}");
        let bits = |w: &WeakestDirection| {
            [
                w.angle_rad,
                w.f_h_refined_n,
                w.infimum_n,
                w.infimum_angle_rad,
            ]
            .map(f64::to_bits)
        };
        assert_eq!(bits(&full), bits(&bounded), "{file}");
        assert_eq!(full.at_boundary, bounded.at_boundary);
        let bound = bound.unwrap();
        let mut left_out = 0;
        for (&(w1, f1), &(w2, f2)) in full.grid.iter().zip(&bounded.grid) {
            assert_eq!(w1.to_bits(), w2.to_bits());
            let f1 = f1.unwrap();
            match f2 {
                Some(f2) => assert_eq!(f1.to_bits(), f2.to_bits(), "{file} W = {w1}"),
                None => {
                    left_out += 1;
                    assert!(
                        f1 > bound,
                        "{file} W = {w1}: F_h {f1} left out below {bound}"
                    );
                }
            }
        }
        assert!(left_out > 0, "{file}: the bound leaves no direction out");
    }
}
