//! The static model of real fingers: return springs, stops and an elastic or locked cable. Each
//! check uses a reference the solver does not: a closed form, the joint torque balance
//! recomputed here from the solved geometry, the tension law recomputed from the angles, or the
//! paper's idealised hand.

use handrig::statics::{find_grasp, hold_curve, CableLaw, FingerConfig, HoldCurve, HoldOptions};
use handrig::statics::{Policy, StaticModel};
use handrig::{Actuation, Hand, Scenario, Vec2};
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    Scenario::from_file(Path::new(&format!("scenarios/{name}.toml"))).unwrap()
}

/// The curves at 30°, 60° and 90°, the 90° one followed along the symmetry axis to its end at the
/// fingertip (the paper's Fig. 5), past its sideways instability: the stops and the tip corner
/// are engaged late in that pull.
fn curves(hand: &Hand, radius_m: f64) -> Vec<HoldCurve> {
    let model = StaticModel::new(hand, radius_m);
    let g = find_grasp(&model).unwrap();
    let opts = HoldOptions {
        past_sideways_instability: true,
        ..HoldOptions::default()
    };
    [30.0f64, 60.0, 90.0]
        .iter()
        .map(|w| hold_curve(&model, &g, w.to_radians(), &opts))
        .collect()
}

/// Joint k's balance, T r_k + spring_k + λ_k = Σ_{touching j ≥ k} F_j e_j·(C − J_k), from the
/// solved angles, joints and forces (not from the solver's own sums); the largest residual
/// relative to T_a.
fn torque_balance_residual(hand: &Hand, f: &FingerConfig, c: Vec2) -> f64 {
    let ta = hand.actuation_torque_nm();
    let mut worst: f64 = 0.0;
    for k in 0..f.n {
        let moment: f64 = (k..f.n)
            .filter(|&j| f.set.contains(j))
            .map(|j| {
                if f.tip && j + 1 == f.n {
                    // On the tip corner K: the moment of F along (C − K)/r about J_k.
                    let corner = f.joints[j]
                        + f.dir(j) * hand.phalanx_lengths_m[j]
                        + f.normal(j) * hand.thickness_m;
                    let m = (c - corner) / (c - corner).norm();
                    let a = corner - f.joints[k];
                    f.force[j] * (a.x * m.y - a.y * m.x)
                } else {
                    f.force[j] * f.dir(j).dot(&(c - f.joints[k]))
                }
            })
            .sum();
        let spring =
            -hand.joints[k].stiffness_nm_per_rad * (f.theta[k] - hand.joints[k].rest_angle_rad);
        let drive = f.tension_n * hand.pulley_radii_m[k] + spring + f.stop_torque[k];
        worst = worst.max((drive - moment).abs() / ta);
    }
    worst
}

/// Every point of every curve: each joint balances, the angles lie within the stops, a joint on
/// a stop sits exactly on it and is pushed onto it.
fn assert_equilibrium_everywhere(name: &str, hand: &Hand, curves: &[HoldCurve]) {
    for c in curves {
        for p in &c.points {
            for (side, f, pos) in [
                (
                    "L",
                    &p.state.left,
                    Vec2::new(-p.state.position.x, p.state.position.y),
                ),
                ("R", &p.state.right, p.state.position),
            ] {
                let r = torque_balance_residual(hand, f, pos);
                assert!(
                    r < 1e-8,
                    "{name} u = {} mm {side}: residual {r:e}",
                    p.u_m * 1e3
                );
                for (j, joint) in hand.joints.iter().enumerate() {
                    let th = f.theta[j];
                    assert!(th >= joint.min_rad - 1e-12 && th <= joint.max_rad + 1e-12);
                    if f.stops.at_min.contains(j) {
                        assert_eq!(th, joint.min_rad);
                        assert!(f.stop_torque[j] >= -1e-9, "{name}: a stop that pulls");
                    } else if !f.stops.at_max.contains(j) {
                        assert_eq!(f.stop_torque[j], 0.0);
                    }
                }
            }
        }
    }
}

#[test]
fn a_free_finger_rests_where_its_springs_balance_the_cable() {
    // No object in reach: θ_j = θ_0,j + F_a r_j / k_j, joint by joint (no contact moments).
    let mut hand = scenario("two_phalanx").hand;
    for (j, joint) in hand.joints.iter_mut().enumerate() {
        joint.stiffness_nm_per_rad = [0.5, 0.3][j];
        joint.rest_angle_rad = [5f64, 10.0][j].to_radians();
    }
    let model = StaticModel::new(&hand, 0.005);
    let far = Vec2::new(0.0, 0.3);
    let f = model.finger().solve(far, None, Policy::MostClosed).unwrap();
    assert_eq!(f.set.count(), 0, "nothing touches a far object");
    for j in 0..2 {
        let joint = &hand.joints[j];
        let expected = joint.rest_angle_rad
            + hand.cable_tension_n * hand.pulley_radii_m[j] / joint.stiffness_nm_per_rad;
        assert!((f.theta[j] - expected).abs() < 1e-12, "joint {j}");
        assert!((f.spring_torque[j] + hand.cable_tension_n * hand.pulley_radii_m[j]).abs() < 1e-12);
    }
}

#[test]
fn return_springs_change_f_h_by_more_than_ten_percent_and_every_joint_balances() {
    let s = scenario("two_phalanx_return_springs");
    let paper = scenario("two_phalanx");
    assert!(s.hand.has_springs());
    let with = curves(&s.hand, s.object_radius_m);
    let without = curves(&paper.hand, paper.object_radius_m);
    let change: Vec<f64> = with
        .iter()
        .zip(&without)
        .map(|(a, b)| (a.f_h_refined_n - b.f_h_refined_n) / b.f_h_refined_n)
        .collect();
    // Stronger at 30°, weaker at 90°: the springs open the fingers, which shifts the contacts.
    assert!(change[0] > 0.10 && change[2] < -0.10, "{change:?}");
    let q = |cs: &[HoldCurve]| {
        cs.iter()
            .map(|c| c.f_h_sampled_n)
            .fold(f64::INFINITY, f64::min)
    };
    assert!(
        q(&with) > 1.10 * q(&without),
        "Q_hold {} vs {}",
        q(&with),
        q(&without)
    );
    // The springs pull the fingers open: negative (extending) torques everywhere.
    for c in &with {
        for p in &c.points {
            assert!(p.state.right.spring_torque[..2].iter().all(|&t| t < 0.0));
        }
    }
    assert_equilibrium_everywhere(&s.name, &s.hand, &with);
    // Late in the 90° pull the contact rolls onto the tip corner K = J_2 + l_2 e_2 + t n_2: the
    // object's surface passes through K, in the corner's normal cone.
    let tips: Vec<_> = with[2]
        .points
        .iter()
        .filter(|p| p.state.right.tip)
        .collect();
    assert!(tips.len() > 5, "the 90° curve reaches the tip corner");
    for p in tips {
        let f = &p.state.right;
        let k =
            f.joints[1] + f.dir(1) * s.hand.phalanx_lengths_m[1] + f.normal(1) * s.hand.thickness_m;
        let d = p.state.position - k;
        assert!((d.norm() - s.object_radius_m).abs() < 1e-9);
        assert!(d.dot(&f.dir(1)) >= -1e-12 && d.dot(&f.normal(1)) >= -1e-12);
    }
}

#[test]
fn a_flexion_stop_engages_at_30_and_90_degrees() {
    let s = scenario("two_phalanx_flexion_stop");
    let cs = curves(&s.hand, s.object_radius_m);
    let paper = scenario("two_phalanx");
    let free = curves(&paper.hand, paper.object_radius_m);
    let stop = s.hand.joints[0].max_rad;
    let texts =
        |c: &HoldCurve| -> Vec<String> { c.events.iter().map(|e| e.changes_text()).collect() };
    assert!(
        texts(&cs[0]).iter().any(|t| t == "L1 max stop reached"),
        "{:?}",
        texts(&cs[0])
    );
    assert!(
        !texts(&cs[1]).iter().any(|t| t.contains("stop")),
        "{:?}",
        texts(&cs[1])
    );
    assert!(
        texts(&cs[2])
            .iter()
            .any(|t| t == "L1 max stop reached, R1 max stop reached"),
        "{:?}",
        texts(&cs[2])
    );
    // At 30° the stop takes the torque that would curl the finger: F_h rises by over 10 %; at
    // 60° it is never reached and the peak is the paper's.
    assert!(cs[0].f_h_refined_n > 1.10 * free[0].f_h_refined_n);
    assert!((cs[1].f_h_refined_n - free[1].f_h_refined_n).abs() < 1e-9);
    for c in &cs {
        for pt in &c.points {
            for f in [&pt.state.left, &pt.state.right] {
                if f.stops.at_max.contains(0) {
                    assert_eq!(f.theta[0], stop);
                    assert!(f.stop_torque[0] < 1e-9, "an upper stop pushes to extend");
                } else {
                    assert!(f.theta[0] < stop + 1e-12);
                }
            }
        }
    }
    assert_equilibrium_everywhere(&s.name, &s.hand, &cs);
}

#[test]
fn an_elastic_cable_follows_its_tension_law_and_holds_more() {
    let s = scenario("two_phalanx_elastic_cable");
    let Actuation::ElasticCable { stiffness_n_per_m } = s.hand.actuation else {
        panic!("an elastic cable");
    };
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let g = find_grasp(&model).unwrap();
    let take_up = |f: &FingerConfig| -> f64 {
        (0..f.n)
            .map(|j| s.hand.pulley_radii_m[j] * f.theta[j])
            .sum()
    };
    let cs = curves(&s.hand, s.object_radius_m);
    let paper = curves(
        &scenario("two_phalanx").hand,
        scenario("two_phalanx").object_radius_m,
    );
    for (c, p) in cs.iter().zip(&paper) {
        for pt in &c.points {
            for (f, settled) in [
                (&pt.state.left, &g.state.left),
                (&pt.state.right, &g.state.right),
            ] {
                let ds = take_up(f) - take_up(settled);
                let law = (s.hand.cable_tension_n - stiffness_n_per_m * ds).max(0.0);
                assert!(
                    (f.tension_n - law).abs() < 1e-9,
                    "T = {} vs {law}",
                    f.tension_n
                );
            }
        }
        assert!(
            c.f_h_refined_n > p.f_h_refined_n,
            "W = {:.0}°: opening the fingers stretches the cable",
            c.angle_rad.to_degrees()
        );
    }
    assert_equilibrium_everywhere(&s.name, &s.hand, &cs);
}

#[test]
fn a_stiff_cable_goes_slack_when_the_finger_flexes_further() {
    let mut hand = scenario("two_phalanx").hand;
    hand.actuation = Actuation::ElasticCable {
        stiffness_n_per_m: 5e4,
    };
    let model = StaticModel::new(&hand, 0.065);
    let g = find_grasp(&model).unwrap();
    let c = hold_curve(&model, &g, 10f64.to_radians(), &HoldOptions::default());
    let slack = c
        .events
        .iter()
        .find(|e| e.changes_text().contains("L cable slack"))
        .expect("the left cable goes slack");
    for p in c.points.iter().filter(|p| p.u_m > slack.u_m + 1e-6) {
        assert_eq!(p.state.left.tension_n, 0.0);
        assert!(p.contacts().to_string().contains("slack L"));
    }
    assert_equilibrium_everywhere("slack", &hand, std::slice::from_ref(&c));
}

#[test]
fn a_locked_actuator_makes_the_grasp_form_closed() {
    // Paper section 7.2: with the actuator locked every displacement needs the cable to pay
    // out. As the lock stiffens, F_h grows in proportion to it (F_h / k converges), above the
    // constant-tension hold at the shipped lock's 100 N/mm already.
    let s = scenario("two_phalanx_locked");
    let paper = scenario("two_phalanx");
    let locked = curves(&s.hand, s.object_radius_m);
    let free = curves(&paper.hand, paper.object_radius_m);
    for (l, f) in locked.iter().zip(&free) {
        assert!(l.f_h_refined_n > 1.9 * f.f_h_refined_n);
    }
    let model = StaticModel::new(&paper.hand, paper.object_radius_m);
    let g = find_grasp(&model).unwrap();
    let f_h = |k: f64| {
        let mut h = paper.hand.clone();
        h.actuation = Actuation::ElasticCable {
            stiffness_n_per_m: k,
        };
        let m = StaticModel::new(&h, paper.object_radius_m);
        hold_curve(&m, &g, std::f64::consts::FRAC_PI_2, &HoldOptions::default()).f_h_refined_n
    };
    let per_k: Vec<f64> = [1e6, 1e7, 1e8].iter().map(|&k| f_h(k) / k).collect();
    assert!((per_k[1] - per_k[2]).abs() < 0.01 * per_k[2], "{per_k:?}");
    assert!((per_k[0] - per_k[2]).abs() < 0.1 * per_k[2], "{per_k:?}");
    assert!(model.for_pull(&g.state).finger().cable() == CableLaw::Constant);
}

#[test]
fn springs_that_overpower_the_cable_are_reported_with_their_numbers() {
    let mut hand = scenario("two_phalanx").hand;
    hand.joints[0].stiffness_nm_per_rad = 2.0;
    hand.joints[1].stiffness_nm_per_rad = 1.0;
    let e = find_grasp(&StaticModel::new(&hand, 0.065)).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("the fingers do not reach the object"),
        "{text}"
    );
    // θ_1 = F_a r_1 / k_1 = 22 N · 10 mm / 2000 N·mm = 0.11 rad = 6.30°.
    assert!(text.contains("θ_1 = 6.30°"), "{text}");
}
