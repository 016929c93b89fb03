//! Coulomb friction in the rig: at μ = 0 it is the frictionless rig (the static model's rows
//! under the curve gate), and F_h never falls as μ grows, for both paper hands in the three
//! directions (section 2: friction can only help the fingers hold).

use handrig::engine::{f_h_against_mu, DEFAULT_MUS};
use handrig::{run_pull_test, ContactModel, PullRequest, Scenario};

fn paper_hands() -> Vec<Scenario> {
    ["scenarios/two_phalanx.toml", "scenarios/three_phalanx.toml"]
        .iter()
        .map(|p| Scenario::from_file(std::path::Path::new(p)).unwrap())
        .collect()
}

#[test]
fn without_friction_the_coulomb_rig_reproduces_the_frictionless_rows() {
    for mut s in paper_hands() {
        s.rig.contact_model = ContactModel::Coulomb;
        s.rig.friction_coefficient = 0.0;
        s.rig.palm_friction_coefficient = Some(0.0);
        let req = PullRequest {
            out_dir: None,
            ..PullRequest::default()
        };
        let report = run_pull_test(&s, &req).unwrap();
        assert_eq!(report.runs.len(), 3);
        for r in &report.runs {
            assert!(r.static_is_reference);
            assert!(
                r.comparison.pass,
                "{} at {}°: {:?}",
                s.name,
                r.angle_deg,
                r.comparison
                    .checks
                    .iter()
                    .filter(|c| !c.pass)
                    .collect::<Vec<_>>()
            );
        }
    }
}

#[test]
fn f_h_does_not_fall_as_friction_grows() {
    for s in paper_hands() {
        let rows = f_h_against_mu(&s, &DEFAULT_MUS, &s.pull.directions_deg).unwrap();
        assert_eq!(rows.len(), 3);
        for r in &rows {
            let f: Vec<f64> = r.pulls.iter().map(|p| p.f_h_n).collect();
            assert_eq!(f.len(), DEFAULT_MUS.len());
            assert!(
                r.first_fall(0.0).is_none(),
                "{} at {}°: F_h against μ {:?} = {f:?}",
                s.name,
                r.angle_deg,
                DEFAULT_MUS
            );
            // μ = 0 is the static model's F_h (the curve gate's 0.5 %), and friction helps.
            assert!((f[0] - r.static_f_h_n).abs() < 0.005 * r.static_f_h_n);
            assert!(f[4] > 1.5 * f[0], "{} at {}°: {f:?}", s.name, r.angle_deg);
        }
    }
}
