//! A part of a sweep's output: Parquet (and CSV on request), written one row group per chunk of
//! designs into a temporary file that is renamed to its final name only when complete.

use super::{DesignResult, Input, Kind, Sweep, SweepError};
use crate::model::format_angle;
use crate::record::csv_text;
use arrow::array::{ArrayRef, BooleanBuilder, Float64Builder, StringBuilder, UInt64Builder};
use arrow::datatypes::{DataType, Field, Schema};
use arrow::record_batch::RecordBatch;
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The metadata key holding the sweep file's sha256.
pub(super) const SHA_KEY: &str = "handrig.sweep_sha256";

/// The output columns: `design_id`, the inputs, the metrics, `status` and `error`.
pub(super) fn columns(sweep: &Sweep) -> Vec<String> {
    let mut c = vec!["design_id".to_string()];
    c.extend(sweep.input_columns());
    c.extend(["r_min_mm", "r_max_mm", "q_grasp"].map(String::from));
    c.extend(
        sweep
            .directions_deg
            .iter()
            .map(|d| format!("f_h_refined_n_w{}", format_angle(*d))),
    );
    c.push("q_hold".to_string());
    if sweep.weakest {
        c.extend(WEAKEST_COLUMNS.map(String::from));
    }
    c.extend(["status", "error"].map(String::from));
    c
}

/// The weakest direction's columns, when the sweep asks for it (`weakest = true`).
pub(super) const WEAKEST_COLUMNS: [&str; 3] = ["w_weakest_deg", "f_h_weakest_n", "q_hold_weakest"];

/// How many numbers follow the inputs in a row: r_min, r_max, Q_grasp, F_h per direction,
/// Q_hold, and the weakest direction's three when asked for.
#[derive(Clone, Copy, Debug)]
struct Layout {
    directions: usize,
    weakest: bool,
}

impl Layout {
    fn of(sweep: &Sweep) -> Layout {
        Layout {
            directions: sweep.directions_deg.len(),
            weakest: sweep.weakest,
        }
    }

    fn metrics(self) -> usize {
        self.directions
            + 4
            + if self.weakest {
                WEAKEST_COLUMNS.len()
            } else {
                0
            }
    }
}

/// The Arrow type of an input column: Float64, Utf8 for a name, Boolean for a flag.
fn input_type(kind: Kind) -> DataType {
    match kind {
        Kind::Number => DataType::Float64,
        Kind::Text(_) => DataType::Utf8,
        Kind::Bool => DataType::Boolean,
    }
}

/// The Arrow schema of a sweep's parts.
pub(super) fn schema(sweep: &Sweep) -> Arc<Schema> {
    let cols = columns(sweep);
    let kinds = sweep.input_kinds();
    let fields: Vec<Field> = cols
        .iter()
        .enumerate()
        .map(|(i, name)| match name.as_str() {
            "design_id" => Field::new(name, DataType::UInt64, false),
            "status" => Field::new(name, DataType::Utf8, false),
            "error" => Field::new(name, DataType::Utf8, true),
            _ if i <= kinds.len() => Field::new(name, input_type(kinds[i - 1]), false),
            _ => Field::new(name, DataType::Float64, true),
        })
        .collect();
    Arc::new(Schema::new(fields))
}

/// The builder of an input column, of its type.
enum InputBuilder {
    Number(Float64Builder),
    Text(StringBuilder),
    Bool(BooleanBuilder),
}

impl InputBuilder {
    fn of(kind: Kind) -> InputBuilder {
        match kind {
            Kind::Number => InputBuilder::Number(Float64Builder::new()),
            Kind::Text(_) => InputBuilder::Text(StringBuilder::new()),
            Kind::Bool => InputBuilder::Bool(BooleanBuilder::new()),
        }
    }

    /// Append `x` (a value of another type than the column's is a null: never, for a validated
    /// sweep).
    fn append(&mut self, x: &Input) {
        match (self, x) {
            (InputBuilder::Number(b), Input::Number(x)) => b.append_value(*x),
            (InputBuilder::Text(b), Input::Text(t)) => b.append_value(t),
            (InputBuilder::Bool(b), Input::Bool(v)) => b.append_value(*v),
            (InputBuilder::Number(b), _) => b.append_null(),
            (InputBuilder::Text(b), _) => b.append_null(),
            (InputBuilder::Bool(b), _) => b.append_null(),
        }
    }

    fn finish(&mut self) -> ArrayRef {
        match self {
            InputBuilder::Number(b) => Arc::new(b.finish()),
            InputBuilder::Text(b) => Arc::new(b.finish()),
            InputBuilder::Bool(b) => Arc::new(b.finish()),
        }
    }
}

/// Each row's numbers after the inputs: r_min, r_max, Q_grasp, F_h per direction, Q_hold, and
/// the weakest direction (W in degrees, F_h, Q_hold) when the layout has it.
fn metric_values(r: &DesignResult, layout: Layout) -> Vec<Option<f64>> {
    let mut v = Vec::with_capacity(layout.metrics());
    match &r.metrics {
        Some(m) => {
            v.extend([m.r_min_mm, m.r_max_mm, Some(m.q_grasp)]);
            v.extend((0..layout.directions).map(|i| m.f_h_refined_n.get(i).copied()));
            v.push(m.q_hold);
            if layout.weakest {
                let w = m.weakest.as_ref();
                v.extend([
                    w.map(|w| w.angle_deg),
                    w.map(|w| w.f_h_refined_n),
                    w.map(|w| w.q_hold),
                ]);
            }
        }
        None => v.resize(layout.metrics(), None),
    }
    v
}

/// A chunk of results as one record batch.
fn batch(
    schema: &Arc<Schema>,
    rows: &[DesignResult],
    layout: Layout,
    kinds: &[Kind],
) -> RecordBatch {
    let mut ids = UInt64Builder::with_capacity(rows.len());
    let mut inputs: Vec<InputBuilder> = kinds.iter().map(|k| InputBuilder::of(*k)).collect();
    let mut numbers: Vec<Float64Builder> = (0..layout.metrics())
        .map(|_| Float64Builder::with_capacity(rows.len()))
        .collect();
    let mut status = StringBuilder::new();
    let mut error = StringBuilder::new();
    for r in rows {
        ids.append_value(r.design_id);
        for (b, x) in inputs.iter_mut().zip(&r.inputs) {
            b.append(x);
        }
        for (b, x) in numbers.iter_mut().zip(metric_values(r, layout)) {
            b.append_option(x);
        }
        status.append_value(r.status.as_str());
        error.append_option(r.error.as_deref());
    }
    let mut cols: Vec<ArrayRef> = vec![Arc::new(ids.finish())];
    cols.extend(inputs.iter_mut().map(InputBuilder::finish));
    cols.extend(numbers.iter_mut().map(|b| Arc::new(b.finish()) as ArrayRef));
    cols.push(Arc::new(status.finish()));
    cols.push(Arc::new(error.finish()));
    RecordBatch::try_new(schema.clone(), cols).expect("the columns match the schema")
}

/// One CSV record of a result: empty fields for missing numbers.
fn csv_record(r: &DesignResult, layout: Layout) -> Vec<String> {
    let num = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:?}"));
    let mut rec = vec![r.design_id.to_string()];
    rec.extend(r.inputs.iter().map(Input::to_string));
    rec.extend(metric_values(r, layout).into_iter().map(num));
    rec.push(r.status.as_str().to_string());
    rec.push(r.error.clone().unwrap_or_default());
    rec
}

/// The temporary name of a file being written: `.<name>.tmp-<pid>` beside it.
fn temporary(path: &Path) -> PathBuf {
    path.with_file_name(format!("{}{}", temporary_prefix(path), std::process::id()))
}

/// The name of every temporary file of `path`, any process's, up to the pid: `.<name>.tmp-`.
pub(super) fn temporary_prefix(path: &Path) -> String {
    let name = path
        .file_name()
        .map_or("part".into(), |n| n.to_string_lossy());
    format!(".{name}.tmp-")
}

pub(super) fn output_error(path: &Path, e: impl std::fmt::Display) -> SweepError {
    SweepError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// A chunk of a part, encoded: its record batch (one row group) and its CSV rows.
pub(super) struct Chunk {
    /// The rows, one row group of the part.
    pub(super) batch: RecordBatch,
    /// The CSV rows (when the part has CSV), as text.
    pub(super) csv: Option<Vec<u8>>,
}

/// A part being written.
pub(super) struct PartWriter {
    parquet: ArrowWriter<File>,
    csv: Option<BufWriter<File>>,
    schema: Arc<Schema>,
    layout: Layout,
    kinds: Vec<Kind>,
    /// (temporary, final) names.
    files: Vec<(PathBuf, PathBuf)>,
}

impl PartWriter {
    /// Start `path` (and `csv`, when given) for `sweep`, with `metadata` besides the sweep's.
    pub(super) fn create(
        sweep: &Sweep,
        path: &Path,
        csv: Option<&Path>,
        metadata: Vec<(String, String)>,
    ) -> Result<PartWriter, SweepError> {
        let schema = schema(sweep);
        let mut kv = vec![
            KeyValue::new(
                "handrig.version".into(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
            KeyValue::new("handrig.sweep_file".into(), sweep.file.clone()),
            KeyValue::new("handrig.sweep_toml".into(), sweep.text.clone()),
            KeyValue::new(SHA_KEY.into(), sweep.sha256.clone()),
            KeyValue::new("handrig.base_toml".into(), sweep.base.text.clone()),
        ];
        kv.extend(metadata.into_iter().map(|(k, v)| KeyValue::new(k, v)));
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_key_value_metadata(Some(kv))
            .set_created_by(format!("handrig {}", env!("CARGO_PKG_VERSION")))
            .build();
        let tmp = temporary(path);
        let file = File::create(&tmp).map_err(|e| output_error(&tmp, e))?;
        let parquet = ArrowWriter::try_new(file, schema.clone(), Some(props))
            .map_err(|e| output_error(&tmp, e))?;
        let mut files = vec![(tmp, path.to_path_buf())];
        let csv = match csv {
            Some(c) => {
                let tmp = temporary(c);
                let mut w = BufWriter::new(File::create(&tmp).map_err(|e| output_error(&tmp, e))?);
                let header = csv_text([columns(sweep)]).map_err(|e| output_error(&tmp, e))?;
                w.write_all(&header).map_err(|e| output_error(&tmp, e))?;
                files.push((tmp, c.to_path_buf()));
                Some(w)
            }
            None => None,
        };
        Ok(PartWriter {
            parquet,
            csv,
            schema,
            layout: Layout::of(sweep),
            kinds: sweep.input_kinds(),
            files,
        })
    }

    /// A chunk of results encoded as the part writes them.
    pub(super) fn encode(&self, rows: &[DesignResult]) -> Result<Chunk, SweepError> {
        let batch = batch(&self.schema, rows, self.layout, &self.kinds);
        let csv = match &self.csv {
            Some(_) => Some(
                csv_text(rows.iter().map(|r| csv_record(r, self.layout)))
                    .map_err(|e| output_error(&self.files[1].0, e))?,
            ),
            None => None,
        };
        Ok(Chunk { batch, csv })
    }

    /// Write a chunk as one row group (and its CSV rows).
    pub(super) fn write(&mut self, chunk: &Chunk) -> Result<(), SweepError> {
        if chunk.batch.num_rows() == 0 {
            return Ok(());
        }
        let tmp = &self.files[0].0;
        self.parquet
            .write(&chunk.batch)
            .map_err(|e| output_error(tmp, e))?;
        self.parquet.flush().map_err(|e| output_error(tmp, e))?;
        if let (Some(w), Some(text)) = (&mut self.csv, &chunk.csv) {
            let tmp = &self.files[1].0;
            w.write_all(text).map_err(|e| output_error(tmp, e))?;
        }
        Ok(())
    }

    /// Close the files and give them their final names.
    pub(super) fn finish(self) -> Result<(), SweepError> {
        let tmp = &self.files[0].0;
        self.parquet.close().map_err(|e| output_error(tmp, e))?;
        if let Some(mut w) = self.csv {
            w.flush().map_err(|e| output_error(&self.files[1].0, e))?;
        }
        for (tmp, done) in &self.files {
            std::fs::rename(tmp, done).map_err(|e| output_error(done, e))?;
        }
        Ok(())
    }
}

/// The sweep sha256 stored in a finished part's metadata.
pub(super) fn part_sha256(path: &Path) -> Result<Option<String>, SweepError> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let file = File::open(path).map_err(|e| output_error(path, e))?;
    let reader = SerializedFileReader::new(file).map_err(|e| output_error(path, e))?;
    Ok(sweep_sha256(reader.metadata().file_metadata()))
}

/// The sweep sha256 in a Parquet file's key-value metadata (a part's or a checkpoint's).
pub(super) fn sweep_sha256(meta: &parquet::file::metadata::FileMetaData) -> Option<String> {
    meta.key_value_metadata()
        .and_then(|kv| kv.iter().find(|k| k.key == SHA_KEY))
        .and_then(|k| k.value.clone())
}
