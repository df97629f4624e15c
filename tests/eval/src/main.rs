//! `lava-eval`: the evaluation harness (see the crate docs).
//!
//! * `lava-eval run --policies lava,lava-low,fts --configs all --bowls N --seed S --jobs J
//!   --out DIR [--shard K/M] [--library LIB.json] [--eval config/eval.toml]
//!   [--workcell config/workcell.toml] [--world config/world.toml]
//!   [--controller config/controller.toml] [--models DIR] [--overlays DIR] [--world-seed N]`:
//!   runs the sweep (or its shard K of M), writes `bowls.csv`, `timing.csv`, `summary.csv`,
//!   the plots and `report.md` into DIR. `--world-seed N` gives every bowl the world that
//!   `lava-sim serve --setup S --seed N` builds, instead of the sweep's own bowl seeds.
//! * `lava-eval merge DIR... --out DIR`: joins the shards' rows and writes the same files.

use anyhow::Context as _;
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use lava_eval::bowl::{run_bowl, BowlRow, Context};
use lava_eval::grid::{tasks, Shard, Sweep};
use lava_eval::report::RunInfo;
use lava_vision::nets::Networks;
use lava_vision::pipeline::Pipeline;
use lava_vision::policy::PolicyKind;
use lava_vision::runtime::Runtime;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Mutex};
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "lava-eval",
    about = "LAVA and its baselines on the paper's grid, on a virtual clock"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a sweep (or one shard of it).
    Run(Box<RunArgs>),
    /// Score vision's decisions against the policy's on the simulator's truth, frame by frame.
    Decisions {
        /// Frames (the 16 set-ups in turn).
        #[arg(long, default_value_t = 320)]
        frames: usize,
        /// Seed (never one used to train or tune the networks).
        #[arg(long, default_value_t = 5000)]
        seed: u64,
        /// Also write the score as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write every frame as a PNG into this folder.
        #[arg(long)]
        dump: Option<PathBuf>,
    },
    /// Watch a meal run by the real processes: one line per bite, then report.md and plots.
    Watch {
        /// The simulator's address (its dashboard).
        #[arg(long, default_value = "127.0.0.1")]
        host: std::net::Ipv4Addr,
        /// `lava-vision run`'s stdout (JSON lines).
        #[arg(long)]
        decisions: PathBuf,
        /// `lava-vision run --overlays` folder, embedded in the report.
        #[arg(long)]
        overlays: Option<PathBuf>,
        /// Where report.md and the plots go.
        #[arg(long)]
        out: PathBuf,
        /// Give up after this many seconds.
        #[arg(long, default_value_t = 540)]
        timeout_s: u64,
    },
    /// Join the results of several shards.
    Merge {
        /// The shards' output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the joined results.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(clap::Args)]
struct RunArgs {
    /// Policies, comma-separated: lava, lava-low, fts.
    #[arg(long, default_value = "lava,lava-low,fts", value_delimiter = ',')]
    policies: Vec<String>,
    /// Set-ups, comma-separated, or `all` (the paper's 16).
    #[arg(long, default_value = "all", value_delimiter = ',')]
    configs: Vec<String>,
    /// Bowls per set-up and policy.
    #[arg(long, default_value_t = 7)]
    bowls: u32,
    /// The sweep's seed (every bowl's world seed follows from it).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Every bowl's world seed is this one instead of following from `--seed`: the bowl that
    /// `lava-sim serve --setup S --seed N` builds (the in-process twin of a real-process run).
    #[arg(long)]
    world_seed: Option<u64>,
    /// Worker threads (one ONNX Runtime session set each).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Run only shard K of M (`K/M`).
    #[arg(long)]
    shard: Option<String>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// A trajectory library (JSON from `lava-controller fit-bc`); default: fitted in memory
    /// from `lava-controller gen-demos`' demonstrations (seed 1, 25 per family).
    #[arg(long)]
    library: Option<PathBuf>,
    /// Harness configuration (budget, pacing).
    #[arg(long)]
    eval: Option<PathBuf>,
    /// The workcell.
    #[arg(long)]
    workcell: Option<PathBuf>,
    /// The world (food physics, measurements; the food itself is the set-up's).
    #[arg(long)]
    world: Option<PathBuf>,
    /// The controller configuration.
    #[arg(long)]
    controller: Option<PathBuf>,
    /// The models folder.
    #[arg(long)]
    models: Option<PathBuf>,
    /// Do not show a progress bar.
    #[arg(long)]
    quiet: bool,
    /// Write vision's decision picture of every attempt here
    /// (`SETUP-BOWL-POLICY-ATTEMPT.png`): where a bowl was not cleared, what vision saw.
    #[arg(long)]
    overlays: Option<PathBuf>,
}

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .with_writer(std::io::stderr)
        .init();
    match Cli::parse().command {
        Command::Run(args) => run(*args),
        Command::Decisions {
            frames,
            seed,
            json,
            dump,
        } => decisions(frames, seed, json, dump),
        Command::Watch {
            host,
            decisions,
            overlays,
            out,
            timeout_s,
        } => {
            let w = lava_eval::watch::Watch {
                host,
                decisions,
                overlays,
                out: out.clone(),
                timeout: std::time::Duration::from_secs(timeout_s),
            };
            let t = lava_eval::watch::watch(&w)?;
            println!(
                "tally: {} after {:.0} s, {} bites, eaten {:.0} %, spilled {:.1} %, {} of {} chunks broken; report in {}",
                t["outcome"].as_str().unwrap_or("?"),
                t["time"].as_f64().unwrap_or(0.0),
                t["bites"].as_array().map_or(0, Vec::len),
                t["eaten"].as_f64().unwrap_or(0.0)
                    / t["initial"].as_f64().unwrap_or(1.0).max(1e-12)
                    * 100.0,
                t["spilled"].as_f64().unwrap_or(0.0)
                    / t["initial"].as_f64().unwrap_or(1.0).max(1e-12)
                    * 100.0,
                t["chunks_broken"].as_u64().unwrap_or(0),
                t["chunks"].as_u64().unwrap_or(0),
                out.join("report.md").display()
            );
            Ok(())
        }
        Command::Merge { dirs, out } => {
            let rows = lava_eval::results::merge(&dirs)?;
            let command = std::env::args().collect::<Vec<_>>().join(" ");
            let info = lava_eval::run_info::merged_info(&dirs, command)?;
            write_all(&out, &rows, &info)?;
            println!("merged {} bowls into {}", rows.len(), out.display());
            Ok(())
        }
    }
}

fn write_all(out: &Path, rows: &[BowlRow], info: &RunInfo) -> anyhow::Result<()> {
    lava_eval::results::write_rows(out, rows)?;
    lava_eval::run_info::write_run_info(out, info)?;
    lava_eval::results::write_summary(out, rows)?;
    let plots = lava_eval::plots::draw_all(out, rows).map_err(|e| anyhow::anyhow!("plots: {e}"))?;
    lava_eval::report::write_report(out, rows, info, &plots)
        .with_context(|| format!("writing the report into {}", out.display()))?;
    Ok(())
}

fn run(args: RunArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let policies = args
        .policies
        .iter()
        .map(|p| {
            PolicyKind::parse(p.trim())
                .with_context(|| format!("unknown policy {p:?}: lava, lava-low or fts"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let setups = if args.configs.iter().any(|c| c == "all") {
        lava_eval::setup::all()
    } else {
        args.configs
            .iter()
            .map(|c| {
                lava_eval::setup::parse(c.trim()).with_context(|| format!("unknown set-up {c:?}"))
            })
            .collect::<anyhow::Result<Vec<_>>>()?
    };
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(anyhow::Error::msg)?,
        None => Shard::ALL,
    };
    let sweep = Sweep {
        policies,
        setups,
        bowls: args.bowls,
        seed: args.seed,
    };
    let mut todo = tasks(&sweep, shard);
    if let Some(seed) = args.world_seed {
        for task in &mut todo {
            task.seed = seed;
        }
    }
    let overlays = args.overlays.clone();
    if let Some(dir) = &overlays {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("creating the overlays folder {}", dir.display()))?;
    }
    let workcell =
        lava_config::from_file_or_default::<lava_config::WorkcellFile>(args.workcell.as_deref())?;
    let controller = lava_config::load_controller(args.controller.as_deref(), &workcell)?;
    let world = lava_config::load_world(args.world.as_deref(), &workcell)?;
    let base_success = world.success;
    let eval = lava_config::from_file_or_default::<lava_config::EvalFile>(args.eval.as_deref())?;
    let vision = lava_config::VisionConfig::default();
    let library = match &args.library {
        Some(p) => lava_bc::TrajectoryLibrary::load(p)
            .with_context(|| format!("loading {}", p.display()))?,
        None => lava_bc::fit_generated(
            1,
            25,
            &lava_bc::GeneratorConfig::default(),
            &lava_bc::FitConfig::default(),
        )
        .context("fitting the trajectory library")?,
    };
    let rt = Runtime::init(None)?;
    let models = args
        .models
        .clone()
        .unwrap_or_else(lava_vision::default_models_dir);
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(todo.len() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} bowls, {elapsed} ({eta} left) {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<anyhow::Result<BowlRow>>();
    let first_error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..args.jobs.max(1) {
            let tx = tx.clone();
            let (rt, models, todo, next) = (&rt, &models, &todo, &next);
            let overlays = &overlays;
            let (library, controller, world, vision, workcell) =
                (&library, &controller, &world, &vision, &workcell);
            scope.spawn(move || {
                let nets = match Networks::load(rt, models, 1) {
                    Ok(n) => n,
                    Err(e) => {
                        let _ = tx.send(Err(e.into()));
                        return;
                    }
                };
                let mut ctx = Context {
                    pipeline: Some(Pipeline::new(nets, workcell, &vision.policy)),
                    library: library.clone(),
                    controller: controller.clone(),
                    sim: lava_config::SimConfig::default(),
                    world: world.clone(),
                    eval,
                    overlays: overlays.clone(),
                };
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(task) = todo.get(i) else { break };
                    let row = run_bowl(task, &mut ctx).map_err(anyhow::Error::from);
                    if tx.send(row).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut rows = Vec::new();
        for r in rx {
            match r {
                Ok(row) => {
                    bar.set_message(format!("{} {} {}", row.setup, row.policy, row.outcome));
                    bar.inc(1);
                    rows.push(row);
                }
                Err(e) => {
                    if let Ok(mut slot) = first_error.lock() {
                        slot.get_or_insert(e);
                    }
                }
            }
        }
        bar.finish();
        if let Ok(mut slot) = first_error.lock() {
            if slot.is_none() {
                let command = std::env::args().collect::<Vec<_>>().join(" ");
                let info = RunInfo {
                    runs: vec![command.clone()],
                    command,
                    seed: args.seed,
                    wall_s: started.elapsed().as_secs_f64(),
                    jobs: args.jobs,
                    success: base_success,
                };
                if let Err(e) = write_all(&args.out, &rows, &info) {
                    *slot = Some(e);
                } else {
                    let sim: f64 = rows.iter().map(|r| r.time_s).sum();
                    println!(
                        "{} bowls in {:.0} s wall ({:.0} simulated s, {:.1}x real time per job); results in {}",
                        rows.len(),
                        info.wall_s,
                        sim,
                        sim / info.wall_s.max(1e-9) / args.jobs.max(1) as f64,
                        args.out.display()
                    );
                }
            }
        }
    });
    match first_error.into_inner() {
        Ok(Some(e)) => Err(e),
        _ => Ok(()),
    }
}

fn decisions(
    frames: usize,
    seed: u64,
    json: Option<PathBuf>,
    dump: Option<PathBuf>,
) -> anyhow::Result<()> {
    if let Some(d) = &dump {
        std::fs::create_dir_all(d)?;
    }
    let workcell = lava_config::WorkcellConfig::default();
    let world = lava_config::load_world(None, &workcell)?;
    let vision = lava_config::VisionConfig::default();
    let rt = Runtime::init(None)?;
    let nets = Networks::load(&rt, &lava_vision::default_models_dir(), 1)?;
    let mut pipe = Pipeline::new(nets, &workcell, &vision.policy);
    let bar = ProgressBar::new(frames as u64);
    let score = lava_eval::decisions::score_decisions(
        &mut pipe,
        &world,
        &workcell,
        &vision.policy,
        lava_eval::decisions::DecisionRun {
            frames,
            seed,
            dump: dump.as_deref(),
        },
        |i| bar.set_position(i as u64),
    );
    bar.finish();
    for m in &score.misses {
        println!("miss: {m}");
    }
    for (food, (n, ok)) in &score.per_food {
        println!(
            "{food:>10}: {ok}/{n} agree ({:.1} %)",
            100.0 * *ok as f64 / (*n).max(1) as f64
        );
    }
    println!(
        "decisions agreeing with the truth's: {}/{} ({:.1} %), {} without a decision (seed {seed})",
        score.agreed,
        score.frames,
        100.0 * score.rate(),
        score.errors
    );
    if let Some(path) = json {
        std::fs::write(&path, serde_json::to_string_pretty(&score)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}
