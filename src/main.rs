//! The handrig command line: parses arguments, calls the library, maps errors to exit codes
//! (0 success, 1 curves that differ beyond the tolerances, 2 errors, 130 interrupted).

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use handrig::curve::{compare, Curve, Tolerances};
use handrig::figures::{figure_data, write_figures, FigureRequest};
use handrig::pulltest::{run_pull_test, PullError, PullRequest};
use handrig::report::{analyse, StaticRequest};
use handrig::rig::{ContactModel, RigError};
use handrig::scenario::Scenario;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// indicatif bars on stderr; indicatif hides them when stderr is not a terminal.
struct Bars(indicatif::MultiProgress);

struct Bar(indicatif::ProgressBar);

impl handrig::progress::Task for Bar {
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

impl handrig::progress::Progress for Bars {
    fn start(&self, task: &str, total: u64) -> Arc<dyn handrig::progress::Task> {
        let pb = self.0.add(indicatif::ProgressBar::new(total));
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{msg:>18} [{bar:40}] {percent:>3}% {elapsed}")
        {
            pb.set_style(style.progress_chars("=> "));
        }
        pb.set_message(task.to_string());
        Arc::new(Bar(pb))
    }
}

#[derive(Parser)]
#[command(
    name = "handrig",
    version,
    about = "Virtual test rig for underactuated robotic hands (Kragten & Herder 2010). Without a command: the pull test of the built-in two-phalanx hand."
)]
struct Cli {
    /// No progress bars.
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Args, Clone, Copy)]
struct TolArgs {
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
}

impl From<TolArgs> for Tolerances {
    fn from(t: TolArgs) -> Self {
        Tolerances {
            peak_rel: t.peak_rel,
            kink_mm: t.kink_mm,
            zero_mm: t.zero_mm,
            rms_rel: t.rms_rel,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// The virtual pull test: rig vs static model per direction, recorded to MCAP.
    Pull {
        /// Scenario file (TOML); the built-in two-phalanx hand when omitted.
        scenario: Option<PathBuf>,
        /// Pull direction in degrees from the palm (repeatable; default: the scenario's).
        #[arg(long = "direction")]
        directions: Vec<f64>,
        /// Folder for the recordings.
        #[arg(long, default_value = "recordings")]
        out: PathBuf,
        /// Record nothing.
        #[arg(long)]
        no_record: bool,
        /// Write no Rerun recording (.rrd), only MCAP.
        #[arg(long)]
        no_rerun: bool,
        /// Stream the pull live to a Rerun viewer (`rerun` on PATH).
        #[arg(long)]
        spawn: bool,
        /// Overwrite existing recordings instead of taking the next free name.
        #[arg(long)]
        force: bool,
        /// Override the scenario's contact model: rolling_discs or frictionless.
        #[arg(long)]
        contact_model: Option<String>,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        tol: TolArgs,
    },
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
    /// The paper's figures (Figs. 5-9 and F_h against W) as PNG and SVG.
    Figures {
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
    },
    /// Validate scenario files and report every problem found in each.
    Check {
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
    },
    /// Compare two force-displacement curves shape by shape (A is the reference). Each is a CSV
    /// file (u_mm, force_n[, contacts]), a recording X.mcap (its load cell) or X.mcap#static (the
    /// static curve stored in it). Exits 1 when they differ beyond the tolerances.
    Compare {
        reference: String,
        test: String,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        tol: TolArgs,
    },
}

fn load(path: &Option<PathBuf>) -> Result<Scenario> {
    Ok(match path {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::builtin_default(),
    })
}

fn check_directions(d: &[f64], flag: &str) -> Result<()> {
    for &w in d {
        if !(w.is_finite() && w > 0.0 && w < 180.0) {
            bail!("{flag}: {w} is not strictly between 0 and 180 degrees");
        }
    }
    Ok(())
}

fn run_static(
    scenario: &Option<PathBuf>,
    json: bool,
    directions: Option<Vec<f64>>,
    csv: Option<PathBuf>,
    no_weakest: bool,
) -> Result<ExitCode> {
    let scn = load(scenario)?;
    if let Some(d) = &directions {
        check_directions(d, "--directions")?;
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
    Ok(ExitCode::SUCCESS)
}

#[allow(clippy::too_many_arguments)]
fn run_pull(
    scenario: &Option<PathBuf>,
    directions: Vec<f64>,
    out: PathBuf,
    no_record: bool,
    (no_rerun, spawn): (bool, bool),
    force: bool,
    contact_model: Option<String>,
    json: bool,
    tol: Tolerances,
) -> Result<ExitCode> {
    let mut scn = load(scenario)?;
    check_directions(&directions, "--direction")?;
    if let Some(m) = contact_model {
        scn.rig.contact_model = match m.as_str() {
            "rolling_discs" => ContactModel::RollingDiscs,
            "frictionless" => ContactModel::Frictionless,
            other => bail!("--contact-model: `{other}` is not rolling_discs or frictionless"),
        };
    }
    // Ctrl-C / SIGTERM: the running pull stops, its recording is finished and marked incomplete.
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, Arc::clone(&stop))
            .context("installing the signal handler")?;
    }
    let req = PullRequest {
        directions_deg: (!directions.is_empty()).then_some(directions),
        out_dir: (!no_record).then_some(out),
        force,
        tolerances: tol,
        stop: Some(stop),
        rerun: cfg!(feature = "rerun") && !no_rerun,
        spawn,
    };
    if spawn && !cfg!(feature = "rerun") {
        bail!("--spawn: this handrig was built without the `rerun` feature");
    }
    let report = match run_pull_test(&scn, &req) {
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
    if json {
        println!("{}", serde_json::to_string(&report.to_json())?);
    } else {
        print!("{}", report.to_table());
    }
    Ok(ExitCode::SUCCESS)
}

fn run_figures(
    scenario: &Option<PathBuf>,
    out: &std::path::Path,
    measured: Vec<PathBuf>,
    grid: usize,
    no_rig: bool,
) -> Result<ExitCode> {
    let scn = load(scenario)?;
    if !(2..=2000).contains(&grid) {
        bail!("--grid: {grid} is not between 2 and 2000");
    }
    let req = FigureRequest {
        field_nx: grid,
        field_ny: grid,
        measured,
        rig: !no_rig,
    };
    let data = figure_data(&scn, &req)?;
    for f in write_figures(&data, out)? {
        println!("wrote {}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn run_check(files: &[PathBuf]) -> Result<ExitCode> {
    let mut bad = 0;
    for f in files {
        match Scenario::from_file(f) {
            Ok(s) => println!(
                "{}: ok: `{}`, N = {} phalanges, r_obj = {} mm, {} pull direction(s), rig {}",
                f.display(),
                s.name,
                s.hand.phalanges(),
                s.object_radius_m * 1e3,
                s.pull.directions_deg.len(),
                s.rig.contact_model.as_str()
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

fn run_compare(reference: &str, test: &str, json: bool, tol: Tolerances) -> Result<ExitCode> {
    let a = Curve::from_path(reference)?;
    let b = Curve::from_path(test)?;
    let c = compare(&a, &b, &tol);
    if json {
        println!("{}", serde_json::to_string(&c)?);
    } else {
        println!("reference: {}\ntest:      {}", a.source, b.source);
        print!("{}", c.to_table());
    }
    Ok(if c.pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn main() -> ExitCode {
    // Rerun stamps wall-clock time on the blueprint unless told not to; set before any thread.
    if std::env::var_os("RERUN_LOG_TIME").is_none() {
        std::env::set_var("RERUN_LOG_TIME", "0");
    }
    let cli = Cli::parse();
    if !cli.quiet {
        handrig::progress::install(Box::new(Bars(indicatif::MultiProgress::with_draw_target(
            indicatif::ProgressDrawTarget::stderr(),
        ))));
    }
    let result = match cli.command {
        None => run_pull(
            &None,
            Vec::new(),
            PathBuf::from("recordings"),
            false,
            (false, false),
            false,
            None,
            false,
            Tolerances::default(),
        ),
        Some(Command::Pull {
            scenario,
            directions,
            out,
            no_record,
            no_rerun,
            spawn,
            force,
            contact_model,
            json,
            tol,
        }) => run_pull(
            &scenario,
            directions,
            out,
            no_record,
            (no_rerun, spawn),
            force,
            contact_model,
            json,
            tol.into(),
        ),
        Some(Command::Static {
            scenario,
            json,
            directions,
            csv,
            no_weakest,
        }) => run_static(&scenario, json, directions, csv, no_weakest),
        Some(Command::Check { scenarios }) => run_check(&scenarios),
        Some(Command::Figures {
            scenario,
            out,
            measured,
            grid,
            no_rig,
        }) => run_figures(&scenario, &out, measured, grid, no_rig),
        Some(Command::Compare {
            reference,
            test,
            json,
            tol,
        }) => run_compare(&reference, &test, json, tol.into()),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
