//! The shipped real-finger scenarios pulled on the rig at 30°, 60° and 90° agree with the static
//! model under the default curve gate (the same gate `handrig pull` applies), and each shows on
//! the rig what its comment promises: the springs' weaker or stronger hold, the stop events, the
//! tension law, the locked actuator's far stronger hold.

use handrig::pulltest::{run_pull_test, PullReport, PullRequest};
use handrig::{Actuation, Scenario};
use std::path::Path;

fn pull(name: &str) -> PullReport {
    let s = Scenario::from_file(Path::new(&format!("scenarios/{name}.toml"))).unwrap();
    let req = PullRequest {
        directions_deg: Some(vec![30.0, 60.0, 90.0]),
        ..PullRequest::unrecorded()
    };
    run_pull_test(&s, &req).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every direction passes every check of the gate.
fn agrees(report: &PullReport) {
    for r in &report.runs {
        let failed: Vec<String> = r
            .comparison
            .checks
            .iter()
            .filter(|k| !k.pass)
            .map(|k| {
                format!(
                    "{} ({:?} vs {:?}, tolerance {})",
                    k.what, k.reference, k.test, k.tolerance
                )
            })
            .collect();
        assert!(
            r.agrees(),
            "{} at {}°: {failed:?}",
            report.scenario.name,
            r.angle_deg
        );
    }
}

/// The rig's F_h at 30°, 60° and 90°.
fn f_h(report: &PullReport) -> Vec<f64> {
    report
        .runs
        .iter()
        .map(|r| r.comparison.test.peak_force_n)
        .collect()
}

#[test]
fn return_springs_on_the_rig() {
    let springs = pull("two_phalanx_return_springs");
    agrees(&springs);
    let paper = [1.063, 1.260, 1.614];
    let change: Vec<f64> = f_h(&springs)
        .iter()
        .zip(paper)
        .map(|(f, p)| (f - p) / p)
        .collect();
    assert!(change[0] > 0.10 && change[2] < -0.10, "{change:?}");
}

#[test]
fn the_flexion_stop_is_reached_on_the_rig() {
    let stop = pull("two_phalanx_flexion_stop");
    agrees(&stop);
    for (r, expected) in stop.runs.iter().zip([
        Some("L1 max stop reached"),
        None,
        Some("R1 max stop reached"),
    ]) {
        // Up to the end of the quasi-static pull: released fingers curl onto their stops.
        let end = r.rig.quasi_static_end_m();
        let rig: Vec<String> = r
            .rig
            .events
            .iter()
            .filter(|e| e.u_m <= end)
            .map(|e| e.changes_text())
            .collect();
        match expected {
            Some(text) => assert!(
                rig.iter().any(|t| t.contains(text)),
                "{}°: {rig:?}",
                r.angle_deg
            ),
            None => assert!(
                !rig.iter().any(|t| t.contains("stop")),
                "{}°: {rig:?}",
                r.angle_deg
            ),
        }
    }
}

#[test]
fn an_elastic_cable_on_the_rig() {
    let elastic = pull("two_phalanx_elastic_cable");
    agrees(&elastic);
    let paper = [1.063, 1.260, 1.614];
    assert!(f_h(&elastic).iter().zip(paper).all(|(f, p)| *f > p));
}

#[test]
fn a_locked_actuator_on_the_rig() {
    let locked = pull("two_phalanx_locked");
    assert_eq!(locked.scenario.hand.actuation, Actuation::Locked);
    // The stiff cable needs the shorter step (RigSpec::fit_to).
    assert!((locked.scenario.rig.time_step() - 1e-3).abs() < 1e-12);
    agrees(&locked);
    let paper = [1.063, 1.260, 1.614];
    assert!(
        f_h(&locked).iter().zip(paper).all(|(f, p)| *f > 1.9 * p),
        "{:?}",
        f_h(&locked)
    );
}
