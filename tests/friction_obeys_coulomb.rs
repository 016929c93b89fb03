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

#[test]
fn on_its_joint_stop_the_phalanx_holds_the_object_for_five_seconds() {
    // rapier's joint stop under a sustained load holds for ~7 s, then chatters (README, Coulomb
    // friction: "on a joint stop"); this checks the part that holds.
    let s = FrictionSetup {
        fixture: Fixture::Stop,
        ..setup(0.3)
    };
    let h = hold(&s, 0.5 * 0.3 * s.normal_force_n, 0.5, 5.0).unwrap();
    assert!(
        h.drift_m_per_s().abs() < 1e-6,
        "drift {} m/s",
        h.drift_m_per_s()
    );
}
