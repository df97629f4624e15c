//! [`Mask`]: one instance mask over the whole camera frame, kept at the resolution the network
//! produced it (TargetNet: its 320 x 320 input), never upsampled on the decision path.
//!
//! Invariants: `bits.len() == width * height`, row-major from the top left; mask pixel
//! `(i, j)` covers the frame rectangle `[i * sx, (i + 1) * sx) x [j * sy, (j + 1) * sy)` with
//! `sx = 640 / width`, `sy = 480 / height`, so its centre in frame pixels is
//! `((i + 0.5) * sx, (j + 0.5) * sy)`. Upsampling to 640 x 480 (for evaluation and pictures)
//! is nearest-neighbour on those rectangles.

use lava_msg::frame::{FRAME_HEIGHT, FRAME_WIDTH};

/// A binary instance mask covering the whole frame at `width` x `height`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mask {
    width: usize,
    height: usize,
    bits: Vec<bool>,
}

impl Mask {
    /// A mask from row-major bits; `None` when the sizes disagree or a side is 0.
    pub fn new(width: usize, height: usize, bits: Vec<bool>) -> Option<Mask> {
        (width > 0 && height > 0 && bits.len() == width * height).then_some(Mask {
            width,
            height,
            bits,
        })
    }

    /// An empty mask.
    pub fn empty(width: usize, height: usize) -> Mask {
        Mask {
            width: width.max(1),
            height: height.max(1),
            bits: vec![false; width.max(1) * height.max(1)],
        }
    }

    /// Mask width, px.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Mask height, px.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The bits, row-major.
    pub fn bits(&self) -> &[bool] {
        &self.bits
    }

    /// Whether mask pixel `(i, j)` is set (false outside).
    pub fn get(&self, i: usize, j: usize) -> bool {
        i < self.width && j < self.height && self.bits[j * self.width + i]
    }

    /// Frame pixels per mask pixel along x and y.
    pub fn scale(&self) -> (f32, f32) {
        (
            FRAME_WIDTH as f32 / self.width as f32,
            FRAME_HEIGHT as f32 / self.height as f32,
        )
    }

    /// Set mask pixels.
    pub fn count(&self) -> usize {
        self.bits.iter().filter(|b| **b).count()
    }

    /// The area in frame pixels (set mask pixels times the frame area of one).
    pub fn frame_area(&self) -> f32 {
        let (sx, sy) = self.scale();
        self.count() as f32 * sx * sy
    }

    /// The centre, in frame pixels, of every set mask pixel.
    pub fn frame_points(&self) -> impl Iterator<Item = [f32; 2]> + '_ {
        let (sx, sy) = self.scale();
        self.bits
            .iter()
            .enumerate()
            .filter(|(_, b)| **b)
            .map(move |(k, _)| {
                let (i, j) = (k % self.width, k / self.width);
                [(i as f32 + 0.5) * sx, (j as f32 + 0.5) * sy]
            })
    }

    /// The centre, in frame pixels, of every set mask pixel with an unset 4-neighbour or on
    /// the mask's edge (the outline).
    pub fn outline_points(&self) -> impl Iterator<Item = [f32; 2]> + '_ {
        let (sx, sy) = self.scale();
        (0..self.height).flat_map(move |j| {
            (0..self.width).filter_map(move |i| {
                let inner = self.get(i, j)
                    && i > 0
                    && j > 0
                    && self.get(i - 1, j)
                    && self.get(i + 1, j)
                    && self.get(i, j - 1)
                    && self.get(i, j + 1);
                (self.get(i, j) && !inner).then_some([(i as f32 + 0.5) * sx, (j as f32 + 0.5) * sy])
            })
        })
    }

    /// The mask at 640 x 480, nearest neighbour (for evaluation and pictures).
    pub fn to_frame(&self) -> Vec<bool> {
        let mut out = vec![false; FRAME_WIDTH * FRAME_HEIGHT];
        for (y, row) in out.chunks_exact_mut(FRAME_WIDTH).enumerate() {
            let j = y * self.height / FRAME_HEIGHT;
            for (x, px) in row.iter_mut().enumerate() {
                *px = self.get(x * self.width / FRAME_WIDTH, j);
            }
        }
        out
    }

    /// A mask of this one's resolution from a 640 x 480 frame mask: a mask pixel is set when
    /// at least half of the frame pixels it covers are (for ground truth and tests).
    pub fn from_frame(frame: &[bool], width: usize, height: usize) -> Option<Mask> {
        if frame.len() != FRAME_WIDTH * FRAME_HEIGHT || width == 0 || height == 0 {
            return None;
        }
        let mut counts = vec![(0u32, 0u32); width * height];
        for (y, row) in frame.chunks_exact(FRAME_WIDTH).enumerate() {
            let j = y * height / FRAME_HEIGHT;
            for (x, px) in row.iter().enumerate() {
                let c = &mut counts[j * width + x * width / FRAME_WIDTH];
                c.0 += u32::from(*px);
                c.1 += 1;
            }
        }
        let bits = counts
            .iter()
            .map(|(on, all)| 2 * on >= *all && *on > 0)
            .collect();
        Mask::new(width, height, bits)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_maps_to_the_frame_and_back() {
        let mut frame = vec![false; FRAME_WIDTH * FRAME_HEIGHT];
        for y in 100..200 {
            for x in 300..400 {
                frame[y * FRAME_WIDTH + x] = true;
            }
        }
        let m = Mask::from_frame(&frame, 320, 320).unwrap();
        assert!(
            (m.frame_area() - 10_000.0).abs() < 400.0,
            "{}",
            m.frame_area()
        );
        let back = m.to_frame();
        let diff = back.iter().zip(&frame).filter(|(a, b)| a != b).count();
        assert!(diff < 600, "{diff}");
        let (sx, sy): (f32, f32) = m
            .frame_points()
            .fold((0.0, 0.0), |s, p| (s.0 + p[0], s.1 + p[1]));
        let n = m.count() as f32;
        assert!((sx / n - 350.0).abs() < 1.5 && (sy / n - 150.0).abs() < 1.5);
        assert!(m.outline_points().count() < m.count());
    }

    #[test]
    fn sizes_must_agree() {
        assert!(Mask::new(2, 2, vec![true; 3]).is_none());
        assert!(Mask::new(0, 2, vec![]).is_none());
        assert!(!Mask::empty(4, 4).get(9, 9));
    }
}
