//! A hold curve that alternates between two distant finger configurations, each infeasible
//! within nanometres of being entered, ends as `CurveEnd::Chatter` instead of creeping on in
//! nanometre steps for hours. The three-phalanx hand with its fingertip corner holding has such
//! directions next to its weakest one (the weakest-direction search used to hang on one, W =
//! 0.6915°, until the events were located by the margins; now W = 0.603° is one): its right
//! finger flips between a flat-face and a tip-corner configuration at u = 68.55 mm.

mod common;

use handrig::statics::grasp::find_grasp;
use handrig::statics::hold::{hold_curve, CurveEnd, HoldOptions};
use handrig::{Scenario, StaticModel};

/// The three-phalanx hand of Table 2 with its square tip corner holding.
fn three_phalanx_with_corner_toml() -> String {
    std::fs::read_to_string(common::crate_file("scenarios/three_phalanx.toml"))
        .unwrap()
        .replacen("[hand]\n", "[hand]\nfingertip_corner = true\n", 1)
}

fn three_phalanx_with_corner() -> Scenario {
    Scenario::from_str_named(
        &three_phalanx_with_corner_toml(),
        "three_phalanx_corner.toml",
    )
    .unwrap()
}

#[test]
fn a_curve_that_flips_between_two_finger_configurations_ends_as_chatter() {
    let s = three_phalanx_with_corner();
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).unwrap();
    let opts = HoldOptions::for_scenario(&s);
    // A direction that chatters (found by a scan of 0.6-0.8° in steps of 0.0005°: the only
    // one of 400). Should the solver's last bits move, this exact direction may no longer
    // chatter: find the new one by such a scan.
    let w = 0.603_f64.to_radians();
    let curve = hold_curve(&model, &grasp, w, &opts);
    assert_eq!(
        curve.end,
        CurveEnd::Chatter,
        "ends at u = {} m",
        curve.u_end_m
    );
    assert!(
        curve.u_end_m > 0.068 && curve.u_end_m < 0.069,
        "u_end = {} m",
        curve.u_end_m
    );
    // Its F_h is its neighbours': the chatter starts well past the peak.
    for dw in [-1e-6, 1e-6] {
        let near = hold_curve(&model, &grasp, w + dw, &opts);
        assert_ne!(near.end, CurveEnd::Chatter);
        assert!(
            (curve.f_h_refined_n - near.f_h_refined_n).abs() < 1e-3,
            "F_h {} N, at W {dw:+e} rad {} N",
            curve.f_h_refined_n,
            near.f_h_refined_n
        );
    }
}

#[test]
fn the_weakest_direction_of_the_hand_with_a_corner_is_found() {
    let dir = common::fresh_dir("chatter");
    let text = three_phalanx_with_corner_toml();
    assert!(text.contains("fingertip_corner = true"));
    let path = common::write_scenario(&dir, "three_phalanx_corner", &text);
    let (code, out, err) =
        common::handrig(&["static", path.to_str().unwrap(), "--json", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = v["hold"]["weakest"]["f_h_refined_n"].as_f64().unwrap();
    // The corner does not change the three-phalanx hand's weakest pull (1.14160 N without it):
    // its contacts there are on the flat faces.
    assert!((f - 1.14160).abs() < 1e-3, "weakest F_h {f} N");
}
