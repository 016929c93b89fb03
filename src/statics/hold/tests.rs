//! The hold curve's defining equations, checked on the paper's two-phalanx hand.

use super::*;
use crate::math::Vec2;
use crate::statics::find_grasp;

fn paper_hand() -> (StaticModel, Grasp) {
    let s = Scenario::builtin_default();
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).expect("the paper's hand grasps its 65 mm object");
    (model, grasp)
}

#[test]
fn every_free_point_is_an_equilibrium_across_the_pull_eq_18() {
    let (model, grasp) = paper_hand();
    for deg in [30.0f64, 60.0, 90.0] {
        let w = deg.to_radians();
        let c = hold_curve(&model, &grasp, w, &HoldOptions::default());
        let ev = Vec2::new(-w.sin(), w.cos());
        let scale = model.hand().force_scale_n();
        for p in c.points.iter().filter(|p| p.palm_reaction_n == 0.0) {
            let across = p.state.force.dot(&ev);
            assert!(
                across.abs() < 1e-9 * scale,
                "W = {deg}°, u = {}: F_c·e_v = {across}",
                p.u_m
            );
        }
    }
}

#[test]
fn the_disturbing_force_is_the_resultant_against_the_pull_eq_19() {
    let (model, grasp) = paper_hand();
    let w = 60f64.to_radians();
    let c = hold_curve(&model, &grasp, w, &HoldOptions::default());
    let eu = Vec2::new(w.cos(), w.sin());
    // The object sits where the curve says, u along e_u and v across it from the grasp.
    for p in &c.points {
        let ev = Vec2::new(-w.sin(), w.cos());
        let expected = grasp.state.position + eu * p.u_m + ev * p.v_m;
        assert!((p.state.position - expected).norm() < 1e-12);
        let total = p.state.force + Vec2::new(0.0, p.palm_reaction_n);
        assert!((p.force_n + total.dot(&eu)).abs() < 1e-12);
    }
    // At the grasp the resultant vanishes (Eq. 13), so the pull starts from zero force.
    assert!(c.points[0].force_n.abs() < 1e-8 * model.hand().force_scale_n());
}

#[test]
fn samples_land_on_the_grid_and_events_between_them() {
    let (model, grasp) = paper_hand();
    let opts = HoldOptions::default();
    let c = hold_curve(&model, &grasp, 30f64.to_radians(), &opts);
    for (k, p) in c.samples().enumerate() {
        assert!((p.u_m - k as f64 * opts.sample_step_m).abs() < 1e-12);
    }
    assert!(c.points.windows(2).all(|w| w[1].u_m >= w[0].u_m));
    assert!(!c.events.is_empty());
    for e in &c.events {
        assert!(!e.changes().is_empty(), "an event changes something");
        assert_ne!(e.before, e.after);
    }
    assert!(c.f_h_refined_n >= c.f_h_sampled_n);
}
