//! Benchmark: decoding the controller's state package and encoding a servo package, in ns per
//! package with allocations counted, against a plain copy of the same bytes as baseline.
//! Run with `cargo bench -p lava-rtde --bench codec` (or `scripts/bench`).

// A benchmark, not product code: fixed-size buffers sliced by known lengths.
#![allow(clippy::indexing_slicing)]

use lava_rtde::*;
use lava_testkit::bench::{ns_per_iter, write_report, Measurement};
use lava_testkit::{allocations_during, CountingAllocator};
use std::hint::black_box;

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

const ITERS: u64 = 2_000_000;

fn main() -> std::io::Result<()> {
    use FieldType::*;
    // The lava-controller output recipe: 12 fields, 243 payload bytes.
    let state = Recipe::new(
        Some(1),
        vec![
            Double, Vector6d, Vector6d, Vector6d, Int32, Int32, Uint32, Double, Uint32, Uint32,
            Int32, Vector6d,
        ],
    );
    let values: Vec<Value> = state.fields().iter().map(|t| t.zero()).collect();
    let mut wire = [0u8; 512];
    let n = state.encode(&values, &mut wire).unwrap_or(0);
    let servo = Recipe::new(
        Some(2),
        std::iter::once(Int32).chain([Double; 11]).collect(),
    );
    let mut servo_values = [Value::Double(0.1); 12];
    servo_values[0] = Value::Int32(11);
    let mut out = [0u8; 256];
    let mut copy = [0u8; 512];

    let decode = || {
        let Ok(Some(frame)) = split_frame(black_box(&wire[..n]), DEFAULT_MAX_PACKAGE) else {
            return;
        };
        if let Ok(ServerMessage::Data { payload, .. }) =
            ServerMessage::decode(frame.kind, frame.payload, ProtocolVersion::V2)
        {
            for i in 0..12 {
                let _ = black_box(state.read(payload, i));
            }
        }
    };
    let (decode_ns, decode_allocs) = allocations_during(|| ns_per_iter(ITERS, decode));
    let (encode_ns, encode_allocs) = allocations_during(|| {
        ns_per_iter(ITERS, || {
            let _ = black_box(servo.encode(black_box(&servo_values), &mut out));
        })
    });
    let copy_ns = ns_per_iter(ITERS, || {
        copy[..n].copy_from_slice(black_box(&wire[..n]));
        black_box(&copy);
    });
    let servo_len = servo.package_len();
    let report = [
        Measurement::new("decode state package (12 fields)", decode_ns, "ns/pkg")
            .against(copy_ns)
            .note(format!("{n} bytes; baseline: memcpy of the package")),
        Measurement::new(
            "decode state package: allocations",
            decode_allocs as f64,
            "count",
        )
        .note(format!("over {} packages", ITERS + ITERS / 10)),
        Measurement::new("encode servo package (12 fields)", encode_ns, "ns/pkg")
            .against(copy_ns)
            .note(format!(
                "{servo_len} bytes; baseline: memcpy of the state package"
            )),
        Measurement::new(
            "encode servo package: allocations",
            encode_allocs as f64,
            "count",
        )
        .note(format!("over {} packages", ITERS + ITERS / 10)),
    ];
    write_report("codec", &report)?;
    if decode_allocs + encode_allocs != 0 {
        eprintln!("FAIL: the data path allocated");
        std::process::exit(1);
    }
    Ok(())
}
