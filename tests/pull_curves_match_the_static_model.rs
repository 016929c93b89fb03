//! Curve-shape regression of the virtual rig against the static model, through the same
//! comparison users run (`handrig compare`): both paper hands, W = 30°, 60°, 90°, both contact
//! models. Rig F_h within 0.5 % of the static refined F_h; the peak and every kink within 0.5 mm;
//! the same number of kinks; the settled grasp within 0.1 mm; RMS difference under 1 % of F_h;
//! at 90° the sign change of the force within 2 mm.

use handrig::curve::Tolerances;
use handrig::pulltest::{run_pull_test, PullReport, PullRequest};
use handrig::ContactModel;
use handrig::Scenario;
use std::path::Path;

fn pull(file: &str, model: ContactModel) -> PullReport {
    let mut s = Scenario::from_file(Path::new(file)).unwrap();
    s.rig.contact_model = model;
    let req = PullRequest {
        directions_deg: Some(vec![30.0, 60.0, 90.0]),
        force: false,
        tolerances: Tolerances::default(),
        ..PullRequest::unrecorded()
    };
    run_pull_test(&s, &req).unwrap_or_else(|e| panic!("{e}"))
}

fn check(report: &PullReport) {
    let name = format!(
        "{} / {}",
        report.scenario.name, report.scenario.rig.contact_model
    );
    for r in &report.runs {
        let c = &r.comparison;
        let what = format!("{name} at {}°", r.angle_deg);
        let failed: Vec<String> = c
            .checks
            .iter()
            .filter(|k| !k.pass)
            .map(|k| {
                format!(
                    "{} (reference {:?}, rig {:?}, tolerance {})",
                    k.what, k.reference, k.test, k.tolerance
                )
            })
            .collect();
        assert!(c.pass, "{what}: {failed:?}");
        assert!(
            c.peak_rel.abs() <= 0.005,
            "{what}: F_h off by {:.3} %",
            100.0 * c.peak_rel
        );
        assert!(
            (c.test.peak_u_m - c.reference.peak_u_m).abs() <= 0.5e-3,
            "{what}: peak position"
        );
        assert!(c.rms_rel < 0.01, "{what}: rms {:.3} %", 100.0 * c.rms_rel);
        assert!(
            r.equilibrium_deviation_m < 1e-4,
            "{what}: grasp off by {} mm",
            r.equilibrium_deviation_m * 1e3
        );
        let end = c.reference.end_u_m.min(c.test.end_u_m) - 0.5e-3;
        let ka: Vec<f64> = c
            .reference
            .kinks
            .iter()
            .map(|k| k.u_m)
            .filter(|&u| u < end)
            .map(|u| u * 1e3)
            .collect();
        let kb: Vec<f64> = c
            .test
            .kinks
            .iter()
            .map(|k| k.u_m)
            .filter(|&u| u < end)
            .map(|u| u * 1e3)
            .collect();
        assert_eq!(ka.len(), kb.len(), "{what}: kinks static {ka:?} rig {kb:?}");
        assert!(!ka.is_empty(), "{what}: the static curve has kinks");
        for (a, b) in ka.iter().zip(&kb) {
            assert!((a - b).abs() <= 0.5, "{what}: kink at {a} mm, rig {b} mm");
        }
        if r.angle_deg == 90.0 {
            let z = c
                .reference
                .zero_crossings_mm()
                .first()
                .copied()
                .expect("static sign change");
            if report.scenario.name == "two_phalanx" {
                assert!(
                    (58.0..62.0).contains(&z),
                    "{what}: static sign change at {z} mm"
                );
            }
            let near = c
                .test
                .zero_crossings_mm()
                .iter()
                .any(|&x| (x - z).abs() <= 2.0);
            assert!(
                near,
                "{what}: rig sign changes {:?} vs static {z}",
                c.test.zero_crossings_mm()
            );
        }
        // The load cell balances the contact forces on the object (impulse -> force conversions;
        // the load cell is averaged over the DAQ period, the contacts are the last step's).
        let band = 0.03 * report.scenario.hand.force_scale_n();
        for s in r
            .rig
            .samples
            .iter()
            .filter(|s| s.u_m > 1e-3 && s.u_m < 0.8 * r.rig.quasi_static_end_m())
            .step_by(97)
        {
            let contact: f64 = s
                .contacts
                .iter()
                .flatten()
                .map(|p| {
                    p.force.x * r.angle_deg.to_radians().cos()
                        + p.force.y * r.angle_deg.to_radians().sin()
                })
                .sum();
            let palm = if s.palm_force_n > 0.0 {
                s.palm_force_n
            } else {
                0.0
            };
            assert!(
                (s.force_u_n + contact).abs() < band + palm,
                "{what} at u = {:.2} mm: load cell {} N, contacts {} N",
                s.u_m * 1e3,
                s.force_u_n,
                -contact
            );
        }
    }
}

#[test]
fn two_phalanx_rolling_discs() {
    check(&pull(
        "scenarios/two_phalanx.toml",
        ContactModel::RollingDiscs,
    ));
}

#[test]
fn two_phalanx_frictionless() {
    check(&pull(
        "scenarios/two_phalanx.toml",
        ContactModel::Frictionless,
    ));
}

#[test]
fn three_phalanx_rolling_discs() {
    check(&pull(
        "scenarios/three_phalanx.toml",
        ContactModel::RollingDiscs,
    ));
}

#[test]
fn three_phalanx_frictionless() {
    check(&pull(
        "scenarios/three_phalanx.toml",
        ContactModel::Frictionless,
    ));
}
