//! Curves read from files: a recording's load cell up to the end of the quasi-static pull
//! (`X.mcap`: the snap or the release, as `handrig pull` compares it), the static curve stored in
//! a recording (`X.mcap#static`), or a CSV file (`u_mm` and `force_n` or `force_u_n`, an optional
//! `contacts` column). Millimetres in the files, metres in the [`Curve`].

use super::mcap::{read_recording, Recording, CONTACTS, LOAD_CELL, STATIC_CURVE};
use super::RecordError;
use crate::curve::{Curve, CurvePoint};
use crate::model::Contacts;
use std::path::Path;

/// The recording metadata key of the load cell's quasi-static end (mm): the rig's curve is
/// compared up to there.
pub const QUASI_STATIC_END_KEY: &str = "rig_quasi_static_end_mm";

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
        let (mut points, topic, end_key) = if part == "static" {
            (static_points(&rec, path)?, STATIC_CURVE, "static_end")
        } else {
            (load_cell_points(&rec, path)?, LOAD_CELL, "rig_end")
        };
        let quasi_static_end_m = rec
            .metadata
            .get(QUASI_STATIC_END_KEY)
            .filter(|_| part != "static")
            .and_then(|v| v.parse::<f64>().ok())
            .map(|mm| mm * 1e-3);
        if let Some(end) = quasi_static_end_m {
            points.retain(|p| p.u_m <= end + 1e-12);
        }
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
/// for a measured curve against the object position); `source` names it in errors. Read by the
/// `csv` crate: quoted fields, a byte-order mark, CRLF line ends and `#` comment lines work.
pub fn read_curve_csv(text: &str, source: &str, x_column: &str) -> Result<Curve, CurveError> {
    let err = |what: String| CurveError::Read {
        path: source.to_string(),
        what,
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.trim_start_matches('\u{feff}').as_bytes());
    let cols: Vec<String> = reader
        .headers()
        .map_err(|e| err(format!("header: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    if cols.iter().all(|c| c.is_empty()) {
        return Err(err("empty file".into()));
    }
    let find = |names: &[&str]| cols.iter().position(|c| names.contains(&c.as_str()));
    let iu = find(&[x_column]).ok_or_else(|| err(format!("no `{x_column}` column")))?;
    let iforce = find(&["force_n", "force_u_n"])
        .ok_or_else(|| err("no `force_n` (or `force_u_n`) column".into()))?;
    let ic = find(&["contacts"]);
    let mut points = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| err(located(&e)))?;
        if record.iter().all(str::is_empty) {
            continue;
        }
        let line = record.position().map_or(0, |p| p.line());
        points.push(csv_point(&record, line, (iu, iforce, ic), &cols, &err)?);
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

/// A CSV error with its line.
fn located(e: &csv::Error) -> String {
    match e.position() {
        Some(p) => format!("line {}: {e}", p.line()),
        None => e.to_string(),
    }
}

/// One CSV record as a curve point: the displacement (mm) and force columns, and the contacts
/// column when there is one.
fn csv_point(
    record: &csv::StringRecord,
    line: u64,
    (iu, iforce, ic): (usize, usize, Option<usize>),
    cols: &[String],
    err: &dyn Fn(String) -> CurveError,
) -> Result<CurvePoint, CurveError> {
    let num = |i: usize| -> Result<f64, CurveError> {
        record
            .get(i)
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|x| x.is_finite())
            .ok_or_else(|| err(format!("line {line}: `{}` is not a finite number", cols[i])))
    };
    let contacts = match ic.and_then(|i| record.get(i)) {
        Some(label) => Some(
            label
                .parse::<Contacts>()
                .map_err(|e| err(format!("line {line}: `contacts`: {e}")))?,
        ),
        None => None,
    };
    Ok(CurvePoint {
        u_m: num(iu)? * 1e-3,
        force_n: num(iforce)?,
        contacts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_fields_a_bom_and_crlf_are_read() {
        let text = "\u{feff}u_mm,force_n,contacts\r\n# a comment\r\n0,1,\"L12/R12\"\r\n1.5,\"2\",L2/R2\r\n";
        let c = read_curve_csv(text, "x.csv", "u_mm").unwrap();
        assert_eq!(c.points.len(), 2);
        assert_eq!(c.points[1].u_m, 1.5e-3);
        assert_eq!(c.points[1].force_n, 2.0);
        assert_eq!(c.points[0].contacts.unwrap().to_string(), "L12/R12");
    }

    #[test]
    fn bad_csv_is_located() {
        let e = read_curve_csv("u_mm,force_n\n0,1\n1,abc\n", "x.csv", "u_mm").unwrap_err();
        assert!(e.to_string().contains("x.csv: line 3: `force_n`"), "{e}");
        let e = read_curve_csv("u_mm,force_n\n0,1\n2,1\n1,1\n", "x.csv", "u_mm").unwrap_err();
        assert!(e.to_string().contains("must not decrease"), "{e}");
        let e = read_curve_csv("u_mm,force_n\n0,1\n1,1,L9/R9x\n", "x.csv", "u_mm");
        assert!(e.is_ok(), "a column past the header's is ignored: {e:?}");
    }
}
