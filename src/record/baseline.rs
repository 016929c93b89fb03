//! Curves compared by name across two folders of results: a user's baseline in CI. Every
//! recording (`.mcap`, its load cell) and CSV curve of the reference folder is compared with the
//! file of the same name in the test folder; a file in only one of them is reported.

use super::curves::{read_curve, CurveError};
use crate::curve::{compare, Comparison, Tolerances};
use std::collections::BTreeSet;
use std::path::Path;

/// What became of one curve name.
#[derive(Clone, Debug)]
pub enum PairOutcome {
    /// Both folders have it: the comparison.
    Compared(Box<Comparison>),
    /// Only the reference folder has it.
    MissingInTest,
    /// Only the test folder has it.
    MissingInReference,
}

/// One curve name and its outcome.
#[derive(Clone, Debug)]
pub struct NamedComparison {
    /// The file name, e.g. `two_phalanx-w90.mcap`.
    pub name: String,
    /// Compared, or missing on one side.
    pub outcome: PairOutcome,
}

impl NamedComparison {
    /// Compared and agreeing.
    pub fn pass(&self) -> bool {
        matches!(&self.outcome, PairOutcome::Compared(c) if c.pass)
    }
}

/// The curve files of a folder: `*.mcap` and `*.csv`, by name, sorted.
fn curve_files(dir: &Path) -> Result<BTreeSet<String>, CurveError> {
    let entries = std::fs::read_dir(dir).map_err(|e| CurveError::Read {
        path: dir.display().to_string(),
        what: format!("cannot list the folder: {e}"),
    })?;
    Ok(entries
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && (n.ends_with(".mcap") || n.ends_with(".csv")))
        .collect())
}

/// Compare every curve of `reference` with the one of the same name in `test`.
pub fn compare_dirs(
    reference: &Path,
    test: &Path,
    tol: &Tolerances,
) -> Result<Vec<NamedComparison>, CurveError> {
    let a = curve_files(reference)?;
    let b = curve_files(test)?;
    if a.is_empty() && b.is_empty() {
        // A gate that compares nothing must not pass: most likely a wrong path.
        return Err(CurveError::Read {
            path: reference.display().to_string(),
            what: format!("no curves (.mcap, .csv) here nor in {}", test.display()),
        });
    }
    let mut out = Vec::new();
    for name in a.union(&b) {
        let outcome = match (a.contains(name), b.contains(name)) {
            (true, true) => {
                let path = |d: &Path| d.join(name).display().to_string();
                let r = read_curve(&path(reference))?;
                let t = read_curve(&path(test))?;
                PairOutcome::Compared(Box::new(compare(&r, &t, tol)))
            }
            (true, false) => PairOutcome::MissingInTest,
            _ => PairOutcome::MissingInReference,
        };
        out.push(NamedComparison {
            name: name.clone(),
            outcome,
        });
    }
    Ok(out)
}
