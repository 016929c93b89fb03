//! `handrig figures`: the paper's figures as PNG and SVG.

use super::load;
use anyhow::{bail, Result};
use clap::Args;
use handrig::figures::{figure_data, write_figures, FigureRequest};
use handrig::progress::SharedProgress;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct FiguresArgs {
    /// Scenario file (TOML); the built-in two-phalanx hand when omitted.
    scenario: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "recordings/figures")]
    out: PathBuf,
    /// Measured 90° curves to overlay on Fig. 6 (CSV: `force_n` and `y_mm` or `u_mm`).
    #[arg(long)]
    measured: Vec<PathBuf>,
    /// Work-field grid points per axis (Figs. 7 and 9).
    #[arg(long, default_value_t = 200)]
    grid: usize,
    /// Skip the virtual rig's curve in Fig. 6.
    #[arg(long)]
    no_rig: bool,
    /// One-finger set-up: repeats of the rig's measurement drawn on Fig. 6.
    #[arg(long, default_value_t = 5)]
    repeats: usize,
    /// The repeats' seed (as `handrig pull --seed`).
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

pub fn run(a: &FiguresArgs, progress: SharedProgress) -> Result<ExitCode> {
    let scn = load(&a.scenario)?;
    if !(2..=2000).contains(&a.grid) {
        bail!("--grid: {} is not between 2 and 2000", a.grid);
    }
    let req = FigureRequest {
        field_nx: a.grid,
        field_ny: a.grid,
        measured: a.measured.clone(),
        rig: !a.no_rig,
        repeats: a.repeats,
        seed: a.seed,
        progress,
    };
    let data = figure_data(&scn, &req)?;
    for f in write_figures(&data, &a.out)? {
        println!("wrote {}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}
