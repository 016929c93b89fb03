//! A sweep's parts read back as one table (the union of `part-K-of-N.parquet` files), and a
//! selection of its rows written out as Parquet and CSV (the Pareto front).

use super::{Sweep, SweepError};
use arrow::array::{
    Array, ArrayRef, BooleanArray, Float64Array, StringArray, StringBuilder, UInt64Array,
    UInt64Builder,
};
use arrow::datatypes::{DataType, Field, Schema};
use arrow::record_batch::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::collections::{BTreeMap, HashSet};
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why a sweep's parts cannot be read as one table, or a front cannot be computed or written.
#[derive(Debug, thiserror::Error)]
pub enum ParetoError {
    /// No part was given.
    #[error("no sweep part given: name part-K-of-N.parquet files or their folder")]
    NoParts,
    /// A part (or folder) could not be opened.
    #[error("{path}: cannot open: {error}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        error: std::io::Error,
    },
    /// A folder holds no part.
    #[error("{path}: no part-*.parquet file in this folder")]
    EmptyFolder {
        /// The folder.
        path: PathBuf,
    },
    /// A file is not Parquet, or cannot be decoded.
    #[error("{path}: not a readable Parquet file: {message}")]
    NotParquet {
        /// The file.
        path: PathBuf,
        /// What the reader said.
        message: String,
    },
    /// A Parquet file lacks a column every sweep part has.
    #[error("{path}: not a sweep part: it has no `{column}` column (columns: {columns})")]
    NotASweepPart {
        /// The file.
        path: PathBuf,
        /// The missing column.
        column: String,
        /// Its columns.
        columns: String,
    },
    /// Two parts have different columns.
    #[error("{path}: its columns differ from those of {first}: {columns} against {first_columns}")]
    ColumnsDiffer {
        /// The part.
        path: PathBuf,
        /// Its columns.
        columns: String,
        /// The first part.
        first: PathBuf,
        /// The first part's columns.
        first_columns: String,
    },
    /// Two parts were written by different sweep files.
    #[error("{path}: written by another sweep file (sha256 {sha256}) than {first} ({first_sha256}); a front is of one sweep")]
    DifferentSweeps {
        /// The part.
        path: PathBuf,
        /// Its sweep's sha256.
        sha256: String,
        /// The first part.
        first: PathBuf,
        /// The first part's sweep's sha256.
        first_sha256: String,
    },
    /// A design is in two parts (e.g. the whole run and one of its shards).
    #[error("{path}: design {design_id} is in an earlier part too; give each design once (the shards of one run, or the whole run)")]
    DuplicateDesign {
        /// The part.
        path: PathBuf,
        /// The design.
        design_id: u64,
    },
    /// An objective or map axis names no column.
    #[error("{what} `{column}`: no such column in {files}; the numeric columns are {available}")]
    UnknownColumn {
        /// Where it was named (`--objective`, `--map-x`).
        what: String,
        /// The name.
        column: String,
        /// The parts.
        files: String,
        /// The numeric columns.
        available: String,
    },
    /// An objective or map axis names a column that is not numeric (a name or a flag).
    #[error("{what} `{column}`: a {kind} column, carried through but not a number (not an objective or an axis); the numeric columns are {available}")]
    NotNumeric {
        /// Where it was named (`--objective`, `--map-x`).
        what: String,
        /// The name.
        column: String,
        /// `text` or `boolean`.
        kind: String,
        /// The numeric columns.
        available: String,
    },
    /// An objective could not be parsed.
    #[error("--objective `{text}`: {why}")]
    BadObjective {
        /// The objective as given.
        text: String,
        /// The rule it breaks.
        why: String,
    },
    /// The sweep stored in a part's metadata could not be read back.
    #[error("{path}: the sweep stored in its metadata: {error}")]
    StoredSweep {
        /// The part.
        path: PathBuf,
        /// The sweep's own error.
        error: Box<SweepError>,
    },
    /// The front could not be written.
    #[error("{path}: cannot write: {message}")]
    Output {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// The values of a column that is not numeric, one per row (`None` for a null).
#[derive(Clone, Debug, PartialEq)]
pub enum Labels {
    /// Names (a Utf8 column, e.g. `hand.actuation`).
    Text(Vec<Option<String>>),
    /// Flags (a Boolean column, e.g. `hand.fingertip_corner`).
    Bool(Vec<Option<bool>>),
}

impl Labels {
    /// `text` or `boolean`, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Labels::Text(_) => "text",
            Labels::Bool(_) => "boolean",
        }
    }

    /// Row `r`'s value as written in the CSV (`None` for a null).
    pub fn text(&self, r: usize) -> Option<String> {
        match self {
            Labels::Text(v) => v[r].clone(),
            Labels::Bool(v) => v[r].map(|b| b.to_string()),
        }
    }

    fn extend(&mut self, other: Labels) {
        match (self, other) {
            (Labels::Text(a), Labels::Text(b)) => a.extend(b),
            (Labels::Bool(a), Labels::Bool(b)) => a.extend(b),
            _ => unreachable!("the parts' columns are checked to match"),
        }
    }

    /// The rows `rows` as an Arrow array of the column's type.
    fn array(&self, rows: &[usize]) -> ArrayRef {
        match self {
            Labels::Text(v) => Arc::new(StringArray::from_iter(rows.iter().map(|&r| v[r].clone()))),
            Labels::Bool(v) => Arc::new(BooleanArray::from_iter(rows.iter().map(|&r| v[r]))),
        }
    }
}

/// A column that is not numeric, carried through from the parts to the front.
#[derive(Clone, Debug, PartialEq)]
pub struct LabelColumn {
    /// Its name (a scenario key, e.g. `hand.actuation`).
    pub name: String,
    /// Its values.
    pub values: Labels,
}

/// The union of a sweep's parts: every design's numbers (column-major) and status.
#[derive(Clone, Debug)]
pub struct SweepTable {
    /// The parts read, in the order given.
    pub files: Vec<PathBuf>,
    /// The numeric columns, in file order: the inputs, then the metrics.
    pub columns: Vec<String>,
    /// The input columns (those between `design_id` and `r_min_mm`), numeric or not.
    pub inputs: Vec<String>,
    /// Every column between `design_id` and `status`, numeric or not, in file order.
    pub layout: Vec<String>,
    /// `values[column][row]`; a null is NaN.
    pub values: Vec<Vec<f64>>,
    /// The columns that are not numeric (Utf8 and Boolean inputs), in file order.
    pub labels: Vec<LabelColumn>,
    /// Each row's design id.
    pub design_id: Vec<u64>,
    /// Whether each row's status is `ok`.
    pub ok: Vec<bool>,
    /// Rows per status.
    pub status_counts: BTreeMap<String, u64>,
    /// The sweep that wrote the parts, read back from their metadata (`None` without it).
    pub sweep: Option<Sweep>,
    /// Why the stored sweep could not be read back (e.g. a part of another handrig version):
    /// the front is computed all the same, without the paper's hand.
    pub sweep_error: Option<String>,
}

/// The parts named by `paths`: files as given, folders as their `part-*.parquet` files.
pub fn part_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, ParetoError> {
    if paths.is_empty() {
        return Err(ParetoError::NoParts);
    }
    let mut out = Vec::new();
    for p in paths {
        if !p.is_dir() {
            out.push(p.clone());
            continue;
        }
        let io = |error| ParetoError::Io {
            path: p.clone(),
            error,
        };
        let mut parts: Vec<PathBuf> = std::fs::read_dir(p)
            .map_err(io)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|f| {
                let name = f
                    .file_name()
                    .map_or(String::new(), |n| n.to_string_lossy().into());
                name.starts_with("part-") && name.ends_with(".parquet")
            })
            .collect();
        if parts.is_empty() {
            return Err(ParetoError::EmptyFolder { path: p.clone() });
        }
        parts.sort();
        out.extend(parts);
    }
    Ok(out)
}

impl SweepTable {
    /// Read the parts (files, or folders of `part-*.parquet`) as one table.
    pub fn read(paths: &[PathBuf]) -> Result<SweepTable, ParetoError> {
        let files = part_files(paths)?;
        let first = read_part(&files[0])?;
        let first_sha = first.meta.get("handrig.sweep_sha256").cloned();
        let mut table = first.empty_table();
        match stored_sweep(&files[0], &first.meta) {
            Ok(s) => table.sweep = s,
            Err(e) => table.sweep_error = Some(e.to_string()),
        }
        let mut seen = HashSet::new();
        table.append(&files[0], first, &mut seen)?;
        for f in &files[1..] {
            let part = read_part(f)?;
            if part.columns != table.columns_with_ids() {
                return Err(ParetoError::ColumnsDiffer {
                    path: f.clone(),
                    columns: part.columns.join(", "),
                    first: files[0].clone(),
                    first_columns: table.columns_with_ids().join(", "),
                });
            }
            let sha = part.meta.get("handrig.sweep_sha256").cloned();
            if sha != first_sha {
                let none = || "none".to_string();
                return Err(ParetoError::DifferentSweeps {
                    path: f.clone(),
                    sha256: sha.unwrap_or_else(none),
                    first: files[0].clone(),
                    first_sha256: first_sha.unwrap_or_else(none),
                });
            }
            table.append(f, part, &mut seen)?;
        }
        table.files = files;
        Ok(table)
    }

    fn columns_with_ids(&self) -> Vec<String> {
        let mut c = vec!["design_id".to_string()];
        c.extend(self.layout.iter().cloned());
        c.extend(["status", "error"].map(String::from));
        c
    }

    fn append(
        &mut self,
        path: &Path,
        part: Part,
        seen: &mut HashSet<u64>,
    ) -> Result<(), ParetoError> {
        for &id in &part.design_id {
            if !seen.insert(id) {
                return Err(ParetoError::DuplicateDesign {
                    path: path.to_path_buf(),
                    design_id: id,
                });
            }
        }
        self.design_id.extend(part.design_id);
        for (col, v) in self.values.iter_mut().zip(part.values) {
            col.extend(v);
        }
        for (col, v) in self.labels.iter_mut().zip(part.labels) {
            col.values.extend(v.values);
        }
        for s in part.status {
            self.ok.push(s == "ok");
            *self.status_counts.entry(s).or_default() += 1;
        }
        Ok(())
    }

    /// The rows.
    pub fn len(&self) -> usize {
        self.design_id.len()
    }

    /// Whether it has no rows.
    pub fn is_empty(&self) -> bool {
        self.design_id.is_empty()
    }

    /// The index of a numeric column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// A column that is not numeric.
    pub fn label(&self, name: &str) -> Option<&LabelColumn> {
        self.labels.iter().find(|c| c.name == name)
    }

    /// The index of a numeric column, or an error naming `what` (e.g. `--map-x`), the parts and
    /// the columns there are (a column that is not numeric is an error of its own).
    pub fn require(&self, what: &str, name: &str) -> Result<usize, ParetoError> {
        self.column(name).ok_or_else(|| self.unknown(what, name))
    }

    /// Row `r`'s value of column `name` as printed: a number to 4 decimals (`–` for none), a
    /// name or flag as it is.
    pub fn cell(&self, name: &str, r: usize) -> String {
        match (self.column(name), self.label(name)) {
            (Some(c), _) if self.values[c][r].is_finite() => format!("{:.4}", self.values[c][r]),
            (_, Some(l)) => l.values.text(r).unwrap_or_else(|| "–".into()),
            _ => "–".into(),
        }
    }

    /// The error for a column `name` that the table does not have as a number, named by `what`.
    pub fn unknown(&self, what: &str, name: &str) -> ParetoError {
        if let Some(l) = self.label(name) {
            return ParetoError::NotNumeric {
                what: what.to_string(),
                column: name.to_string(),
                kind: l.values.kind().to_string(),
                available: self.columns.join(", "),
            };
        }
        ParetoError::UnknownColumn {
            what: what.to_string(),
            column: name.to_string(),
            files: self.files_list(),
            available: self.columns.join(", "),
        }
    }

    /// The parts, for messages.
    pub fn files_list(&self) -> String {
        let f: Vec<String> = self.files.iter().map(|f| f.display().to_string()).collect();
        f.join(", ")
    }
}

/// What a column between `design_id` and `status` holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Class {
    Number,
    Text,
    Bool,
}

/// One part as read.
struct Part {
    columns: Vec<String>,
    /// The class of each column between `design_id` and `status`.
    classes: Vec<Class>,
    meta: BTreeMap<String, String>,
    design_id: Vec<u64>,
    values: Vec<Vec<f64>>,
    labels: Vec<LabelColumn>,
    status: Vec<String>,
}

impl Part {
    /// The columns between `design_id` and `status` of a class.
    fn data(&self, class: Class) -> impl Iterator<Item = &String> + '_ {
        let data = &self.columns[1..self.columns.len() - 2];
        data.iter()
            .zip(&self.classes)
            .filter(move |(_, c)| **c == class)
            .map(|(n, _)| n)
    }

    /// A table with this part's columns and no rows.
    fn empty_table(&self) -> SweepTable {
        let layout: Vec<String> = self.columns[1..self.columns.len() - 2].to_vec();
        let numeric: Vec<String> = self.data(Class::Number).cloned().collect();
        let inputs = layout
            .iter()
            .take_while(|c| c.as_str() != "r_min_mm")
            .cloned()
            .collect();
        SweepTable {
            files: Vec::new(),
            values: vec![Vec::new(); numeric.len()],
            columns: numeric,
            labels: empty_labels(&layout, &self.classes),
            layout,
            inputs,
            design_id: Vec::new(),
            ok: Vec::new(),
            status_counts: BTreeMap::new(),
            sweep: None,
            sweep_error: None,
        }
    }
}

/// The label columns of a layout, without rows.
fn empty_labels(layout: &[String], classes: &[Class]) -> Vec<LabelColumn> {
    (layout.iter().zip(classes))
        .filter_map(|(name, c)| {
            let values = match c {
                Class::Number => return None,
                Class::Text => Labels::Text(Vec::new()),
                Class::Bool => Labels::Bool(Vec::new()),
            };
            Some(LabelColumn {
                name: name.clone(),
                values,
            })
        })
        .collect()
}

/// The columns every sweep part has, in place: `design_id` first, `status`, `error` last,
/// numeric `q_grasp` and `q_hold`; the class of each column between (numbers, text or flags).
fn check_layout(
    path: &Path,
    columns: &[String],
    types: &[DataType],
) -> Result<Vec<Class>, ParetoError> {
    let missing = |column: &str| ParetoError::NotASweepPart {
        path: path.to_path_buf(),
        column: column.to_string(),
        columns: columns.join(", "),
    };
    let n = columns.len();
    if n < 3 || columns[0] != "design_id" || !types[0].is_integer() {
        return Err(missing("design_id"));
    }
    let text =
        |t: &DataType| matches!(t, DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View);
    if columns[n - 2] != "status" || columns[n - 1] != "error" || !text(&types[n - 2]) {
        return Err(missing("status"));
    }
    let mut classes = Vec::new();
    for (c, t) in columns[1..n - 2].iter().zip(&types[1..n - 2]) {
        classes.push(match t {
            t if t.is_numeric() => Class::Number,
            DataType::Boolean => Class::Bool,
            t if text(t) => Class::Text,
            _ => return Err(missing(&format!("{c} (as a number, text or a boolean)"))),
        });
    }
    for c in ["q_grasp", "q_hold"] {
        match columns[1..n - 2].iter().position(|x| x == c) {
            None => return Err(missing(c)),
            Some(i) if classes[i] != Class::Number => {
                return Err(missing(&format!("{c} (as a number)")))
            }
            Some(_) => {}
        }
    }
    Ok(classes)
}

fn read_part(path: &Path) -> Result<Part, ParetoError> {
    let file = File::open(path).map_err(|error| ParetoError::Io {
        path: path.to_path_buf(),
        error,
    })?;
    let bad = |e: &dyn std::fmt::Display| ParetoError::NotParquet {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| bad(&e))?;
    let meta: BTreeMap<String, String> = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    let fields = builder.schema().fields().clone();
    let columns: Vec<String> = fields.iter().map(|f| f.name().clone()).collect();
    let types: Vec<DataType> = fields.iter().map(|f| f.data_type().clone()).collect();
    let classes = check_layout(path, &columns, &types)?;
    let numeric = classes.iter().filter(|c| **c == Class::Number).count();
    let labels = empty_labels(&columns[1..columns.len() - 2], &classes);
    let mut part = Part {
        columns,
        classes,
        meta,
        design_id: Vec::new(),
        values: vec![Vec::new(); numeric],
        labels,
        status: Vec::new(),
    };
    for batch in builder.build().map_err(|e| bad(&e))? {
        let batch = batch.map_err(|e| bad(&e))?;
        append_batch(&mut part, &batch).ok_or_else(|| bad(&"a column of an unexpected type"))?;
    }
    Ok(part)
}

/// A column cast to `to` (the parts of other writers: Int64 ids, LargeUtf8 or Utf8View strings).
fn cast_to(batch: &RecordBatch, i: usize, to: &DataType) -> Option<ArrayRef> {
    arrow::compute::cast(batch.column(i), to).ok()
}

fn append_batch(part: &mut Part, batch: &RecordBatch) -> Option<()> {
    let n = batch.num_columns();
    let ids = cast_to(batch, 0, &DataType::UInt64)?;
    let ids = ids.as_any().downcast_ref::<UInt64Array>()?;
    if ids.null_count() > 0 {
        return None;
    }
    part.design_id.extend(ids.values().iter().copied());
    let (mut numbers, mut labels) = (part.values.iter_mut(), part.labels.iter_mut());
    for (c, class) in part.classes.iter().enumerate() {
        let to = match class {
            Class::Number => DataType::Float64,
            Class::Text => DataType::Utf8,
            Class::Bool => DataType::Boolean,
        };
        let a = cast_to(batch, c + 1, &to)?;
        let valid = |i: usize| !a.is_null(i);
        match class {
            Class::Number => {
                let f = a.as_any().downcast_ref::<Float64Array>()?;
                let out = numbers.next()?;
                out.extend((0..a.len()).map(|i| if valid(i) { f.value(i) } else { f64::NAN }));
            }
            Class::Text => {
                let t = a.as_any().downcast_ref::<StringArray>()?;
                let v = (0..a.len()).map(|i| valid(i).then(|| t.value(i).to_string()));
                labels.next()?.values.extend(Labels::Text(v.collect()));
            }
            Class::Bool => {
                let b = a.as_any().downcast_ref::<BooleanArray>()?;
                let v = (0..a.len()).map(|i| valid(i).then(|| b.value(i)));
                labels.next()?.values.extend(Labels::Bool(v.collect()));
            }
        }
    }
    let status = cast_to(batch, n - 2, &DataType::Utf8)?;
    let status = status.as_any().downcast_ref::<StringArray>()?;
    part.status
        .extend((0..status.len()).map(|i| status.value(i).to_string()));
    Some(())
}

/// The sweep in a part's metadata (`handrig.sweep_toml`, `handrig.base_toml`), if it has one.
fn stored_sweep(
    path: &Path,
    meta: &BTreeMap<String, String>,
) -> Result<Option<Sweep>, ParetoError> {
    let (Some(text), Some(base)) = (
        meta.get("handrig.sweep_toml"),
        meta.get("handrig.base_toml"),
    ) else {
        return Ok(None);
    };
    let file = meta
        .get("handrig.sweep_file")
        .cloned()
        .unwrap_or_else(|| path.display().to_string());
    Sweep::from_stored(text, &file, base, u64::MAX)
        .map(Some)
        .map_err(|e| ParetoError::StoredSweep {
            path: path.to_path_buf(),
            error: Box::new(e),
        })
}

/// Rows of a table to write: the table's columns, then extra named columns.
pub struct Selection<'a> {
    /// The table.
    pub table: &'a SweepTable,
    /// The rows, in the order to write.
    pub rows: &'a [usize],
    /// Extra columns: (name, one value per selected row).
    pub extra: Vec<(String, Vec<f64>)>,
    /// Key-value metadata.
    pub metadata: Vec<(String, String)>,
}

impl Selection<'_> {
    fn names(&self) -> Vec<String> {
        let mut c = vec!["design_id".to_string()];
        c.extend(self.table.layout.iter().cloned());
        c.extend(self.extra.iter().map(|(n, _)| n.clone()));
        c
    }

    /// Column `name` of the selected rows: a number (NaN for none) or a label.
    fn numbers(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.table.column(name)?;
        Some(self.rows.iter().map(|&r| self.table.values[c][r]).collect())
    }

    /// The data columns of the selected rows as Arrow arrays, in layout order, then the extra
    /// ones: numbers as Float64 (NaN as null), labels as they were read.
    fn arrays(&self) -> Vec<(Field, ArrayRef)> {
        let float = |name: &str, v: &[f64]| -> (Field, ArrayRef) {
            let a = Float64Array::from_iter(v.iter().map(|x| x.is_finite().then_some(*x)));
            (Field::new(name, DataType::Float64, true), Arc::new(a))
        };
        let mut out = Vec::new();
        for name in &self.table.layout {
            match (self.numbers(name), self.table.label(name)) {
                (Some(v), _) => out.push(float(name, &v)),
                (None, Some(l)) => {
                    let a = l.values.array(self.rows);
                    out.push((Field::new(name, a.data_type().clone(), true), a));
                }
                (None, None) => unreachable!("every layout column is a number or a label"),
            }
        }
        out.extend(self.extra.iter().map(|(n, v)| float(n, v)));
        out
    }

    fn batch(&self) -> Result<RecordBatch, arrow::error::ArrowError> {
        let mut fields = vec![Field::new("design_id", DataType::UInt64, false)];
        let mut ids = UInt64Builder::new();
        let mut status = StringBuilder::new();
        for &r in self.rows {
            ids.append_value(self.table.design_id[r]);
            status.append_value(if self.table.ok[r] { "ok" } else { "not_ok" });
        }
        let mut cols: Vec<ArrayRef> = vec![Arc::new(ids.finish())];
        for (f, a) in self.arrays() {
            fields.push(f);
            cols.push(a);
        }
        fields.push(Field::new("status", DataType::Utf8, false));
        cols.push(Arc::new(status.finish()));
        RecordBatch::try_new(Arc::new(Schema::new(fields)), cols)
    }

    /// Write the rows as Parquet at `path` (Snappy, the metadata as key-value pairs).
    pub fn write_parquet(&self, path: &Path) -> Result<(), ParetoError> {
        let err = |e: &dyn std::fmt::Display| ParetoError::Output {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let batch = self.batch().map_err(|e| err(&e))?;
        let kv = self
            .metadata
            .iter()
            .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
            .collect();
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_key_value_metadata(Some(kv))
            .build();
        let file = File::create(path).map_err(|e| err(&e))?;
        let mut w = ArrowWriter::try_new(file, batch.schema(), Some(props)).map_err(|e| err(&e))?;
        w.write(&batch).map_err(|e| err(&e))?;
        w.close().map_err(|e| err(&e))?;
        Ok(())
    }

    /// Write the rows as CSV at `path` (the same columns; empty fields for nulls).
    pub fn write_csv(&self, path: &Path) -> Result<(), ParetoError> {
        let err = |e: &dyn std::fmt::Display| ParetoError::Output {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let mut w = csv::Writer::from_path(path).map_err(|e| err(&e))?;
        let mut head = self.names();
        head.push("status".into());
        w.write_record(&head).map_err(|e| err(&e))?;
        let columns: Vec<Vec<String>> = (self.table.layout.iter())
            .map(|name| match (self.numbers(name), self.table.label(name)) {
                (Some(v), _) => v.iter().map(|x| csv_number(*x)).collect(),
                (None, Some(l)) => (self.rows.iter())
                    .map(|&r| l.values.text(r).unwrap_or_default())
                    .collect(),
                (None, None) => vec![String::new(); self.rows.len()],
            })
            .chain((self.extra.iter()).map(|(_, v)| v.iter().map(|x| csv_number(*x)).collect()))
            .collect();
        for (k, &r) in self.rows.iter().enumerate() {
            let mut rec = vec![self.table.design_id[r].to_string()];
            rec.extend(columns.iter().map(|c| c[k].clone()));
            rec.push(if self.table.ok[r] { "ok" } else { "not_ok" }.into());
            w.write_record(&rec).map_err(|e| err(&e))?;
        }
        w.flush().map_err(|e| err(&e))
    }
}

/// A number as the CSV writes it: exactly (`{:?}`), empty for none.
fn csv_number(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        String::new()
    }
}
