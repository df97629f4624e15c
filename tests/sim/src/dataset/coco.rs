//! COCO instance annotations: images, categories, and one annotation per visible instance
//! with an uncompressed run-length mask.
//!
//! Owns [`Coco`] and [`rle`]. Invariants: image and annotation ids start at 1 and increase;
//! RLE counts alternate background/foreground runs in column-major order starting with
//! background (COCO's convention) and sum to `width * height`.

use crate::camera::{Frame, InstanceClass, InstanceId};
use lava_config::FoodKind;
use serde_json::{json, Value};

/// The categories, in id order (id = index + 1).
pub const CATEGORIES: [&str; 4] = ["bowl", "tofu", "fruit", "jelly"];

/// The category of an instance, if it is annotated.
pub fn category(class: InstanceClass, kind: Option<FoodKind>) -> Option<usize> {
    match (class, kind) {
        (InstanceClass::Bowl, _) => Some(1),
        (InstanceClass::Chunk, Some(FoodKind::Tofu)) => Some(2),
        (InstanceClass::Chunk, Some(FoodKind::Fruit)) => Some(3),
        (InstanceClass::Chunk, Some(FoodKind::Jelly)) => Some(4),
        _ => None,
    }
}

/// Column-major run lengths of the pixels equal to `id`.
pub fn rle(ids: &[InstanceId], width: usize, height: usize, id: InstanceId) -> Vec<u32> {
    let mut counts = Vec::new();
    let mut current = false;
    let mut run = 0u32;
    for x in 0..width {
        for y in 0..height {
            let on = ids[y * width + x] == id;
            if on != current {
                counts.push(run);
                run = 0;
                current = on;
            }
            run += 1;
        }
    }
    counts.push(run);
    counts
}

/// A COCO file being assembled.
#[derive(Debug, Default)]
pub struct Coco {
    images: Vec<Value>,
    annotations: Vec<Value>,
}

impl Coco {
    /// Adds one frame stored as `file`.
    pub fn add(&mut self, file: &str, frame: &Frame) {
        let image_id = self.images.len() + 1;
        self.images.push(json!({
            "id": image_id,
            "file_name": file,
            "width": frame.width,
            "height": frame.height,
        }));
        for inst in &frame.truth.instances {
            let Some(cat) = category(inst.class, inst.kind) else {
                continue;
            };
            let id = self.annotations.len() + 1;
            let counts = rle(&frame.ids, frame.width, frame.height, inst.id);
            self.annotations.push(json!({
                "id": id,
                "image_id": image_id,
                "category_id": cat,
                "segmentation": {"counts": counts, "size": [frame.height, frame.width]},
                "area": inst.area,
                "bbox": inst.bbox,
                "iscrowd": 0,
            }));
        }
    }

    /// The JSON document.
    pub fn to_json(&self) -> Value {
        let categories: Vec<Value> = CATEGORIES
            .iter()
            .enumerate()
            .map(|(i, n)| json!({"id": i + 1, "name": n, "supercategory": "scene"}))
            .collect();
        json!({
            "info": {"description": "LAVA simulated wrist-camera frames (lava-sim dataset)"},
            "images": self.images,
            "annotations": self.annotations,
            "categories": categories,
        })
    }
}
