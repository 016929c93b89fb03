//! A hold curve that alternates between two distant finger configurations, each infeasible
//! within nanometres of being entered, ends as `CurveEnd::Chatter` instead of creeping on in
//! nanometre steps for hours. The three-phalanx hand with its fingertip corner holding had such
//! directions next to its weakest one (W = 0.603°: its right finger flipped between a flat-face
//! and a tip-corner configuration at u = 68.55 mm) while its fingers could pass a joint into the
//! palm; with every joint held above the palm, a scan of every direction in steps of 0.005° finds
//! none. The directions around the old one now end as the others do, with continuous F_h.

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
fn the_curves_around_the_direction_that_used_to_chatter_end_and_agree() {
    let s = three_phalanx_with_corner();
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).unwrap();
    let opts = HoldOptions::for_scenario(&s);
    let mut last: Option<f64> = None;
    for k in 0..=60 {
        let w_deg = 0.55 + 0.005 * k as f64;
        let curve = hold_curve(&model, &grasp, w_deg.to_radians(), &opts);
        assert_ne!(curve.end, CurveEnd::Chatter, "W = {w_deg}°");
        assert!(
            curve.u_end_m > 0.068,
            "W = {w_deg}°: ends at {} m",
            curve.u_end_m
        );
        if let Some(f) = last {
            assert!(
                (curve.f_h_refined_n - f).abs() < 1e-3 * f,
                "W = {w_deg}°: F_h {} N after {f} N",
                curve.f_h_refined_n
            );
        }
        last = Some(curve.f_h_refined_n);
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
