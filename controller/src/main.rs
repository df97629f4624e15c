//! `lava-controller`: LAVA's robot-side controller.

mod cmd;

use anyhow::Context;
use clap::{Parser, Subcommand};
use lava_bc::{BowlPose, TrajectoryFamily};
use lava_config::{ControllerConfig, ControllerFile};
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "lava-controller", about = "LAVA's robot-side controller")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Family {
    WallGuidedScoop,
    DirectScoop,
}

#[derive(Subcommand)]
enum Command {
    /// Run the 500 Hz feeding controller (primitive commands in over iceoryx2, servoj out).
    Run {
        /// Configuration file (TOML).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Robot (or simulator) address, overriding the configuration.
        #[arg(long)]
        host: Option<std::net::Ipv4Addr>,
        /// The trajectory library (JSON, from `fit-bc`).
        #[arg(long)]
        library: PathBuf,
        /// Write one CSV row per tick here.
        #[arg(long)]
        telemetry: Option<PathBuf>,
        /// Prefix of the iceoryx2 service names (several controllers on one machine).
        #[arg(long, default_value = "")]
        service_prefix: String,
        /// Fail instead of warning when SCHED_FIFO, mlockall or CPU pinning fail.
        #[arg(long)]
        require_rt: bool,
        /// Stop after this many seconds (default: until Ctrl-C).
        #[arg(long)]
        seconds: Option<f64>,
    },
    /// Print timing percentiles of a telemetry CSV and draw its histograms (PNG).
    Report {
        /// The telemetry CSV of `run --telemetry`.
        file: PathBuf,
    },
    /// Stream a smooth servo trajectory to the robot and count late and missed cycles.
    ServoTest {
        /// Configuration file (TOML).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Robot (or simulator) address, overriding the configuration.
        #[arg(long)]
        host: Option<std::net::Ipv4Addr>,
        /// Seconds to stream.
        #[arg(long, default_value_t = 10.0)]
        seconds: f64,
    },
    /// Record a kinesthetic demonstration (arm in freedrive) until Ctrl-C.
    RecordDemo {
        /// Configuration file (TOML).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Robot (or simulator) address, overriding the configuration.
        #[arg(long)]
        host: Option<std::net::Ipv4Addr>,
        /// Manifest to add the demonstration to (created if missing).
        #[arg(long)]
        manifest: PathBuf,
        /// CSV file name, relative to the manifest's folder.
        #[arg(long)]
        file: PathBuf,
        /// Trajectory family.
        #[arg(long, value_enum)]
        family: Family,
        /// Food in the bowl.
        #[arg(long, default_value = "unknown")]
        food: String,
        /// Food depth, m.
        #[arg(long, default_value_t = 0.04)]
        depth: f64,
        /// Bowl pose in the base frame: x,y,z (m),yaw (rad).
        #[arg(long, value_delimiter = ',', num_args = 4)]
        bowl: Option<Vec<f64>>,
        /// Stop after this many seconds even without Ctrl-C.
        #[arg(long, default_value_t = 600.0)]
        max_seconds: f64,
    },
    /// Write synthetic human-like demonstrations (deterministic per seed).
    GenDemos {
        /// Output folder (gets manifest.toml and one CSV per demonstration).
        #[arg(long)]
        out: PathBuf,
        /// Seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Demonstrations per family.
        #[arg(long, default_value_t = 25)]
        per_family: usize,
    },
    /// Fit the trajectory library (Weiszfeld median per family) from a manifest.
    FitBc {
        /// The demonstrations' manifest.
        #[arg(long)]
        manifest: PathBuf,
        /// The library file to write (JSON).
        #[arg(long)]
        out: PathBuf,
    },
    /// Plot demonstrations and their median (PNG per family).
    PlotDemos {
        /// The demonstrations' manifest.
        #[arg(long)]
        manifest: PathBuf,
        /// A fitted library (fitted in memory if absent).
        #[arg(long)]
        library: Option<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
}

fn load(
    config: &Option<PathBuf>,
    host: Option<std::net::Ipv4Addr>,
) -> anyhow::Result<ControllerConfig> {
    let mut cfg = match config {
        Some(path) => lava_config::from_file::<ControllerFile>(path)?,
        None => ControllerConfig::default(),
    };
    if let Some(h) = host {
        cfg.robot.host = h;
    }
    Ok(cfg)
}

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .init();
    match Cli::parse().command {
        Command::Run {
            config,
            host,
            library,
            telemetry,
            service_prefix,
            require_rt,
            seconds,
        } => {
            let args = cmd::run::RunArgs {
                library,
                telemetry,
                service_prefix,
                require_rt,
                seconds,
            };
            cmd::run::run(&load(&config, host)?, args)
        }
        Command::Report { file } => cmd::report::run(&file),
        Command::ServoTest {
            config,
            host,
            seconds,
        } => cmd::servo_test::run(&load(&config, host)?, seconds),
        Command::RecordDemo {
            config,
            host,
            manifest,
            file,
            family,
            food,
            depth,
            bowl,
            max_seconds,
        } => {
            let bowl = match bowl.as_deref() {
                Some([x, y, z, yaw]) => BowlPose {
                    x: *x,
                    y: *y,
                    z: *z,
                    yaw: *yaw,
                },
                Some(other) => anyhow::bail!("--bowl needs x,y,z,yaw, got {} values", other.len()),
                None => BowlPose::default(),
            };
            let family = match family {
                Family::WallGuidedScoop => TrajectoryFamily::WallGuidedScoop,
                Family::DirectScoop => TrajectoryFamily::DirectScoop,
            };
            let args = cmd::record_demo::RecordArgs {
                manifest: &manifest,
                file: &file,
                family,
                food,
                depth,
                bowl,
                max_seconds,
            };
            cmd::record_demo::run(&load(&config, host)?, args).context("record-demo")
        }
        Command::GenDemos {
            out,
            seed,
            per_family,
        } => cmd::bc::gen_demos(&out, seed, per_family),
        Command::FitBc { manifest, out } => cmd::bc::fit_bc(&manifest, &out),
        Command::PlotDemos {
            manifest,
            library,
            out,
        } => cmd::bc::plot(&manifest, library.as_deref(), &out),
    }
}
