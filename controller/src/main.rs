//! `lava-controller`: LAVA's robot-side controller.

use anyhow::Context;
use clap::{Parser, Subcommand};
use lava_config::{ControllerConfig, ControllerFile};
use std::path::PathBuf;
use std::time::Duration;

#[derive(Parser)]
#[command(name = "lava-controller", about = "LAVA's robot-side controller")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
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
}

fn load(config: &Option<PathBuf>) -> anyhow::Result<ControllerConfig> {
    Ok(match config {
        Some(path) => lava_config::from_file::<ControllerFile>(path)?,
        None => ControllerConfig::default(),
    })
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
        Command::ServoTest {
            config,
            host,
            seconds,
        } => {
            let mut cfg = load(&config)?;
            if let Some(h) = host {
                cfg.robot.host = h;
            }
            if !(seconds.is_finite() && seconds > 0.0 && seconds <= 3600.0) {
                anyhow::bail!("--seconds {seconds} is outside (0, 3600]");
            }
            let r = lava_controller::servo_test::run(&cfg, Duration::from_secs_f64(seconds))
                .with_context(|| format!("servo test against {}", cfg.robot.host))?;
            println!(
                "servo test: {} cycles in {seconds} s at {:.0} Hz: {} late (> half a period), {} missed, worst wake-up {:.0} us late; {} state packages; max tracking error {:.4} rad (lag-compensated), moved {:.3} rad",
                r.cycles, 1.0 / cfg.servo.period_s, r.late, r.missed, r.worst_late_us, r.packages, r.max_tracking_error, r.moved
            );
        }
    }
    Ok(())
}
