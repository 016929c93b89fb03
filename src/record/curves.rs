//! Curves read from files: a recording's load cell (`X.mcap`), the static curve stored in a
//! recording (`X.mcap#static`), or a CSV file (`u_mm` and `force_n` or `force_u_n`, an optional
//! `contacts` column). Millimetres in the files, metres in the [`Curve`].

use super::mcap::{read_recording, Recording, CONTACTS, LOAD_CELL, STATIC_CURVE};
use super::RecordError;
use crate::curve::{Curve, CurvePoint};
use crate::model::Contacts;
use std::path::Path;

/// Why a curve could not be read.
#[derive(Debug, thiserror::Error)]
pub enum CurveError {
    /// The file is there but does not hold a curve.
    #[error("{path}: {what}")]
    Read {
        /// The file (and `#static` when asked).
        path: String,
        /// What is wrong.
        what: String,
    },
    /// The recording could not be read.
    #[error(transparent)]
    Recording(#[from] RecordError),
}

/// Read a curve from `spec`: `X.csv`, `X.mcap` (the load cell) or `X.mcap#static`.
pub fn read_curve(spec: &str) -> Result<Curve, CurveError> {
    let (path, part) = match spec.rsplit_once('#') {
        Some((p, "static")) => (p, "static"),
        _ => (spec, ""),
    };
    let err = |what: String| CurveError::Read {
        path: path.to_string(),
        what,
    };
    if path.ends_with(".mcap") {
        let rec = read_recording(Path::new(path))?;
        let (points, topic, end_key) = if part == "static" {
            (static_points(&rec, path)?, STATIC_CURVE, "static_end")
        } else {
            (load_cell_points(&rec, path)?, LOAD_CELL, "rig_end")
        };
        if points.is_empty() {
            return Err(err(format!("no {topic} messages")));
        }
        return Ok(Curve {
            source: spec.to_string(),
            points,
            end_reason: rec.metadata.get(end_key).cloned(),
        });
    }
    let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
    read_curve_csv(&text, spec, "u_mm")
}

/// A number field of a recorded message.
fn number(v: &serde_json::Value, key: &str, path: &str) -> Result<f64, CurveError> {
    v.get(key)
        .and_then(|x| x.as_f64())
        .ok_or_else(|| CurveError::Read {
            path: path.to_string(),
            what: format!("a message has no number `{key}`"),
        })
}

/// A contact label field of a recorded message, if present.
fn contacts(v: &serde_json::Value, path: &str) -> Result<Option<Contacts>, CurveError> {
    let Some(label) = v.get("contacts").and_then(|c| c.as_str()) else {
        return Ok(None);
    };
    label.parse().map(Some).map_err(|e| CurveError::Read {
        path: path.to_string(),
        what: format!("{e}"),
    })
}

fn static_points(rec: &Recording, path: &str) -> Result<Vec<CurvePoint>, CurveError> {
    let mut points = Vec::new();
    for (_, v) in rec.topics.get(STATIC_CURVE).into_iter().flatten() {
        points.push(CurvePoint {
            u_m: number(v, "u_mm", path)? * 1e-3,
            force_n: number(v, "force_n", path)?,
            contacts: contacts(v, path)?,
        });
    }
    Ok(points)
}

/// The load cell's samples, each with the contacts of the contact message of the same index.
fn load_cell_points(rec: &Recording, path: &str) -> Result<Vec<CurvePoint>, CurveError> {
    let labels = rec.topics.get(CONTACTS);
    let mut points = Vec::new();
    for (i, (_, v)) in rec.topics.get(LOAD_CELL).into_iter().flatten().enumerate() {
        let label = match labels.and_then(|c| c.get(i)) {
            Some((_, c)) => contacts(c, path)?,
            None => None,
        };
        points.push(CurvePoint {
            u_m: number(v, "u_mm", path)? * 1e-3,
            force_n: number(v, "force_u_n", path)?,
            contacts: label,
        });
    }
    Ok(points)
}

/// A curve from CSV text whose displacement column (mm) is `x_column` (e.g. `u_mm`, or `y_mm`
/// for a measured curve against the object position); `source` names it in errors.
pub fn read_curve_csv(text: &str, source: &str, x_column: &str) -> Result<Curve, CurveError> {
    let err = |what: String| CurveError::Read {
        path: source.to_string(),
        what,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (_, header) = lines.next().ok_or_else(|| err("empty file".into()))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |names: &[&str]| cols.iter().position(|c| names.contains(c));
    let iu = find(&[x_column]).ok_or_else(|| err(format!("no `{x_column}` column")))?;
    let iforce = find(&["force_n", "force_u_n"])
        .ok_or_else(|| err("no `force_n` (or `force_u_n`) column".into()))?;
    let ic = find(&["contacts"]);
    let mut points = Vec::new();
    for (ln, line) in lines {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |i: usize, name: &str| -> Result<f64, CurveError> {
            f.get(i)
                .and_then(|s| s.parse::<f64>().ok())
                .filter(|x| x.is_finite())
                .ok_or_else(|| err(format!("line {}: `{name}` is not a finite number", ln + 1)))
        };
        let contacts = match ic.and_then(|i| f.get(i)) {
            Some(label) => Some(
                label
                    .parse::<Contacts>()
                    .map_err(|e| err(format!("line {}: `contacts`: {e}", ln + 1)))?,
            ),
            None => None,
        };
        points.push(CurvePoint {
            u_m: num(iu, x_column)? * 1e-3,
            force_n: num(iforce, cols[iforce])?,
            contacts,
        });
    }
    if points.len() < 2 {
        return Err(err("fewer than two points".into()));
    }
    if points.windows(2).any(|w| w[1].u_m < w[0].u_m) {
        return Err(err(format!("{x_column} must not decrease")));
    }
    Ok(Curve {
        source: source.to_string(),
        points,
        end_reason: None,
    })
}
