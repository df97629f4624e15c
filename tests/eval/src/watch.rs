//! `lava-eval watch`: an observer's notebook for a meal run by the real processes. It polls the
//! simulator's `sim tally` on the dashboard (5 Hz), follows `lava-vision run`'s decision lines
//! (a JSON-lines file), prints one line per bite (primitive, parameters, bite size, time) and
//! the final tally, and writes `report.md` with the overlays, a plot of the spoon tip's path
//! and the bite timeline.
//!
//! Owns [`Watch`], [`WatchError`] and [`watch`]. Invariants: it only reads (the dashboard's
//! tally is simulator-only and never reaches vision); it ends when the bowl is empty with the
//! spoon empty, when vision declared the bowl done and the arm is back, or at the deadline.

use plotters::prelude::*;
use serde_json::Value;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader, Write};
use std::net::{Ipv4Addr, TcpStream};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// What to watch.
#[derive(Debug, Clone)]
pub struct Watch {
    /// The simulator's address (dashboard on 29999).
    pub host: Ipv4Addr,
    /// `lava-vision run`'s stdout, one JSON decision per line.
    pub decisions: PathBuf,
    /// The overlays folder of `lava-vision run --overlays` (embedded in the report).
    pub overlays: Option<PathBuf>,
    /// Where the report and plots go.
    pub out: PathBuf,
    /// Give up after this long.
    pub timeout: Duration,
}

/// Why watching failed.
#[derive(Debug, thiserror::Error)]
pub enum WatchError {
    /// The dashboard did not answer.
    #[error("dashboard of {host}: {source}")]
    Dashboard {
        /// The address.
        host: Ipv4Addr,
        /// The cause.
        source: std::io::Error,
    },
    /// `sim tally` was not JSON (a simulator without a bowl world?).
    #[error("sim tally: {0}")]
    Tally(String),
    /// Writing the report.
    #[error("writing {path}: {reason}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        reason: String,
    },
}

struct Dashboard {
    reader: BufReader<TcpStream>,
    writer: TcpStream,
}

impl Dashboard {
    fn connect(host: Ipv4Addr) -> std::io::Result<Dashboard> {
        let stream = TcpStream::connect((host, 29999))?;
        stream.set_read_timeout(Some(Duration::from_secs(2)))?;
        let mut reader = BufReader::new(stream.try_clone()?);
        let mut greeting = String::new();
        reader.read_line(&mut greeting)?;
        Ok(Dashboard {
            reader,
            writer: stream,
        })
    }

    fn ask(&mut self, cmd: &str) -> std::io::Result<String> {
        writeln!(self.writer, "{cmd}")?;
        let mut line = String::new();
        self.reader.read_line(&mut line)?;
        Ok(line.trim_end().to_owned())
    }
}

/// One bite as the watcher saw it.
#[derive(Debug, Clone)]
struct BiteLine {
    time: f64,
    grams: f64,
    chunks: u64,
    primitive: String,
    params: String,
}

fn decisions(path: &Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect()
}

fn params_text(d: &Value) -> String {
    match d["params"].as_object() {
        Some(m) if !m.is_empty() => m
            .iter()
            .map(|(k, v)| format!("{k}={:.3}", v.as_f64().unwrap_or(f64::NAN)))
            .collect::<Vec<_>>()
            .join(" "),
        _ => "-".to_owned(),
    }
}

/// Watches one meal; returns the final tally.
pub fn watch(w: &Watch) -> Result<Value, WatchError> {
    let dash_err = |source| WatchError::Dashboard {
        host: w.host,
        source,
    };
    let mut dash = Dashboard::connect(w.host).map_err(dash_err)?;
    let started = Instant::now();
    let mut path: Vec<(f64, [f64; 3])> = Vec::new();
    let mut bites: Vec<BiteLine> = Vec::new();
    let mut done_seen: Option<Instant> = None;
    let tally = loop {
        let line = dash.ask("sim tally").map_err(dash_err)?;
        let t: Value = serde_json::from_str(&line).map_err(|_| WatchError::Tally(line.clone()))?;
        let time = t["time"].as_f64().unwrap_or(0.0);
        if let Some(tip) = t["tip"].as_array() {
            let p = [0, 1, 2].map(|i| tip.get(i).and_then(Value::as_f64).unwrap_or(0.0));
            path.push((time, p));
        }
        let seen = t["bites"].as_array().cloned().unwrap_or_default();
        let ds = decisions(&w.decisions);
        for b in seen.iter().skip(bites.len()) {
            let last = ds.iter().rev().find(|d| d["primitive"] != "bowl_done");
            let bite = BiteLine {
                time: b["time"].as_f64().unwrap_or(0.0),
                grams: b["mass"].as_f64().unwrap_or(0.0) * 1e3,
                chunks: b["chunks"].as_u64().unwrap_or(0),
                primitive: last.map_or("?".to_owned(), |d| d["primitive"].to_string()),
                params: last.map_or("-".to_owned(), params_text),
            };
            println!(
                "bite {:>2} at {:>6.1} s: {} ({}), {:.1} g{}",
                bites.len() + 1,
                bite.time,
                bite.primitive.trim_matches('"'),
                bite.params,
                bite.grams,
                if bite.chunks > 0 {
                    format!(", {} chunk(s)", bite.chunks)
                } else {
                    String::new()
                }
            );
            bites.push(bite);
        }
        // Looked at with the spoon up at the observation pose (nothing carried over the rim).
        let high = path.last().is_some_and(|(_, p)| p[2] > 0.15);
        let empty = t["bowl_empty"] == true && t["in_spoon"].as_f64() == Some(0.0) && high;
        if done_seen.is_none() && ds.iter().any(|d| d["primitive"] == "bowl_done") {
            done_seen = Some(Instant::now());
        }
        let done_settled = done_seen.is_some_and(|at| at.elapsed() > Duration::from_secs(3));
        if empty || done_settled || started.elapsed() > w.timeout {
            break t;
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    write_report(w, &tally, &bites, &path)?;
    Ok(tally)
}

fn write_report(
    w: &Watch,
    tally: &Value,
    bites: &[BiteLine],
    path: &[(f64, [f64; 3])],
) -> Result<(), WatchError> {
    let fail = |p: &Path, e: String| WatchError::Write {
        path: p.to_owned(),
        reason: e,
    };
    std::fs::create_dir_all(&w.out).map_err(|e| fail(&w.out, e.to_string()))?;
    let path_png = w.out.join("spoon_path.png");
    plot_path(&path_png, path).map_err(|e| fail(&path_png, e))?;
    let bites_png = w.out.join("bites.png");
    plot_bites(&bites_png, bites, tally).map_err(|e| fail(&bites_png, e))?;
    let mut md = String::new();
    let pct = |k: &str| {
        tally[k].as_f64().unwrap_or(0.0) / tally["initial"].as_f64().unwrap_or(1.0).max(1e-12)
            * 100.0
    };
    let _ = writeln!(md, "# A meal on the simulator\n");
    let _ = writeln!(
        md,
        "Set-up `{}` (seed {}), run by `lava-sim serve`, `lava-controller run` and `lava-vision run` as real processes (RTDE and iceoryx2), written by `lava-eval watch`.\n",
        tally["setup"].as_str().unwrap_or("?"),
        tally["seed"]
    );
    let _ = writeln!(
        md,
        "**Outcome: {}** after {:.0} s: {} bites, {} attempts, eaten {:.0} %, spilled {:.1} %, left {:.1} %, {} of {} chunks broken.\n",
        tally["outcome"].as_str().unwrap_or("?"),
        tally["time"].as_f64().unwrap_or(0.0),
        bites.len(),
        tally["attempts"],
        pct("eaten"),
        pct("spilled"),
        pct("in_bowl"),
        tally["chunks_broken"],
        tally["chunks"]
    );
    let _ = writeln!(md, "| bite | time (s) | primitive | parameters | size (g) | chunks |\n|---:|---:|---|---|---:|---:|");
    for (i, b) in bites.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {:.1} | {} | {} | {:.1} | {} |",
            i + 1,
            b.time,
            b.primitive.trim_matches('"'),
            b.params,
            b.grams,
            b.chunks
        );
    }
    let _ = writeln!(
        md,
        "\n![spoon path](spoon_path.png)\n\n![bite timeline](bites.png)\n"
    );
    if let Some(dir) = &w.overlays {
        let mut pngs: Vec<PathBuf> = std::fs::read_dir(dir)
            .map(|r| r.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        pngs.retain(|p| p.extension().is_some_and(|x| x == "png"));
        pngs.sort();
        let _ = writeln!(md, "## What vision saw and decided\n");
        for p in pngs {
            let rel = pathdiff(&p, &w.out);
            let _ = writeln!(md, "![{}]({})", rel, rel);
        }
    }
    let report = w.out.join("report.md");
    std::fs::write(&report, md).map_err(|e| fail(&report, e.to_string()))
}

/// `p` relative to `base` when it lies under it, else as given.
fn pathdiff(p: &Path, base: &Path) -> String {
    p.strip_prefix(base)
        .unwrap_or(p)
        .to_string_lossy()
        .into_owned()
}

fn plot_path(file: &Path, path: &[(f64, [f64; 3])]) -> Result<(), String> {
    let root = BitMapBackend::new(file, (1000, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (top, side) = root.split_horizontally(480);
    let mut c = ChartBuilder::on(&top)
        .caption("spoon tip, top view (bowl frame, m)", ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(-0.12..0.12, -0.12..0.12)
        .map_err(|e| e.to_string())?;
    c.configure_mesh().draw().map_err(|e| e.to_string())?;
    c.draw_series(std::iter::once(Circle::new((0.0, 0.0), 0, BLACK)))
        .map_err(|e| e.to_string())?;
    let inside: Vec<(f64, f64)> = path
        .iter()
        .filter(|(_, p)| p[2] < 0.08)
        .map(|(_, p)| (p[0], p[1]))
        .collect();
    c.draw_series(
        inside
            .iter()
            .map(|&(x, y)| Circle::new((x, y), 2, BLUE.filled())),
    )
    .map_err(|e| e.to_string())?;
    let t_max = path.last().map_or(1.0, |p| p.0.max(1.0));
    let mut s = ChartBuilder::on(&side)
        .caption(
            "spoon tip height above the bowl floor (m)",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(0.0..t_max, -0.01..0.45)
        .map_err(|e| e.to_string())?;
    s.configure_mesh()
        .x_desc("time (s)")
        .draw()
        .map_err(|e| e.to_string())?;
    s.draw_series(LineSeries::new(path.iter().map(|(t, p)| (*t, p[2])), RED))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

fn plot_bites(file: &Path, bites: &[BiteLine], tally: &Value) -> Result<(), String> {
    let root = BitMapBackend::new(file, (800, 360)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let t_max = tally["time"].as_f64().unwrap_or(1.0).max(1.0);
    let g_max = bites.iter().map(|b| b.grams).fold(1.0, f64::max) * 1.2;
    let mut c = ChartBuilder::on(&root)
        .caption("bites: size and time", ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..t_max, 0.0..g_max)
        .map_err(|e| e.to_string())?;
    c.configure_mesh()
        .x_desc("time (s)")
        .y_desc("bite (g)")
        .draw()
        .map_err(|e| e.to_string())?;
    c.draw_series(bites.iter().map(|b| {
        Rectangle::new(
            [(b.time - 0.4, 0.0), (b.time + 0.4, b.grams)],
            GREEN.filled(),
        )
    }))
    .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}
