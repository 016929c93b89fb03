//! `finite_phalanges = true`: a free phalanx is the finite plate the rig builds, so the object
//! may lie beyond its line past its distal joint. In the paper's model (the gap to the infinite
//! line, Eq. 10) a hold curve ends where a free phalanx lines up with the touching one after it
//! (θ = 0); the plate finger goes on into the hyperextension its stops allow. The hand is
//! random hand 44 of the campaign seeded 42, pulled along its symmetry line.

use handrig::statics::grasp::find_grasp;
use handrig::statics::hold::{hold_curve, CurveEnd, HoldCurve, HoldOptions};
use handrig::{Scenario, StaticModel};

fn scenario(finite: bool) -> Scenario {
    let text = format!(
        "name = \"random-42-44\"\n[hand]\nhalf_palm_width_mm = 36.3\nthickness_mm = 5.3\n\
         cable_tension_n = 20.6\nphalanx_lengths_mm = [21.9, 82.9, 56.4, 75.2]\n\
         pulley_radii_mm = [10.0, 6.51, 4.79, 3.97]\nfinite_phalanges = {finite}\n\
         [object]\nradius_mm = 33.0\n[pull]\ndirections_deg = [90.0]\nspeed_mm_per_s = 1.76\n"
    );
    Scenario::from_str_named(&text, "random-42-44.toml").unwrap()
}

fn curve_at_90(s: &Scenario) -> HoldCurve {
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).unwrap();
    hold_curve(
        &model,
        &grasp,
        90f64.to_radians(),
        &HoldOptions::for_scenario(s),
    )
}

/// The least distance (m) from the object centre to a free phalanx's plate face (the segment
/// at +t from its centre line, between its joints), minus r: independent of the solver's gaps.
fn least_free_plate_clearance(s: &Scenario, curve: &HoldCurve) -> f64 {
    let (r, t) = (s.object_radius_m, s.hand.thickness_m);
    let mut least = f64::INFINITY;
    for p in &curve.points {
        let f = &p.state.right;
        for j in 0..f.n {
            if f.set.contains(j) {
                continue;
            }
            let (a, b) = (f.joints[j], f.joints[j + 1]);
            let e = (b - a) / (b - a).norm();
            let n = handrig::math::Vec2::new(-e.y, e.x);
            let (fa, fb) = (a + n * t, b + n * t);
            let d = p.state.position - fa;
            let along = d.dot(&e).clamp(0.0, (fb - fa).norm());
            least = least.min((d - e * along).norm() - r);
        }
    }
    least
}

#[test]
fn the_plate_finger_goes_on_into_hyperextension_where_the_paper_s_ends() {
    let paper = scenario(false);
    let plate = scenario(true);
    let a = curve_at_90(&paper);
    let b = curve_at_90(&plate);
    // The paper's curve ends as its free proximal phalanx lines up with the touching second.
    assert_eq!(a.end, CurveEnd::NoFingerEquilibrium);
    let last = a.points.last().unwrap();
    assert!(
        last.state.right.theta[1].abs() < 1e-3,
        "{}",
        last.state.right.theta[1]
    );
    // The plate finger passes θ_2 = 0 and reaches into the stop's hyperextension.
    let least_theta2 = b
        .points
        .iter()
        .map(|p| p.state.right.theta[1])
        .fold(f64::INFINITY, f64::min);
    assert!(
        least_theta2 < -1f64.to_radians(),
        "{}",
        least_theta2.to_degrees()
    );
    assert!(
        b.u_end_m > a.u_end_m + 5e-3,
        "{} vs {}",
        b.u_end_m,
        a.u_end_m
    );
    // Up to the paper's end the two curves are the same curve.
    for p in a.points.iter().filter(|p| p.u_m < a.u_end_m - 1e-4) {
        let f = b.force_at(p.u_m).unwrap();
        assert!((f - p.force_n).abs() < 1e-6, "u = {} mm", p.u_m * 1e3);
    }
    // No free plate cuts the object anywhere on the plate finger's curve.
    let clearance = least_free_plate_clearance(&plate, &b);
    assert!(clearance > -1e-9, "{clearance}");
}
