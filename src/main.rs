//! The handrig command line: parses arguments, calls the library, maps errors to exit codes.

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use handrig::report::{analyse, StaticRequest};
use handrig::scenario::Scenario;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "handrig",
    version,
    about = "Virtual test rig for underactuated robotic hands (Kragten & Herder 2010)"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// The static model: grasp, ability to grasp and hold (a table like the paper's Table 3).
    Static {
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
    },
}

fn load(path: &Option<PathBuf>) -> Result<Scenario> {
    Ok(match path {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::builtin_default(),
    })
}

fn run_static(
    scenario: &Option<PathBuf>,
    json: bool,
    directions: Option<Vec<f64>>,
    csv: Option<PathBuf>,
    no_weakest: bool,
) -> Result<()> {
    let scn = load(scenario)?;
    if let Some(d) = &directions {
        for &w in d {
            if !(w.is_finite() && w > 0.0 && w < 180.0) {
                bail!("--directions: {w} is not strictly between 0 and 180 degrees");
            }
        }
    }
    let req = StaticRequest {
        directions_deg: directions,
        weakest: !no_weakest,
    };
    let analysis = analyse(&scn, &req);
    if let Some(dir) = &csv {
        let files = analysis
            .write_csv(dir)
            .with_context(|| format!("writing CSV curves into {}", dir.display()))?;
        if !json {
            for f in files {
                eprintln!("wrote {}", f.display());
            }
        }
    }
    if json {
        println!("{}", serde_json::to_string(&analysis.to_json())?);
    } else {
        print!("{}", analysis.to_table());
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        None => run_static(&None, false, None, None, false),
        Some(Command::Static {
            scenario,
            json,
            directions,
            csv,
            no_weakest,
        }) => run_static(
            scenario,
            *json,
            directions.clone(),
            csv.clone(),
            *no_weakest,
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
