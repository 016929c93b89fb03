//! `handrig grasp-range` and `handrig friction`: what only the physics engine can test.

use super::{check_directions, load};
use anyhow::{bail, Result};
use clap::Args;
use handrig::engine::{f_h_against_mu, rig_grasp_range, Start, DEFAULT_MUS};
use handrig::figures::write_line_figure;
use handrig::report::engine::{friction_json, friction_table};
use handrig::{ContactModel, MAX_FRICTION_COEFFICIENT};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct GraspRangeArgs {
    /// Scenario file (TOML); the built-in two-phalanx hand when omitted.
    scenario: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Override the scenario's contact model.
    #[arg(long, value_enum)]
    contact_model: Option<ContactModel>,
    /// Smallest radius to try (mm); default 5 mm below the static model's r_min.
    #[arg(long)]
    from_mm: Option<f64>,
    /// Largest radius to try (mm); default 5 mm above the static model's r_max.
    #[arg(long)]
    to_mm: Option<f64>,
    /// Where the fingers start: the static model's pose around the object (the pull's start),
    /// straight and open, or both (open fingers again where the static pose does not hold).
    #[arg(long, value_enum, default_value = "both")]
    start: Start,
    /// Let the two fingers collide with each other, as the pulls do. Without it (the default)
    /// they pass each other, as in the static model, which has no finger-finger contact.
    #[arg(long)]
    finger_collisions: bool,
}

pub fn grasp_range(a: &GraspRangeArgs) -> Result<ExitCode> {
    let mut scn = load(&a.scenario)?;
    if let Some(m) = a.contact_model {
        scn.rig.contact_model = m;
    }
    scn.rig.finger_collisions = a.finger_collisions;
    let range = match (a.from_mm, a.to_mm) {
        (None, None) => None,
        (from, to) => {
            let (lo, hi) = (from.unwrap_or(0.0), to.unwrap_or(f64::INFINITY));
            if !(lo.is_finite() && lo >= 0.0 && hi > lo) {
                bail!("--from-mm {lo} / --to-mm {hi}: the radius range must be 0 <= from < to");
            }
            Some([lo * 1e-3, hi * 1e-3])
        }
    };
    let out = rig_grasp_range(&scn, range, a.start);
    let model = scn.rig.contact_model.to_string();
    if a.json {
        println!(
            "{}",
            serde_json::to_string(&out.to_json(&scn.name, &model))?
        );
    } else {
        print!("{}", out.to_table(&scn.name, &model));
    }
    Ok(ExitCode::SUCCESS)
}

#[derive(Args)]
pub struct FrictionArgs {
    /// Scenario file (TOML); the built-in two-phalanx hand when omitted.
    scenario: Option<PathBuf>,
    /// Friction coefficients, comma separated, ascending.
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_MUS)]
    mu: Vec<f64>,
    /// Pull directions in degrees from the palm, comma separated (default: the scenario's).
    #[arg(long, value_delimiter = ',')]
    directions: Option<Vec<f64>>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Draw F_h against μ as DIR/<scenario>-fh-vs-mu.png and .svg.
    #[arg(long)]
    figure: Option<PathBuf>,
}

pub fn friction(a: &FrictionArgs) -> Result<ExitCode> {
    let scn = load(&a.scenario)?;
    let dirs = a
        .directions
        .clone()
        .unwrap_or(scn.pull.directions_deg.clone());
    check_directions(&dirs, "--directions")?;
    for (i, &mu) in a.mu.iter().enumerate() {
        if !(mu.is_finite() && (0.0..=MAX_FRICTION_COEFFICIENT).contains(&mu)) {
            bail!("--mu: {mu} is not a friction coefficient from 0 to {MAX_FRICTION_COEFFICIENT}");
        }
        if i > 0 && mu <= a.mu[i - 1] {
            bail!(
                "--mu: the coefficients must ascend ({} then {mu})",
                a.mu[i - 1]
            );
        }
    }
    let rows = f_h_against_mu(&scn, &a.mu, &dirs)?;
    if let Some(dir) = &a.figure {
        let lines: Vec<_> = rows
            .iter()
            .map(|r| {
                let pts = r.pulls.iter().map(|p| (p.mu, p.f_h_n)).collect();
                (format!("W = {}°", r.angle_deg), pts)
            })
            .collect();
        let title = format!("{}: the rig's F_h against friction", scn.name);
        let files = write_line_figure(
            dir,
            &format!("{}-fh-vs-mu", scn.name),
            &title,
            ("friction coefficient μ", "F_h (N)"),
            &lines,
        )?;
        for f in files {
            eprintln!("wrote {}", f.display());
        }
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string(&friction_json(&scn.name, &a.mu, &rows))?
        );
    } else {
        print!("{}", friction_table(&scn.name, &a.mu, &rows));
    }
    Ok(ExitCode::SUCCESS)
}
