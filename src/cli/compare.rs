//! `handrig compare`: two curves shape by shape, or two folders of curves by name; exit 1 when
//! any differ (or one is missing).

use super::TolArgs;
use anyhow::{bail, Context, Result};
use clap::Args;
use handrig::compare;
use handrig::figures::write_comparison_plot;
use handrig::record::{compare_dirs, read_curve, NamedComparison, PairOutcome};
use handrig::report::junit_xml;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct CompareArgs {
    /// The reference: a curve (X.csv, X.mcap or X.mcap#static) or a folder of them.
    reference: String,
    /// The curve tested against it (or a folder: every curve is paired by file name).
    test: String,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Write a JUnit XML report: one test case per curve and check.
    #[arg(long)]
    junit: Option<PathBuf>,
    /// Draw both curves with the failed checks marked (PNG, or SVG by the extension).
    #[arg(long)]
    plot: Option<PathBuf>,
    #[command(flatten)]
    tol: TolArgs,
}

pub fn run(a: &CompareArgs) -> Result<ExitCode> {
    let tol = (&a.tol).into();
    let pairs = if Path::new(&a.reference).is_dir() || Path::new(&a.test).is_dir() {
        if a.plot.is_some() {
            bail!("--plot: draws one pair of curves, not folders");
        }
        compare_dirs(Path::new(&a.reference), Path::new(&a.test), &tol)?
    } else {
        let r = read_curve(&a.reference)?;
        let t = read_curve(&a.test)?;
        let c = compare(&r, &t, &tol);
        if let Some(p) = &a.plot {
            write_comparison_plot(&r, &t, &c, p)?;
        }
        if !a.json {
            println!("reference: {}\ntest:      {}", r.source, t.source);
        }
        vec![NamedComparison {
            name: a.test.clone(),
            outcome: PairOutcome::Compared(Box::new(c)),
        }]
    };
    if let Some(path) = &a.junit {
        let xml = junit_xml(&format!("handrig compare {}", a.reference), &pairs);
        std::fs::write(path, xml).with_context(|| format!("writing {}", path.display()))?;
    }
    print_pairs(&pairs, a.json)?;
    Ok(if pairs.iter().all(NamedComparison::pass) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// One comparison as before (its table, or its JSON object); several as a table per curve, or
/// one JSON object `{curves: [{name, missing, comparison}], agree}`.
fn print_pairs(pairs: &[NamedComparison], json: bool) -> Result<()> {
    if let [NamedComparison {
        outcome: PairOutcome::Compared(c),
        ..
    }] = pairs
    {
        if json {
            println!("{}", serde_json::to_string(c)?);
        } else {
            print!("{}", c.to_table());
        }
        return Ok(());
    }
    if json {
        let curves: Vec<serde_json::Value> = pairs
            .iter()
            .map(|p| match &p.outcome {
                PairOutcome::Compared(c) => {
                    serde_json::json!({"name": p.name, "missing": null, "comparison": c})
                }
                PairOutcome::MissingInTest => {
                    serde_json::json!({"name": p.name, "missing": "test"})
                }
                PairOutcome::MissingInReference => {
                    serde_json::json!({"name": p.name, "missing": "reference"})
                }
            })
            .collect();
        let agree = pairs.iter().all(NamedComparison::pass);
        println!("{}", serde_json::json!({"curves": curves, "agree": agree}));
        return Ok(());
    }
    for p in pairs {
        match &p.outcome {
            PairOutcome::Compared(c) => print!("== {}\n{}", p.name, c.to_table()),
            PairOutcome::MissingInTest => println!("== {}\nmissing from the test folder", p.name),
            PairOutcome::MissingInReference => {
                println!("== {}\nmissing from the reference folder", p.name)
            }
        }
    }
    Ok(())
}
