//! Both paper hands reproduce every entry of Table 3 at the precision the paper prints
//! (Kragten & Herder 2010), and the π/2 curve of the two-phalanx hand, followed along the
//! symmetry axis as the paper's Fig. 5 does, ends where the fingers are straight with the contact
//! at the tip; by default it ends earlier, where that symmetric equilibrium turns unstable
//! sideways (past its peak: F_h is the same).

use handrig::statics::grasp::find_grasp;
use handrig::statics::hold::{hold_curve, CurveEnd, HoldOptions};
use handrig::{analyse, StaticAnalysis, StaticRequest};
use handrig::{Scenario, StaticModel};
use std::path::Path;

struct Table3 {
    q_grasp_percent: f64,
    r_min_mm: f64,
    r_max_mm: f64,
    q_hold: f64,
    f_h: [f64; 3], // π/6, π/3, π/2
}

fn run(file: &str) -> StaticAnalysis {
    let s = Scenario::from_file(Path::new(file)).expect("scenario parses");
    analyse(
        &s,
        &StaticRequest {
            directions_deg: Some(vec![30.0, 60.0, 90.0]),
            weakest: false,
            ..StaticRequest::default()
        },
    )
}

fn check(a: &StaticAnalysis, t: &Table3) {
    let r_min = a.radii.r_min_m.expect("a smallest radius") * 1e3;
    let r_max = a.radii.r_max_m.expect("a largest radius") * 1e3;
    assert!(
        (r_min - t.r_min_mm).abs() < 1e-6,
        "r_min {r_min} mm, paper {}",
        t.r_min_mm
    );
    assert!(
        (r_max - t.r_max_mm).abs() < 1e-6,
        "r_max {r_max} mm, paper {}",
        t.r_max_mm
    );
    let q = (100.0 * a.radii.q_grasp).round();
    assert_eq!(
        q,
        t.q_grasp_percent,
        "Q_grasp {} %",
        100.0 * a.radii.q_grasp
    );
    let hold = a.hold.as_ref().expect("hold curves");
    for (c, f) in hold.curves.iter().zip(t.f_h) {
        assert!(
            // The paper prints two decimals: the value rounds to it (±0.005).
            (c.f_h_sampled_n - f).abs() <= 0.005,
            "F_h at {:.0}°: {:.4} N, paper {f} N",
            c.angle_rad.to_degrees(),
            c.f_h_sampled_n
        );
        // The refined peak is never below the sampled one and only slightly above it.
        assert!(c.f_h_refined_n >= c.f_h_sampled_n - 1e-12);
        assert!(c.f_h_refined_n - c.f_h_sampled_n < 0.05);
    }
    assert!(
        (hold.q_hold - t.q_hold).abs() <= 0.005,
        "Q_hold {:.4}, paper {}",
        hold.q_hold,
        t.q_hold
    );
}

#[test]
fn two_phalanx_hand_matches_table3() {
    let a = run("scenarios/two_phalanx.toml");
    check(
        &a,
        &Table3 {
            q_grasp_percent: 60.0,
            r_min_mm: 12.0,
            r_max_mm: 85.0,
            q_hold: 0.77,
            f_h: [1.05, 1.25, 1.57],
        },
    );
}

#[test]
fn three_phalanx_hand_matches_table3() {
    let a = run("scenarios/three_phalanx.toml");
    check(
        &a,
        &Table3 {
            q_grasp_percent: 62.0,
            r_min_mm: 18.0,
            r_max_mm: 93.0,
            q_hold: 0.98,
            f_h: [1.34, 1.58, 1.61],
        },
    );
}

#[test]
fn two_phalanx_pull_at_right_angle_ends_with_straight_fingers_and_contact_at_the_tip() {
    let a = run("scenarios/two_phalanx.toml");
    let hand = &a.scenario.hand;
    let default = &a.hold.as_ref().unwrap().curves[2];
    assert_eq!(default.end, CurveEnd::Sideways);
    let model = StaticModel::new(hand, a.scenario.object_radius_m);
    let opts = HoldOptions {
        past_sideways_instability: true,
        ..HoldOptions::for_scenario(&a.scenario)
    };
    let grasp = find_grasp(&model).unwrap();
    let curve = &hold_curve(&model, &grasp, std::f64::consts::FRAC_PI_2, &opts);
    assert_eq!(curve.end, CurveEnd::NoFingerEquilibrium);
    assert!(default.u_end_m < curve.u_end_m && default.f_h_refined_n == curve.f_h_refined_n);
    let last = curve.points.last().unwrap();
    // Closed form: Y = sqrt(L² + (r + t)² − B²).
    let l = hand.finger_length_m();
    let h = a.scenario.object_radius_m + hand.thickness_m;
    let b = hand.half_palm_width_m;
    let y_end = (l * l + h * h - b * b).sqrt();
    assert!(
        (last.state.position.y - y_end).abs() < 1e-6,
        "curve ends at Y = {} mm, closed form {} mm",
        last.state.position.y * 1e3,
        y_end * 1e3
    );
    assert!(last.state.position.x.abs() < 1e-9);
    for f in [&last.state.left, &last.state.right] {
        // Only the distal phalanx touches, at its tip, and the finger is straight.
        assert_eq!(f.set.label(2), "2");
        assert!(
            (f.p[1] - hand.phalanx_lengths_m[1]).abs() < 1e-6,
            "p_2 = {}",
            f.p[1]
        );
        assert!(f.theta[1].abs() < 1e-3, "θ_2 = {}", f.theta[1]);
    }
    // The paper's Fig. 5: the π/2 peak is the loss of both proximal contacts.
    let first = &curve.events[0];
    let changes: Vec<String> = first.changes().iter().map(|c| c.to_string()).collect();
    assert!(changes.contains(&"L1 lost".to_string()), "{changes:?}");
    assert!(changes.contains(&"R1 lost".to_string()), "{changes:?}");
    assert!((curve.u_peak_refined_m - first.u_m).abs() < 1e-9);
}

#[test]
fn every_peak_is_a_contact_loss() {
    // Fig. 8: at each peak of the curve one of the contact forces becomes zero.
    for file in ["scenarios/two_phalanx.toml", "scenarios/three_phalanx.toml"] {
        let a = run(file);
        for c in &a.hold.as_ref().unwrap().curves {
            let at_event = c.events.iter().any(|e| {
                (e.u_m - c.u_peak_refined_m).abs() < 1e-9 && e.changes().iter().any(|c| !c.gained)
            });
            assert!(
                at_event,
                "{file} W = {:.0}°: peak at u = {} mm is not a contact loss",
                c.angle_rad.to_degrees(),
                c.u_peak_refined_m * 1e3
            );
        }
    }
}
