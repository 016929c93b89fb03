//! `handrig check`: validate scenario files, every problem of each.

use anyhow::Result;
use clap::Args;
use handrig::Scenario;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct CheckArgs {
    /// Scenario files (TOML).
    #[arg(required = true)]
    scenarios: Vec<PathBuf>,
}

pub fn run(a: &CheckArgs) -> Result<ExitCode> {
    let mut bad = 0;
    for f in &a.scenarios {
        match Scenario::from_file(f) {
            Ok(s) => println!(
                "{}: ok: `{}`, N = {} phalanges, r_obj = {} mm, {} pull direction(s), rig {}",
                f.display(),
                s.name,
                s.hand.phalanges(),
                s.object_radius_m * 1e3,
                s.pull.directions_deg.len(),
                s.rig.contact_model
            ),
            Err(e) => {
                bad += 1;
                let n = e.problems().len().max(1);
                eprintln!("{e}");
                eprintln!("{}: {n} problem(s)", f.display());
            }
        }
    }
    Ok(if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}
