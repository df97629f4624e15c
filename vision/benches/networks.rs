//! `cargo bench -p lava-vision --bench networks`: per-network latency (OpenCV preprocessing +
//! ONNX Runtime run + decoding, from a decoded 640x480 RGB frame) p50 and p99 on CPU with 1
//! and 2 intra-op threads, against Python onnxruntime + opencv-python doing the same steps on
//! the same models and images in the same command (`benches/vision_python.py` under
//! `$LAVA_PYTHON`, default `python3`; skipped with a message when it cannot run).
//!
//! Images: 8 ScoopNet-dataset frames the simulator renders here (seed 4242). Writes
//! `$LAVA_BENCH_DIR/vision.json` (default `<workspace>/out/bench/vision.json`).

use lava_sim::dataset::{write_dataset, Task};
use lava_testkit::bench::{percentile, write_report, Measurement};
use lava_vision::nets::Networks;
use lava_vision::preprocess::Image;
use lava_vision::runtime::Runtime;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const IMAGES: usize = 8;
const ROUNDS: usize = 6;

fn images(dir: &Path) -> Vec<PathBuf> {
    let cfg = lava_config::WorldConfig::default();
    if let Err(e) = write_dataset(&cfg, Task::ScoopNet, IMAGES, 4242, dir, false) {
        panic!("cannot render the bench images: {e}");
    }
    (0..IMAGES)
        .map(|i| dir.join("images").join(format!("{i:06}.png")))
        .collect()
}

fn stats(mut ms: Vec<f64>) -> (f64, f64) {
    (percentile(&mut ms, 50.0), percentile(&mut ms, 99.0))
}

/// Milliseconds per call of each network over every image, ROUNDS times.
fn rust_latency(rt: &Runtime, threads: usize, imgs: &[Image]) -> [(f64, f64); 3] {
    let mut nets = match Networks::load(rt, &lava_vision::default_models_dir(), threads) {
        Ok(n) => n,
        Err(e) => panic!("cannot load the models: {e}"),
    };
    let mut times = [Vec::new(), Vec::new(), Vec::new()];
    for _ in 0..ROUNDS {
        for img in imgs {
            let t = Instant::now();
            let ok = nets.scoopnet.decide(img).is_ok();
            times[0].push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            let ok = ok && nets.targetnet.detect(img).is_ok();
            times[1].push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            let ok = ok && nets.depthnet.estimate(img).is_ok();
            times[2].push(t.elapsed().as_secs_f64() * 1e3);
            assert!(ok, "a network failed on a bench image");
        }
    }
    times.map(stats)
}

/// The same from Python: {"scoopnet": [p50, p99], ...} in ms.
fn python_latency(threads: usize, files: &[PathBuf]) -> Option<serde_json::Value> {
    let python = std::env::var("LAVA_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/vision_python.py");
    let out = Command::new(&python)
        .arg(&script)
        .arg(lava_vision::default_models_dir())
        .arg(threads.to_string())
        .arg(ROUNDS.to_string())
        .args(files)
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!(
            "python baseline skipped: {}",
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .last()
                .unwrap_or("")
        );
        return None;
    }
    serde_json::from_slice(&out.stdout).ok()
}

fn main() {
    let dir = std::env::temp_dir().join(format!("lava-vision-bench-{}", std::process::id()));
    let files = images(&dir);
    let imgs: Vec<Image> = files
        .iter()
        .map(|f| Image::read(f).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    let rt = Runtime::init(None).unwrap_or_else(|e| panic!("{e}"));
    let names = ["scoopnet", "targetnet", "depthnet"];
    let mut report = Vec::new();
    for threads in [1, 2] {
        let rust = rust_latency(&rt, threads, &imgs);
        let py = python_latency(threads, &files);
        for (i, name) in names.iter().enumerate() {
            let (p50, p99) = rust[i];
            let base = |q: usize| {
                py.as_ref()
                    .and_then(|v| v.get(name))
                    .and_then(|v| v.get(q))
                    .and_then(serde_json::Value::as_f64)
            };
            for (label, value, q) in [("p50", p50, 0), ("p99", p99, 1)] {
                let mut m = Measurement::new(
                    format!("{name}: {threads} thread(s), latency {label}"),
                    value,
                    "ms",
                )
                .note("ratio = Rust ort+OpenCV / Python onnxruntime+opencv-python");
                if let Some(b) = base(q) {
                    m = m.against(b);
                }
                println!(
                    "{name} threads={threads} {label}: rust {value:.2} ms, python {}",
                    base(q).map_or("-".to_owned(), |b| format!("{b:.2} ms"))
                );
                report.push(m);
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    match write_report("vision", &report) {
        Ok(p) => println!("wrote {}", p.display()),
        Err(e) => panic!("cannot write the report: {e}"),
    }
}
