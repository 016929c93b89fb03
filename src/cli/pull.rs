//! `handrig pull`: the virtual pull test, rig against static model per direction.

use super::{check_directions, load, stop_on_signals, RecordArgs, TolArgs};
use anyhow::{bail, Context, Result};
use clap::Args;
use handrig::figures::write_comparison_plot;
use handrig::progress::SharedProgress;
use handrig::pulltest::{PullReport, Repeats};
use handrig::record::{NamedComparison, PairOutcome};
use handrig::report::junit_xml;
use handrig::Curve;
use handrig::{run_pull_test, ContactModel, PullError, PullRequest, PullTest, RigError};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct PullArgs {
    /// Scenario file (TOML); the built-in two-phalanx hand when omitted.
    scenario: Option<PathBuf>,
    /// Pull direction in degrees from the palm (repeatable; default: the scenario's).
    #[arg(long = "direction")]
    directions: Vec<f64>,
    #[command(flatten)]
    record: RecordArgs,
    /// Stream the pull live to a Rerun viewer (`rerun` on PATH).
    #[arg(long)]
    spawn: bool,
    /// Override the scenario's contact model.
    #[arg(long, value_enum)]
    contact_model: Option<ContactModel>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Compare each rig curve with the recording of the same scenario and direction in this
    /// folder (tolerances: rig against rig, tight).
    #[arg(long)]
    baseline: Option<PathBuf>,
    /// Write a JUnit XML report: one test case per direction and check.
    #[arg(long)]
    junit: Option<PathBuf>,
    /// Draw each direction's rig curve over its static curve, failed checks marked, as
    /// DIR/<scenario>-w<deg>-compare.png.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Repeat the measurement N times with seeded perturbations like a real rig's (start
    /// position, cable tension, load-cell noise); one-finger set-up only.
    #[arg(long, default_value_t = 0)]
    repeats: usize,
    /// The repeats' seed: the same seed gives the same numbers.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    tol: TolArgs,
}

impl From<&PullArgs> for PullRequest {
    /// Everything but the stop flag and the progress display, which the caller provides.
    fn from(a: &PullArgs) -> Self {
        PullRequest {
            directions_deg: (!a.directions.is_empty()).then(|| a.directions.clone()),
            contact_model: a.contact_model,
            out_dir: a.record.out_dir(),
            force: a.record.force,
            tolerances: (&a.tol).into(),
            baseline: a.baseline.clone(),
            rerun: a.record.rerun(a.spawn),
            ..PullRequest::default()
        }
    }
}

pub fn run(a: &PullArgs, progress: SharedProgress) -> Result<ExitCode> {
    let scn = load(&a.scenario)?;
    check_directions(&a.directions, "--direction")?;
    if a.spawn && !cfg!(feature = "rerun") {
        bail!("--spawn: this handrig was built without the `rerun` feature");
    }
    let stop = stop_on_signals()?;
    let req = PullRequest {
        stop: Some(stop),
        progress,
        ..PullRequest::from(a)
    };
    if a.repeats > 0 && !scn.rig.one_finger() {
        bail!("--repeats: the repeated measurement is the paper's one-finger set-up; scenario `{}` has rig.setup = \"{}\"", scn.name, scn.rig.setup);
    }
    let report = match run_pull_test(&scn, &req).and_then(|r| with_repeats(r, &scn, &req, a)) {
        Ok(r) => r,
        Err(
            e @ PullError::Rig {
                error: RigError::Interrupted { .. },
                ..
            },
        ) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(130));
        }
        Err(e) => return Err(e.into()),
    };
    let (report, repeats) = report;
    if let Some(path) = &a.junit {
        let xml = junit_xml(
            &format!("handrig pull {}", report.scenario.name),
            &junit_cases(&report),
        );
        std::fs::write(path, xml).with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(dir) = &a.plot {
        plot_runs(&report, dir)?;
    }
    if a.json {
        let mut json = report.to_json();
        if let Some(r) = &repeats {
            json["repeats"] = r.to_json(report.runs[0].static_curve.f_h_refined_n);
        }
        println!("{}", serde_json::to_string(&json)?);
    } else {
        print!("{}", report.to_table());
        if let Some(r) = &repeats {
            print!("{}", r.to_table(report.runs[0].static_curve.f_h_refined_n));
        }
    }
    Ok(if report.all_agree() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The report with the repeats of its first direction, when asked for.
fn with_repeats(
    report: PullReport,
    scn: &handrig::Scenario,
    req: &PullRequest,
    a: &PullArgs,
) -> Result<(PullReport, Option<Repeats>), PullError> {
    let Some(first) = report.runs.first().filter(|_| a.repeats > 0) else {
        return Ok((report, None));
    };
    let repeats = PullTest::new(scn, req)?.repeats(first.angle_deg, a.repeats, a.seed)?;
    Ok((report, Some(repeats)))
}

/// The JUnit test cases of a pull test: each direction's rig against static, and its baseline.
fn junit_cases(report: &PullReport) -> Vec<NamedComparison> {
    let mut out = Vec::new();
    for r in report.runs.iter() {
        if !r.static_is_reference {
            // With friction the frictionless static model is no reference: no test case.
            out.extend(r.baseline.clone());
            continue;
        }
        out.push(NamedComparison {
            name: format!("{} rig vs static", report.scenario.curve_stem(r.angle_deg)),
            outcome: PairOutcome::Compared(Box::new(r.comparison.clone())),
        });
        out.extend(r.baseline.clone());
    }
    out
}

/// Each direction's rig curve over its static curve, with the failed checks marked.
fn plot_runs(report: &PullReport, dir: &std::path::Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for r in &report.runs {
        let stem = report.scenario.curve_stem(r.angle_deg);
        let path = dir.join(format!("{stem}-compare.png"));
        let (reference, test) = (Curve::from(&r.static_curve), Curve::from(&r.rig));
        write_comparison_plot(&reference, &test, &r.comparison, &path)?;
    }
    Ok(())
}
