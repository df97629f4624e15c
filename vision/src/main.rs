//! `lava-vision`: the vision coprocessor.
//!
//! * `lava-vision eval --dataset DIR [--dataset DIR ...] [--models DIR] [--threads N] [--json FILE]`:
//!   loads the three models through ONNX Runtime and reports each network's accuracy on
//!   datasets `lava-sim dataset` wrote (the dataset's files say which network it is for).
//!   `--record` writes the figures into the cards' `[metrics.eval]` tables.
//! * `lava-vision check [--models DIR]`: loads, checks and warms up the three models and
//!   prints their cards' inputs.
//!
//! ONNX Runtime comes from `ORT_DYLIB_PATH` (set by `.cargo/config.toml` for cargo; scripts
//! export it) or `--ort-lib FILE`.

use anyhow::Context;
use clap::{Parser, Subcommand};
use lava_vision::eval::evaluate;
use lava_vision::nets::{LazyNetworks, Networks};
use lava_vision::runtime::Runtime;
use std::path::PathBuf;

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
    let dir = cli.models.unwrap_or_else(lava_vision::default_models_dir);
    tracing::info!(library = %rt.library().display(), models = %dir.display(), "ONNX Runtime loaded");
    match cli.command {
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
