//! `lava-sim`: the simulated UR5e. `lava-sim serve [--config FILE] [--bind ADDR]`.

use anyhow::Context;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "lava-sim",
    about = "A simulated UR5e controller speaking real RTDE"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Serve RTDE, dashboard and script ports until killed.
    Serve {
        /// Configuration file (TOML); defaults apply without one.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Address to bind, overriding the configuration (e.g. 127.0.0.2).
        #[arg(long)]
        bind: Option<std::net::Ipv4Addr>,
    },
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
        Command::Serve { config, bind } => {
            let mut cfg = match &config {
                Some(path) => lava_config::from_file::<lava_config::SimFile>(path)?,
                None => lava_config::SimConfig::default(),
            };
            if let Some(addr) = bind {
                cfg.bind = addr;
            }
            let server = lava_sim::Server::start(cfg.clone())
                .with_context(|| format!("cannot bind the simulator's ports on {}", cfg.bind))?;
            println!("lava-sim ready on {} (rtde {})", cfg.bind, server.addrs[0]);
            use std::io::Write;
            std::io::stdout().flush()?;
            loop {
                std::thread::park();
            }
        }
    }
}
