//! The static model on hands a designer writes, each case a class of failure the shipped hands
//! never showed, checked against the independent reference (`handrig::campaign::reference`):
//! Q_grasp from every radius of the domain, a grasp whose first feasible sample already pulls
//! down, stops that hide nothing between them, no finger through the palm, and the 90° pull
//! ending where the symmetric equilibrium turns unstable sideways.

mod common;

use handrig::campaign::reference::ReferenceModel;
use handrig::statics::analysis::grasp_and_hold;
use handrig::statics::grasp::{find_grasp, radius_search};
use handrig::statics::hold::{hold_curve, CurveEnd, HoldOptions};
use handrig::{Hand, Scenario, StaticModel};

fn scenario(hand: &str, radius_mm: f64) -> Scenario {
    let text = format!(
        "name = \"any_hand\"\n[hand]\n{hand}\n[object]\nradius_mm = {radius_mm:?}\n\
         [pull]\ndirections_deg = [30.0, 60.0, 90.0]\nspeed_mm_per_s = 1.76\n"
    );
    Scenario::from_str_named(&text, "any_hand.toml").unwrap()
}

/// Design 0 of the shipped ratio × split sweep: l = 48/112 mm, r_2 = 2 mm.
const DESIGN_0: &str = "half_palm_width_mm = 30.0\nthickness_mm = 8.5\ncable_tension_n = 22.0\n\
    phalanx_lengths_mm = [48.0, 112.0]\npulley_radii_mm = [10.0, 2.0]";

fn graspable_in_reference(hand: &Hand, r_mm: f64) -> bool {
    ReferenceModel::new(hand, r_mm * 1e-3).unwrap().graspable()
}

#[test]
fn a_hand_that_misses_the_reference_object_still_gets_its_range() {
    let s = scenario(DESIGN_0, 65.0);
    let found = grasp_and_hold(&s, &[30.0]);
    assert!(found.grasp.is_err() && found.hold.is_none());
    let r = &found.radii;
    assert!(!r.reference_graspable() && r.any_graspable());
    let (lo, hi) = (r.r_min_m.unwrap() * 1e3, r.r_max_m.unwrap() * 1e3);
    assert_eq!(
        (lo.round(), hi.round()),
        (11.0, 41.0),
        "{:?}",
        r.intervals_m
    );
    // Eq. 1 from r_min and r_max.
    let q = std::f64::consts::PI * (hi - lo) * 1e-3 / s.hand.span_m();
    assert!((r.q_grasp - q).abs() < 1e-12 && (r.q_grasp - 0.248).abs() < 1e-3);
    // The independent reference: graspable at the ends, not beyond them, nor at 65 mm.
    let hand = &s.hand;
    assert!(graspable_in_reference(hand, 11.0) && graspable_in_reference(hand, 41.0));
    assert!(!graspable_in_reference(hand, 10.0) && !graspable_in_reference(hand, 42.0));
    assert!(!graspable_in_reference(hand, 65.0));
}

#[test]
fn the_radius_search_is_the_same_from_any_reference_radius() {
    let hand = scenario(DESIGN_0, 65.0).hand;
    let a = radius_search(&hand, 0.065, 1e-3);
    let b = radius_search(&hand, 0.030, 1e-3);
    // The same grid radii bit for bit, the same graspable ones, the same Q_grasp.
    assert_eq!(a.intervals_m, b.intervals_m);
    assert_eq!(a.q_grasp, b.q_grasp);
}

#[test]
fn a_grasp_whose_first_feasible_sample_already_pulls_down_is_found() {
    // Below Y = 82.3 mm no finger equilibrium exists; the first sample above pulls down already.
    let s = scenario(
        "half_palm_width_mm = 34.0\nthickness_mm = 7.4\ncable_tension_n = 21.4\n\
         phalanx_lengths_mm = [108.6, 56.9]\npulley_radii_mm = [10.0, 3.71]",
        65.0,
    );
    let grasp = find_grasp(&StaticModel::new(&s.hand, 0.065)).expect("a stable grasp");
    let reference = ReferenceModel::new(&s.hand, 0.065).unwrap().grasps();
    let y_ref = reference
        .first()
        .expect("the reference's grasp")
        .position_m
        .y;
    let y = grasp.state.position.y;
    assert!(
        (y - y_ref).abs() < 1e-6,
        "Y = {} mm, reference {} mm",
        y * 1e3,
        y_ref * 1e3
    );
    assert!((y * 1e3 - 82.56).abs() < 0.01 && !grasp.on_palm);
}

/// Four equal phalanges, decreasing pulley radii.
const FOUR: &str = "half_palm_width_mm = 30.0\nthickness_mm = 8.5\ncable_tension_n = 22.0\n\
    phalanx_lengths_mm = [40.0, 40.0, 40.0, 40.0]\npulley_radii_mm = [10.0, 7.5, 5.0, 2.5]";

#[test]
fn the_default_stops_hide_no_grasp_between_them() {
    let default = scenario(FOUR, 65.0);
    let wide = scenario(
        &format!("{FOUR}\njoint_limits_deg = [[-179.0, 179.0], [-179.0, 179.0], [-179.0, 179.0], [-179.0, 179.0]]"),
        65.0,
    );
    let gw = find_grasp(&StaticModel::new(&wide.hand, 0.065)).expect("a grasp without stops");
    // Its joints lie inside the default stops ...
    for (j, joint) in default.hand.joints.iter().enumerate() {
        let th = gw.state.right.theta[j];
        assert!(th > joint.min_rad && th < joint.max_rad, "joint {j}: {th}");
    }
    // ... so the default stops give the same grasp and the same range.
    let gd = find_grasp(&StaticModel::new(&default.hand, 0.065)).expect("a grasp with the stops");
    assert!((gd.state.position - gw.state.position).norm() < 1e-12);
    let (rd, rw) = (
        radius_search(&default.hand, 0.065, 1e-3),
        radius_search(&wide.hand, 0.065, 1e-3),
    );
    assert_eq!((rd.r_min_m, rd.r_max_m), (rw.r_min_m, rw.r_max_m));
    assert!(rd.q_grasp > 0.5, "{}", rd.q_grasp);
}

#[test]
fn a_finger_never_passes_into_the_palm() {
    // The three-phalanx paper hand folded back over a 5 mm object would hold it with its middle
    // joint inside the palm; its smallest graspable radius stays Table 3's 18 mm.
    let s = Scenario::from_file(std::path::Path::new(&common::crate_file(
        "scenarios/three_phalanx.toml",
    )))
    .unwrap();
    assert!(find_grasp(&StaticModel::new(&s.hand, 0.005)).is_err());
    assert!(!graspable_in_reference(&s.hand, 5.0));
    let r = radius_search(&s.hand, s.object_radius_m, 1e-3);
    assert_eq!(r.intervals_m.len(), 1, "{:?}", r.intervals_m);
    assert_eq!(
        (
            r.r_min_m.map(|x| (x * 1e3).round()),
            r.r_max_m.map(|x| (x * 1e3).round())
        ),
        (Some(18.0), Some(93.0))
    );
    let g = find_grasp(&StaticModel::new(&s.hand, 0.018)).unwrap();
    assert!(g.state.right.joints[1..=3].iter().all(|j| j.y > 0.0));
}

#[test]
fn the_90_degree_pull_ends_where_the_grasp_turns_unstable_sideways() {
    let s = Scenario::builtin_default();
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).unwrap();
    let w = std::f64::consts::FRAC_PI_2;
    let curve = hold_curve(&model, &grasp, w, &HoldOptions::for_scenario(&s));
    let reference = ReferenceModel::new(&s.hand, s.object_radius_m).unwrap();
    let rc = reference.hold(&reference.grasps()[0], w);
    assert_eq!(curve.end, CurveEnd::Sideways);
    assert!(
        (curve.u_end_m - rc.end_u_m).abs() < 0.1e-3,
        "ends at {} mm, the reference at {} mm",
        curve.u_end_m * 1e3,
        rc.end_u_m * 1e3
    );
    // Past the peak, so F_h is Table 3's.
    assert!((curve.f_h_sampled_n - 1.57).abs() < 0.01);
    assert!((curve.f_h_refined_n - rc.f_h_n).abs() < 1e-3 * rc.f_h_n);
}
