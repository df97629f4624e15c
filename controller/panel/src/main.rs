//! `lava-panel`: the operator panel, a separate process so that nothing on the web side can
//! touch the 500 Hz loop. It serves one local page (assets embedded) that shows the live
//! camera, vision's last decision drawn over its frame, the controller's state as a timeline,
//! vision's state and the meal's tally, and lets a person pause, resume and stop a meal and
//! unlock after a protective or operator stop, with a confirmation (typed iceoryx2 messages
//! to `lava-controller`: [`lava_msg::operator::OperatorCommand`]), start a meal, choose the
//! next piece by tapping it, and switch to "ask before each bite" and approve each proposed
//! bite (to `lava-vision`: [`lava_msg::operator::VisionRequest`]).
//!
//! Binds 127.0.0.1:8088 by default. Any other address needs `--token-file`: control requests
//! then carry that token (`X-Lava-Token`), and a page without it is read-only. Prints
//! `lava-panel ready on http://ADDR` once it listens; SIGINT or SIGTERM end it.

mod bus;
mod jpeg;
mod view;
mod web;

use anyhow::Context;
use clap::Parser;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The operator panel: a local web page to watch and steer a meal.
#[derive(Debug, Parser)]
#[command(name = "lava-panel", version)]
struct Args {
    /// Address to serve on (a non-loopback one needs --token-file).
    #[arg(long, default_value = "127.0.0.1:8088")]
    bind: SocketAddr,
    /// File whose first line is the token control requests must carry.
    #[arg(long)]
    token_file: Option<PathBuf>,
    /// Prefix of the controller's and vision's iceoryx2 services.
    #[arg(long, default_value = "")]
    service_prefix: String,
    /// The camera's iceoryx2 service.
    #[arg(long, default_value = lava_msg::service::CAMERA_FRAME)]
    camera_service: String,
    /// The simulator's truth service (the meal's tally on the simulator).
    #[arg(long, default_value = lava_msg::service::SIM_TRUTH)]
    truth_service: String,
    /// Preview frames per second sent to the page at most.
    #[arg(long, default_value_t = 5.0)]
    preview_fps: f64,
}

/// The token from `path`: its first line, at least 16 characters.
fn read_token(path: &std::path::Path) -> anyhow::Result<String> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading the token file {}", path.display()))?;
    let token = text.lines().next().unwrap_or("").trim().to_owned();
    anyhow::ensure!(
        token.len() >= 16,
        "token file {}: the token must be at least 16 characters, found {}",
        path.display(),
        token.len()
    );
    Ok(token)
}

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    let args = Args::parse();
    let token = args.token_file.as_deref().map(read_token).transpose()?;
    anyhow::ensure!(
        args.bind.ip().is_loopback() || token.is_some(),
        "--bind {}: a non-loopback address needs --token-file (control requests must carry its token)",
        args.bind
    );
    let stop = Arc::new(AtomicBool::new(false));
    let bus = bus::spawn(
        bus::BusConfig {
            service_prefix: args.service_prefix.clone(),
            camera_service: args.camera_service.clone(),
            truth_service: args.truth_service.clone(),
            preview_fps: args.preview_fps,
        },
        stop.clone(),
    )
    .context("bus thread")?;
    let state = Arc::new(web::AppState {
        latest: bus.latest.clone(),
        requests: Mutex::new(bus.requests.clone()),
        token,
        bucket: Mutex::new((Instant::now(), web::CONTROL_PER_SECOND)),
    });
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("tokio runtime")?;
    let served = runtime.block_on(serve(args.bind, state));
    stop.store(true, Ordering::SeqCst);
    match bus.thread.join() {
        Ok(r) => r.context("bus thread")?,
        Err(_) => anyhow::bail!("the bus thread panicked"),
    }
    served
}

async fn serve(addr: SocketAddr, state: Arc<web::AppState>) -> anyhow::Result<()> {
    let listener = tokio::net::TcpListener::bind(addr)
        .await
        .with_context(|| format!("binding {addr}"))?;
    println!("lava-panel ready on http://{}", listener.local_addr()?);
    axum::serve(listener, web::router(state))
        .with_graceful_shutdown(shutdown())
        .await
        .context("serving")
}

async fn shutdown() {
    let mut term = match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
        Ok(s) => s,
        Err(e) => {
            tracing::warn!("no SIGTERM handler: {e}");
            let _ = tokio::signal::ctrl_c().await;
            return;
        }
    };
    tokio::select! {
        _ = tokio::signal::ctrl_c() => {}
        _ = term.recv() => {}
    }
    tracing::info!("lava-panel stopping");
}
