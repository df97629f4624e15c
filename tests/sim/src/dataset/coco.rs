//! COCO instance annotations: images, categories, and one annotation per visible instance
//! with an uncompressed run-length mask.
//!
//! Owns [`Coco`], [`rle`] and [`rle_of`]. Invariants: image and annotation ids start at 1 and
//! increase; RLE counts alternate background/foreground runs in column-major order starting
//! with background (COCO's convention) and sum to `width * height`; a frame has at most one
//! `jelly` annotation, the whole visible jelly region (every jelly cube's pixels merged, its
//! `area` and `bbox` those of the union), written after the bowl and the chunks.

use crate::camera::{Frame, Instance, InstanceClass, InstanceId};
use lava_config::FoodKind;
use serde_json::{json, Value};

/// The categories, in id order (id = index + 1).
pub const CATEGORIES: [&str; 4] = ["bowl", "tofu", "fruit", "jelly"];

/// The category id of jelly (one region per frame, not one per cube).
pub const JELLY: usize = 4;

/// The category of an instance, if it is annotated.
pub fn category(class: InstanceClass, kind: Option<FoodKind>) -> Option<usize> {
    match (class, kind) {
        (InstanceClass::Bowl, _) => Some(1),
        (InstanceClass::Chunk, Some(FoodKind::Tofu)) => Some(2),
        (InstanceClass::Chunk, Some(FoodKind::Fruit)) => Some(3),
        (InstanceClass::Chunk, Some(FoodKind::Jelly)) => Some(JELLY),
        _ => None,
    }
}

/// Column-major run lengths of the pixels equal to `id`.
pub fn rle(ids: &[InstanceId], width: usize, height: usize, id: InstanceId) -> Vec<u32> {
    rle_of(ids, width, height, |p| p == id)
}

/// Column-major run lengths of the pixels whose id satisfies `on`.
pub fn rle_of(
    ids: &[InstanceId],
    width: usize,
    height: usize,
    on: impl Fn(InstanceId) -> bool,
) -> Vec<u32> {
    let mut counts = Vec::new();
    let mut current = false;
    let mut run = 0u32;
    for x in 0..width {
        for y in 0..height {
            let hit = ids.get(y * width + x).is_some_and(|p| on(*p));
            if hit != current {
                counts.push(run);
                run = 0;
                current = hit;
            }
            run += 1;
        }
    }
    counts.push(run);
    counts
}

/// The union of `x, y, w, h` boxes (None for none).
fn union_bbox(boxes: impl Iterator<Item = [usize; 4]>) -> Option<[usize; 4]> {
    boxes
        .map(|[x, y, w, h]| [x, y, x + w, y + h])
        .reduce(|a, b| {
            [
                a[0].min(b[0]),
                a[1].min(b[1]),
                a[2].max(b[2]),
                a[3].max(b[3]),
            ]
        })
        .map(|[x1, y1, x2, y2]| [x1, y1, x2 - x1, y2 - y1])
}

/// A COCO file being assembled.
#[derive(Debug, Default)]
pub struct Coco {
    images: Vec<Value>,
    annotations: Vec<Value>,
}

impl Coco {
    fn push(
        &mut self,
        image_id: usize,
        size: [usize; 2],
        cat: usize,
        region: (Vec<u32>, usize, [usize; 4]),
    ) {
        let (counts, area, bbox) = region;
        let id = self.annotations.len() + 1;
        self.annotations.push(json!({
            "id": id,
            "image_id": image_id,
            "category_id": cat,
            "segmentation": {"counts": counts, "size": size},
            "area": area,
            "bbox": bbox,
            "iscrowd": 0,
        }));
    }

    /// Adds one frame stored as `file`.
    pub fn add(&mut self, file: &str, frame: &Frame) {
        let image_id = self.images.len() + 1;
        self.images.push(json!({
            "id": image_id,
            "file_name": file,
            "width": frame.width,
            "height": frame.height,
        }));
        let (w, h) = (frame.width, frame.height);
        let mut jelly: Vec<&Instance> = Vec::new();
        for inst in &frame.truth.instances {
            match category(inst.class, inst.kind) {
                Some(JELLY) => jelly.push(inst),
                Some(cat) => {
                    let counts = rle(&frame.ids, w, h, inst.id);
                    self.push(image_id, [h, w], cat, (counts, inst.area, inst.bbox));
                }
                None => {}
            }
        }
        if let Some(bbox) = union_bbox(jelly.iter().map(|i| i.bbox)) {
            let ids: Vec<InstanceId> = jelly.iter().map(|i| i.id).collect();
            let counts = rle_of(&frame.ids, w, h, |p| ids.contains(&p));
            let area = jelly.iter().map(|i| i.area).sum();
            self.push(image_id, [h, w], JELLY, (counts, area, bbox));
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
            "info": {"description": "LAVA simulated wrist-camera frames (lava-sim dataset); jelly is one region per frame"},
            "images": self.images,
            "annotations": self.annotations,
            "categories": categories,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rle_of_merges_ids() {
        // 2 wide, 2 high, ids column-major (0,0)=1 (0,1)=2 (1,0)=3 (1,1)=1.
        let ids = [1, 3, 2, 1];
        assert_eq!(rle_of(&ids, 2, 2, |p| p == 1 || p == 2), vec![0, 2, 1, 1]);
        assert_eq!(rle(&ids, 2, 2, 3), vec![2, 1, 1]);
    }

    #[test]
    fn jelly_cubes_become_one_region() {
        use crate::camera::GroundTruth;
        use lava_config::PrimitiveClass;
        let (w, h) = (4, 3);
        // Row-major ids: the bowl (1) on the left column, two jelly cubes (4, 5), a tofu (6).
        let ids = vec![1, 4, 4, 0, 1, 0, 5, 6, 1, 0, 5, 6];
        let inst = |id, class, kind, area, bbox| Instance {
            id,
            class,
            kind,
            area,
            bbox,
        };
        let frame = Frame {
            width: w,
            height: h,
            rgb: vec![0; 3 * w * h],
            ids,
            truth: GroundTruth {
                kind: FoodKind::Jelly,
                primitive: PrimitiveClass::Wide,
                depth_h: 0.02,
                instances: vec![
                    inst(1, InstanceClass::Bowl, None, 3, [0, 0, 1, 3]),
                    inst(
                        4,
                        InstanceClass::Chunk,
                        Some(FoodKind::Jelly),
                        2,
                        [1, 0, 2, 1],
                    ),
                    inst(
                        5,
                        InstanceClass::Chunk,
                        Some(FoodKind::Jelly),
                        2,
                        [2, 1, 1, 2],
                    ),
                    inst(
                        6,
                        InstanceClass::Chunk,
                        Some(FoodKind::Tofu),
                        2,
                        [3, 1, 1, 2],
                    ),
                ],
                camera_pose: nalgebra::Isometry3::identity(),
                time: 0.0,
            },
        };
        let mut coco = Coco::default();
        coco.add("a.png", &frame);
        let doc = coco.to_json();
        let anns = doc["annotations"].as_array().unwrap();
        let cats: Vec<u64> = anns
            .iter()
            .map(|a| a["category_id"].as_u64().unwrap())
            .collect();
        assert_eq!(cats, vec![1, 2, JELLY as u64]);
        let jelly = &anns[2];
        assert_eq!(jelly["area"], 4);
        assert_eq!(jelly["bbox"], json!([1, 0, 2, 3]));
        // Column-major: column 0 off, column 1 (4, 0, 0) on 1, column 2 (4, 5, 5) on 3.
        assert_eq!(jelly["segmentation"]["counts"], json!([3, 1, 2, 3, 3]));
        assert_eq!(jelly["segmentation"]["size"], json!([3, 4]));
    }

    #[test]
    fn bbox_union() {
        assert_eq!(
            union_bbox([[1, 2, 3, 4], [0, 5, 2, 2]].into_iter()),
            Some([0, 2, 4, 5])
        );
        assert_eq!(union_bbox(std::iter::empty()), None);
    }
}
