//! `handrig compare`: two curves shape by shape; exit 1 when they differ.

use super::TolArgs;
use anyhow::Result;
use clap::Args;
use handrig::compare;
use handrig::record::read_curve;
use std::process::ExitCode;

#[derive(Args)]
pub struct CompareArgs {
    /// The reference curve: X.csv, X.mcap or X.mcap#static.
    reference: String,
    /// The curve tested against it.
    test: String,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    tol: TolArgs,
}

pub fn run(a: &CompareArgs) -> Result<ExitCode> {
    let r = read_curve(&a.reference)?;
    let t = read_curve(&a.test)?;
    let c = compare(&r, &t, &(&a.tol).into());
    if a.json {
        println!("{}", serde_json::to_string(&c)?);
    } else {
        println!("reference: {}\ntest:      {}", r.source, t.source);
        print!("{}", c.to_table());
    }
    Ok(if c.pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
