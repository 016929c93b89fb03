//! The verbs of the command line, one file each; this file holds what they share.

mod accelerate;
mod bars;
mod check;
mod compare;
mod engine;
mod figures;
mod pareto;
mod pull;
mod statics;
mod sweep;

use anyhow::{bail, Result};
use clap::{Args, FromArgMatches, Parser, Subcommand};
use handrig::progress::silent;
use handrig::{RerunOutput, Scenario, Tolerances};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "handrig",
    version,
    about = "Virtual test rig for underactuated robotic hands (Kragten & Herder 2010). Without a command: the pull test of the built-in two-phalanx hand."
)]
pub struct Cli {
    /// No progress bars.
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// The virtual pull test: rig vs static model per direction, recorded to MCAP and Rerun.
    Pull(pull::PullArgs),
    /// The static model: grasp, ability to grasp and hold (a table like the paper's Table 3).
    Static(statics::StaticArgs),
    /// The paper's figures (Figs. 5-9 and F_h against W) as PNG and SVG.
    Figures(figures::FiguresArgs),
    /// Validate scenario files and report every problem found in each.
    Check(check::CheckArgs),
    /// Compare two force-displacement curves shape by shape (A is the reference). Each is a CSV
    /// file (u_mm, force_n[, contacts]), a recording X.mcap (its load cell) or X.mcap#static (the
    /// static curve stored in it). Exits 1 when they differ beyond the tolerances.
    Compare(compare::CompareArgs),
    /// The EURON holding test: the palm accelerated along −W at a set jerk until the object is
    /// lost; m a_loss against the static model's F_h per direction, recorded to MCAP and Rerun.
    Accelerate(accelerate::AccelerateArgs),
    /// Design sweeps: the static model (Q_grasp, r_min, r_max, F_h per direction, Q_hold) over
    /// the designs of a sweep file, one Parquet row per design; sharded and resumable.
    Sweep(sweep::SweepArgs),
    /// The Pareto front of a sweep's Parquet parts: the designs no other design beats on
    /// Q_grasp, Q_hold and any secondary objective; as front.parquet, a table and figures (the
    /// front, metric maps over two inputs), with the paper's hand placed against it.
    Pareto(pareto::ParetoArgs),
    /// The rig's own ability to grasp: it closes on objects of a range of radii (1 mm grid, in
    /// parallel) and reports which it holds in a stable grasp, pinches only or ejects, beside the
    /// static model's r_min and r_max.
    GraspRange(engine::GraspRangeArgs),
    /// F_h against Coulomb friction: the rig's pull at each friction coefficient and direction,
    /// beside the frictionless static model's F_h.
    Friction(engine::FrictionArgs),
}

/// Run the parsed command line; without a command, the pull test's defaults.
pub fn run(cli: Cli) -> Result<ExitCode> {
    let progress = if cli.quiet {
        silent()
    } else {
        bars::Bars::shared()
    };
    match cli.command.unwrap_or_else(|| Command::Pull(defaults())) {
        Command::Pull(a) => pull::run(&a, progress),
        Command::Static(a) => statics::run(&a, progress),
        Command::Figures(a) => figures::run(&a, progress),
        Command::Check(a) => check::run(&a),
        Command::Compare(a) => compare::run(&a),
        Command::Sweep(a) => sweep::run(&a, progress),
        Command::Pareto(a) => pareto::run(&a),
        Command::GraspRange(a) => engine::grasp_range(&a),
        Command::Friction(a) => engine::friction(&a),
        Command::Accelerate(a) => accelerate::run(&a, progress),
    }
}

/// A verb's arguments as if none were given: its defaults.
fn defaults<T: Args + FromArgMatches>() -> T {
    let cmd = T::augment_args(clap::Command::new("handrig"));
    T::from_arg_matches(&cmd.get_matches_from(["handrig"])).expect("every argument has a default")
}

/// A flag raised by Ctrl-C or SIGTERM: the running pull or test stops, its recording is finished
/// and marked incomplete.
fn stop_on_signals() -> Result<std::sync::Arc<std::sync::atomic::AtomicBool>> {
    use anyhow::Context;
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, std::sync::Arc::clone(&stop))
            .context("installing the signal handler")?;
    }
    Ok(stop)
}

/// The scenario file, or the built-in two-phalanx hand.
fn load(path: &Option<PathBuf>) -> Result<Scenario> {
    Ok(match path {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::builtin_default(),
    })
}

/// Directions must lie strictly between 0° and 180°.
fn check_directions(d: &[f64], flag: &str) -> Result<()> {
    for &w in d {
        if !(w.is_finite() && w > 0.0 && w < 180.0) {
            bail!("{flag}: {w} is not strictly between 0 and 180 degrees");
        }
    }
    Ok(())
}

/// Where and what a rig test records: the flags `pull` and `accelerate` share.
#[derive(Args, Clone)]
pub struct RecordArgs {
    /// Folder for the recordings.
    #[arg(long, default_value = "recordings")]
    out: PathBuf,
    /// Record nothing.
    #[arg(long)]
    no_record: bool,
    /// Write no Rerun recording (.rrd), only MCAP.
    #[arg(long)]
    no_rerun: bool,
    /// Overwrite existing recordings instead of taking the next free name.
    #[arg(long)]
    force: bool,
}

impl RecordArgs {
    /// The folder to record into, `None` with `--no-record`.
    fn out_dir(&self) -> Option<PathBuf> {
        (!self.no_record).then(|| self.out.clone())
    }

    /// The Rerun output: the `.rrd` file unless `--no-rerun` (or built without the `rerun`
    /// feature), and the live viewer too with `spawn`.
    fn rerun(&self, spawn: bool) -> RerunOutput {
        match (cfg!(feature = "rerun"), spawn, self.no_rerun) {
            (true, true, _) => RerunOutput::FileAndViewer,
            (true, false, false) => RerunOutput::File,
            _ => RerunOutput::None,
        }
    }
}

/// The curve comparison's tolerances, in the paper's units.
#[derive(Args, Clone, Copy)]
pub struct TolArgs {
    /// Peak force tolerance, relative.
    #[arg(long, default_value_t = 0.005)]
    peak_rel: f64,
    /// Peak and kink position tolerance (mm).
    #[arg(long, default_value_t = 0.5)]
    kink_mm: f64,
    /// Zero-crossing tolerance (mm).
    #[arg(long, default_value_t = 2.0)]
    zero_mm: f64,
    /// RMS difference tolerance, relative to the reference peak.
    #[arg(long, default_value_t = 0.01)]
    rms_rel: f64,
    /// End position tolerance (mm).
    #[arg(long, default_value_t = 2.0)]
    end_mm: f64,
    /// End position tolerance between end reasons that differ by design, e.g. the static fold
    /// and the rig's snap (mm).
    #[arg(long, default_value_t = 3.0)]
    paired_end_mm: f64,
}

impl From<&TolArgs> for Tolerances {
    fn from(t: &TolArgs) -> Self {
        Tolerances {
            peak_rel: t.peak_rel,
            kink_m: t.kink_mm * 1e-3,
            zero_m: t.zero_mm * 1e-3,
            rms_rel: t.rms_rel,
            end_m: t.end_mm * 1e-3,
            paired_end_m: t.paired_end_mm * 1e-3,
        }
    }
}
