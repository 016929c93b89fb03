//! Running a sweep: the shard's designs in chunks, each chunk evaluated in parallel (rayon) and
//! written in design order as one row group, so memory stays flat and the output is
//! deterministic; each finished chunk also kept as a checkpoint until the part is complete.
//! Resuming skips finished parts and, inside an interrupted part, its finished chunks.

use super::checkpoint::{statuses, Checkpoints};
use super::output::{part_sha256, schema, PartWriter};
use super::{Status, Sweep, SweepError};
use crate::progress::{silent, SharedProgress};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Designs evaluated (and written as one row group, and kept as one checkpoint) at a time, by
/// default.
pub const CHUNK: u64 = 1024;

/// A deterministic 1/N of the designs: those with `design_id % count == index - 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, 1-based.
    pub index: u64,
    /// N.
    pub count: u64,
}

impl Default for Shard {
    fn default() -> Self {
        Shard { index: 1, count: 1 }
    }
}

/// The environment variables a shard's 0-based index is read from, in order.
pub const SHARD_INDEX_VARS: [&str; 2] = ["SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"];

impl Shard {
    /// `K/N` (1 ≤ K ≤ N), or `N` alone: K is then 1 + the 0-based index in the first of
    /// [`SHARD_INDEX_VARS`] that `env` knows (Slurm array task, Kubernetes Indexed Job).
    pub fn parse(text: &str, env: impl Fn(&str) -> Option<String>) -> Result<Shard, SweepError> {
        let bad = |why: String| SweepError::Shard(format!("--shard {text}: {why}"));
        let number = |s: &str, what: &str| {
            s.trim()
                .parse::<u64>()
                .map_err(|_| bad(format!("{what} `{s}` is not a whole number")))
        };
        let (k, n) = match text.split_once('/') {
            Some((k, n)) => (number(k, "K")?, number(n, "N")?),
            None => {
                let n = number(text, "N")?;
                let (var, value) = SHARD_INDEX_VARS
                    .iter()
                    .find_map(|v| env(v).map(|x| (*v, x)))
                    .ok_or_else(|| {
                        bad("without K, the shard index is read from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX, and neither is set".into())
                    })?;
                (number(&value, var)? + 1, n)
            }
        };
        if n == 0 || k == 0 || k > n {
            return Err(bad(format!(
                "needs 1 <= K <= N, got K = {k}, N = {n} (an index from the environment is 0-based: K = index + 1)"
            )));
        }
        Ok(Shard { index: k, count: n })
    }

    /// Its part's file name without extension: `part-K-of-N`.
    pub fn stem(&self) -> String {
        format!("part-{}-of-{}", self.index, self.count)
    }

    /// How many of `total` designs it holds.
    pub fn len(&self, total: u64) -> u64 {
        let first = self.index - 1;
        if total <= first {
            0
        } else {
            (total - first).div_ceil(self.count)
        }
    }

    /// Whether it holds no design of `total`.
    pub fn is_empty(&self, total: u64) -> bool {
        self.len(total) == 0
    }

    /// The design id of its `j`-th design.
    pub fn design_id(&self, j: u64) -> u64 {
        self.index - 1 + j * self.count
    }
}

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct RunRequest {
    /// The folder of the parts (created).
    pub out_dir: PathBuf,
    /// Which designs.
    pub shard: Shard,
    /// Skip the part when it is finished already (it has its final name), and inside an
    /// interrupted part the chunks it finished.
    pub resume: bool,
    /// Designs per chunk (row group and checkpoint), at least 1.
    pub chunk: u64,
    /// Write CSV besides the Parquet.
    pub csv: bool,
    /// Where the designs done are counted.
    pub progress: SharedProgress,
}

impl RunRequest {
    /// The whole sweep into `out_dir`, Parquet only, silently.
    pub fn new(out_dir: PathBuf) -> RunRequest {
        RunRequest {
            out_dir,
            shard: Shard::default(),
            resume: false,
            chunk: CHUNK,
            csv: false,
            progress: silent(),
        }
    }
}

/// What a run did.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RunSummary {
    /// The Parquet part.
    pub parquet: PathBuf,
    /// The CSV part, when asked for.
    pub csv: Option<PathBuf>,
    /// The part was finished already and skipped (`--resume`).
    pub skipped: bool,
    /// Designs taken from the checkpoints of an interrupted run (`--resume`), not evaluated.
    pub resumed_designs: u64,
    /// The sweep's designs.
    pub designs_total: u64,
    /// The designs of this part.
    pub designs: u64,
    /// Designs per status (`ok`, `invalid_design`, ...).
    pub status: BTreeMap<String, u64>,
    /// Wall-clock time (s).
    pub seconds: f64,
    /// Designs per second.
    pub designs_per_s: f64,
}

/// Evaluate a shard of `sweep` into `part-K-of-N.parquet` (and `.csv`) in the request's folder.
pub fn run_sweep(sweep: &Sweep, req: &RunRequest) -> Result<RunSummary, SweepError> {
    let total = u64::try_from(sweep.design_count()).unwrap_or(u64::MAX);
    let stem = req.shard.stem();
    let parquet = req.out_dir.join(format!("{stem}.parquet"));
    let csv = req.csv.then(|| req.out_dir.join(format!("{stem}.csv")));
    let mut summary = RunSummary {
        parquet: parquet.clone(),
        csv: csv.clone(),
        skipped: false,
        resumed_designs: 0,
        designs_total: total,
        designs: req.shard.len(total),
        status: BTreeMap::new(),
        seconds: 0.0,
        designs_per_s: 0.0,
    };
    if req.resume && finished(sweep, &parquet, csv.as_deref())? {
        summary.skipped = true;
        return Ok(summary);
    }
    std::fs::create_dir_all(&req.out_dir).map_err(|e| SweepError::Output {
        path: req.out_dir.display().to_string(),
        message: e.to_string(),
    })?;
    let metadata = part_metadata(req.shard, total);
    let shard_id = |j: u64| req.shard.design_id(j);
    // The checkpoints first: opening them clears what an interrupted run left half-written.
    let checkpoints = Checkpoints::open(
        &req.out_dir,
        &stem,
        sweep,
        schema(sweep),
        (req.resume, csv.is_some()),
    )?;
    let mut writer = PartWriter::create(sweep, &parquet, csv.as_deref(), metadata)?;
    let start = Instant::now();
    let task = req.progress.start_items("designs", summary.designs);
    let step = req.chunk.max(1);
    let mut j = 0;
    while j < summary.designs {
        let end = (j + step).min(summary.designs);
        let chunk = match checkpoints.load(j, end - j, (shard_id(j), shard_id(end - 1)))? {
            Some(chunk) => {
                summary.resumed_designs += end - j;
                task.inc(end - j);
                chunk
            }
            None => {
                let rows: Vec<_> = (j..end)
                    .into_par_iter()
                    .map(|i| {
                        let r = sweep.evaluate(shard_id(i));
                        task.inc(1);
                        r
                    })
                    .collect();
                let chunk = writer.encode(&rows)?;
                checkpoints.save(j, end - j, &chunk)?;
                chunk
            }
        };
        for s in statuses(&chunk.batch) {
            *summary.status.entry(s).or_default() += 1;
        }
        writer.write(&chunk)?;
        j = end;
    }
    task.finish();
    writer.finish()?;
    checkpoints.remove()?;
    summary.seconds = start.elapsed().as_secs_f64();
    summary.designs_per_s = summary.designs as f64 / summary.seconds.max(1e-9);
    Ok(summary)
}

/// Whether the part (and its CSV, when asked for) is finished already: an error when it is
/// another sweep file's.
fn finished(sweep: &Sweep, parquet: &Path, csv: Option<&Path>) -> Result<bool, SweepError> {
    if !parquet.exists() || csv.is_some_and(|c| !c.exists()) {
        return Ok(false);
    }
    if part_sha256(parquet)?.as_deref() != Some(sweep.sha256.as_str()) {
        return Err(SweepError::Output {
            path: parquet.display().to_string(),
            message: format!("--resume: this part was written by another sweep file than {} (sha256 {}); move it away or run without --resume", sweep.file, sweep.sha256),
        });
    }
    Ok(true)
}

/// The part's own metadata besides the sweep's: its shard and the rule that chose its designs.
fn part_metadata(shard: Shard, total: u64) -> Vec<(String, String)> {
    vec![
        (
            "handrig.shard".to_string(),
            format!("{}/{}", shard.index, shard.count),
        ),
        (
            "handrig.shard_rule".to_string(),
            "design_id % N == K - 1".to_string(),
        ),
        ("handrig.designs_total".to_string(), total.to_string()),
    ]
}

/// The count of a status in a summary.
pub fn count(summary: &RunSummary, status: Status) -> u64 {
    summary.status.get(status.as_str()).copied().unwrap_or(0)
}
