//! Physical properties the static model must have whatever the hand: the contact force is the
//! negative gradient of the work field (virtual work), the hand is mirror symmetric, forces are
//! linear in the cable tension, and nothing but positions changes when all lengths are scaled.
//! The first two hold for real fingers too: return springs, an elastic cable, both at once.

use handrig::statics::grasp::{find_grasp, radius_search};
use handrig::statics::hold::{hold_curve, HoldOptions, PointKind};
use handrig::statics::{mirror, HandState, Policy, StaticModel};
use handrig::Scenario;
use handrig::Vec2;
use handrig::{Actuation, Hand};
use std::collections::BTreeSet;
use std::path::Path;

fn hand(file: &str) -> (Hand, f64) {
    let s = Scenario::from_file(Path::new(file)).unwrap();
    (s.hand, s.object_radius_m)
}

/// The paper's hands and real fingers: springs with a rest angle inside the stops, an elastic
/// cable, and both on the three-phalanx hand.
fn cases() -> Vec<(String, Hand, f64)> {
    let (h2, r2) = hand("scenarios/two_phalanx.toml");
    let (h3, r3) = hand("scenarios/three_phalanx.toml");
    let mut springs = h2.clone();
    springs.joints[0].stiffness_nm_per_rad = 0.04;
    springs.joints[1].stiffness_nm_per_rad = 0.02;
    springs.joints[1].rest_angle_rad = 20f64.to_radians();
    // with the tip corner holding, so that the curves reach tip contacts
    springs.fingertip_corner = true;
    let mut elastic = h2.clone();
    elastic.actuation = Actuation::ElasticCable {
        stiffness_n_per_m: 5e3,
    };
    let mut both = h3.clone();
    for (j, joint) in both.joints.iter_mut().enumerate() {
        joint.stiffness_nm_per_rad = 0.01 * (3 - j) as f64;
    }
    both.actuation = Actuation::ElasticCable {
        stiffness_n_per_m: 2e4,
    };
    vec![
        ("two_phalanx".into(), h2, r2),
        ("three_phalanx".into(), h3, r3),
        (
            "two_phalanx with springs and the tip corner".into(),
            springs,
            r2,
        ),
        ("two_phalanx with an elastic cable".into(), elastic, r2),
        (
            "three_phalanx with springs and an elastic cable".into(),
            both,
            r3,
        ),
    ]
}

/// The model during the pulls from the grasp (its cable law holds the settled take-up).
fn pull_model(model: &StaticModel) -> StaticModel {
    model.for_pull(&find_grasp(model).expect("stable grasp").state)
}

/// States of many contact types: the points of the hold curves in several directions (the 90°
/// one followed along the symmetry axis to the fingertip, past its sideways instability, where
/// the contact reaches the tip corner).
fn sampled_states(model: &StaticModel) -> Vec<HandState> {
    let g = find_grasp(model).expect("stable grasp");
    let mut out = Vec::new();
    let opts = HoldOptions {
        past_sideways_instability: true,
        ..HoldOptions::default()
    };
    for w in [20.0f64, 45.0, 90.0, 120.0, 150.0] {
        let c = hold_curve(model, &g, w.to_radians(), &opts);
        // (not the end point: it sits exactly on a feasibility boundary)
        out.extend(
            c.points
                .iter()
                .filter(|p| p.kind == PointKind::Sample)
                .step_by(7)
                .map(|p| p.state),
        );
        // just past every event: a new contact type
        out.extend(c.events.iter().filter_map(|e| {
            c.points
                .iter()
                .find(|p| p.u_m > e.u_m + 1e-4)
                .map(|p| p.state)
        }));
    }
    out
}

#[test]
fn contact_force_is_minus_the_gradient_of_the_work_field() {
    for (file, h, r) in cases() {
        let grasp_model = StaticModel::new(&h, r);
        let model = pull_model(&grasp_model);
        let scale = h.force_scale_n();
        let d = 1e-6 * h.finger_length_m();
        let mut types = BTreeSet::new();
        let mut checked = 0;
        let mut tips = 0;
        for st in sampled_states(&grasp_model) {
            let v = |dp: Vec2| -> Option<f64> {
                let s = model
                    .solve(st.position + dp, Some(&st), Policy::Continue)
                    .ok()?;
                s.same_contacts(&st).then(|| model.potential_j(&s))
            };
            let (Some(xp), Some(xm), Some(yp), Some(ym)) = (
                v(Vec2::new(d, 0.0)),
                v(Vec2::new(-d, 0.0)),
                v(Vec2::new(0.0, d)),
                v(Vec2::new(0.0, -d)),
            ) else {
                continue; // on a contact-change boundary: the gradient is one-sided there
            };
            let grad = Vec2::new((xp - xm) / (2.0 * d), (yp - ym) / (2.0 * d));
            let err = (st.force + grad).norm();
            let reference = st.force.norm().max(scale);
            assert!(
                err <= 1e-6 * reference,
                "{file} at ({:.3}, {:.3}) mm, {}: F_c = {:?}, −∇W = {:?}, relative error {:.2e}",
                st.position.x * 1e3,
                st.position.y * 1e3,
                st.contacts(),
                st.force,
                -grad,
                err / reference
            );
            types.insert(st.contacts().to_string());
            checked += 1;
            tips += usize::from(st.left.tip || st.right.tip);
        }
        assert!(checked >= 20, "{file}: only {checked} positions checked");
        if file.contains("tip corner") {
            assert!(tips > 0, "{file}: no tip contact checked");
        }
        assert!(types.len() >= 4, "{file}: only contact types {types:?}");
    }
}

#[test]
fn the_hand_is_mirror_symmetric() {
    for (file, h, r) in cases() {
        let grasp_model = StaticModel::new(&h, r);
        let model = pull_model(&grasp_model);
        for st in sampled_states(&grasp_model) {
            let m = model
                .solve(mirror(st.position), None, Policy::MostClosed)
                .expect("mirror position solves");
            let a = model.solve(st.position, None, Policy::MostClosed).unwrap();
            assert!((m.force - mirror(a.force)).norm() <= 1e-9 * h.force_scale_n());
            assert_eq!(m.left.set, a.right.set);
            assert_eq!(m.right.set, a.left.set);
            for j in 0..h.phalanges() {
                assert!((m.left.theta[j] - a.right.theta[j]).abs() < 1e-9);
            }
        }
        // and so are the hold curves: W and π − W give the same F_h
        let g = find_grasp(&grasp_model).unwrap();
        for w in [15.0f64, 40.0, 70.0] {
            let a = hold_curve(&grasp_model, &g, w.to_radians(), &HoldOptions::default());
            let b = hold_curve(
                &grasp_model,
                &g,
                (180.0 - w).to_radians(),
                &HoldOptions::default(),
            );
            assert!(
                (a.f_h_refined_n - b.f_h_refined_n).abs() < 1e-7,
                "{file} W = {w}"
            );
            assert!((a.u_end_m - b.u_end_m).abs() < 1e-7);
        }
    }
}

#[test]
fn forces_scale_linearly_with_the_cable_tension() {
    let (h, r) = hand("scenarios/three_phalanx.toml");
    let a = StaticModel::new(&h, r);
    let b = StaticModel::new(&h.with_tension(3.0 * h.cable_tension_n), r);
    let ga = find_grasp(&a).unwrap();
    let gb = find_grasp(&b).unwrap();
    assert!((ga.state.position - gb.state.position).norm() < 1e-9);
    for st in sampled_states(&a) {
        let sb = b.solve(st.position, Some(&st), Policy::Continue).unwrap();
        assert!((sb.force - 3.0 * st.force).norm() <= 1e-9 * h.force_scale_n());
        for j in 0..h.phalanges() {
            assert!((sb.right.force[j] - 3.0 * st.right.force[j]).abs() < 1e-9);
            assert!((sb.right.theta[j] - st.right.theta[j]).abs() < 1e-12);
        }
    }
    let ca = hold_curve(&a, &ga, 1.0, &HoldOptions::default());
    let cb = hold_curve(&b, &gb, 1.0, &HoldOptions::default());
    assert!((cb.f_h_refined_n - 3.0 * ca.f_h_refined_n).abs() < 1e-8);
    assert!((cb.f_h_sampled_n - 3.0 * ca.f_h_sampled_n).abs() < 1e-8);
}

#[test]
fn scaling_every_length_changes_only_positions() {
    for file in ["scenarios/two_phalanx.toml", "scenarios/three_phalanx.toml"] {
        let (h, r) = hand(file);
        let base = StaticModel::new(&h, r);
        let g0 = find_grasp(&base).unwrap();
        let c0 = hold_curve(&base, &g0, 60f64.to_radians(), &HoldOptions::default());
        let q0 = radius_search(&h, r, 1e-3);
        for k in [1e3, 1e-3] {
            // metres read as millimetres and the other way round
            let hk = h.scaled(k);
            let m = StaticModel::new(&hk, r * k);
            let g = find_grasp(&m).unwrap();
            assert!((g.state.position / k - g0.state.position).norm() < 1e-9);
            let opts = HoldOptions {
                sample_step_m: 1e-3 * k,
                max_travel_m: k,
                event_tol_m: 1e-9 * k,
                stop_above_n: None,
                past_sideways_instability: false,
            };
            let c = hold_curve(&m, &g, 60f64.to_radians(), &opts);
            assert!(
                (c.f_h_sampled_n - c0.f_h_sampled_n).abs() < 1e-8,
                "{file} ×{k}"
            );
            assert!((c.f_h_refined_n - c0.f_h_refined_n).abs() < 1e-8);
            assert!((c.u_end_m / k - c0.u_end_m).abs() < 1e-7);
            assert_eq!(c.events.len(), c0.events.len());
            let q = radius_search(&hk, r * k, 1e-3 * k);
            assert!((q.q_grasp - q0.q_grasp).abs() < 1e-9);
        }
    }
}

/// The hand solved at `points` + 1 heights from the palm to the fingers' reach on the symmetry
/// axis, as the grasp search walks it (each from the one below, cold after a height without an
/// equilibrium): every solved state with the hint it was solved from.
fn along_the_axis(model: &StaticModel, points: usize) -> Vec<(Option<HandState>, HandState)> {
    let (palm, top) = (model.palm_height_m(), model.reach_height_m());
    let mut hint: Option<HandState> = None;
    let mut out = Vec::new();
    for i in 0..=points {
        let c = Vec2::new(0.0, palm + (top - palm) * i as f64 / points as f64);
        let solved = model.solve(c, hint.as_ref(), Policy::MostClosed).ok();
        if let Some(state) = solved {
            out.push((hint, state));
        }
        hint = solved;
    }
    out
}

/// On the symmetry line the model takes the left finger to be the right one: for every hand and
/// every object height from the palm to the fingers' reach (cold, then along the axis as the
/// grasp search goes), that is what the left finger's own solve in its mirrored frame gives, bit
/// for bit.
#[test]
fn on_the_symmetry_line_the_left_finger_is_the_right_one() {
    use handrig::model::Side;
    for (name, hand, r) in cases() {
        let model = StaticModel::new(&hand, r);
        let mut checked = 0;
        for (hint, state) in along_the_axis(&model, 60) {
            let c = state.position;
            let own = model
                .finger_on(Side::Left)
                .solve(
                    mirror(c),
                    hint.as_ref().map(|h| &h.left),
                    Policy::MostClosed,
                )
                .unwrap();
            assert!(state.left.is_the_same(&own), "{name}: Y = {} m", c.y);
            assert!(state.is_mirror_symmetric());
            checked += 1;
        }
        assert!(checked > 10, "{name}: {checked} heights solved");
    }
}

/// A mirror pair of positions off the symmetry line, from a state on it that is its own mirror
/// image (as the grasp's stiffness takes them): `StaticModel::solve_mirror_pair` solves each
/// finger once, and gives what the two hand solves give, bit for bit, failures included.
#[test]
fn a_mirror_pair_is_two_hand_solves() {
    let same = |a: &HandState, b: &HandState| {
        a.right.is_the_same(&b.right)
            && a.left.is_the_same(&b.left)
            && a.position == b.position
            && a.force == b.force
    };
    for (name, hand, r) in cases() {
        let model = StaticModel::new(&hand, r);
        let mut pairs = 0;
        for (_, state) in along_the_axis(&model, 40) {
            let c = state.position;
            for dx in [1e-6, 1e-3, 2e-2] {
                let p = c + Vec2::new(dx, 0.0);
                let [a, b] = model.solve_mirror_pair(p, &state, Policy::Continue);
                let (x, y) = (
                    model.solve(p, Some(&state), Policy::Continue),
                    model.solve(mirror(p), Some(&state), Policy::Continue),
                );
                for (pair, own) in [(&a, &x), (&b, &y)] {
                    match (pair, own) {
                        (Ok(s), Ok(t)) => assert!(same(s, t), "{name}: Y = {} m, dx {dx}", c.y),
                        (Err(e), Err(f)) => assert_eq!(e, f, "{name}: Y = {} m, dx {dx}", c.y),
                        _ => panic!("{name}: Y = {} m, dx {dx}: {pair:?} against {own:?}", c.y),
                    }
                }
                pairs += 1;
            }
        }
        assert!(pairs > 30, "{name}: {pairs} pairs");
    }
}
