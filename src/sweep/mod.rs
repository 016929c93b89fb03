//! Design sweeps: the static model over many designs, one row per design, into Parquet.
//!
//! A sweep file names a base scenario and the keys to vary; every design is the base scenario's
//! TOML document with the design's keys set, validated as a scenario (so a bad design is a row
//! with its located error, not a crash). Per design: Q_grasp with r_min and r_max from the
//! radius search of `handrig static`, the refined F_h per direction and Q_hold.
//!
//! ```toml
//! base = "../scenarios/two_phalanx.toml"   # relative to the sweep file
//! directions_deg = [30.0, 60.0, 90.0]      # optional: the base's by default
//!
//! [[fixed_total]]                          # l_1 + l_2 = 160 mm, the split varies
//! keys = ["hand.phalanx_lengths_mm[0]", "hand.phalanx_lengths_mm[1]"]
//! total = 160.0
//! fraction = "l1_over_L"
//!
//! [[vary]]
//! key = "l1_over_L"
//! range = { from = 0.3, to = 0.7, steps = 5 }   # linear, both ends included
//!
//! [[vary]]
//! key = "hand.pulley_radii_mm[1]"
//! values = [4.0, 5.0, 6.0]
//!
//! [[vary]]
//! key = "hand.actuation"                        # a name: listed values only
//! values = ["constant_tension", "locked"]
//!
//! [[vary]]
//! key = "hand.cable_tension_n"
//! sample = { from = 15.0, to = 30.0 }           # a coordinate of the sampled points
//!
//! [sampling]
//! method = "sobol"                              # or "latin_hypercube"
//! samples = 64                                  # Sobol: at most 2^16, a 32-bit seed
//! seed = 1
//! ```
//!
//! Keys are the scenario file's, in its units (mm, deg, N, N·mm/rad as their names say; SI inside
//! the model). Numbers vary by `values`, `range` or `sample`; the two keys that are not numbers,
//! `hand.actuation` and `hand.fingertip_corner`, by `values` only, and are Utf8 and Boolean
//! columns in the output.
//!
//! | file | what |
//! |---|---|
//! | [`file`](mod@file) | the sweep file and its validation |
//! | [`keys`] | the scenario keys a sweep can set (numbers, names, flags), and setting them |
//! | `totals` | fixed totals with a varying split |
//! | `designs` | the deterministic design order, the Latin hypercube and the Sobol points |
//! | [`evaluate`] | one design's numbers and status |
//! | `output` | the Parquet and CSV parts, streamed, an input column of its key's type |
//! | [`run`] | shards, resume, progress |
//! | `checkpoint` | the finished chunks of a part being written, for resuming inside it |
//! | [`table`] | the parts read back as one table (text and boolean columns carried); rows written out |
//! | [`pareto`] | the Pareto front over Q_grasp, Q_hold and secondary objectives |

mod checkpoint;
mod designs;
pub mod evaluate;
pub mod file;
pub mod keys;
mod output;
pub mod pareto;
pub mod run;
pub mod table;
mod totals;

pub use evaluate::{evaluate_scenario, DesignMetrics, DesignResult, Status, Weakest};
pub use file::{sha256_hex, DESIGN_LIMIT};
pub use keys::{Input, Kind};
pub use pareto::{pareto_front, Front, Objective, PaperHand, Sense};
pub use run::{run_sweep, RunRequest, RunSummary, Shard};
pub use table::{ParetoError, Selection, SweepTable};

use crate::model::{Problem, Scenario, ScenarioError};
use designs::Vary;
use totals::FixedTotal;

/// A validated sweep: the base scenario, the directions and the inputs that vary.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The sweep file (as named).
    pub file: String,
    /// Its text, verbatim (stored in the output's metadata).
    pub text: String,
    /// The sha256 of its bytes (hex).
    pub sha256: String,
    /// The base scenario.
    pub base: Scenario,
    base_doc: toml_edit::DocumentMut,
    /// The pull directions of the F_h columns (degrees).
    pub directions_deg: Vec<f64>,
    /// Also search each design's weakest direction (`weakest = true`; a curve per degree).
    pub weakest: bool,
    varies: Vec<Vary>,
    totals: Vec<FixedTotal>,
    /// The samples of the sampled keys (1 without sampled keys).
    samples: u64,
    /// The sampled points in the unit cube (Latin hypercube or Sobol).
    points: designs::Points,
}

/// A sweep that cannot be read, is invalid, or whose output cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{file}: cannot read sweep file: {error}")]
    /// The sweep file could not be read.
    Io {
        /// The file.
        file: String,
        /// What the system said.
        error: std::io::Error,
    },
    #[error("{}", ScenarioError::Invalid { file: file.clone(), problems: problems.clone() })]
    /// The sweep file is invalid.
    Invalid {
        /// The file.
        file: String,
        /// Every problem found.
        problems: Vec<Problem>,
    },
    #[error("{file}:{line}: `base`: the base scenario is invalid:\n{error}")]
    /// The base scenario cannot be read or is invalid.
    Base {
        /// The sweep file.
        file: String,
        /// The line of its `base`.
        line: usize,
        /// The scenario's own error.
        error: ScenarioError,
    },
    #[error("{path}: {message}")]
    /// An output file could not be written or read.
    Output {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    #[error("{0}")]
    /// A bad `--shard` or shard index from the environment.
    Shard(String),
}

impl SweepError {
    /// The problems of an invalid sweep file (empty otherwise).
    pub fn problems(&self) -> &[Problem] {
        match self {
            SweepError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}
