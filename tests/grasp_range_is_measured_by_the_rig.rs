//! `handrig grasp-range`: the rig's own ability to grasp. With its fingers passing each other and
//! its fingertips stopping at the palm's mid-plane (as in the static model: no finger-finger
//! contact, Eq. 15), the frictionless rig holds the static model's radii from its r_min to its
//! r_max within the paper's 1 mm grid, and nothing beyond; the JSON carries both sides.

use handrig::engine::{rig_grasp_range, Start, Verdict};
use handrig::{ContactModel, Scenario};
use std::process::Command;

#[test]
fn frictionless_the_rig_holds_up_to_the_static_r_max() {
    let mut s = Scenario::builtin_default();
    s.rig.contact_model = ContactModel::Frictionless;
    s.rig.finger_collisions = false;
    let out = rig_grasp_range(&s, Some([60e-3, 90e-3]), Start::StaticPose);
    let st = out.static_search.r_max_m.unwrap();
    let rig = out
        .r_max_m
        .expect("the rig holds the scenario's own radius");
    assert!(
        (rig - st).abs() <= 1.0e-3 + 1e-9,
        "rig r_max {} mm, static {} mm",
        rig * 1e3,
        st * 1e3
    );
    // Beyond it the rig does not hold the object.
    let above = out.trials.iter().filter(|t| t.r_mm > st * 1e3 + 1.5);
    for t in above {
        assert_ne!(t.verdict, Verdict::Held, "held r = {} mm", t.r_mm);
    }
    assert!(out.q_grasp > 0.0);
}

#[test]
fn grasp_range_json_has_the_rig_beside_the_static_model() {
    let out = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args(["grasp-range", "--json", "--from-mm", "62", "--to-mm", "68"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let radii = v["rig"]["radii"].as_array().unwrap();
    assert_eq!(radii.len(), 7);
    assert!(radii.iter().all(|r| r["verdict"] == "held"), "{radii:?}");
    assert_eq!(v["rig"]["r_min_mm"], 62.0);
    assert_eq!(v["rig"]["r_max_mm"], 68.0);
    assert_eq!(v["static"]["r_min_mm"].as_f64().unwrap().round(), 12.0);
    assert_eq!(v["static"]["r_max_mm"].as_f64().unwrap().round(), 85.0);
}

#[test]
fn frictionless_the_rig_holds_the_static_range_from_r_min_to_r_max() {
    let mut s = Scenario::builtin_default();
    s.rig.contact_model = ContactModel::Frictionless;
    s.rig.finger_collisions = false;
    let out = rig_grasp_range(&s, None, Start::StaticPose);
    let (st_min, st_max) = (
        out.static_search.r_min_m.unwrap(),
        out.static_search.r_max_m.unwrap(),
    );
    let (rig_min, rig_max) = (out.r_min_m.unwrap(), out.r_max_m.unwrap());
    for (what, rig, st) in [("r_min", rig_min, st_min), ("r_max", rig_max, st_max)] {
        assert!(
            (rig - st).abs() <= 1.0e-3 + 1e-9,
            "rig {what} {} mm, static {} mm",
            rig * 1e3,
            st * 1e3
        );
    }
    // Every radius in between is held on the axis.
    for t in out
        .trials
        .iter()
        .filter(|t| t.r_mm >= rig_min * 1e3 && t.r_mm <= rig_max * 1e3)
    {
        assert_eq!(t.verdict, Verdict::Held, "r = {} mm", t.r_mm);
    }
}

#[test]
fn with_finger_collisions_small_objects_are_held_off_the_axis() {
    // The fingers meet above a small object and one of them leaves it: the object rolls
    // against the other finger (the guide's engine studies, "The rig's own ability to grasp").
    let mut s = Scenario::builtin_default();
    assert!(
        !s.rig.finger_collisions,
        "the default: as the static model, no finger contact"
    );
    s.rig.finger_collisions = true;
    let out = rig_grasp_range(&s, Some([20e-3, 30e-3]), Start::StaticPose);
    let off = out
        .trials
        .iter()
        .filter(|t| matches!(t.verdict, Verdict::OffAxis { .. }))
        .count();
    assert!(off >= 5, "{off} of {} radii off the axis", out.trials.len());
}
