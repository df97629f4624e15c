//! `cargo bench -p lava-bc`: fitting and planning figures, plus a numpy baseline.
//!
//! Writes `$LAVA_BENCH_DIR/bc.json` (default `<workspace>/out/bench/bc.json`):
//! an array of `{"bench", "metric", "value", "unit", "baseline"?, "ratio"?}`.
//! The numpy baseline runs `$LAVA_PYTHON` (default `python3`) on
//! `benches/weiszfeld_numpy.py` with the same 25 × 1000 × 6 matrix; it is
//! skipped with a message when numpy cannot be imported.

use lava_bc::fit::{demo_matrix, fit_family, FitConfig};
use lava_bc::generator::{generate_family, GeneratorConfig, HOME_JOINTS};
use lava_bc::{
    geometric_median, Demonstration, Planner, PlannerConfig, Primitive, TrajectoryFamily,
    TrajectoryLibrary, LIBRARY_VERSION,
};
use lava_testkit::bench::{write_report, Measurement};
use std::hint::black_box;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

struct Report(Vec<Measurement>);

impl Report {
    fn add(&mut self, bench: &str, metric: &str, value: f64, unit: &str) {
        self.0
            .push(Measurement::new(format!("{bench}: {metric}"), value, unit));
    }
    /// A figure with the numpy baseline; the ratio is value / baseline, as everywhere.
    fn add_vs(&mut self, bench: &str, metric: &str, value: f64, unit: &str, baseline: f64) {
        self.0.push(
            Measurement::new(format!("{bench}: {metric}"), value, unit)
                .against(baseline)
                .note("baseline: the same Weiszfeld in numpy, same input"),
        );
    }
}

fn median_time<F: FnMut()>(repeats: usize, mut f: F) -> f64 {
    let mut t: Vec<f64> = (0..repeats)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn write_npy(path: &Path, rows: usize, cols: usize, data: &[f64]) {
    let mut header =
        format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend((header.len() as u16).to_le_bytes());
    bytes.extend(header.as_bytes());
    for v in data {
        bytes.extend(v.to_le_bytes());
    }
    std::fs::write(path, bytes).unwrap();
}

fn read_npy_f64(path: &Path) -> Vec<f64> {
    let bytes = std::fs::read(path).unwrap();
    let (major, hlen_at) = (bytes[6], 8);
    let (hlen, data_at) = if major == 1 {
        (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10)
    } else {
        (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        )
    };
    let _ = hlen_at;
    bytes[data_at + hlen..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

fn main() {
    let mut report = Report(Vec::new());
    let gen_cfg = GeneratorConfig::default();
    let per_family = 25;

    let mut demos = Vec::new();
    let t = median_time(1, || {
        demos = TrajectoryFamily::ALL
            .iter()
            .map(|&f| generate_family(f, 2024, per_family, &gen_cfg).unwrap())
            .collect::<Vec<_>>();
    });
    let samples: usize = demos.iter().flatten().map(|d| d.times.len()).sum();
    report.add("generate", "2 families x 25 demos", t, "s");
    report.add(
        "generate",
        "IK per 500 Hz sample",
        t / samples as f64 * 1e6,
        "us",
    );
    let mut by_family: Vec<Vec<Demonstration>> = demos
        .into_iter()
        .map(|v| v.into_iter().map(Demonstration::from).collect())
        .collect();

    // --- Weiszfeld on 25 demos x 1000 samples x 6 joints.
    let cfg = FitConfig::default();
    let wall = by_family.remove(0);
    let direct = by_family.remove(0);
    let n = 1000;
    let dim = n * 6;
    let data = demo_matrix(&wall, n, cfg.trim);
    let mut result = None;
    let t = median_time(7, || {
        result = Some(black_box(
            geometric_median(&data, dim, &cfg.weiszfeld).unwrap(),
        ))
    });
    let result = result.unwrap();
    report.add(
        "fit_25x1000x6",
        "iterations",
        result.iterations as f64,
        "count",
    );
    report.add("fit_25x1000x6", "final_step", result.final_step, "rad");
    report.add(
        "fit_25x1000x6",
        "per_iteration",
        t / result.iterations as f64 * 1e6,
        "us",
    );

    let python = std::env::var("LAVA_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/weiszfeld_numpy.py");
    let tmp = std::env::temp_dir().join(format!("lava-bc-bench-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let (npy, out_npy) = (tmp.join("demos.npy"), tmp.join("median.npy"));
    write_npy(&npy, wall.len(), dim, &data);
    let eps = cfg.weiszfeld.epsilon.to_string();
    let maxit = cfg.weiszfeld.max_iterations.to_string();
    let output = Command::new(&python)
        .arg(&script)
        .args([
            npy.as_os_str(),
            eps.as_ref(),
            maxit.as_ref(),
            "7".as_ref(),
            out_npy.as_os_str(),
        ])
        .output();
    match output {
        Ok(o) if o.status.success() => {
            let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            let base = v["time_s"].as_f64().unwrap();
            report.add_vs("fit_25x1000x6", "weiszfeld_time", t, "s", base);
            report.add(
                "fit_25x1000x6",
                "numpy_iterations",
                v["iterations"].as_f64().unwrap(),
                "count",
            );
            let np_median = read_npy_f64(&out_npy);
            let diff = np_median
                .iter()
                .zip(&result.median)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            report.add("fit_25x1000x6", "max_abs_diff_vs_numpy", diff, "rad");
        }
        Ok(o) => {
            report.add("fit_25x1000x6", "weiszfeld_time", t, "s");
            println!(
                "numpy baseline skipped: `{python} {}` failed ({}): {}",
                script.display(),
                o.status,
                String::from_utf8_lossy(&o.stdout).trim()
            );
        }
        Err(e) => {
            report.add("fit_25x1000x6", "weiszfeld_time", t, "s");
            println!("numpy baseline skipped: cannot run `{python}`: {e}");
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);

    // --- Library (default N) and planning.
    let mut lib = TrajectoryLibrary {
        version: LIBRARY_VERSION,
        samples: cfg.samples,
        tool: cfg.tool,
        families: Vec::new(),
    };
    let t = median_time(1, || {
        lib.families = vec![
            fit_family(TrajectoryFamily::WallGuidedScoop, &wall, &cfg)
                .unwrap()
                .0,
            fit_family(TrajectoryFamily::DirectScoop, &direct, &cfg)
                .unwrap()
                .0,
        ];
    });
    report.add("fit_library", "2 families, N=200 (align+median)", t, "s");
    let planner = Planner::new(lib, PlannerConfig::default()).unwrap();
    let mut buf = planner.new_buffer();
    for (name, p) in [
        (
            "plan_wall_guided_scoop",
            Primitive::WallGuidedScoop {
                delta: 0.03,
                gamma: 2.5,
            },
        ),
        ("plan_direct_scoop", Primitive::DirectScoop { depth: 0.04 }),
        (
            "plan_align",
            Primitive::Align {
                delta: 0.02,
                gamma: -1.0,
                push_distance: 0.02,
            },
        ),
    ] {
        let mut summary = None;
        let t = median_time(31, || {
            summary = Some(planner.plan_into(&p, &HOME_JOINTS, &mut buf).unwrap())
        });
        let s = summary.unwrap();
        report.add(name, "plan_time", t * 1e3, "ms");
        report.add(
            name,
            "path_samples (IK calls)",
            s.path_samples as f64,
            "count",
        );
        report.add(name, "trajectory_duration", s.duration, "s");
        report.add(name, "primitive_time_scale", s.primitive_time_scale, "x");
        report.add(
            name,
            "nominal_peak_velocity/limit",
            s.nominal_velocity_ratio,
            "x",
        );
        report.add(
            name,
            "nominal_peak_acceleration/limit",
            s.nominal_acceleration_ratio,
            "x",
        );
        report.add(name, "smoothing_deviation", s.smoothing_deviation, "rad");
        report.add(name, "max_joint_velocity", s.max_velocity, "rad/s");
        report.add(
            name,
            "max_joint_acceleration",
            s.max_acceleration,
            "rad/s^2",
        );
    }
    let dur = buf.duration();
    let calls = 100_000;
    let t = median_time(5, || {
        for k in 0..calls {
            black_box(buf.sample(black_box(dur * k as f64 / calls as f64)));
        }
    });
    report.add(
        "sample_trajectory",
        "per_call",
        t / calls as f64 * 1e9,
        "ns",
    );

    let path = write_report("bc", &report.0).unwrap();
    println!("wrote {}", path.display());
}
