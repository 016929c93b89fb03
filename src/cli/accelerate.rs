//! `handrig accelerate`: the EURON holding test, the palm accelerated until the object is lost.

use super::{check_directions, load, stop_on_signals, RecordArgs};
use anyhow::{bail, Result};
use clap::Args;
use handrig::engine::accelerate::{run_accelerate_test, AccelerateError, AccelerateRequest};
use handrig::progress::SharedProgress;
use handrig::{ContactModel, RigError};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct AccelerateArgs {
    /// Scenario file (TOML); the built-in two-phalanx hand when omitted.
    scenario: Option<PathBuf>,
    /// Direction W in degrees from the palm (repeatable; default: the scenario's pull
    /// directions); the palm is accelerated along −W.
    #[arg(long = "direction")]
    directions: Vec<f64>,
    /// The jerk J (m/s³), the acceleration growing as a = J t (default: the scenario's
    /// `[accelerate] jerk_m_per_s3`).
    #[arg(long)]
    jerk: Option<f64>,
    #[command(flatten)]
    record: RecordArgs,
    /// Override the scenario's contact model.
    #[arg(long, value_enum)]
    contact_model: Option<ContactModel>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &AccelerateArgs, progress: SharedProgress) -> Result<ExitCode> {
    let scn = load(&a.scenario)?;
    check_directions(&a.directions, "--direction")?;
    if let Some(j) = a.jerk {
        if !(j.is_finite() && j > 0.0) {
            bail!("--jerk: {j} is not a finite number greater than zero (m/s³)");
        }
    }
    let stop = stop_on_signals()?;
    let req = AccelerateRequest {
        directions_deg: (!a.directions.is_empty()).then(|| a.directions.clone()),
        contact_model: a.contact_model,
        jerk_m_per_s3: a.jerk,
        out_dir: a.record.out_dir(),
        force: a.record.force,
        stop: Some(stop),
        rerun: a.record.rerun(false),
        progress,
    };
    let report = match run_accelerate_test(&scn, &req) {
        Ok(r) => r,
        Err(
            e @ AccelerateError::Rig {
                error: RigError::Interrupted { .. },
                ..
            },
        ) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(130));
        }
        Err(e) => return Err(e.into()),
    };
    if a.json {
        println!("{}", serde_json::to_string(&report.to_json())?);
    } else {
        print!("{}", report.to_table());
    }
    Ok(ExitCode::SUCCESS)
}
