//! The EURON holding test against d'Alembert: with light fingers and a slow ramp, the force
//! equivalent to the acceleration at which the object is lost, m a_loss, is the static model's
//! F_h for that direction (the quasi-static hold curve's true peak) within 2 %, for the
//! frictionless disc and for the paper's rolling discs (whose spin the test damps: undamped, the
//! held discs rattle and are shaken loose early). With the rig's own fingers (aluminium, 20 % of
//! the object's mass together) the fingers' inertia loads their joints too and the hand lets go
//! earlier: measurably below the light-finger figure. The reference is the static model, computed
//! independently of the rig (no rapier in it).

use handrig::engine::accelerate::{run_accelerate_test, AccelerateRequest, AccelerateResult};
use handrig::model::ContactModel;
use handrig::rig::AccelerateEnd;
use handrig::Scenario;

/// The built-in two-phalanx hand, frictionless, jerk `jerk`, phalanges of `density`.
fn runs(jerk: f64, density: Option<f64>, dirs: &[f64]) -> Vec<AccelerateResult> {
    runs_with(ContactModel::Frictionless, None, jerk, density, dirs)
}

/// The built-in two-phalanx hand with `contact`, an object of `mass_kg` (the rig's own when
/// `None`), jerk `jerk`, phalanges of `density`.
fn runs_with(
    contact: ContactModel,
    mass_kg: Option<f64>,
    jerk: f64,
    density: Option<f64>,
    dirs: &[f64],
) -> Vec<AccelerateResult> {
    let mut s = Scenario::builtin_default();
    s.accelerate.phalanx_density_kg_per_m3 = density;
    s.object_mass_kg = mass_kg;
    let req = AccelerateRequest {
        directions_deg: Some(dirs.to_vec()),
        contact_model: Some(contact),
        jerk_m_per_s3: Some(jerk),
        out_dir: None,
        ..AccelerateRequest::default()
    };
    run_accelerate_test(&s, &req).unwrap().runs
}

/// Every run lost its object at m a_loss = F_h within 2 %, with fingers light against it.
fn assert_dalembert(what: &str, runs: &[AccelerateResult]) {
    for r in runs {
        assert_ne!(
            r.rig.end,
            AccelerateEnd::MaxAcceleration,
            "{what}, W {}: never lost",
            r.angle_deg
        );
        let ratio = r.ratio().unwrap();
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "{what}, W {}: m a_loss = {:.4} N against static F_h {:.4} N (ratio {ratio:.4})",
            r.angle_deg,
            r.f_equivalent_n().unwrap(),
            r.static_f_h_n
        );
        // The fingers are light against the object: d'Alembert's set-up.
        assert!(r.rig.finger_mass_kg < 0.03 * r.rig.object_mass_kg);
    }
}

#[test]
fn light_fingers_on_a_slow_ramp_lose_the_object_at_the_static_f_h() {
    assert_dalembert("frictionless", &runs(0.1, Some(270.0), &[30.0, 60.0, 90.0]));
}

#[test]
fn the_rolling_discs_lose_the_object_at_the_static_f_h_on_a_slow_ramp() {
    // Their own 717 g object, twice the frictionless disc's: at the same jerk the load m J t
    // grows twice as fast and the loss lags it more (1.035-1.040 at 0.1 m/s³), so the ramp is
    // slower. Measured 1.009, 1.011, 1.012.
    let own = runs_with(
        ContactModel::RollingDiscs,
        None,
        0.03,
        Some(270.0),
        &[30.0, 60.0, 90.0],
    );
    assert!(own.iter().all(|r| r.rig.object_mass_kg > 0.7));
    assert_dalembert("rolling discs, 717 g, J 0.03", &own);
    // The frictionless disc's mass and ramp: the rolling discs match d'Alembert as it does
    // (measured 1.005, 1.009, 1.011). This also checks that the object's mass can be set: the
    // axle's mass must be counted before it is scaled.
    let same = runs_with(
        ContactModel::RollingDiscs,
        Some(0.3584),
        0.1,
        Some(270.0),
        &[30.0, 60.0, 90.0],
    );
    for r in &same {
        assert!((r.rig.object_mass_kg - 0.3584).abs() < 1e-4);
    }
    assert_dalembert("rolling discs, 358 g, J 0.1", &same);
}

#[test]
fn the_fingers_own_inertia_lowers_the_acceleration_the_hand_holds() {
    let light = runs(0.1, Some(270.0), &[30.0, 60.0, 90.0]);
    let real = runs(0.1, None, &[30.0, 60.0, 90.0]);
    for (l, r) in light.iter().zip(&real) {
        let (rl, rr) = (l.ratio().unwrap(), r.ratio().unwrap());
        assert!(
            rr < rl - 0.02,
            "W {}: realistic fingers {rr:.4} against light ones {rl:.4}",
            l.angle_deg
        );
        assert!(r.rig.finger_mass_kg > 0.15 * r.rig.object_mass_kg);
    }
}

#[test]
fn a_fast_ramp_loses_the_object_later_than_the_quasi_static_hold() {
    // At 10 m/s³ the acceleration grows by several m/s² while the object is still leaving.
    let slow = runs(0.1, Some(270.0), &[90.0]);
    let fast = runs(10.0, Some(270.0), &[90.0]);
    let (s, f) = (slow[0].ratio().unwrap(), fast[0].ratio().unwrap());
    assert!(f > s + 0.2, "fast ramp {f:.4}, slow {s:.4}");
}

#[test]
fn the_same_scenario_runs_the_same() {
    let a = runs(1.0, None, &[60.0]);
    let b = runs(1.0, None, &[60.0]);
    assert_eq!(a[0].rig.a_loss_m_per_s2, b[0].rig.a_loss_m_per_s2);
    assert_eq!(a[0].rig.samples.len(), b[0].rig.samples.len());
    for (x, y) in a[0].rig.samples.iter().zip(&b[0].rig.samples) {
        assert_eq!(
            (x.t_s, x.u_m, x.v_m, x.force_u_n),
            (y.t_s, y.u_m, y.v_m, y.force_u_n)
        );
        assert_eq!(x.palm, y.palm);
        assert_eq!(x.object, y.object);
    }
}
