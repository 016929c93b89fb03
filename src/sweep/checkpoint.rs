//! The finished chunks of a part still being written, kept beside it until the part is complete,
//! so that `--resume` goes on inside an interrupted part instead of restarting it.
//!
//! Each chunk is its own small Parquet file, `.<part>.chunks/chunk-<first>-<count>.parquet`
//! (and `.csv`), written under a temporary name and renamed when whole, with the sweep file's
//! sha256 in its metadata. Resuming, a chunk whose file is there, of the same sweep and with
//! the expected design ids, is copied into the part instead of evaluated again: the part comes
//! out byte for byte as an uninterrupted run writes it (the same record batches, one row group
//! per chunk).

use super::output::{output_error, sweep_sha256, temporary_prefix, Chunk, SHA_KEY};
use super::{Sweep, SweepError};
use arrow::array::{Array, StringArray, UInt64Array};
use arrow::datatypes::Schema;
use arrow::record_batch::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The checkpoints of one part.
pub(super) struct Checkpoints {
    dir: PathBuf,
    sha256: String,
    schema: Arc<Schema>,
    csv: bool,
}

impl Checkpoints {
    /// The checkpoints of part `stem` in `out_dir`. Without `resume` any left by an earlier run
    /// are discarded (the part starts afresh), with it they are kept for [`Self::load`]; either
    /// way the temporary files an interrupted run left of this part are removed.
    pub(super) fn open(
        out_dir: &Path,
        stem: &str,
        sweep: &Sweep,
        schema: Arc<Schema>,
        (resume, csv): (bool, bool),
    ) -> Result<Checkpoints, SweepError> {
        let dir = out_dir.join(format!(".{stem}.chunks"));
        if !resume && dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| output_error(&dir, e))?;
        }
        std::fs::create_dir_all(&dir).map_err(|e| output_error(&dir, e))?;
        let stale =
            ["parquet", "csv"].map(|ext| temporary_prefix(Path::new(&format!("{stem}.{ext}"))));
        for entry in std::fs::read_dir(out_dir).map_err(|e| output_error(out_dir, e))? {
            let path = entry.map_err(|e| output_error(out_dir, e))?.path();
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
            if name.is_some_and(|n| stale.iter().any(|s| n.starts_with(s.as_str()))) {
                std::fs::remove_file(&path).map_err(|e| output_error(&path, e))?;
            }
        }
        Ok(Checkpoints {
            dir,
            sha256: sweep.sha256.clone(),
            schema,
            csv,
        })
    }

    fn path(&self, first: u64, count: u64, ext: &str) -> PathBuf {
        self.dir.join(format!("chunk-{first}-{count}.{ext}"))
    }

    /// Keep a finished chunk of `count` designs from the part's `first`-th on.
    pub(super) fn save(&self, first: u64, count: u64, chunk: &Chunk) -> Result<(), SweepError> {
        if let Some(text) = &chunk.csv {
            let path = self.path(first, count, "csv");
            let tmp = path.with_extension("csv.tmp");
            std::fs::write(&tmp, text).map_err(|e| output_error(&tmp, e))?;
            std::fs::rename(&tmp, &path).map_err(|e| output_error(&path, e))?;
        }
        let path = self.path(first, count, "parquet");
        let tmp = path.with_extension("parquet.tmp");
        let file = File::create(&tmp).map_err(|e| output_error(&tmp, e))?;
        let props = WriterProperties::builder()
            .set_key_value_metadata(Some(vec![KeyValue::new(
                SHA_KEY.into(),
                self.sha256.clone(),
            )]))
            .build();
        let mut w = ArrowWriter::try_new(file, self.schema.clone(), Some(props))
            .map_err(|e| output_error(&tmp, e))?;
        w.write(&chunk.batch).map_err(|e| output_error(&tmp, e))?;
        w.close().map_err(|e| output_error(&tmp, e))?;
        std::fs::rename(&tmp, &path).map_err(|e| output_error(&path, e))
    }

    /// The chunk of `count` designs from the part's `first`-th on, whose design ids are
    /// `ids.0..=ids.1`, if an earlier run kept it; an error when the file there is of another
    /// sweep or holds other designs.
    pub(super) fn load(
        &self,
        first: u64,
        count: u64,
        ids: (u64, u64),
    ) -> Result<Option<Chunk>, SweepError> {
        let path = self.path(first, count, "parquet");
        let csv_path = self.path(first, count, "csv");
        if !path.exists() || (self.csv && !csv_path.exists()) {
            return Ok(None);
        }
        let bad = |why: String| SweepError::Output {
            path: path.display().to_string(),
            message: format!(
                "--resume: {why}; remove {} or run without --resume",
                self.dir.display()
            ),
        };
        let file = File::open(&path).map_err(|e| output_error(&path, e))?;
        let builder =
            ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| output_error(&path, e))?;
        let sha = sweep_sha256(builder.metadata().file_metadata());
        if sha.as_deref() != Some(self.sha256.as_str()) {
            return Err(bad(format!(
                "this chunk was written by another sweep file (sha256 {}, this one {})",
                sha.unwrap_or_else(|| "none".into()),
                self.sha256
            )));
        }
        let reader = builder
            .with_batch_size(count.max(1) as usize)
            .build()
            .map_err(|e| output_error(&path, e))?;
        let batches: Vec<RecordBatch> = reader
            .collect::<Result<_, _>>()
            .map_err(|e| output_error(&path, e))?;
        let batch = arrow::compute::concat_batches(&self.schema, &batches)
            .map_err(|e| bad(format!("its columns are not this sweep's ({e})")))?;
        let batch = RecordBatch::try_new(self.schema.clone(), batch.columns().to_vec())
            .map_err(|e| bad(format!("its columns are not this sweep's ({e})")))?;
        let got = design_ids(&batch);
        if batch.num_rows() as u64 != count || got != Some(ids) {
            return Err(bad(format!(
                "it holds {} designs ({got:?}), expected {count} (design ids {ids:?})",
                batch.num_rows()
            )));
        }
        let csv = match self.csv {
            true => Some(std::fs::read(&csv_path).map_err(|e| output_error(&csv_path, e))?),
            false => None,
        };
        Ok(Some(Chunk { batch, csv }))
    }

    /// The part is complete: its checkpoints go.
    pub(super) fn remove(self) -> Result<(), SweepError> {
        std::fs::remove_dir_all(&self.dir).map_err(|e| output_error(&self.dir, e))
    }
}

/// The first and last design ids of a chunk.
fn design_ids(b: &RecordBatch) -> Option<(u64, u64)> {
    let ids = b.column(0).as_any().downcast_ref::<UInt64Array>()?;
    (!ids.is_empty()).then(|| (ids.value(0), ids.value(ids.len() - 1)))
}

/// The status column of a chunk, one entry per design.
pub(super) fn statuses(b: &RecordBatch) -> Vec<String> {
    let i = b.num_columns() - 2;
    b.column(i)
        .as_any()
        .downcast_ref::<StringArray>()
        .map(|s| {
            s.iter()
                .map(|x| x.unwrap_or_default().to_string())
                .collect()
        })
        .unwrap_or_default()
}
