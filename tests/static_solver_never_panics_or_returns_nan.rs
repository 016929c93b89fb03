//! The static solver over a dense grid of object positions and radii — including positions with
//! no feasible finger configuration, contact-set boundaries, the palm and below it — never panics
//! and never returns NaN: every point is an equilibrium with finite numbers or a typed
//! "no equilibrium" with its reason.

use handrig::statics::grasp::{find_grasp, NoGrasp};
use handrig::statics::hold::{hold_curve, HoldOptions};
use handrig::statics::{NoEquilibrium, NoFingerEquilibrium, Policy, StaticModel};
use handrig::Scenario;
use handrig::Vec2;
use std::path::Path;

fn finite_state(model: &StaticModel, p: Vec2) -> Result<(), String> {
    match model.solve(p, None, Policy::MostClosed) {
        Ok(s) => {
            let n = model.hand().phalanges();
            let mut vals = vec![s.force.x, s.force.y, model.potential_j(&s)];
            for f in [&s.left, &s.right] {
                vals.extend_from_slice(&f.theta[..n]);
                vals.extend_from_slice(&f.p[..n]);
                vals.extend_from_slice(&f.force[..n]);
                vals.extend_from_slice(&f.gap[..n]);
                for j in 0..n {
                    if f.set.contains(j) && (f.force[j].is_nan() || f.force[j] < -1e-9) {
                        return Err(format!("negative contact force {}", f.force[j]));
                    }
                }
            }
            match vals.iter().find(|v| !v.is_finite()) {
                Some(v) => Err(format!("non-finite value {v} in {}", s.contacts())),
                None => Ok(()),
            }
        }
        Err(NoEquilibrium::BelowPalm { y_m, palm_m }) => {
            if y_m < palm_m {
                Ok(())
            } else {
                Err("BelowPalm above the palm".into())
            }
        }
        Err(NoEquilibrium::Finger {
            reason: NoFingerEquilibrium::NoFeasibleContactSet { best_margin },
            ..
        }) => {
            if best_margin.is_nan() {
                Err("NaN margin".into())
            } else {
                Ok(())
            }
        }
    }
}

#[test]
fn a_dense_grid_of_positions_and_radii_gives_finite_answers() {
    let mut points = 0;
    let mut equilibria = 0;
    for file in ["scenarios/two_phalanx.toml", "scenarios/three_phalanx.toml"] {
        let s = Scenario::from_file(Path::new(file)).unwrap();
        for r_mm in [3.0, 12.0, 40.0, 65.0, 93.0, 110.0] {
            let model = StaticModel::new(&s.hand, r_mm * 1e-3);
            let palm = model.palm_height_m();
            let mut ys: Vec<f64> = (0..=25).map(|i| i as f64 * 1e-2).collect();
            ys.extend([palm, palm + 1e-12, palm - 1e-12]);
            for &y in &ys {
                for i in -20..=20 {
                    let p = Vec2::new(i as f64 * 1e-2 + 1e-3, y);
                    if let Err(e) = finite_state(&model, p) {
                        panic!(
                            "{file} r = {r_mm} mm at ({:.1}, {:.1}) mm: {e}",
                            p.x * 1e3,
                            p.y * 1e3
                        );
                    }
                    points += 1;
                    equilibria += model.solve(p, None, Policy::MostClosed).is_ok() as usize;
                }
            }
            // The grasp search answers with a grasp or a typed reason.
            match find_grasp(&model) {
                Ok(g) => assert!(
                    g.state.force.norm().is_finite() && g.stiffness.iter().all(|k| k.is_finite())
                ),
                Err(NoGrasp::OnlyUnstable { first_unstable_y_m }) => {
                    assert!(first_unstable_y_m.is_finite())
                }
                Err(_) => {}
            }
        }
        // Contact-set boundaries: the exact event points of the hold curves, and just beside them.
        let model = StaticModel::new(&s.hand, s.object_radius_m);
        let g = find_grasp(&model).unwrap();
        for w in [10.0f64, 30.0, 60.0, 90.0, 120.0, 170.0] {
            let c = hold_curve(&model, &g, w.to_radians(), &HoldOptions::default());
            assert!(c.f_h_refined_n.is_finite() && c.u_end_m.is_finite());
            for p in &c.points {
                assert!(
                    p.force_n.is_finite(),
                    "{file} W = {w}: NaN force on the curve"
                );
            }
            for e in &c.events {
                for d in [-1e-9, 0.0, 1e-9, 1e-6] {
                    let p = e
                        .object_m
                        .expect("a static event knows the object position")
                        + Vec2::new(d, d);
                    finite_state(&model, p)
                        .unwrap_or_else(|m| panic!("{file} near event {e:?}: {m}"));
                    points += 1;
                }
            }
        }
    }
    assert!(points > 10_000, "{points} points");
    assert!(
        equilibria > 500,
        "only {equilibria} equilibria among {points} points"
    );
}
