//! `lava-vision`: the vision coprocessor.
//!
//! * `lava-vision eval --dataset DIR [--dataset DIR ...] [--models DIR] [--threads N] [--json FILE]`:
//!   loads the three models through ONNX Runtime and reports each network's accuracy on
//!   datasets `lava-sim dataset` wrote (the dataset's files say which network it is for).
//!   `--record` writes the figures into the cards' `[metrics.eval]` tables.
//! * `lava-vision check [--models DIR]`: loads, checks and warms up the three models and
//!   prints their cards' inputs.
//! * `lava-vision run [--config config/vision.toml] [--workcell config/workcell.toml]
//!   [--overlays DIR] [--service-prefix P] [--camera-service NAME | --video FILE | --folder DIR]
//!   [--seconds S]`: the live loop (see [`lava_vision::live`]): one JSON line per decision on
//!   stdout, until the bowl is done.
//! * `lava-vision infer IMAGE... [--json] [--overlays DIR] [--workcell FILE]`: the same
//!   decision on image files, taken from the workcell's observation pose.
//!
//! ONNX Runtime comes from `ORT_DYLIB_PATH` (set by `.cargo/config.toml` for cargo; scripts
//! export it) or `--ort-lib FILE`.

use anyhow::Context;
use clap::{Parser, Subcommand};
use lava_config::vision::SourceKind;
use lava_config::{VisionConfig, VisionFile, WorkcellConfig, WorkcellFile};
use lava_vision::camera_pose::camera_pose;
use lava_vision::eval::evaluate;
use lava_vision::live::LiveOptions;
use lava_vision::nets::{LazyNetworks, Networks};
use lava_vision::pipeline::{FrameView, Pipeline};
use lava_vision::policy::PolicyKind;
use lava_vision::preprocess::Image;
use lava_vision::runtime::Runtime;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Parser)]
#[command(name = "lava-vision", about = "LAVA's vision coprocessor")]
struct Cli {
    /// The ONNX Runtime library (default: $ORT_DYLIB_PATH).
    #[arg(long, global = true)]
    ort_lib: Option<PathBuf>,
    /// The models directory (cards and ONNX files).
    #[arg(long, global = true)]
    models: Option<PathBuf>,
    /// ONNX Runtime intra-op threads per model.
    #[arg(long, global = true, default_value_t = 1)]
    threads: usize,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Accuracy of each network on simulator datasets.
    Eval {
        /// A dataset directory (repeat for several).
        #[arg(long, required = true)]
        dataset: Vec<PathBuf>,
        /// Also write the figures as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Record the figures in each evaluated network's model card (`[metrics.eval]`).
        #[arg(long)]
        record: bool,
    },
    /// Load, check and warm up the models.
    Check,
    /// The live loop: look, decide, publish, wait for the controller, until the bowl is done
    /// (or, with --wait-for-start, meal after meal as the operator starts them).
    Run {
        /// Vision configuration (TOML); defaults apply without one.
        #[arg(long)]
        config: Option<PathBuf>,
        /// The workcell (TOML); defaults apply without one.
        #[arg(long)]
        workcell: Option<PathBuf>,
        /// Write one decision picture (PNG) per decision here.
        #[arg(long)]
        overlays: Option<PathBuf>,
        /// Prefix of the iceoryx2 service names (as given to lava-controller).
        #[arg(long, default_value = "")]
        service_prefix: String,
        /// Frames from this iceoryx2 service (overrides the configured source).
        #[arg(long, conflicts_with_all = ["video", "folder"])]
        camera_service: Option<String>,
        /// Frames from this video file (overrides the configured source).
        #[arg(long, conflicts_with = "folder")]
        video: Option<PathBuf>,
        /// Frames from this folder of images (overrides the configured source).
        #[arg(long)]
        folder: Option<PathBuf>,
        /// Stop after this many seconds.
        #[arg(long)]
        seconds: Option<f64>,
        /// The policy: lava, or one of the paper's baselines lava-low and fts.
        #[arg(long, default_value = "lava", value_parser = parse_policy)]
        policy: PolicyKind,
        /// A simulator's dashboard (address) that turns the bowl when LAVA-low asks a person
        /// to (`sim rotate bowl DEG`); without it vision asks in its log.
        #[arg(long)]
        turn_bowl_dashboard: Option<std::net::Ipv4Addr>,
        /// Wait for the operator's start (the panel's Start button) before each meal, and
        /// keep running after a bowl is done (default: start at once, end with the bowl).
        #[arg(long)]
        wait_for_start: bool,
    },
    /// Decide on image files, as seen from the workcell's observation pose.
    Infer {
        /// The images (640 x 480).
        #[arg(required = true)]
        images: Vec<PathBuf>,
        /// Vision configuration (TOML; its policy section).
        #[arg(long)]
        config: Option<PathBuf>,
        /// The workcell (TOML).
        #[arg(long)]
        workcell: Option<PathBuf>,
        /// One JSON object per image instead of a line of text.
        #[arg(long)]
        json: bool,
        /// Write a decision picture (PNG) per image here.
        #[arg(long)]
        overlays: Option<PathBuf>,
        /// The policy: lava, lava-low or fts.
        #[arg(long, default_value = "lava", value_parser = parse_policy)]
        policy: PolicyKind,
    },
}

fn parse_policy(name: &str) -> Result<PolicyKind, String> {
    PolicyKind::parse(name).ok_or_else(|| format!("unknown policy {name:?}: lava, lava-low or fts"))
}

/// The vision configuration and the folder its relative paths start from.
fn vision_config(path: &Option<PathBuf>) -> anyhow::Result<(VisionConfig, PathBuf)> {
    let cfg = lava_config::from_file_or_default::<VisionFile>(path.as_deref())?;
    let base = path
        .as_ref()
        .and_then(|p| p.parent().map(|d| d.to_path_buf()))
        .unwrap_or_else(|| PathBuf::from("."));
    Ok((cfg, base))
}

fn models_dir(cli: &Option<PathBuf>, cfg: &VisionConfig, base: &std::path::Path) -> PathBuf {
    match (cli, &cfg.models_dir) {
        (Some(d), _) => d.clone(),
        (None, Some(d)) if d.is_absolute() => d.clone(),
        (None, Some(d)) => base.join(d),
        (None, None) => lava_vision::default_models_dir(),
    }
}

fn pipeline(
    rt: &Runtime,
    dir: &std::path::Path,
    threads: usize,
    cfg: &VisionConfig,
    workcell: &WorkcellConfig,
) -> anyhow::Result<Pipeline> {
    let nets = Networks::load(rt, dir, threads)
        .with_context(|| format!("cannot load the models in {}", dir.display()))?;
    Ok(Pipeline::new(nets, workcell, &cfg.policy))
}

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    let rt = Runtime::init(cli.ort_lib.as_deref())?;
    let models = cli.models.clone();
    let dir = cli.models.unwrap_or_else(lava_vision::default_models_dir);
    tracing::info!(library = %rt.library().display(), "ONNX Runtime loaded");
    match cli.command {
        Command::Run {
            config,
            workcell,
            overlays,
            service_prefix,
            camera_service,
            video,
            folder,
            seconds,
            policy,
            turn_bowl_dashboard,
            wait_for_start,
        } => {
            let (mut cfg, base) = vision_config(&config)?;
            let workcell = lava_config::from_file_or_default::<WorkcellFile>(workcell.as_deref())?;
            if let Some(service) = camera_service {
                cfg.source = SourceKind::Iceoryx2 { service };
            } else if let Some(path) = video {
                cfg.source = SourceKind::Video { path };
            } else if let Some(path) = folder {
                cfg.source = SourceKind::Folder { path };
            }
            let dir = models_dir(&models, &cfg, &base);
            let mut pipe = pipeline(&rt, &dir, cli.threads.max(cfg.threads), &cfg, &workcell)?
                .with_policy(policy);
            let stop = Arc::new(AtomicBool::new(false));
            let flag = stop.clone();
            ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
                .context("signal handler")?;
            let source = lava_vision::source::open(&cfg.source, &base)?;
            tracing::info!(source = %source.describe(), models = %dir.display(), "vision running");
            let opts = LiveOptions {
                service_prefix,
                overlays,
                max_seconds: seconds,
                timing: cfg.live,
                turn_bowl_dashboard,
                wait_for_start,
            };
            let s = lava_vision::live::run(&mut pipe, &workcell, source, opts, stop)?;
            eprintln!(
                "vision: {} frames ({} bad), {} decisions, {} without a decision; bowl done: {}; meals started by the operator: {}",
                s.frames, s.bad_frames, s.decisions, s.errors, s.bowl_done, s.meals_started
            );
        }
        Command::Infer {
            images,
            config,
            workcell,
            json,
            overlays,
            policy,
        } => {
            let (cfg, base) = vision_config(&config)?;
            let workcell = lava_config::from_file_or_default::<WorkcellFile>(workcell.as_deref())?;
            let dir = models_dir(&models, &cfg, &base);
            let mut pipe = pipeline(&rt, &dir, cli.threads, &cfg, &workcell)?.with_policy(policy);
            if let Some(d) = &overlays {
                std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
            }
            let pose = camera_pose(&workcell.observation_q, &workcell.camera);
            let mut failed = 0;
            for (i, path) in images.iter().enumerate() {
                match infer_one(
                    &mut pipe,
                    path,
                    i as u64 + 1,
                    pose,
                    &workcell,
                    json,
                    &overlays,
                ) {
                    Ok(()) => {}
                    Err(e) => {
                        failed += 1;
                        eprintln!("{}: {e:#}", path.display());
                    }
                }
            }
            if failed > 0 {
                anyhow::bail!("{failed} of {} images gave no decision", images.len());
            }
        }
        Command::Check => {
            let nets = Networks::load(&rt, &dir, cli.threads)
                .with_context(|| format!("cannot load the models in {}", dir.display()))?;
            for card in [
                &nets.scoopnet.model.card,
                &nets.targetnet.model.card,
                &nets.depthnet.model.card,
            ] {
                println!(
                    "{}: {} input {:?} {}x{}, outputs {:?}",
                    card.name.as_str(),
                    card.onnx.display(),
                    card.input.name,
                    card.input.width,
                    card.input.height,
                    card.outputs
                        .iter()
                        .map(|o| o.name.as_str())
                        .collect::<Vec<_>>()
                );
            }
        }
        Command::Eval {
            dataset,
            json,
            record,
        } => {
            let command = std::env::args().collect::<Vec<_>>().join(" ");
            let mut nets = LazyNetworks::new(&rt, &dir, cli.threads);
            let mut reports = Vec::new();
            for d in &dataset {
                let r = evaluate(&mut nets, d, true)
                    .with_context(|| format!("evaluating {}", d.display()))?;
                println!("{} ({})", r.summary(), d.display());
                if record {
                    lava_vision::eval::record::record(&dir, &r, d, &command)?;
                }
                reports.push(r);
            }
            if let Some(path) = json {
                std::fs::write(&path, serde_json::to_string_pretty(&reports)?)
                    .with_context(|| format!("writing {}", path.display()))?;
            }
        }
    }
    Ok(())
}

/// Decides on one image file and prints the decision.
fn infer_one(
    pipe: &mut Pipeline,
    path: &Path,
    sequence: u64,
    pose: [f64; 16],
    workcell: &WorkcellConfig,
    json: bool,
    overlays: &Option<PathBuf>,
) -> anyhow::Result<()> {
    let image = Image::read(path)?;
    let capture_ns = lava_msg::clock::now_ns();
    let view = FrameView {
        sequence,
        capture_ns,
        width: lava_msg::frame::FRAME_WIDTH,
        height: lava_msg::frame::FRAME_HEIGHT,
        rgb: image.rgb(),
        intrinsics: workcell.camera.intrinsics,
        camera_pose: pose,
    };
    let outcome = pipe.decide(&view)?;
    let cmd = outcome.command(sequence, capture_ns);
    if json {
        let mut v = lava_vision::decision_json(&cmd, sequence, &outcome, capture_ns);
        v["file"] = serde_json::Value::String(path.display().to_string());
        println!("{v}");
    } else {
        println!(
            "{}: {}",
            path.display(),
            lava_vision::overlay::caption(&outcome).join("; ")
        );
    }
    if let Some(dir) = overlays {
        let name = path
            .file_stem()
            .map_or("image".into(), |s| s.to_string_lossy());
        pipe.write_overlay(&dir.join(format!("{name}_decision.png")), &view, &outcome)?;
    }
    Ok(())
}
