//! "Stopped changing", not only "stopped arriving": a live camera whose image is the same
//! frame after frame (a frozen driver, a USB camera that repeats its last buffer, a stuck
//! shared-memory publisher) is as lost as one that sends nothing. A real sensor's noise makes
//! two consecutive frames differ in thousands of pixels; [`FreezeWatch`] fingerprints a sparse
//! sample of each frame's bytes and reports the camera frozen once the fingerprint has not
//! changed for the camera-lost bound.
//!
//! Invariants: only live sources are watched (a video or a folder may repeat a picture on
//! purpose); the fingerprint reads one byte in [`STRIDE`] (about 15 000 of a 640x480 RGB
//! frame), so it costs microseconds per frame.

/// One byte in this many is fingerprinted.
pub const STRIDE: usize = 61;

/// Watches whether the image still changes.
#[derive(Debug, Clone, Copy)]
pub struct FreezeWatch {
    last_print: Option<u64>,
    changed_ns: u64,
}

impl FreezeWatch {
    /// A watch started at `now` (ns).
    pub fn new(now: u64) -> FreezeWatch {
        FreezeWatch {
            last_print: None,
            changed_ns: now,
        }
    }

    /// Takes a frame's bytes, received at `now`.
    pub fn observe(&mut self, rgb: &[u8], now: u64) {
        let print = fingerprint(rgb);
        if self.last_print != Some(print) {
            self.last_print = Some(print);
            self.changed_ns = now;
        }
    }

    /// Whether the image has not changed for more than `bound_ns` at `now`.
    pub fn frozen(&self, now: u64, bound_ns: u64) -> bool {
        self.last_print.is_some() && now.saturating_sub(self.changed_ns) > bound_ns
    }
}

/// FNV-1a over every [`STRIDE`]th byte and the length.
fn fingerprint(rgb: &[u8]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64 ^ rgb.len() as u64;
    for b in rgb.iter().step_by(STRIDE) {
        h = (h ^ u64::from(*b)).wrapping_mul(0x100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_image_for_longer_than_the_bound_is_frozen() {
        let img = vec![7u8; 640 * 480 * 3];
        let mut w = FreezeWatch::new(0);
        for t in 0..20u64 {
            w.observe(&img, t * 100_000_000);
        }
        assert!(w.frozen(1_900_000_000, 1_000_000_000));
        assert!(!w.frozen(900_000_000, 1_000_000_000));
    }

    #[test]
    fn a_changing_image_is_not_frozen() {
        let mut img = vec![7u8; 640 * 480 * 3];
        let mut w = FreezeWatch::new(0);
        for t in 0..20u64 {
            // One sampled pixel changes per frame, as sensor noise does (many more).
            if let Some(b) = img.get_mut((t as usize % 100) * STRIDE) {
                *b = b.wrapping_add(1);
            }
            w.observe(&img, t * 100_000_000);
        }
        assert!(!w.frozen(1_950_000_000, 1_000_000_000));
    }

    #[test]
    fn nothing_seen_is_not_frozen() {
        let w = FreezeWatch::new(0);
        assert!(!w.frozen(10_000_000_000, 1_000_000_000));
    }
}
