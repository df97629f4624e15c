//! Decoding a state package and encoding a servo package allocate nothing, counted by a
//! counting global allocator.

// Test code: panicking on a broken expectation is how a test fails.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_rtde::*;
use lava_testkit::{allocations_during, CountingAllocator};

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

fn state_recipe() -> Recipe {
    use FieldType::*;
    Recipe::new(
        Some(1),
        vec![
            Double, Vector6d, Vector6d, Vector6d, Int32, Int32, Uint32, Double, Uint32, Uint32,
            Int32, Vector6d,
        ],
    )
}

#[test]
fn data_packages_decode_and_encode_without_allocating() {
    let recipe = state_recipe();
    let values: Vec<Value> = recipe.fields().iter().map(|t| t.zero()).collect();
    let mut wire = [0u8; 512];
    let n = recipe.encode(&values, &mut wire).unwrap();
    let servo = Recipe::new(
        Some(2),
        std::iter::once(FieldType::Int32)
            .chain([FieldType::Double; 11])
            .collect(),
    );
    let servo_values = [
        Value::Int32(11),
        Value::Double(0.1),
        Value::Double(0.2),
        Value::Double(0.3),
        Value::Double(0.4),
        Value::Double(0.5),
        Value::Double(0.6),
        Value::Double(0.0),
        Value::Double(0.0),
        Value::Double(0.002),
        Value::Double(0.1),
        Value::Double(300.0),
    ];
    let mut out = [0u8; 256];
    let mut rx = StreamBuffer::new(4096, DEFAULT_MAX_PACKAGE);

    let (sum, allocs) = allocations_during(|| {
        let mut sum = 0.0;
        for _ in 0..10_000 {
            rx.spare()[..n].copy_from_slice(&wire[..n]);
            rx.commit(n);
            let frame = rx.peek().unwrap().unwrap();
            let len = frame.len;
            let ServerMessage::Data { payload, .. } =
                ServerMessage::decode(frame.kind, frame.payload, ProtocolVersion::V2).unwrap()
            else {
                panic!("not data");
            };
            for i in 0..recipe.fields().len() {
                if let Value::Double(x) = recipe.read(payload, i).unwrap() {
                    sum += x;
                }
            }
            rx.consume(len);
            sum += servo.encode(&servo_values, &mut out).unwrap() as f64;
        }
        sum
    });
    assert!(sum > 0.0);
    assert_eq!(
        allocs, 0,
        "the data path allocated {allocs} times in 10 000 packages"
    );
}

#[test]
fn the_counter_sees_allocations() {
    let (_v, allocs) = allocations_during(|| vec![1u8; 100]);
    assert!(allocs >= 1);
}
