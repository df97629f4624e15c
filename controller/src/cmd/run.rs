//! `lava-controller run`: the feeding controller. Loads the trajectory library, starts the
//! planner and telemetry threads (their ports first), then the real-time thread, which opens
//! the robot link and runs the 500 Hz loop until Ctrl-C / SIGTERM (or `--seconds`, counted
//! from the loop's first tick).

use anyhow::Context;
use lava_bc::{Planner, TrajectoryLibrary};
use lava_config::ControllerConfig;
use lava_controller::executor::{Executor, PlanWorker};
use lava_controller::rt::control_loop::{self, LoopParts};
use lava_controller::rt::ring::{tick_ring, RING_TICKS};
use lava_controller::rt::tick::{TickCore, TickRecord};
use lava_controller::safety::SafetyFilter;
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

    let executor = Executor::new(cfg.executor, cfg.servo.period_s, handoff);
    let filter = SafetyFilter::new(cfg.limits, cfg.servo.period_s);
    let started = Arc::new(AtomicBool::new(false));
    let parts = LoopParts {
        core: TickCore::new(executor, filter),
        cfg: cfg.clone(),
        ring,
        stop: stop.clone(),
        started: started.clone(),
        command_service: service::scoped(p, service::PRIMITIVE_COMMAND),
        operator_service: service::scoped(p, service::OPERATOR_COMMAND),
        require_rt: args.require_rt,
    };
    let rt_thread = std::thread::Builder::new()
        .name("lava-rt".to_owned())
        .spawn(move || control_loop::run(parts))
        .context("real-time thread")?;
    if let Some(seconds) = args.seconds {
        while !started.load(Ordering::Relaxed) && !rt_thread.is_finished() {
            std::thread::sleep(Duration::from_millis(5));
        }
        let until = Instant::now() + Duration::from_secs_f64(seconds.clamp(0.0, 86_400.0));
        while Instant::now() < until && !stop.load(Ordering::Relaxed) && !rt_thread.is_finished() {
            std::thread::sleep(Duration::from_millis(20));
        }
        stop.store(true, Ordering::SeqCst);
    }
    let joined = rt_thread.join();
    drain_stop.store(true, Ordering::SeqCst);
    planner_stop.store(true, Ordering::SeqCst);
    let drained = drain.join();
    let _ = planner_thread.join();
    let (link, summary) = match joined {
        Ok(r) => r.context("control loop")?,
        Err(_) => anyhow::bail!("the real-time thread panicked"),
    };
    let rt = &summary.rt;
    for failure in &rt.failures {
        tracing::warn!("real time: {failure}");
    }
    println!(
        "run: {} ticks, {} overruns, {} telemetry records dropped; PREEMPT_RT {}, SCHED_FIFO {:?}, memory locked {}, cpu {:?}, idle states held {}; fault {:?}",
        summary.ticks,
        summary.overruns,
        ring_stats.dropped(),
        rt.preempt_rt,
        rt.fifo_priority,
        rt.memory_locked,
        rt.cpu,
        rt.idle_states_held,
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
