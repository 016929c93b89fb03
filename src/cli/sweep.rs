//! `handrig sweep`: the static model over the designs of a sweep file, into Parquet parts.

use anyhow::{Context, Result};
use clap::Args;
use handrig::progress::SharedProgress;
use handrig::sweep::{run_sweep, RunRequest, Shard, Sweep, DESIGN_LIMIT};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct SweepArgs {
    /// The sweep file (TOML): a base scenario and the keys to vary (the guide's chapter on the sweep file).
    sweep: PathBuf,
    /// Folder of the parts [default: sweep-results/<the sweep file's name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Evaluate the designs with design_id % N == K - 1 into part-K-of-N.parquet. `N` alone
    /// takes K from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX (0-based: K = index + 1).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Skip the part if it is finished already (it exists under its final name); inside a part an
    /// earlier run left unfinished, take the chunks it finished from its checkpoints.
    #[arg(long)]
    resume: bool,
    /// Designs evaluated at a time: one row group of the part, one checkpoint for --resume.
    #[arg(long, value_name = "N", default_value_t = handrig::sweep::run::CHUNK,
          value_parser = clap::value_parser!(u64).range(1..))]
    chunk_designs: u64,
    /// Print a JSON summary instead of the text one.
    #[arg(long)]
    json: bool,
    /// Write part-K-of-N.csv besides the Parquet.
    #[arg(long)]
    csv: bool,
    /// Run sweeps of more than 10^7 designs.
    #[arg(long)]
    yes: bool,
    /// Print the scenario file of design ID (as `handrig static` reads it) and exit.
    #[arg(long, value_name = "ID")]
    show_design: Option<u64>,
    /// Then compute the Pareto front of the part (as `handrig pareto`) into <out>/pareto; with
    /// --json its summary is a second JSON line. Not with a shard of N > 1: run `handrig pareto`
    /// on all the parts once every shard has finished.
    #[arg(long)]
    pareto: bool,
    #[command(flatten)]
    front: super::pareto::FrontOptions,
}

pub fn run(a: &SweepArgs, progress: SharedProgress) -> Result<ExitCode> {
    let limit = if a.yes { u64::MAX } else { DESIGN_LIMIT };
    let sweep = Sweep::from_file(&a.sweep, limit)?;
    if let Some(id) = a.show_design {
        let total = sweep.design_count();
        anyhow::ensure!(
            u128::from(id) < total,
            "--show-design {id}: the sweep has {total} designs (0 to {})",
            total - 1
        );
        print!("{}", sweep.scenario_text(id));
        return Ok(ExitCode::SUCCESS);
    }
    let shard = match &a.shard {
        Some(s) => Shard::parse(s, |v| std::env::var(v).ok())?,
        None => Shard::default(),
    };
    anyhow::ensure!(
        !a.pareto || shard.count == 1,
        "--pareto with --shard {}/{}: a shard's front is not the sweep's; run `handrig pareto` on all {} parts once every shard has finished",
        shard.index,
        shard.count,
        shard.count
    );
    let out = a.out.clone().unwrap_or_else(|| {
        let stem = a.sweep.file_stem().unwrap_or_default();
        PathBuf::from("sweep-results").join(stem)
    });
    let req = RunRequest {
        out_dir: out.clone(),
        shard,
        resume: a.resume,
        chunk: a.chunk_designs,
        csv: a.csv,
        progress,
    };
    let summary =
        run_sweep(&sweep, &req).with_context(|| format!("sweep {}", a.sweep.display()))?;
    if a.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else if summary.skipped {
        eprintln!(
            "{}: finished already; skipped (--resume)",
            summary.parquet.display()
        );
    } else {
        if summary.resumed_designs > 0 {
            eprintln!(
                "resumed: {} of {} designs from the checkpoints of an interrupted run",
                summary.resumed_designs, summary.designs
            );
        }
        let status: Vec<String> = summary
            .status
            .iter()
            .map(|(k, v)| format!("{v} {k}"))
            .collect();
        eprintln!(
            "wrote {}{}: {} of {} designs ({}) in {:.1} s, {:.0} designs/s",
            summary.parquet.display(),
            summary
                .csv
                .as_ref()
                .map_or(String::new(), |c| format!(" and {}", c.display())),
            summary.designs,
            summary.designs_total,
            status.join(", "),
            summary.seconds,
            summary.designs_per_s
        );
    }
    if a.pareto {
        let parts = [summary.parquet.clone()];
        return super::pareto::front(&parts, &out.join("pareto"), a.csv, a.json, &a.front);
    }
    Ok(ExitCode::SUCCESS)
}
