//! `handrig pareto` (and `handrig sweep --pareto`): the Pareto front of a sweep's parts over
//! Q_grasp, Q_hold and any secondary objective, as Parquet (CSV), a table and figures.

use anyhow::{bail, Result};
use clap::Args;
use handrig::figures::write_pareto_figures;
use handrig::sweep::{pareto_front, Front, Objective, Selection, SweepTable};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The rows of the front printed; all of them are in front.parquet.
const PRINTED_ROWS: usize = 40;

#[derive(Args)]
pub struct ParetoArgs {
    /// The sweep's Parquet parts (part-K-of-N.parquet), or folders of them.
    #[arg(required = true)]
    parts: Vec<PathBuf>,
    /// Folder of front.parquet and the figures [default: <the first part's folder>/pareto].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write front.csv besides front.parquet.
    #[arg(long)]
    csv: bool,
    /// Print a JSON summary instead of the table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    front: FrontOptions,
}

/// How the front is computed and drawn (shared with `handrig sweep --pareto`).
#[derive(Args, Clone)]
pub struct FrontOptions {
    /// A secondary objective besides max:q_grasp and max:q_hold: `min:COLUMN` or
    /// `max:COLUMN`, a sum `min:a+b`, or a list key without index for the sum of its elements
    /// (`min:hand.phalanx_lengths_mm`, the total finger length). Repeatable.
    #[arg(long, value_name = "min|max:COLUMN")]
    objective: Vec<String>,
    /// The metric maps' x column, numeric [default: the sweep's first numeric input].
    #[arg(long, value_name = "COLUMN")]
    map_x: Option<String>,
    /// The metric maps' y column, numeric [default: the sweep's second numeric input].
    #[arg(long, value_name = "COLUMN")]
    map_y: Option<String>,
    /// Write no figures.
    #[arg(long)]
    no_figures: bool,
}

pub fn run(a: &ParetoArgs) -> Result<ExitCode> {
    let out = a.out.clone().unwrap_or_else(|| {
        let first = a.parts[0].as_path();
        let dir = if first.is_dir() {
            first
        } else {
            first.parent().unwrap_or(Path::new("."))
        };
        dir.join("pareto")
    });
    front(&a.parts, &out, a.csv, a.json, &a.front)
}

/// The map's axes: both given, or the first two inputs, or none.
fn map_axes(t: &SweepTable, o: &FrontOptions) -> Result<Option<(String, String)>> {
    match (&o.map_x, &o.map_y) {
        (Some(x), Some(y)) => {
            t.require("--map-x", x)?;
            t.require("--map-y", y)?;
            Ok(Some((x.clone(), y.clone())))
        }
        (None, None) => {
            let numeric: Vec<&String> = t.inputs.iter().filter(|c| t.column(c).is_some()).collect();
            Ok((numeric.len() >= 2).then(|| (numeric[0].clone(), numeric[1].clone())))
        }
        _ => bail!("--map-x and --map-y go together: give both or neither"),
    }
}

/// Read the parts, compute the front, write it (and its figures) into `out`, print it.
pub fn front(
    parts: &[PathBuf],
    out: &Path,
    csv: bool,
    json: bool,
    o: &FrontOptions,
) -> Result<ExitCode> {
    let table = SweepTable::read(parts)?;
    if let Some(e) = &table.sweep_error {
        eprintln!("note: the paper's hand is not placed: {e}");
    }
    let secondary = (o.objective.iter())
        .map(|s| Objective::parse(s, &table))
        .collect::<Result<Vec<_>, _>>()?;
    let map = map_axes(&table, o)?;
    let front = pareto_front(&table, secondary);
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("{}: cannot create: {e}", out.display()))?;
    let mut files = write_front(&table, &front, out, csv)?;
    if !o.no_figures {
        let title = table.sweep.as_ref().map_or("sweep".to_string(), |s| {
            Path::new(&s.file)
                .file_stem()
                .map_or(s.file.clone(), |f| f.to_string_lossy().into())
        });
        let map = map.as_ref().map(|(x, y)| (x.as_str(), y.as_str()));
        files.extend(write_pareto_figures(&table, &front, map, &title, out)?);
    }
    if json {
        println!(
            "{}",
            serde_json::to_string(&summary_json(&table, &front, &files))?
        );
    } else {
        print_front(&table, &front);
        for f in &files {
            println!("wrote {}", f.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// front.parquet (and front.csv): the front's rows with every numeric column, then each
/// objective that is not a column as it is (a sum, a base value).
fn write_front(t: &SweepTable, f: &Front, out: &Path, csv: bool) -> Result<Vec<PathBuf>> {
    let extra = (f.objectives.iter().enumerate())
        .filter(|(_, o)| !o.is_column())
        .map(|(i, o)| (o.name.clone(), f.values.iter().map(|v| v[i]).collect()))
        .collect();
    let specs: Vec<String> = f.objectives.iter().map(|o| o.spec()).collect();
    let mut metadata = vec![
        (
            "handrig.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        ("handrig.front_of".to_string(), t.files_list()),
        ("handrig.objectives".to_string(), specs.join(", ")),
        (
            "handrig.candidates".to_string(),
            f.candidates.len().to_string(),
        ),
        (
            "handrig.excluded_not_ok".to_string(),
            f.excluded_not_ok.to_string(),
        ),
    ];
    if let Some(s) = &t.sweep {
        metadata.push(("handrig.sweep_sha256".to_string(), s.sha256.clone()));
        metadata.push(("handrig.sweep_toml".to_string(), s.text.clone()));
    }
    if let Some(p) = f.paper_statement() {
        metadata.push(("handrig.paper_hand".to_string(), p));
    }
    let sel = Selection {
        table: t,
        rows: &f.rows,
        extra,
        metadata,
    };
    let parquet = out.join("front.parquet");
    sel.write_parquet(&parquet)?;
    let mut files = vec![parquet];
    if csv {
        let c = out.join("front.csv");
        sel.write_csv(&c)?;
        files.push(c);
    }
    Ok(files)
}

fn cell(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        "–".into()
    }
}

/// The front as a table (inputs, then the objectives), the exclusions and the paper's hand.
fn print_front(t: &SweepTable, f: &Front) {
    let mut head = vec!["design_id".to_string()];
    head.extend(t.inputs.iter().cloned());
    head.extend(f.objectives.iter().map(|o| o.spec()));
    let mut rows: Vec<Vec<String>> = vec![head];
    for (k, &r) in f.rows.iter().enumerate().take(PRINTED_ROWS) {
        let mut row = vec![t.design_id[r].to_string()];
        row.extend(t.inputs.iter().map(|c| t.cell(c, r)));
        row.extend(f.values[k].iter().map(|x| cell(*x)));
        rows.push(row);
    }
    let widths: Vec<usize> = (0..rows[0].len())
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    for r in &rows {
        let cells: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect();
        println!("{}", cells.join("  "));
    }
    if f.rows.len() > PRINTED_ROWS {
        println!(
            "... and {} more rows (all in front.parquet)",
            f.rows.len() - PRINTED_ROWS
        );
    }
    let not_ok: Vec<String> = (t.status_counts.iter())
        .filter(|(s, _)| s.as_str() != "ok")
        .map(|(s, n)| format!("{n} {s}"))
        .collect();
    println!(
        "front: {} of {} ok designs ({} designs in {} part(s); excluded: {} not ok{}{})",
        f.rows.len(),
        f.candidates.len(),
        t.len(),
        t.files.len(),
        f.excluded_not_ok,
        if not_ok.is_empty() {
            String::new()
        } else {
            format!(": {}", not_ok.join(", "))
        },
        if f.excluded_no_value > 0 {
            format!(", {} ok without an objective's value", f.excluded_no_value)
        } else {
            String::new()
        },
    );
    if let Some(p) = f.paper_statement() {
        println!("{p}");
    }
}

fn summary_json(t: &SweepTable, f: &Front, files: &[PathBuf]) -> serde_json::Value {
    let front: Vec<serde_json::Value> = (f.rows.iter().zip(&f.values))
        .map(|(&r, v)| serde_json::json!({ "design_id": t.design_id[r], "objectives": v }))
        .collect();
    serde_json::json!({
        "objectives": f.objectives.iter().map(|o| o.spec()).collect::<Vec<_>>(),
        "designs": t.len(),
        "status": t.status_counts,
        "candidates": f.candidates.len(),
        "excluded_not_ok": f.excluded_not_ok,
        "excluded_no_value": f.excluded_no_value,
        "front": front,
        "paper_hand": f.paper,
        "paper_statement": f.paper_statement(),
        "files": files,
    })
}
