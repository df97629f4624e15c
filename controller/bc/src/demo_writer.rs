//! Streaming one demonstration to disk (used by `record-demo` and the generator).
//!
//! Owns [`DemoWriter`]. Invariants:
//! * samples go to a hidden `.NAME.partial` file; the real CSV appears (by
//!   rename) and its manifest entry is appended (atomic manifest rewrite) only
//!   in [`DemoWriter::finish`], after every sample passed the same checks the
//!   reader applies — so nothing visible is written on error;
//! * a writer that is dropped unfinished, or whose sample was refused,
//!   removes its partial file.

use crate::atomic_file::partial_path;
use crate::demo_error::DemoError;
use crate::demo_reader::{CSV_HEADER, MIN_SAMPLES};
use crate::manifest::{DemoMetadata, Manifest, ManifestEntry};
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes `t,q0..q5` rows and, on [`finish`](Self::finish), the manifest entry.
#[derive(Debug)]
pub struct DemoWriter {
    manifest: PathBuf,
    relative: PathBuf,
    target: PathBuf,
    partial: PathBuf,
    meta: DemoMetadata,
    out: Option<BufWriter<File>>,
    last_t: Option<f64>,
    samples: usize,
    failed_at: Option<usize>,
}

impl DemoWriter {
    /// Start `file_name` (relative to the manifest directory) for `meta`.
    pub fn create(
        manifest: &Path,
        file_name: &Path,
        meta: DemoMetadata,
    ) -> Result<Self, DemoError> {
        let dir = manifest.parent().unwrap_or_else(|| Path::new("."));
        let target = dir.join(file_name);
        let partial = partial_path(&target);
        let io = |source| DemoError::Io {
            file: partial.clone(),
            source,
        };
        if let Some(parent) = partial.parent() {
            fs::create_dir_all(parent).map_err(io)?;
        }
        let mut out = BufWriter::new(File::create(&partial).map_err(io)?);
        writeln!(out, "{CSV_HEADER}").map_err(io)?;
        Ok(Self {
            manifest: manifest.to_path_buf(),
            relative: file_name.to_path_buf(),
            target,
            partial,
            meta,
            out: Some(out),
            last_t: None,
            samples: 0,
            failed_at: None,
        })
    }

    /// Line the next sample will occupy (1-based; the header is line 1).
    fn next_line(&self) -> usize {
        self.samples + 2
    }

    /// Append one sample; refuses non-finite values and non-increasing time.
    pub fn push(&mut self, t: f64, q: &[f64; 6]) -> Result<(), DemoError> {
        if let Some(line) = self.failed_at {
            return Err(DemoError::WriterPoisoned {
                file: self.target.clone(),
                line,
            });
        }
        let line = self.next_line();
        let result = self.check_and_write(t, q, line);
        if result.is_err() {
            self.failed_at = Some(line);
            self.discard();
        }
        result
    }

    fn check_and_write(&mut self, t: f64, q: &[f64; 6], line: usize) -> Result<(), DemoError> {
        let file = self.target.clone();
        for (c, &v) in std::iter::once(&t).chain(q.iter()).enumerate() {
            if !v.is_finite() {
                return Err(DemoError::NonFinite {
                    file,
                    line,
                    column: c + 1,
                    value: v,
                });
            }
        }
        if let Some(previous) = self.last_t {
            if t <= previous {
                return Err(DemoError::TimeNotIncreasing {
                    file,
                    line,
                    t,
                    previous,
                });
            }
        }
        let Some(out) = self.out.as_mut() else {
            return Err(DemoError::WriterPoisoned { file, line });
        };
        let [a, b, c, d, e, f] = q;
        writeln!(out, "{t},{a},{b},{c},{d},{e},{f}").map_err(|source| DemoError::Io {
            file: self.partial.clone(),
            source,
        })?;
        self.last_t = Some(t);
        self.samples += 1;
        Ok(())
    }

    /// Number of samples accepted so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Close the CSV, move it into place and append its manifest entry.
    pub fn finish(mut self) -> Result<ManifestEntry, DemoError> {
        if let Some(line) = self.failed_at {
            return Err(DemoError::WriterPoisoned {
                file: self.target.clone(),
                line,
            });
        }
        if self.samples < MIN_SAMPLES {
            let err = DemoError::TooFewSamples {
                file: self.target.clone(),
                found: self.samples,
                min: MIN_SAMPLES,
            };
            self.discard();
            return Err(err);
        }
        let io = |file: &Path| {
            let file = file.to_path_buf();
            move |source| DemoError::Io { file, source }
        };
        let result = (|| {
            if let Some(mut out) = self.out.take() {
                out.flush().map_err(io(&self.partial))?;
                out.get_ref().sync_all().map_err(io(&self.partial))?;
            }
            let mut manifest = Manifest::load_or_default(&self.manifest)?;
            let entry = ManifestEntry {
                file: self.relative.clone(),
                meta: self.meta.clone(),
            };
            manifest.demos.retain(|e| e.file != entry.file);
            manifest.demos.push(entry.clone());
            fs::rename(&self.partial, &self.target).map_err(io(&self.target))?;
            if let Err(e) = manifest.save(&self.manifest) {
                let _ = fs::remove_file(&self.target);
                return Err(e);
            }
            Ok(entry)
        })();
        if result.is_err() {
            self.discard();
        }
        result
    }

    /// Drop the partial file (best effort).
    fn discard(&mut self) {
        self.out = None;
        let _ = fs::remove_file(&self.partial);
    }
}

impl Drop for DemoWriter {
    fn drop(&mut self) {
        if self.out.is_some() {
            self.discard();
        }
    }
}
