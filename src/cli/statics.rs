//! `handrig static`: the static model's Table 3, events, JSON and CSV curves.

use super::{check_directions, load};
use anyhow::{Context, Result};
use clap::Args;
use handrig::progress::SharedProgress;
use handrig::{analyse, StaticRequest};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct StaticArgs {
    /// Scenario file (TOML); the built-in two-phalanx hand when omitted.
    scenario: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Pull directions in degrees from the palm, comma separated (default: the scenario's).
    #[arg(long, value_delimiter = ',')]
    directions: Option<Vec<f64>>,
    /// Write each force-displacement curve as CSV into this folder.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Skip the weakest-direction search.
    #[arg(long)]
    no_weakest: bool,
    /// Follow every curve of the weakest direction's 1° grid to its end, so that the JSON's
    /// `weakest.grid` holds F_h at every direction. By default a grid curve stops once its force
    /// passes the smallest F_h of the directions above (its grid value is then null): the same
    /// weakest direction, at about 0.6 of the time.
    #[arg(long)]
    full_grid: bool,
}

pub fn run(a: &StaticArgs, progress: SharedProgress) -> Result<ExitCode> {
    let scn = load(&a.scenario)?;
    if let Some(d) = &a.directions {
        check_directions(d, "--directions")?;
    }
    let req = StaticRequest {
        directions_deg: a.directions.clone(),
        weakest: !a.no_weakest,
        full_grid: a.full_grid,
        progress,
    };
    let analysis = analyse(&scn, &req);
    if let Some(dir) = &a.csv {
        let files = analysis
            .write_csv(dir)
            .with_context(|| format!("writing CSV curves into {}", dir.display()))?;
        if !a.json {
            for f in files {
                eprintln!("wrote {}", f.display());
            }
        }
    }
    if a.json {
        println!("{}", serde_json::to_string(&analysis.to_json())?);
    } else {
        print!("{}", analysis.to_table());
    }
    Ok(ExitCode::SUCCESS)
}
