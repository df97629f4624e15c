//! Writing a dataset to disk with a progress bar.
//!
//! Owns [`write_dataset`], [`DatasetReport`] and [`DatasetError`]. Invariants: the output
//! directory is created if needed; images are written as they are rendered; label files are
//! written once at the end, so a label file always describes complete images.

use crate::camera::png_io::{write_rgb, PngError};
use crate::dataset::coco::Coco;
use crate::dataset::sample::make;
use crate::dataset::Task;
use crate::scene::SceneError;
use indicatif::{ProgressBar, ProgressStyle};
use lava_config::WorldConfig;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A dataset could not be written.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// A file or directory cannot be written.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// An image cannot be encoded.
    #[error(transparent)]
    Png(#[from] PngError),
    /// A scene cannot be built.
    #[error(transparent)]
    Scene(#[from] SceneError),
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetReport {
    /// Images written.
    pub images: usize,
    /// Instances annotated (TargetNet) or rows written (ScoopNet, DepthNet).
    pub labels: usize,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> DatasetError + '_ {
    move |source| DatasetError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Renders `n` samples of `task` seeded `seed` into `out`; `progress` shows a bar on stderr.
pub fn write_dataset(
    base: &WorldConfig,
    task: Task,
    n: usize,
    seed: u64,
    out: &Path,
    progress: bool,
) -> Result<DatasetReport, DatasetError> {
    let images = out.join("images");
    std::fs::create_dir_all(&images).map_err(io(&images))?;
    let bar = if progress {
        let b = ProgressBar::new(n as u64);
        if let Ok(style) =
            ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {per_sec} eta {eta}")
        {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_prefix(task.name());
        b
    } else {
        ProgressBar::hidden()
    };
    let mut coco = Coco::default();
    let mut rows = Vec::new();
    for i in 0..n {
        let sample = make(base, task, seed, i as u64)?;
        let f = &sample.frame;
        let name = format!("images/{i:06}.png");
        write_rgb(&out.join(&name), f.width, f.height, &f.rgb)?;
        let t = &f.truth;
        match task {
            Task::ScoopNet => rows.push(format!("{name},{},{}", t.kind.name(), t.primitive.name())),
            Task::DepthNet => rows.push(format!(
                "{name},{},{:.4},{:.3},{}",
                t.kind.name(),
                t.depth_h,
                sample.fill_depth,
                u8::from(sample.part_eaten)
            )),
            Task::TargetNet => coco.add(&name, f),
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let labels = match task {
        Task::TargetNet => {
            let path = out.join("annotations.json");
            let doc = coco.to_json();
            let count = doc["annotations"].as_array().map_or(0, Vec::len);
            std::fs::write(&path, doc.to_string()).map_err(io(&path))?;
            count
        }
        _ => {
            let path = out.join("labels.csv");
            let header = if task == Task::ScoopNet {
                "file,kind,primitive"
            } else {
                "file,kind,depth_h_m,fill_depth_m,part_eaten"
            };
            let mut file = std::fs::File::create(&path).map_err(io(&path))?;
            writeln!(file, "{header}").map_err(io(&path))?;
            for r in &rows {
                writeln!(file, "{r}").map_err(io(&path))?;
            }
            rows.len()
        }
    };
    Ok(DatasetReport { images: n, labels })
}
