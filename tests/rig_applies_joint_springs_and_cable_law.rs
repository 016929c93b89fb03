//! The rig's fingers have the hand's joints: each joint's stops are the rapier joint's limits, its
//! return spring and the cable act every step from the current joint angles, and an elastic or
//! locked actuator holds its position once the grasp has settled. Checked against closed forms:
//! a free finger settles where the cable torque r_j T balances the spring, k_j (θ_j − θ_0,j); a
//! stop holds a joint whose balance lies beyond it; a held cable's tension follows
//! T = max(0, F_a − k (Σ r_j θ_j − s_0)) along a pull.

// Index loops over fingers and joints mirror the sums Σ_j of the closed forms.
#![allow(clippy::needless_range_loop)]

mod common;

use handrig::model::Hand;
use handrig::rig::{run_pull, NoSink, PullSetup, RigRun, RigWorld};
use handrig::{RigSpec, Scenario, Vec2};

/// The built-in two-phalanx hand (F_a = 22 N, r = 10, 5 mm).
fn hand() -> Hand {
    Scenario::builtin_default().hand
}

/// The hand's rig with the object far out of reach, after `steps` steps of cable and springs
/// (phalanges damped as in the pull): the fingers move freely.
fn free_fingers(hand: &Hand, pose: Option<&[Vec<f64>; 2]>, steps: usize) -> RigWorld {
    let spec = RigSpec::default();
    let mut rig = RigWorld::new(hand, 0.0325, &spec, Vec2::new(0.0, 1.0), pose);
    rig.set_phalanx_damping(spec.phalanx_damping_per_s);
    for _ in 0..steps {
        rig.apply_joint_torques();
        rig.step();
    }
    rig
}

fn assert_angles_deg(rig: &RigWorld, expected_deg: &[f64], tol_deg: f64, what: &str) {
    for f in 0..2 {
        let got: Vec<f64> = rig.angles(f).iter().map(|a| a.to_degrees()).collect();
        for (g, e) in got.iter().zip(expected_deg) {
            assert!(
                (g - e).abs() < tol_deg,
                "{what}: finger {f} at {got:?}°, expected {expected_deg:?}° (±{tol_deg}°)"
            );
        }
    }
}

#[test]
fn a_free_finger_settles_where_the_cable_balances_the_springs() {
    let mut h = hand();
    // θ_j = θ_0,j + F_a r_j / k_j: 5° + 30° at the proximal joint, 0° + 40° at the distal one.
    let target_deg = [35.0f64, 40.0];
    let rest_deg = [5.0f64, 0.0];
    for j in 0..2 {
        let lift = (target_deg[j] - rest_deg[j]).to_radians();
        h.joints[j].rest_angle_rad = rest_deg[j].to_radians();
        h.joints[j].stiffness_nm_per_rad = h.cable_tension_n * h.pulley_radii_m[j] / lift;
    }
    let rig = free_fingers(&h, None, 1200);
    assert_angles_deg(&rig, &target_deg, 0.05, "cable against springs");
    // What was applied last: F_a, and springs that cancel the cable torque at every joint.
    for f in 0..2 {
        assert_eq!(rig.drive().tension_n(f), h.cable_tension_n);
        for j in 0..2 {
            let cable = h.cable_tension_n * h.pulley_radii_m[j];
            let spring = rig.drive().spring_torques_nm(f)[j];
            assert!(
                (spring + cable).abs() < 1e-3 * cable,
                "finger {f} joint {j}: spring {spring} N·m against cable {cable} N·m"
            );
        }
    }
}

#[test]
fn a_stop_holds_a_joint_whose_balance_lies_beyond_it() {
    // The cable would flex the proximal joint to 60° against its spring; its stop is at 20°.
    let mut h = hand();
    h.joints[0].max_rad = 20f64.to_radians();
    h.joints[0].stiffness_nm_per_rad = h.cable_tension_n * h.pulley_radii_m[0] / 60f64.to_radians();
    // A preloaded spring (rest angle −40°, beyond the −10° stop) holds the distal joint open
    // against the cable: its balance would be at −40° + F_a r_2 / k_2 = −19°. Each joint is
    // locked on its stop, on it to the solver's f32 (rapier's bare limit rattles by τ h² / I
    // under a torque τ, h the substep: 0.05 N·m into it here, 0.01°).
    h.joints[1].rest_angle_rad = -40f64.to_radians();
    h.joints[1].stiffness_nm_per_rad = 0.3;
    let rig = free_fingers(&h, None, 1200);
    assert_angles_deg(&rig, &[20.0, -10.0], 1e-3, "both joints on their stops");
}

#[test]
fn the_palms_acceleration_lifts_a_phalanx_off_its_stop_by_dalembert() {
    // One phalanx per finger, straight on its 0° stop, pressed onto it by a preloaded spring
    // (τ = k · 0.1 rad, no cable). The palm accelerates along −y at a = J t: in its frame the
    // phalanx's weight m a at its centre, l/2 out, flexes it. It leaves the stop when
    // m a l / 2 = τ, and not before: the lock on the stop must count the phalanx's inertia.
    let (b, t, l) = (30e-3, 8.5e-3, 50e-3);
    let mut h = Hand::new(b, t, 0.0, vec![l], vec![10e-3]);
    h.joints[0].stiffness_nm_per_rad = 0.01;
    h.joints[0].rest_angle_rad = -0.1;
    let press_nm = 0.01 * 0.1;
    let spec = RigSpec::default();
    let mass_kg = spec.density_kg_per_m3 * spec.depth_m * l * 2.0 * t;
    let a_lift = press_nm / (mass_kg * l / 2.0);
    let jerk = a_lift; // reached after 1 s
    let mut rig = RigWorld::new(&h, 0.0325, &spec, Vec2::new(0.0, 1.0), None);
    rig.set_phalanx_damping(spec.phalanx_damping_per_s);
    rig.make_palm_kinematic();
    let dt = spec.time_step();
    let mut lifted = [None, None];
    for k in 1..=400 {
        let t_s = k as f64 * dt;
        rig.move_palm(Vec2::new(0.0, -jerk * t_s.powi(3) / 6.0));
        rig.apply_joint_torques();
        rig.step();
        for f in 0..2 {
            if lifted[f].is_none() && rig.angles(f)[0] > 0.002f64.to_radians() {
                lifted[f] = Some(jerk * t_s);
            }
        }
    }
    // The lock judges the last step's motion, so the phalanx leaves 2-3 steps late: +1.5 %
    // here. (rapier's bare limit, which rattles, let go at 0.66 a.)
    for f in 0..2 {
        let a = lifted[f].unwrap_or_else(|| panic!("finger {f} never left its stop"));
        assert!(
            (a - a_lift).abs() < 0.02 * a_lift,
            "finger {f} left its stop at a = {a} m/s², d'Alembert: {a_lift} m/s²"
        );
    }
}

#[test]
fn the_start_pose_is_clamped_into_the_stops() {
    let mut h = hand();
    h.joints[1].min_rad = 20f64.to_radians();
    h.joints[1].max_rad = 90f64.to_radians();
    let straight = free_fingers(&h, None, 0);
    assert_angles_deg(&straight, &[0.0, 20.0], 1e-4, "straight fingers");
    let pose = [vec![0.3, 2.0], vec![0.3, 2.0]];
    let bent = free_fingers(&h, Some(&pose), 0);
    assert_angles_deg(
        &bent,
        &[0.3f64.to_degrees(), 90.0],
        1e-4,
        "fingers bent too far",
    );
}

/// The 90° pull of the two-phalanx hand cut at `travel_mm`, with `extra` hand keys.
fn pull(extra: &str, travel_mm: f64) -> (Scenario, RigRun) {
    let text = common::two_phalanx_with(
        "pulley_radii_mm = [10.0, 5.0]",
        &format!("pulley_radii_mm = [10.0, 5.0]\n{extra}"),
    )
    .replace(
        "speed_mm_per_s = 1.76",
        &format!("speed_mm_per_s = 1.76\nmax_travel_mm = {travel_mm:?}"),
    );
    let s = Scenario::from_str_named(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
    let setup = PullSetup::new(
        &s.name,
        &s.hand,
        s.object_radius_m,
        &s.pull,
        90f64.to_radians(),
    );
    let run = run_pull(&setup, &s.rig, &mut NoSink).unwrap_or_else(|e| panic!("{e}"));
    (s, run)
}

#[test]
fn an_elastic_cable_follows_its_tension_law_along_a_pull() {
    let (s, run) = pull(
        "actuation = \"elastic_cable\"\ncable_stiffness_n_per_mm = 20.0\n\
         joint_stiffness_nmm_per_rad = [20.0, 10.0]\njoint_rest_angles_deg = [0.0, 10.0]",
        6.0,
    );
    let h = &s.hand;
    let k = 20e3;
    let held = run.cable_held_m.expect("the elastic actuator is held");
    let (mut t_min, mut t_max) = (f64::INFINITY, 0.0f64);
    for sample in &run.samples {
        for f in 0..2 {
            let a = &sample.angles_rad[f];
            let taken_up: f64 = (0..2).map(|j| h.pulley_radii_m[j] * a[j]).sum();
            let law = (h.cable_tension_n - k * (taken_up - held[f])).max(0.0);
            let t = sample.cable_tension_n[f];
            // The tension is the last step's, from the angles it started from.
            assert!(
                (t - law).abs() < 0.02,
                "u = {:.3} mm, finger {f}: tension {t} N, law {law} N",
                sample.u_m * 1e3
            );
            for j in 0..2 {
                let spring = h.joints[j].spring_torque_nm(a[j]);
                let got = sample.spring_torques_nm[f][j];
                assert!((got - spring).abs() < 1e-5, "spring {j}: {got} vs {spring}");
            }
            t_min = t_min.min(t);
            t_max = t_max.max(t);
        }
    }
    // The fingers are pushed open: the held cable stretches and pulls harder than F_a.
    assert!(t_min > 0.9 * h.cable_tension_n, "tension fell to {t_min} N");
    assert!(
        t_max > h.cable_tension_n + 1.0,
        "tension only reached {t_max} N"
    );
}

#[test]
fn a_locked_actuator_holds_harder_than_the_constant_tension() {
    let (_, constant) = pull("", 6.0);
    assert!(constant.cable_held_m.is_none());
    assert!(constant
        .samples
        .iter()
        .all(|s| s.cable_tension_n == [22.0; 2] && s.spring_torques_nm[0] == [0.0; 2]));
    let (_, locked) = pull("actuation = \"locked\"", 6.0);
    assert!(locked.cable_held_m.is_some());
    let last = locked.samples.last().unwrap();
    assert!(
        last.cable_tension_n.iter().all(|&t| t > 25.0),
        "the locked cable takes the pull: {:?} N",
        last.cable_tension_n
    );
    assert!(
        locked.f_h_n > constant.f_h_n * 1.02,
        "locked {} N, constant tension {} N",
        locked.f_h_n,
        constant.f_h_n
    );
}
