//! The rig's force readings are in newtons: the load cell (a prismatic joint's impulse, which
//! rapier keeps for the last substep only) and the contact forces (impulses over the whole step)
//! read a known applied force, whatever the time step and substeps.

use handrig::rig::RigWorld;
use handrig::Scenario;
use handrig::Vec2;
use handrig::{ContactModel, RigSpec};

fn world(spec: &RigSpec, y: f64) -> RigWorld {
    let s = Scenario::builtin_default();
    RigWorld::new(&s.hand, s.object_radius_m, spec, Vec2::new(0.0, y), None)
}

fn specs() -> Vec<RigSpec> {
    let mut out = Vec::new();
    for model in [ContactModel::RollingDiscs, ContactModel::Frictionless] {
        for (dt, sub) in [(5e-3, 4), (4e-3, 1), (2e-3, 8)] {
            out.push(RigSpec {
                contact_model: model,
                time_step_s: Some(dt),
                substeps: Some(sub),
                ..RigSpec::default()
            });
        }
    }
    out
}

#[test]
fn the_load_cell_reads_a_known_pull() {
    for spec in specs() {
        for w_deg in [90.0f64, 30.0, 135.0] {
            // The object is free of the fingers (no cable torque, straight fingers far below it).
            let mut rig = world(&spec, 0.2);
            let w = w_deg.to_radians();
            let eu = Vec2::new(w.cos(), w.sin());
            rig.attach_carriage(w);
            rig.set_object_force(-eu * 1.0); // 1 N pushing the object back along −e_u
            for _ in 0..200 {
                rig.step();
            }
            let f = rig.load_cell();
            assert!(
                (f - eu).norm() < 1e-3,
                "{:?} dt {:?} x {}: W = {w_deg}: load cell {f:?}, expected {eu:?}",
                spec.contact_model,
                spec.time_step_s,
                spec.substeps()
            );
        }
    }
}

#[test]
fn contact_forces_read_a_known_push() {
    for spec in specs() {
        let s = Scenario::builtin_default();
        // The object rests on the palm, pushed into it with 1 N.
        let mut rig = world(&spec, s.object_radius_m + s.hand.thickness_m);
        rig.set_object_force(Vec2::new(0.0, -1.0));
        for _ in 0..300 {
            rig.step();
        }
        let (fingers, palm) = rig.contacts();
        assert!(fingers.iter().flatten().all(|c| c.force_n == 0.0));
        assert!(
            (palm - Vec2::new(0.0, 1.0)).norm() < 1e-3,
            "{:?} dt {:?} x {}: palm force {palm:?}",
            spec.contact_model,
            spec.time_step_s,
            spec.substeps()
        );
    }
}
