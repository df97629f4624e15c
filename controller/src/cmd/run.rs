//! `lava-controller run`: the feeding controller. Loads the trajectory library, starts the
//! planner and telemetry threads (their ports first), then the supervisor
//! ([`lava_controller::supervisor`]), whose real-time thread opens the robot link and runs the
//! 500 Hz loop until Ctrl-C / SIGTERM (or `--seconds`, counted from the loop's first tick).
//! The supervisor carries out the operator's unlock (`lava-controller unlock`, the panel).

use anyhow::Context;
use lava_bc::{Planner, TrajectoryLibrary};
use lava_config::ControllerConfig;
use lava_controller::executor::PlanWorker;
use lava_controller::rt::ring::{tick_ring, RING_TICKS};
use lava_controller::rt::tick::TickRecord;
use lava_controller::supervisor::{LoopRecipe, Supervisor};
use lava_controller::telemetry::TelemetryDrain;
use lava_controller::workcell::planner_config;
use lava_msg::service;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// `run`'s options.
#[derive(Debug)]
pub struct RunArgs {
    /// The trajectory library (JSON, from `fit-bc`).
    pub library: PathBuf,
    /// Telemetry CSV to write.
    pub telemetry: Option<PathBuf>,
    /// Rotate it at this size.
    pub telemetry_max_bytes: u64,
    /// Prefix of the iceoryx2 service names ("" = the standard names).
    pub service_prefix: String,
    /// Fail when real-time set-up fails.
    pub require_rt: bool,
    /// Stop after this long.
    pub seconds: Option<f64>,
}

/// Runs the controller.
pub fn run(cfg: &ControllerConfig, args: RunArgs) -> anyhow::Result<()> {
    let library = TrajectoryLibrary::load(&args.library)
        .with_context(|| format!("loading the trajectory library {}", args.library.display()))?;
    let planner = Planner::new(library, planner_config(&cfg.workcell)).context("planner")?;
    let worker = PlanWorker::new(planner, &cfg.executor);
    let handoff = Arc::new(worker.new_handoff());

    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst)).context("signal handler")?;

    let planner_stop = Arc::new(AtomicBool::new(false));
    let planner_thread = worker
        .spawn(handoff.clone(), planner_stop.clone())
        .context("planner thread")?;
    let (ring, ring_out, ring_stats) = tick_ring::<TickRecord, RING_TICKS>();
    let drain_stop = Arc::new(AtomicBool::new(false));
    let p = &args.service_prefix;
    let drain = TelemetryDrain {
        file: args.telemetry.clone(),
        file_max_bytes: args.telemetry_max_bytes,
        status_service: service::scoped(p, service::CONTROLLER_STATUS),
        telemetry_service: service::scoped(p, service::TICK_TELEMETRY),
        status_every_ticks: cfg.rt.status_every_ticks,
    }
    .spawn(ring_out, drain_stop.clone())
    .context("telemetry thread")?;

    let recipe = LoopRecipe {
        cfg: cfg.clone(),
        handoff,
        command_service: service::scoped(p, service::PRIMITIVE_COMMAND),
        operator_service: service::scoped(p, service::OPERATOR_COMMAND),
        require_rt: args.require_rt,
    };
    let mut supervisor = Supervisor::start(recipe, ring).context("real-time thread")?;
    let mut until = None;
    while !stop.load(Ordering::Relaxed) && !supervisor.finished() {
        if let (Some(seconds), None, true) = (args.seconds, until, supervisor.started()) {
            until = Some(Instant::now() + Duration::from_secs_f64(seconds.clamp(0.0, 86_400.0)));
        }
        if until.is_some_and(|u| Instant::now() >= u) {
            break;
        }
        supervisor.poll();
        std::thread::sleep(Duration::from_millis(20));
    }
    stop.store(true, Ordering::SeqCst);
    let rearms = supervisor.rearms;
    let finished = supervisor.finish();
    drain_stop.store(true, Ordering::SeqCst);
    planner_stop.store(true, Ordering::SeqCst);
    let drained = drain.join();
    let _ = planner_thread.join();
    let (link, summary) = match finished {
        Some((link, summary)) => (link.context("control loop")?, summary),
        None => anyhow::bail!("the real-time thread panicked"),
    };
    let rt = &summary.rt;
    for failure in &rt.failures {
        tracing::warn!("real time: {failure}");
    }
    println!(
        "run: {} ticks, {} overruns, {} telemetry records dropped; PREEMPT_RT {}, SCHED_FIFO {:?}, memory locked {}, cpu {:?}, idle states held {}; re-armed {} times; fault {:?}",
        summary.ticks,
        summary.overruns,
        ring_stats.dropped(),
        rt.preempt_rt,
        rt.fifo_priority,
        rt.memory_locked,
        rt.cpu,
        rt.idle_states_held,
        rearms,
        summary.fault
    );
    if let Ok(d) = drained {
        println!(
            "telemetry: {} rows, {} status messages, {} rotations{}",
            d.rows,
            d.statuses,
            d.rotations,
            if d.write_failed {
                ", a write failed (disk full?): rows after it lost"
            } else {
                ""
            }
        );
    }
    if summary.fault.is_none() {
        link.close(cfg.robot.timeout)
            .context("closing the control program")?;
    }
    Ok(())
}
