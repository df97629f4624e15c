//! The telemetry ring: one record per tick from the real-time thread to the telemetry thread,
//! on `heapless::spsc::Queue` (wait-free on both sides, fixed capacity, no allocation after
//! construction, no unsafe code of ours).
//!
//! [`tick_ring`] makes the queue once on the heap and splits it into a [`RingProducer`] (the
//! control loop's) and a [`RingConsumer`] (the drain's). The split halves borrow the queue
//! for `'static`, so the queue is leaked: one ring lives as long as the controller process
//! (one per `lava-controller run`), as a `static` would.
//!
//! Invariants: [`RingProducer::push`] never blocks or allocates; when the ring is full the
//! record is dropped and counted ([`RingStats::dropped`]); records come out in the order they
//! went in. The queue holds `N - 1` records (heapless's `spsc::Queue<T, N>`).

use heapless::spsc::{Consumer, Producer, Queue};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// The controller's ring size: 8191 records, 16 s at 500 Hz.
pub const RING_TICKS: usize = 8192;

/// The real-time side.
pub struct RingProducer<T: 'static, const N: usize> {
    inner: Producer<'static, T, N>,
    dropped: Arc<AtomicU64>,
}

/// The telemetry side.
pub struct RingConsumer<T: 'static, const N: usize> {
    inner: Consumer<'static, T, N>,
}

/// Counters anyone may read.
#[derive(Debug, Clone, Default)]
pub struct RingStats {
    dropped: Arc<AtomicU64>,
}

impl<T: 'static, const N: usize> std::fmt::Debug for RingProducer<T, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RingProducer")
            .field("len", &self.inner.len())
            .field("capacity", &self.inner.capacity())
            .finish()
    }
}

impl<T: 'static, const N: usize> std::fmt::Debug for RingConsumer<T, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RingConsumer")
            .field("len", &self.inner.len())
            .field("capacity", &self.inner.capacity())
            .finish()
    }
}

/// A ring of `N - 1` records.
pub fn tick_ring<T: 'static, const N: usize>() -> (RingProducer<T, N>, RingConsumer<T, N>, RingStats)
{
    let queue: &'static mut Queue<T, N> = Box::leak(Box::new(Queue::new()));
    let (inner, consumer) = queue.split();
    let stats = RingStats::default();
    let producer = RingProducer {
        inner,
        dropped: stats.dropped.clone(),
    };
    (producer, RingConsumer { inner: consumer }, stats)
}

impl<T: 'static, const N: usize> RingProducer<T, N> {
    /// Appends `value`, or drops it (counted) when full. Returns whether it was stored.
    pub fn push(&mut self, value: T) -> bool {
        match self.inner.enqueue(value) {
            Ok(()) => true,
            Err(_) => {
                self.dropped.fetch_add(1, Ordering::Relaxed);
                false
            }
        }
    }
}

impl<T: 'static, const N: usize> RingConsumer<T, N> {
    /// Takes the oldest record, if any.
    pub fn pop(&mut self) -> Option<T> {
        self.inner.dequeue()
    }
}

impl RingStats {
    /// Records dropped because the ring was full.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fifo_order_and_drop_when_full() {
        let (mut tx, mut rx, stats) = tick_ring::<u32, 4>();
        assert!(tx.push(1) && tx.push(2) && tx.push(3));
        assert!(!tx.push(4), "4 slots hold 3 records");
        assert_eq!(stats.dropped(), 1);
        assert_eq!((rx.pop(), rx.pop()), (Some(1), Some(2)));
        assert!(tx.push(5));
        assert_eq!((rx.pop(), rx.pop(), rx.pop()), (Some(3), Some(5), None));
    }

    #[test]
    fn crosses_threads_in_order() {
        let (mut tx, mut rx, _) = tick_ring::<u64, 64>();
        let producer = std::thread::spawn(move || {
            let mut i = 1;
            while i <= 10_000 {
                if tx.push(i) {
                    i += 1;
                }
            }
        });
        let mut expect = 1;
        while expect <= 10_000 {
            if let Some(v) = rx.pop() {
                assert_eq!(v, expect);
                expect += 1;
            }
        }
        producer.join().unwrap();
    }
}
