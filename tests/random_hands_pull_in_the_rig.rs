//! The rig on hands nobody has seen: random hands of the shared generator
//! (`handrig::campaign`) that the static model grasps are pulled at 30°, 60° and 90° with the
//! default settings. `HANDRIG_CAMPAIGN_HANDS` (default 24) and `HANDRIG_CAMPAIGN_SEED` choose
//! the hands; the figures, the failed checks and the worst cases are printed (`cargo test
//! --release --test random_hands_pull_in_the_rig -- --nocapture`; the bench `rig_campaign`
//! pulls hundreds).

use handrig::campaign::rig::{RigFailure, RigOutcome};
use handrig::campaign::{run_rig_campaign, RigCampaignReport, StaticFinger};

fn env_u64(key: &str, default: u64) -> u64 {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn campaign(finger: StaticFinger) -> RigCampaignReport {
    let seed = env_u64("HANDRIG_CAMPAIGN_SEED", 20261222);
    let count = env_u64("HANDRIG_CAMPAIGN_HANDS", 24);
    let report = run_rig_campaign(seed, count, finger);
    println!("{}", report.summary());
    report
}

/// The failures of the grasp stage: a blow-up there or a grasp that did not settle, with the
/// step halved down to an eighth.
fn grasp_failures(report: &RigCampaignReport) -> Vec<String> {
    report
        .pulls()
        .filter_map(|(h, d)| match &d.outcome {
            RigOutcome::Failed {
                kind: RigFailure::GraspBlowUp | RigFailure::NotSettled,
                message,
            } => Some(format!("{} W = {}°: {message}", h.name, d.angle_deg)),
            _ => None,
        })
        .collect()
}

#[test]
fn every_grasp_of_the_scenarios_settles_in_the_rig() {
    // The scenarios as written (the paper's static finger places the fingers): the grasp stage
    // halves its step until it settles, and no random hand of the CI set fails there.
    let report = campaign(StaticFinger::Paper);
    let c = report.counts();
    assert!(c.pulls > 0, "no hand was pulled:\n{}", report.summary());
    let failures = grasp_failures(&report);
    assert!(failures.is_empty(), "{failures:#?}\n{}", report.summary());
    assert!(
        c.completed as f64 >= 0.9 * c.pulls as f64,
        "completed pulls:\n{}",
        report.summary()
    );
}

#[test]
fn most_pulls_complete_against_the_rigs_own_finger() {
    // The static model of the rig's finger (square tip corner, finite phalanges) grasps more
    // hands, harder ones among them. Measured when written (seed 20261222, 24 hands): 23 of 27
    // pulls complete, 3 grasps of one hand do not settle; the completed share may not fall
    // below four in five.
    let report = campaign(StaticFinger::Rig);
    let c = report.counts();
    assert!(c.pulls > 0, "no hand was pulled:\n{}", report.summary());
    // The CSV a campaign writes reads back with a CSV reader: one row per pull, every row of
    // the header's width (a stop list such as `L4min,R4min` is quoted).
    let csv = report.csv();
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let width = reader.headers().expect("a header").len();
    let rows: Vec<_> = reader
        .records()
        .map(|r| r.unwrap_or_else(|e| panic!("{e}\n{csv}")))
        .collect();
    assert_eq!(rows.len(), report.pulls().count());
    assert!(rows.iter().all(|r| r.len() == width), "{csv}");
    assert_eq!(c.grasp_blow_ups, 0, "{}", report.summary());
    assert!(
        c.completed as f64 >= 0.8 * c.pulls as f64,
        "completed pulls:\n{}",
        report.summary()
    );
}
