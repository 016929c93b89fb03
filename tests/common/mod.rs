//! Helpers shared by the test files: running the binary, fresh temporary folders, and the
//! built-in scenario with changed keys. (Each test file compiles this module on its own, so not
//! every helper is used by every file.)
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The shipped two-phalanx scenario, the base of every changed scenario.
pub const TWO_PHALANX: &str = include_str!("../../scenarios/two_phalanx.toml");

/// Run `handrig ARGS`: (exit code, −1 if killed; stdout; stderr).
pub fn handrig(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args(args)
        .output()
        .expect("the handrig binary runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// [`handrig`] with success as a flag.
pub fn handrig_ok(args: &[&str]) -> (bool, String, String) {
    let (code, out, err) = handrig(args);
    (code == 0, out, err)
}

/// An empty folder of this test process, `handrig-<tag>-<pid>` in the temporary folder. The
/// folders of the same tag that earlier test processes left (their pid no longer running) are
/// removed first, so that runs do not pile up recordings in the temporary folder: the last run's
/// stay for a look after a failure.
pub fn fresh_dir(tag: &str) -> PathBuf {
    let d = own_dir(tag);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a temporary folder");
    d
}

/// This test process's folder `handrig-<tag>-<pid>`, created if needed and kept as it is (for
/// tests of one process that share it), after removing the folders earlier processes left.
pub fn own_dir(tag: &str) -> PathBuf {
    let tmp = std::env::temp_dir();
    let prefix = format!("handrig-{tag}-");
    if Path::new("/proc/self").exists() {
        for entry in std::fs::read_dir(&tmp).into_iter().flatten().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let pid = name
                .strip_prefix(&prefix)
                .and_then(|p| p.parse::<u32>().ok());
            if pid.is_some_and(|p| !Path::new(&format!("/proc/{p}")).exists()) {
                let _ = std::fs::remove_dir_all(entry.path());
            }
        }
    }
    let d = tmp.join(format!("{prefix}{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("a temporary folder");
    d
}

/// The two-phalanx scenario with `from` replaced by `to` (which must be in it).
pub fn two_phalanx_with(from: &str, to: &str) -> String {
    assert!(TWO_PHALANX.contains(from), "base scenario has no `{from}`");
    TWO_PHALANX.replacen(from, to, 1)
}

/// Write scenario `text` as `dir/name.toml`.
pub fn write_scenario(dir: &Path, name: &str, text: &str) -> PathBuf {
    std::fs::create_dir_all(dir).expect("the folder");
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).expect("the scenario file");
    p
}

/// The two-phalanx scenario cut short at `max_travel_mm`, written as `dir/short.toml`: a quick
/// pull for recording tests.
pub fn short_scenario(dir: &Path, max_travel_mm: f64) -> PathBuf {
    let text = two_phalanx_with(
        "speed_mm_per_s = 1.76",
        &format!("speed_mm_per_s = 1.76\nmax_travel_mm = {max_travel_mm:?}"),
    );
    write_scenario(dir, "short", &text)
}

/// The features of the failed checks in a JSON list of checks (`handrig compare --json`'s
/// `checks`, or a pull's `deviation.checks` and `baseline.checks`).
pub fn failed_features(checks: &serde_json::Value) -> Vec<String> {
    checks
        .as_array()
        .expect("a list of checks")
        .iter()
        .filter(|c| c["pass"] == false)
        .filter_map(|c| c["feature"].as_str().map(str::to_string))
        .collect()
}

/// One cell of a Parquet file read back: numbers by their bits, so that comparisons are exact.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Cell {
    /// An unsigned integer (`design_id`).
    Id(u64),
    /// A float's bits, `None` when null.
    Bits(Option<u64>),
    /// A string, `None` when null.
    Text(Option<String>),
    /// A boolean, `None` when null.
    Bool(Option<bool>),
}

impl Cell {
    /// The float, if the cell holds one.
    pub fn f64(&self) -> Option<f64> {
        match self {
            Cell::Bits(b) => b.map(f64::from_bits),
            _ => None,
        }
    }
}

/// A Parquet file read with the `parquet` crate's arrow reader: (column names, rows, key-value
/// metadata).
pub fn read_parquet(
    path: &Path,
) -> (
    Vec<String>,
    Vec<Vec<Cell>>,
    std::collections::BTreeMap<String, String>,
) {
    use arrow::array::{Array, BooleanArray, Float64Array, StringArray, UInt64Array};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let file = std::fs::File::open(path).expect("the Parquet file");
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).expect("a Parquet file");
    let meta = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    let columns: Vec<String> = builder
        .schema()
        .fields()
        .iter()
        .map(|f| f.name().clone())
        .collect();
    let mut rows = Vec::new();
    for batch in builder.build().expect("a reader") {
        let batch = batch.expect("a record batch");
        for i in 0..batch.num_rows() {
            let row = batch
                .columns()
                .iter()
                .map(|c| {
                    if let Some(a) = c.as_any().downcast_ref::<UInt64Array>() {
                        Cell::Id(a.value(i))
                    } else if let Some(a) = c.as_any().downcast_ref::<Float64Array>() {
                        Cell::Bits((!a.is_null(i)).then(|| a.value(i).to_bits()))
                    } else if let Some(a) = c.as_any().downcast_ref::<BooleanArray>() {
                        Cell::Bool((!a.is_null(i)).then(|| a.value(i)))
                    } else {
                        let a = c
                            .as_any()
                            .downcast_ref::<StringArray>()
                            .expect("a string column");
                        Cell::Text((!a.is_null(i)).then(|| a.value(i).to_string()))
                    }
                })
                .collect();
            rows.push(row);
        }
    }
    (columns, rows, meta)
}

/// The absolute path of a file of the crate, e.g. `scenarios/two_phalanx.toml`.
pub fn crate_file(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(rel)
        .display()
        .to_string()
}

/// One synthetic design of [`write_part`]: its id, input values, Q_grasp, Q_hold and status.
pub type SyntheticRow = (u64, Vec<f64>, f64, f64, &'static str);

/// Write a Parquet file laid out as a sweep's part (design_id, the inputs, r_min_mm, r_max_mm,
/// q_grasp, f_h_refined_n_w90, q_hold, status, error) without a sweep's metadata; a row that is
/// not `ok` gets null metrics except Q_grasp = 0, as the sweep writes them.
pub fn write_part(path: &Path, inputs: &[&str], rows: &[SyntheticRow]) {
    use arrow::array::{ArrayRef, Float64Array, StringArray, UInt64Array};
    use arrow::datatypes::{DataType, Field, Schema};
    use std::sync::Arc;
    let mut fields = vec![Field::new("design_id", DataType::UInt64, false)];
    let metrics = [
        "r_min_mm",
        "r_max_mm",
        "q_grasp",
        "f_h_refined_n_w90",
        "q_hold",
    ];
    for c in inputs.iter().chain(&metrics) {
        fields.push(Field::new(*c, DataType::Float64, true));
    }
    fields.push(Field::new("status", DataType::Utf8, false));
    fields.push(Field::new("error", DataType::Utf8, true));
    let ok = |r: &SyntheticRow| r.4 == "ok";
    let mut cols: Vec<ArrayRef> = vec![Arc::new(UInt64Array::from_iter_values(
        rows.iter().map(|r| r.0),
    ))];
    for i in 0..inputs.len() {
        cols.push(Arc::new(Float64Array::from_iter_values(
            rows.iter().map(|r| r.1[i]),
        )));
    }
    let metric = |f: &dyn Fn(&SyntheticRow) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from_iter(
            rows.iter().map(|r| ok(r).then(|| f(r))),
        ))
    };
    cols.push(metric(&|_| 40.0));
    cols.push(metric(&|_| 90.0));
    cols.push(Arc::new(Float64Array::from_iter_values(
        rows.iter().map(|r| if ok(r) { r.2 } else { 0.0 }),
    )));
    cols.push(metric(&|r| r.3 * 22.0 / 160.0));
    cols.push(metric(&|r| r.3));
    cols.push(Arc::new(StringArray::from_iter_values(
        rows.iter().map(|r| r.4),
    )));
    cols.push(Arc::new(StringArray::from_iter(
        rows.iter().map(|r| (!ok(r)).then_some("no grasp")),
    )));
    let batch = arrow::record_batch::RecordBatch::try_new(Arc::new(Schema::new(fields)), cols)
        .expect("the columns match");
    let file = std::fs::File::create(path).expect("the part");
    let mut w = parquet::arrow::ArrowWriter::try_new(file, batch.schema(), None).expect("a writer");
    w.write(&batch).expect("written");
    w.close().expect("closed");
}

/// A deterministic stream of numbers in [0, 1) (a 64-bit LCG), for synthetic designs.
pub struct Lcg(pub u64);

impl Lcg {
    /// The next number in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}
