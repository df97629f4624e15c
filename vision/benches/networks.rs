//! `cargo bench -p lava-vision --bench networks`: per-network latency (OpenCV preprocessing +
//! ONNX Runtime run + decoding, from a decoded 640x480 RGB frame) p50 and p99 on CPU with 1
//! and 2 intra-op threads, and the two decisions' network parts (wide: ScoopNet + TargetNet;
//! deep: ScoopNet + DepthNet; the policy's own time is not in them), against two baselines
//! measured in the same command on the same frames:
//!
//! * Python onnxruntime + opencv-python doing the same steps on the same models
//!   (`benches/vision_python.py` under `$LAVA_PYTHON`, default `<workspace>/.venv/bin/python`
//!   where it exists, else `python3`); ratio = Rust / Python;
//! * the paper-style stack, PyTorch eager: torchvision Mask R-CNN ResNet-50-FPN + MobileNetV2 +
//!   the DepthNet CNN (`benches/vision_paper.py` under `$LAVA_TRAIN_PYTHON`, default
//!   `<workspace>/.venv-train/bin/python`, 1 thread only); ratio = Rust / paper-style.
//!
//! With 1 thread ONNX Runtime runs every kernel on the calling thread, so the bench also reports
//! that thread's CPU time per call (`/proc/thread-self/schedstat`): on this shared 2-core
//! machine the wall-clock figures include time spent waiting for a core, the CPU time does not.
//!
//! The load of a shared machine drifts within a run, so the Rust rounds and the Python
//! onnxruntime runs alternate in [`BLOCKS`] blocks and the percentiles are taken over all of
//! each side's calls. The preprocessing stage (OpenCV resize + normalisation into the input
//! tensor) is also timed on its own per network.
//!
//! Each baseline is skipped with a message when it cannot run. Frames: 8 ScoopNet-dataset
//! frames (every food kind, seed 4242) for ScoopNet, DepthNet and the deep decision, and 8
//! TargetNet-dataset frames (chunk and jelly bowls, seed 4243) for TargetNet and the wide
//! decision. Writes `$LAVA_BENCH_DIR/vision.json` (default `<workspace>/out/bench/vision.json`).

use lava_sim::dataset::{write_dataset, Task};
use lava_testkit::bench::{percentile, write_report, Measurement};
use lava_vision::nets::Networks;
use lava_vision::preprocess::{Image, Preprocessor};
use lava_vision::runtime::Runtime;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const IMAGES: usize = 8;
/// Rounds over the frames per block, and blocks (Rust and Python onnxruntime alternate).
const ROUNDS: usize = 2;
const BLOCKS: usize = 3;
/// The paper-style stack takes seconds per TargetNet frame: fewer rounds for its small nets.
const PAPER_ROUNDS: usize = 2;
const NAMES: [&str; 5] = ["scoopnet", "targetnet", "depthnet", "wide", "deep"];

fn images(dir: &Path, task: Task, seed: u64) -> Vec<PathBuf> {
    let cfg = lava_config::WorldConfig::default();
    if let Err(e) = write_dataset(&cfg, task, IMAGES, seed, dir, false) {
        panic!("cannot render the bench images: {e}");
    }
    (0..IMAGES)
        .map(|i| dir.join("images").join(format!("{i:06}.png")))
        .collect()
}

fn stats(mut ms: Vec<f64>) -> [f64; 2] {
    [percentile(&mut ms, 50.0), percentile(&mut ms, 99.0)]
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// This thread's CPU time so far, ms (None where /proc does not say).
fn thread_cpu_ms() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns / 1e6)
}

/// Wall and thread-CPU milliseconds of `f`.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, Option<f64>) {
    let (c0, t) = (thread_cpu_ms(), Instant::now());
    let out = f();
    let wall = ms_since(t);
    let cpu = c0.zip(thread_cpu_ms()).map(|(a, b)| b - a);
    (out, wall, cpu)
}

/// Raw samples of one side: per name of NAMES, wall ms and thread-CPU ms (empty when unknown),
/// and the preprocessing stage of the three networks (wall ms).
#[derive(Default)]
struct Samples {
    wall: [Vec<f64>; 5],
    cpu: [Vec<f64>; 5],
    cpu_known: bool,
    pre: [Vec<f64>; 3],
}

impl Samples {
    fn push(&mut self, k: &[usize], w: f64, c: Option<f64>) {
        for i in k {
            self.wall[*i].push(w);
        }
        match c {
            Some(c) => k.iter().for_each(|i| self.cpu[*i].push(c)),
            None => self.cpu_known = false,
        }
    }
}

/// ROUNDS rounds of every network over every frame, into `out`.
fn rust_rounds(nets: &mut Networks, scoop: &[Image], target: &[Image], out: &mut Samples) {
    let mut pre = [
        Preprocessor::new(&nets.scoopnet.model.card.input),
        Preprocessor::new(&nets.targetnet.model.card.input),
        Preprocessor::new(&nets.depthnet.model.card.input),
    ];
    for _ in 0..ROUNDS {
        for img in scoop {
            let (a, ws, cs) = timed(|| nets.scoopnet.decide(img).is_ok());
            let (b, wd, cd) = timed(|| nets.depthnet.estimate(img).is_ok());
            assert!(a && b, "a network failed on a bench image");
            out.push(&[0], ws, cs);
            out.push(&[2], wd, cd);
            out.push(&[4], ws + wd, cs.zip(cd).map(|(x, y)| x + y));
        }
        for img in target {
            let (a, ws, cs) = timed(|| nets.scoopnet.decide(img).is_ok());
            let (b, wt, ct) = timed(|| nets.targetnet.detect(img).is_ok());
            assert!(a && b, "a network failed on a bench image");
            out.push(&[1], wt, ct);
            out.push(&[3], ws + wt, cs.zip(ct).map(|(x, y)| x + y));
            for (k, p) in pre.iter_mut().enumerate() {
                let (ok, w, _) = timed(|| p.run(img).is_ok());
                assert!(ok, "preprocessing failed on a bench image");
                out.pre[k].push(w);
            }
        }
    }
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_owned)
}

fn python(var: &str, venv: &str) -> String {
    std::env::var(var).unwrap_or_else(|_| {
        let p = workspace().join(venv).join("bin/python");
        if p.exists() {
            p.display().to_string()
        } else {
            "python3".into()
        }
    })
}

/// Runs a baseline script; its JSON ({"scoopnet": [p50, p99], ...} in ms) or None.
fn baseline(what: &str, python: &str, script: &str, args: &[String]) -> Option<serde_json::Value> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("benches")
        .join(script);
    let out = match Command::new(python).arg(&script).args(args).output() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("{what} baseline skipped: cannot run {python}: {e}");
            return None;
        }
    };
    if !out.status.success() {
        eprintln!(
            "{what} baseline skipped ({python}): {}",
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .last()
                .unwrap_or("")
        );
        return None;
    }
    serde_json::from_slice(&out.stdout).ok()
}

fn get(v: &Option<serde_json::Value>, name: &str, q: usize) -> Option<f64> {
    v.as_ref()
        .and_then(|v| v.get(name))
        .and_then(|v| v.get(q))
        .and_then(serde_json::Value::as_f64)
}

/// Appends the per-call samples a vision_python.py run printed.
fn append_samples(into: &mut [Vec<f64>; 5], run: &serde_json::Value) {
    for (i, name) in NAMES.iter().enumerate() {
        if let Some(v) = run.get(name).and_then(serde_json::Value::as_array) {
            into[i].extend(v.iter().filter_map(serde_json::Value::as_f64));
        }
    }
}

fn main() {
    let base = std::env::temp_dir().join(format!("lava-vision-bench-{}", std::process::id()));
    let scoop_files = images(&base.join("scoop"), Task::ScoopNet, 4242);
    let target_files = images(&base.join("target"), Task::TargetNet, 4243);
    let read = |files: &[PathBuf]| -> Vec<Image> {
        files
            .iter()
            .map(|f| Image::read(f).unwrap_or_else(|e| panic!("{e}")))
            .collect()
    };
    let (scoop, target) = (read(&scoop_files), read(&target_files));
    let files: Vec<String> = scoop_files
        .iter()
        .chain(&target_files)
        .map(|f| f.display().to_string())
        .collect();
    let rt = Runtime::init(None).unwrap_or_else(|e| panic!("{e}"));
    let py_ort = python("LAVA_PYTHON", ".venv");
    let py_torch = python("LAVA_TRAIN_PYTHON", ".venv-train");
    let models = lava_vision::default_models_dir().display().to_string();
    let mut report = Vec::new();
    for threads in [1, 2] {
        let mut nets = match Networks::load(&rt, &lava_vision::default_models_dir(), threads) {
            Ok(n) => n,
            Err(e) => panic!("cannot load the models: {e}"),
        };
        let mut rs = Samples {
            cpu_known: true,
            ..Samples::default()
        };
        let mut py_samples: [Vec<f64>; 5] = Default::default();
        let mut py_ok = true;
        let mut args = vec![models.clone(), threads.to_string(), ROUNDS.to_string()];
        args.push(IMAGES.to_string());
        args.extend(files.iter().cloned());
        for _ in 0..BLOCKS {
            rust_rounds(&mut nets, &scoop, &target, &mut rs);
            if py_ok {
                match baseline("python onnxruntime", &py_ort, "vision_python.py", &args) {
                    Some(run) => append_samples(&mut py_samples, &run),
                    None => py_ok = false,
                }
            }
        }
        let rust = rs.wall.clone().map(stats);
        let rust_cpu = (rs.cpu_known && threads == 1).then(|| rs.cpu.clone().map(stats));
        let py = py_ok.then(|| {
            let mut m = serde_json::Map::new();
            for (i, name) in NAMES.iter().enumerate() {
                let [a, b] = stats(py_samples[i].clone());
                m.insert((*name).to_owned(), serde_json::json!([a, b]));
            }
            serde_json::Value::Object(m)
        });
        for (k, name) in ["scoopnet", "targetnet", "depthnet"].iter().enumerate() {
            let [p50, p99] = stats(rs.pre[k].clone());
            println!("{name:<9} threads={threads} preprocessing (OpenCV resize + normalise): p50 {p50:.2} ms, p99 {p99:.2} ms");
            report.push(Measurement::new(
                format!("{name}: {threads} thread(s), preprocessing p50"),
                p50,
                "ms",
            ));
        }
        let paper = if threads == 1 {
            let mut args = vec!["1".to_owned(), PAPER_ROUNDS.to_string(), IMAGES.to_string()];
            args.extend(files.iter().cloned());
            baseline("paper-style pytorch", &py_torch, "vision_paper.py", &args)
        } else {
            None
        };
        for (i, name) in NAMES.iter().enumerate() {
            for (q, label) in ["p50", "p99"].into_iter().enumerate() {
                let value = rust[i][q];
                let metric = format!("{name}: {threads} thread(s), latency {label}");
                let mut m = Measurement::new(metric.clone(), value, "ms")
                    .note("ratio = Rust ort+OpenCV / Python onnxruntime+opencv-python");
                if let Some(b) = get(&py, name, q) {
                    m = m.against(b);
                }
                report.push(m);
                let p = get(&py, name, q);
                let t = get(&paper, name, q);
                if let Some(t) = t {
                    report.push(
                        Measurement::new(format!("{metric} vs paper-style"), value, "ms")
                            .note("ratio = Rust ort+OpenCV / paper-style PyTorch (Mask R-CNN R50-FPN, MobileNetV2, DepthNet CNN)")
                            .against(t),
                    );
                }
                if let Some(c) = rust_cpu.map(|c| c[i][q]) {
                    report.push(
                        Measurement::new(format!("{metric}, thread CPU time"), c, "ms")
                            .note("CPU time of the calling thread (1 intra-op thread: every kernel runs on it)"),
                    );
                    println!(
                        "{name:<9} threads={threads} {label}: rust thread CPU time {c:8.2} ms"
                    );
                }
                let show = |v: Option<f64>| v.map_or("-".to_owned(), |b| format!("{b:.2} ms"));
                let speedup =
                    |v: Option<f64>| v.map_or("-".to_owned(), |b| format!("{:.1}x", b / value));
                println!(
                    "{name:<9} threads={threads} {label}: rust {value:8.2} ms | python ort {} ({} faster) | paper-style {} ({} faster)",
                    show(p),
                    speedup(p),
                    show(t),
                    speedup(t)
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&base);
    match write_report("vision", &report) {
        Ok(p) => println!("wrote {}", p.display()),
        Err(e) => panic!("cannot write the report: {e}"),
    }
}
