//! `lava-controller`: LAVA's robot-side controller (`run`, `unlock`, `doctor`, `report`,
//! `servo-test` and the behaviour-cloning commands).

mod cmd;

use anyhow::Context;
use clap::{Parser, Subcommand};
use lava_bc::{BowlPose, TrajectoryFamily};
use lava_config::{ControllerConfig, WorkcellFile};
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
        /// The workcell (bowl, spoon, camera, observation pose; TOML).
        #[arg(long)]
        workcell: Option<PathBuf>,
        /// Robot (or simulator) address, overriding the configuration.
        #[arg(long)]
        host: Option<std::net::Ipv4Addr>,
        /// The trajectory library (JSON, from `fit-bc`).
        #[arg(long)]
        library: PathBuf,
        /// Write one CSV row per tick here.
        #[arg(long)]
        telemetry: Option<PathBuf>,
        /// Rotate the telemetry file at this size (MiB): FILE becomes FILE.1, two files at most.
        #[arg(long, default_value_t = 64.0)]
        telemetry_max_mib: f64,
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
    /// Recover a running controller from a protective stop (or an operator stop): the
    /// protective stop is unlocked on the robot's dashboard, a new control program is armed,
    /// the arm returns to the observation pose and the meal goes on with vision's next
    /// command. The panel's Unlock button does the same.
    Unlock {
        /// Confirm that the cause of the stop is cleared and the arm may move again.
        #[arg(long)]
        confirm: bool,
        /// Prefix of the iceoryx2 service names (as given to `run`).
        #[arg(long, default_value = "")]
        service_prefix: String,
    },
    /// Check what the compute box lacks for real-time feeding (kernel, limits, governor,
    /// isolated cores, camera, the robot's reachability and remote-control mode).
    Doctor {
        /// Configuration file (TOML).
        #[arg(long)]
        config: Option<PathBuf>,
        /// The workcell (TOML).
        #[arg(long)]
        workcell: Option<PathBuf>,
        /// Robot (or simulator) address, overriding the configuration.
        #[arg(long)]
        host: Option<std::net::Ipv4Addr>,
        /// Vision's configuration (for the camera device).
        #[arg(long)]
        vision: Option<PathBuf>,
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
        /// The workcell (bowl, spoon, camera, observation pose; TOML).
        #[arg(long)]
        workcell: Option<PathBuf>,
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
        /// The workcell (bowl, spoon, camera, observation pose; TOML).
        #[arg(long)]
        workcell: Option<PathBuf>,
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
        /// Bowl pose in the base frame: x,y,z (m),yaw (rad), e.g. -0.49,-0.13,0.05,0.
        #[arg(long, allow_hyphen_values = true, value_parser = cmd::record_demo::parse_bowl)]
        bowl: Option<BowlPose>,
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
    workcell: &Option<PathBuf>,
    host: Option<std::net::Ipv4Addr>,
) -> anyhow::Result<ControllerConfig> {
    let workcell = lava_config::from_file_or_default::<WorkcellFile>(workcell.as_deref())?;
    let mut cfg = lava_config::load_controller(config.as_deref(), &workcell)?;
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
            workcell,
            host,
            library,
            telemetry,
            telemetry_max_mib,
            service_prefix,
            require_rt,
            seconds,
        } => {
            let args = cmd::run::RunArgs {
                library,
                telemetry,
                telemetry_max_bytes: (telemetry_max_mib.clamp(0.01, 1e6) * 1048576.0) as u64,
                service_prefix,
                require_rt,
                seconds,
            };
            cmd::run::run(&load(&config, &workcell, host)?, args)
        }
        Command::Report { file } => cmd::report::run(&file),
        Command::Unlock {
            confirm,
            service_prefix,
        } => cmd::unlock::run(&service_prefix, confirm),
        Command::Doctor {
            config,
            workcell,
            host,
            vision,
        } => {
            let cfg = load(&config, &workcell, host)?;
            let vision =
                lava_config::from_file_or_default::<lava_config::VisionFile>(vision.as_deref())?;
            let device = match vision.source {
                lava_config::vision::SourceKind::V4l2 { index, .. } => Some(index),
                _ => None,
            };
            let checks = lava_controller::doctor::run_checks(&cfg, device);
            print!("{}", lava_controller::doctor::render(&checks));
            let failed = checks
                .iter()
                .filter(|c| c.level == lava_controller::doctor::Level::Fail)
                .count();
            if failed > 0 {
                eprintln!("doctor: {failed} check(s) failed");
                std::process::exit(1);
            }
            Ok(())
        }
        Command::ServoTest {
            config,
            workcell,
            host,
            seconds,
        } => cmd::servo_test::run(&load(&config, &workcell, host)?, seconds),
        Command::RecordDemo {
            config,
            workcell,
            host,
            manifest,
            file,
            family,
            food,
            depth,
            bowl,
            max_seconds,
        } => {
            let bowl = bowl.unwrap_or_default();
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
            cmd::record_demo::run(&load(&config, &workcell, host)?, args).context("record-demo")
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
