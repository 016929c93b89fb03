//! The rig's Coulomb friction against its closed form, independent of the static model: a
//! phalanx held still, the object pressed onto it with a known normal force N. Dragged along the
//! phalanx, the load cell reads μN; pushed below μN, it sticks without creep; pushed above μN,
//! it slips.

use handrig::rig::friction::{drag, hold, Fixture, FrictionSetup};

const PULL_SPEED_M_PER_S: f64 = 1.76e-3;

fn setup(mu: f64) -> FrictionSetup {
    FrictionSetup {
        friction_coefficient: mu,
        ..FrictionSetup::default()
    }
}

#[test]
fn a_sliding_object_loads_the_cell_with_mu_n() {
    for mu in [0.1, 0.3, 0.5, 1.0] {
        let s = setup(mu);
        let d = drag(&s, PULL_SPEED_M_PER_S, 6e-3, 1e-3).unwrap();
        let mu_n = mu * s.normal_force_n;
        let rel = (d.load_cell_mean_n - mu_n) / mu_n;
        assert!(
            rel.abs() < 0.01,
            "μ = {mu}: the load cell reads {} N while sliding, μN = {mu_n} N",
            d.load_cell_mean_n
        );
        // Every step's reading, not only the mean, is the kinetic friction: no stick-slip.
        for f in d.load_cell_range_n {
            assert!(
                (f - mu_n).abs() < 0.01 * mu_n,
                "μ = {mu}: a reading of {f} N while sliding"
            );
        }
        // It really slid the carriage's 5 mm along the phalanx, pressed with N.
        assert!((d.slid_m - 5e-3).abs() < 0.1e-3, "slid {} m", d.slid_m);
        assert!((d.contact_normal_mean_n - s.normal_force_n).abs() < 1e-3 * s.normal_force_n);
    }
}

#[test]
fn below_mu_n_the_object_sticks_without_creep() {
    for mu in [0.1, 0.3, 0.5] {
        let s = setup(mu);
        for frac in [0.5, 0.9, 0.99] {
            let h = hold(&s, frac * mu * s.normal_force_n, 0.5, 10.0).unwrap();
            assert!(
                h.drift_m_per_s().abs() < 1e-6,
                "μ = {mu}, F_t = {frac} μN: the object creeps at {} m/s",
                h.drift_m_per_s()
            );
        }
    }
}

#[test]
fn above_mu_n_the_object_slips() {
    let s = setup(0.3);
    // (F_t − μN)/m accelerates it: far more than a creep in half a second.
    let h = hold(&s, 1.05 * 0.3 * s.normal_force_n, 0.0, 0.5).unwrap();
    assert!(h.displacement_m > 1e-3, "slid only {} m", h.displacement_m);
}

/// The phalanx resting on its joint's lower stop (rapier's joint limit), the rig's settings.
fn on_the_stop(mu: f64) -> FrictionSetup {
    FrictionSetup {
        fixture: Fixture::Stop,
        ..setup(mu)
    }
}

#[test]
fn on_its_joint_stop_the_phalanx_holds_the_object_without_creep() {
    // The hold: below μN the object sticks, drift under 1 µm/s over 10 s, with the
    // phalanx resting on its joint's lower stop instead of a clamp. (μ = 0.1 at 0.99 μN slid
    // off after 2.8 s while the stop was rapier's bare limit, which rattles; README, "On a joint
    // stop".)
    for mu in [0.1, 0.3, 0.5, 1.0] {
        let s = on_the_stop(mu);
        for frac in [0.5, 0.9, 0.99] {
            let h = hold(&s, frac * mu * s.normal_force_n, 0.5, 10.0).unwrap();
            assert!(
                h.drift_m_per_s().abs() < 1e-6,
                "on the stop, μ = {mu}, F_t = {frac} μN: the object creeps at {} m/s",
                h.drift_m_per_s()
            );
        }
    }
}

#[test]
fn on_its_joint_stop_a_sliding_object_loads_the_cell_with_mu_n() {
    for mu in [0.1, 0.3, 0.5, 1.0] {
        let s = on_the_stop(mu);
        let d = drag(&s, PULL_SPEED_M_PER_S, 6e-3, 1e-3).unwrap();
        let mu_n = mu * s.normal_force_n;
        for f in [
            d.load_cell_mean_n,
            d.load_cell_range_n[0],
            d.load_cell_range_n[1],
        ] {
            assert!(
                (f - mu_n).abs() < 0.01 * mu_n,
                "on the stop, μ = {mu}: a reading of {f} N while sliding, μN = {mu_n} N"
            );
        }
        assert!((d.slid_m - 5e-3).abs() < 0.1e-3, "slid {} m", d.slid_m);
        assert!((d.contact_normal_mean_n - s.normal_force_n).abs() < 1e-3 * s.normal_force_n);
    }
}

#[test]
fn on_its_joint_stop_above_mu_n_the_object_slips() {
    let s = on_the_stop(0.3);
    let h = hold(&s, 1.05 * 0.3 * s.normal_force_n, 0.0, 0.5).unwrap();
    assert!(h.displacement_m > 1e-3, "slid only {} m", h.displacement_m);
}
