//! [`TickRing`]: a fixed-capacity single-producer single-consumer ring that carries one
//! record per tick from the real-time thread to the telemetry thread, wait-free on both sides.
//!
//! Invariants: slots are allocated once at construction; `push` never blocks or allocates and
//! drops the record (counting it) when the ring is full; the producer writes only slots the
//! consumer has released and publishes them with a Release store of `head`; the consumer
//! reads only slots published to it (Acquire load of `head`) and releases them with a Release
//! store of `tail`. Only one producer thread and one consumer thread may use a ring.

use std::cell::UnsafeCell;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

/// The ring.
#[derive(Debug)]
pub struct TickRing<T: Copy> {
    slots: Box<[UnsafeCell<T>]>,
    head: AtomicUsize,
    tail: AtomicUsize,
    dropped: AtomicU64,
}

// SAFETY: slot access follows the producer/consumer protocol of the module docs, so a slot is
// never accessed by both threads at once; `T: Copy + Send` holds no references to share.
unsafe impl<T: Copy + Send> Sync for TickRing<T> {}

impl<T: Copy> TickRing<T> {
    /// A ring of `capacity` slots (at least 2), each set to `fill`.
    pub fn new(capacity: usize, fill: T) -> Self {
        let slots = (0..capacity.max(2))
            .map(|_| UnsafeCell::new(fill))
            .collect();
        TickRing {
            slots,
            head: AtomicUsize::new(0),
            tail: AtomicUsize::new(0),
            dropped: AtomicU64::new(0),
        }
    }

    /// Records dropped because the ring was full.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }

    /// Producer: appends `value`, or drops it when full. Returns whether it was stored.
    pub fn push(&self, value: T) -> bool {
        let n = self.slots.len();
        let head = self.head.load(Ordering::Relaxed);
        let next = (head + 1) % n;
        if next == self.tail.load(Ordering::Acquire) {
            self.dropped.fetch_add(1, Ordering::Relaxed);
            return false;
        }
        if let Some(slot) = self.slots.get(head) {
            // SAFETY: `head` is not yet published, and the consumer has released it (it is
            // not `tail`..`head`), so only the producer touches this slot now.
            unsafe { *slot.get() = value };
        }
        self.head.store(next, Ordering::Release);
        true
    }

    /// Consumer: takes the oldest record, if any.
    pub fn pop(&self) -> Option<T> {
        let n = self.slots.len();
        let tail = self.tail.load(Ordering::Relaxed);
        if tail == self.head.load(Ordering::Acquire) {
            return None;
        }
        // SAFETY: `tail` != `head` (Acquire): the producer published this slot and will not
        // touch it until `tail` moves past it.
        let value = self.slots.get(tail).map(|slot| unsafe { *slot.get() });
        self.tail.store((tail + 1) % n, Ordering::Release);
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fifo_order_and_drop_when_full() {
        let ring = TickRing::new(4, 0u32);
        assert!(ring.push(1) && ring.push(2) && ring.push(3));
        assert!(!ring.push(4));
        assert_eq!(ring.dropped(), 1);
        assert_eq!((ring.pop(), ring.pop()), (Some(1), Some(2)));
        assert!(ring.push(5));
        assert_eq!(
            (ring.pop(), ring.pop(), ring.pop()),
            (Some(3), Some(5), None)
        );
    }

    #[test]
    fn crosses_threads_in_order() {
        let ring = std::sync::Arc::new(TickRing::new(64, 0u64));
        let r = ring.clone();
        let producer = std::thread::spawn(move || {
            let mut i = 1;
            while i <= 10_000 {
                if r.push(i) {
                    i += 1;
                }
            }
        });
        let mut expect = 1;
        while expect <= 10_000 {
            if let Some(v) = ring.pop() {
                assert_eq!(v, expect);
                expect += 1;
            }
        }
        producer.join().unwrap();
    }
}
