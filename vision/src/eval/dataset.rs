//! Reading the datasets `lava-sim dataset` writes: `labels.csv` (ScoopNet, DepthNet) and
//! COCO `annotations.json` (TargetNet, masks as column-major uncompressed RLE).
//!
//! Owns [`Dataset`], [`DatasetError`] and the RLE decoder [`decode_rle`]. Invariants: a
//! dataset's task is decided by its files (annotations.json: TargetNet; labels.csv with a
//! `primitive` column: ScoopNet; with `fill_depth_m`: DepthNet); every sample names an image
//! under `DIR/images/`; a decoded mask has exactly `width * height` pixels.

use serde::Deserialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A dataset that cannot be read.
#[derive(Debug, Error)]
pub enum DatasetError {
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// Neither labels.csv nor annotations.json.
    #[error("{0} holds neither labels.csv nor annotations.json: not a lava-sim dataset")]
    Unknown(PathBuf),
    /// A value that does not parse.
    #[error("{path} line {line}: {message}")]
    Row {
        /// The file.
        path: PathBuf,
        /// 1-based line (or annotation index).
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// One ScoopNet sample.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassSample {
    /// Image file.
    pub image: PathBuf,
    /// Food kind.
    pub kind: String,
    /// Deep (else wide).
    pub deep: bool,
}

/// One DepthNet sample.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthSample {
    /// Image file.
    pub image: PathBuf,
    /// Food kind.
    pub kind: String,
    /// Measured food level h, m.
    pub h_m: f64,
    /// Configured fill depth (the bin), m.
    pub fill_m: f64,
    /// Part-eaten before its picture (`part_eaten` = 1; absent in older datasets: served).
    pub part_eaten: bool,
}

/// One ground-truth instance.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthInstance {
    /// Category name.
    pub class: String,
    /// width * height mask, row-major.
    pub mask: Vec<bool>,
}

/// One TargetNet sample.
#[derive(Debug, Clone, PartialEq)]
pub struct InstanceSample {
    /// Image file.
    pub image: PathBuf,
    /// Its instances.
    pub instances: Vec<TruthInstance>,
}

/// A dataset.
#[derive(Debug, Clone, PartialEq)]
pub enum Dataset {
    /// Primitive classes.
    ScoopNet(Vec<ClassSample>),
    /// Depths.
    DepthNet(Vec<DepthSample>),
    /// Instances.
    TargetNet(Vec<InstanceSample>),
}

impl Dataset {
    /// Reads the dataset in `dir`.
    pub fn read(dir: &Path) -> Result<Dataset, DatasetError> {
        let coco = dir.join("annotations.json");
        if coco.is_file() {
            return read_coco(dir, &coco);
        }
        let csv = dir.join("labels.csv");
        if csv.is_file() {
            return read_csv(dir, &csv);
        }
        Err(DatasetError::Unknown(dir.to_owned()))
    }

    /// Samples.
    pub fn len(&self) -> usize {
        match self {
            Dataset::ScoopNet(v) => v.len(),
            Dataset::DepthNet(v) => v.len(),
            Dataset::TargetNet(v) => v.len(),
        }
    }

    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

fn read_error(path: &Path, e: impl std::fmt::Display) -> DatasetError {
    DatasetError::Read {
        path: path.to_owned(),
        message: e.to_string(),
    }
}

fn read_csv(dir: &Path, path: &Path) -> Result<Dataset, DatasetError> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| read_error(path, e))?;
    let headers = reader.headers().map_err(|e| read_error(path, e))?.clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let row_err = |line: usize, message: String| DatasetError::Row {
        path: path.to_owned(),
        line,
        message,
    };
    let (Some(file), Some(kind)) = (col("file"), col("kind")) else {
        return Err(row_err(1, format!("header {headers:?} lacks file,kind")));
    };
    let primitive = col("primitive");
    let depth = col("depth_h_m").zip(col("fill_depth_m"));
    let part_eaten = col("part_eaten");
    let mut classes = Vec::new();
    let mut depths = Vec::new();
    for (i, rec) in reader.records().enumerate() {
        let line = i + 2;
        let rec = rec.map_err(|e| row_err(line, e.to_string()))?;
        let field = |c: usize| rec.get(c).unwrap_or("");
        let image = dir.join(field(file));
        let kind = field(kind).to_owned();
        if let Some(p) = primitive {
            let deep = match field(p) {
                "deep" => true,
                "wide" => false,
                other => return Err(row_err(line, format!("primitive {other:?}: wide or deep"))),
            };
            classes.push(ClassSample { image, kind, deep });
        } else if let Some((h, f)) = depth {
            let num = |c: usize, name: &str| {
                field(c)
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| row_err(line, format!("{name} {:?} is not a number", field(c))))
            };
            depths.push(DepthSample {
                image,
                kind,
                h_m: num(h, "depth_h_m")?,
                fill_m: num(f, "fill_depth_m")?,
                part_eaten: match part_eaten.map(field) {
                    None | Some("0") => false,
                    Some("1") => true,
                    Some(other) => {
                        return Err(row_err(line, format!("part_eaten {other:?}: 0 or 1")))
                    }
                },
            });
        } else {
            return Err(row_err(
                1,
                format!("header {headers:?}: no primitive or depth columns"),
            ));
        }
    }
    Ok(if primitive.is_some() {
        Dataset::ScoopNet(classes)
    } else {
        Dataset::DepthNet(depths)
    })
}

#[derive(Deserialize)]
struct CocoDoc {
    images: Vec<CocoImage>,
    annotations: Vec<CocoAnnotation>,
    categories: Vec<CocoCategory>,
}

#[derive(Deserialize)]
struct CocoImage {
    id: u64,
    file_name: String,
    width: usize,
    height: usize,
}

#[derive(Deserialize)]
struct CocoAnnotation {
    image_id: u64,
    category_id: u64,
    segmentation: CocoRle,
}

#[derive(Deserialize)]
struct CocoRle {
    counts: Vec<u64>,
    size: [usize; 2],
}

#[derive(Deserialize)]
struct CocoCategory {
    id: u64,
    name: String,
}

fn read_coco(dir: &Path, path: &Path) -> Result<Dataset, DatasetError> {
    let text = std::fs::read_to_string(path).map_err(|e| read_error(path, e))?;
    let doc: CocoDoc = serde_json::from_str(&text).map_err(|e| read_error(path, e))?;
    let mut samples: Vec<InstanceSample> = Vec::with_capacity(doc.images.len());
    let mut index = std::collections::HashMap::new();
    for img in &doc.images {
        index.insert(img.id, (samples.len(), img.width, img.height));
        samples.push(InstanceSample {
            image: dir.join(&img.file_name),
            instances: Vec::new(),
        });
    }
    for (i, a) in doc.annotations.iter().enumerate() {
        let bad = |message: String| DatasetError::Row {
            path: path.to_owned(),
            line: i,
            message,
        };
        let &(slot, w, h) = index
            .get(&a.image_id)
            .ok_or_else(|| bad(format!("annotation {i}: no image {}", a.image_id)))?;
        let class = doc
            .categories
            .iter()
            .find(|c| c.id == a.category_id)
            .map(|c| c.name.clone())
            .ok_or_else(|| bad(format!("annotation {i}: no category {}", a.category_id)))?;
        if a.segmentation.size != [h, w] {
            return Err(bad(format!(
                "annotation {i}: mask size {:?}, image {w}x{h}",
                a.segmentation.size
            )));
        }
        let mask = decode_rle(&a.segmentation.counts, w, h)
            .ok_or_else(|| bad(format!("annotation {i}: run lengths do not cover {w}x{h}")))?;
        if let Some(s) = samples.get_mut(slot) {
            s.instances.push(TruthInstance { class, mask });
        }
    }
    Ok(Dataset::TargetNet(samples))
}

/// Decodes column-major uncompressed RLE (background first) into a row-major mask; `None`
/// unless the runs cover exactly `width * height` pixels.
pub fn decode_rle(counts: &[u64], width: usize, height: usize) -> Option<Vec<bool>> {
    let total = width.checked_mul(height)?;
    let mut mask = vec![false; total];
    let mut at = 0usize;
    let mut on = false;
    for &run in counts {
        let run = usize::try_from(run).ok()?;
        let end = at.checked_add(run)?;
        if end > total {
            return None;
        }
        if on {
            for k in at..end {
                let (x, y) = (k / height, k % height);
                if let Some(m) = mask.get_mut(y * width + x) {
                    *m = true;
                }
            }
        }
        at = end;
        on = !on;
    }
    (at == total).then_some(mask)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rle_is_column_major_and_starts_with_background() {
        // 3 wide, 2 high; pixels (x=1, y=0) and (x=1, y=1) set: column 1 is on.
        let m = decode_rle(&[2, 2, 2], 3, 2).unwrap();
        assert_eq!(m, vec![false, true, false, false, true, false]);
    }

    #[test]
    fn rle_that_does_not_cover_the_image_is_refused() {
        assert!(decode_rle(&[2, 2], 3, 2).is_none());
        assert!(decode_rle(&[2, 2, 9], 3, 2).is_none());
        assert!(decode_rle(&[u64::MAX, 1], 3, 2).is_none());
    }
}
