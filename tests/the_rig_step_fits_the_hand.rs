//! The rig's default time step and substeps follow the hand and the set-up as measured (README,
//! "The virtual rig"): 10 ms × 3 only for the two-finger pull of a two-phalanx, constant-tension
//! hand on rolling discs; the finer defaults everywhere they were measured to fail or not
//! measured; and a scenario that names its step or substeps gets exactly those.

use handrig::model::{ContactModel, RigSetup};
use handrig::Scenario;
use std::path::Path;

fn scenario(file: &str) -> Scenario {
    Scenario::from_file(Path::new(file)).unwrap()
}

/// (time step in ms, substeps) in use.
fn step(s: &Scenario) -> (f64, usize) {
    (s.rig.time_step() * 1e3, s.rig.substeps())
}

#[test]
fn the_paper_two_phalanx_hand_on_rolling_discs_takes_the_coarse_step() {
    let s = scenario("scenarios/two_phalanx.toml");
    assert_eq!(step(&s), (10.0, 3));
    assert_eq!(step(&Scenario::builtin_default()), (10.0, 3));
    // Springs and stops do not change the cable's law: the same step (measured to pass).
    for file in [
        "scenarios/two_phalanx_return_springs.toml",
        "scenarios/two_phalanx_flexion_stop.toml",
    ] {
        assert_eq!(step(&scenario(file)), (10.0, 3), "{file}");
    }
}

#[test]
fn other_hands_models_and_set_ups_keep_the_finer_step() {
    // Three phalanges, an elastic or a locked cable: their own defaults.
    assert_eq!(step(&scenario("scenarios/three_phalanx.toml")), (5.0, 4));
    assert_eq!(
        step(&scenario("scenarios/two_phalanx_elastic_cable.toml")),
        (5.0, 4)
    );
    assert!(
        scenario("scenarios/two_phalanx_locked.toml")
            .rig
            .time_step()
            < 5e-3
    );
    // The frictionless disc and Coulomb friction on the paper hand.
    let mut s = scenario("scenarios/two_phalanx.toml");
    s.rig.contact_model = ContactModel::Frictionless;
    assert_eq!(step(&s), (3.5, 4));
    s.rig.contact_model = ContactModel::Coulomb;
    assert_eq!(step(&s), (3.5, 4));
    // The one-finger rig hangs the object on its load cell's spring.
    let mut s = scenario("scenarios/two_phalanx.toml");
    s.rig.setup = RigSetup::OneFinger;
    assert_eq!(step(&s), (5.0, 4));
    assert_eq!(
        step(&scenario("scenarios/two_phalanx_one_finger.toml")).1,
        4
    );
}

#[test]
fn a_named_step_or_substep_count_turns_the_coarse_step_off() {
    let base = std::fs::read_to_string("scenarios/two_phalanx.toml").unwrap();
    let with = |rig: &str| {
        Scenario::from_str_named(&format!("{base}\n[rig]\n{rig}\n"), "pinned.toml").unwrap()
    };
    assert_eq!(step(&with("time_step_ms = 5.0\nsubsteps = 4")), (5.0, 4));
    assert_eq!(step(&with("time_step_ms = 8.0")), (8.0, 4));
    assert_eq!(step(&with("substeps = 2")), (5.0, 2));
}
