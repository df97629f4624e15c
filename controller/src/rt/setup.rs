//! Real-time set-up of the calling thread: memory locking (mlockall), SCHED_FIFO at a
//! priority for this thread only, CPU affinity, no timer slack; the process-wide PM QoS
//! request that keeps the CPUs out of deep idle states (`/dev/cpu_dma_latency` held at 0 us,
//! as cyclictest does: waking from a deep C-state costs tens to hundreds of microseconds);
//! and whether the kernel is PREEMPT_RT.
//!
//! Invariant: each step either succeeds or is reported in [`RtReport`] with its OS error;
//! with `require` set the first failure of mlockall, SCHED_FIFO or pinning is returned as an
//! [`RtSetupError`] instead (the PM QoS request and the timer slack are best effort: a box
//! without cpuidle has no such device). The request lasts as long as the [`RtHold`].

use lava_config::RtParams;
use thiserror::Error;

/// A real-time step that failed while it was required.
#[derive(Debug, Error)]
pub enum RtSetupError {
    /// mlockall failed.
    #[error("mlockall failed: {0} (run as root or raise RLIMIT_MEMLOCK)")]
    LockMemory(std::io::Error),
    /// SCHED_FIFO failed.
    #[error(
        "SCHED_FIFO priority {priority} failed: {source} (run as root or raise RLIMIT_RTPRIO)"
    )]
    Scheduler {
        /// Priority asked for.
        priority: i32,
        /// OS error.
        source: std::io::Error,
    },
    /// sched_setaffinity failed.
    #[error("pinning to CPU {cpu} failed: {source}")]
    Affinity {
        /// CPU asked for.
        cpu: usize,
        /// OS error.
        source: std::io::Error,
    },
}

/// What the set-up achieved.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RtReport {
    /// Memory locked.
    pub memory_locked: bool,
    /// SCHED_FIFO priority in force, if any.
    pub fifo_priority: Option<i32>,
    /// CPU pinned to, if any.
    pub cpu: Option<usize>,
    /// The kernel is PREEMPT_RT.
    pub preempt_rt: bool,
    /// `/dev/cpu_dma_latency` is held at 0 us.
    pub idle_states_held: bool,
    /// Steps that failed (empty when all succeeded), for a warning.
    pub failures: Vec<String>,
}

/// What must stay alive while the loop runs: the PM QoS request.
#[derive(Debug, Default)]
pub struct RtHold {
    _cpu_dma_latency: Option<std::fs::File>,
}

/// Asks for 0 us wake-up latency from idle states (kept while the file stays open).
fn hold_idle_states(report: &mut RtReport) -> Option<std::fs::File> {
    use std::io::Write;
    let path = "/dev/cpu_dma_latency";
    let held = std::fs::OpenOptions::new()
        .write(true)
        .open(path)
        .and_then(|mut f| f.write_all(&0i32.to_ne_bytes()).map(|()| f));
    match held {
        Ok(f) => {
            report.idle_states_held = true;
            Some(f)
        }
        Err(e) => {
            report
                .failures
                .push(format!("{path}: {e} (idle states not held)"));
            None
        }
    }
}

/// Applies `params` to the calling thread. Without `require`, failures are collected in the
/// report; with it, the first failure is returned.
pub fn apply(params: &RtParams, require: bool) -> Result<(RtReport, RtHold), RtSetupError> {
    let mut report = RtReport {
        preempt_rt: kernel_is_preempt_rt(),
        ..RtReport::default()
    };
    let hold = RtHold {
        _cpu_dma_latency: hold_idle_states(&mut report),
    };
    // SAFETY: prctl(PR_SET_TIMERSLACK) takes a plain integer and affects only this thread
    // (an RT thread has no slack anyway; this covers the SCHED_OTHER fallback).
    unsafe { libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong) };
    if params.lock_memory {
        // SAFETY: mlockall takes only flags and touches no memory of ours.
        let rc = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) };
        if rc == 0 {
            report.memory_locked = true;
        } else {
            let e = RtSetupError::LockMemory(std::io::Error::last_os_error());
            fail(&mut report, e, require)?;
        }
    }
    if let Some(cpu) = params.cpu {
        // SAFETY: `set` is a plain bit set, zero-initialised and then filled by CPU_SET
        // (which checks the index against the set size); pid 0 is the calling thread.
        let rc = unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            libc::CPU_SET(cpu, &mut set);
            libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set)
        };
        if rc == 0 {
            report.cpu = Some(cpu);
        } else {
            let source = std::io::Error::last_os_error();
            fail(&mut report, RtSetupError::Affinity { cpu, source }, require)?;
        }
    }
    let param = libc::sched_param {
        sched_priority: params.priority,
    };
    // SAFETY: `param` is a valid sched_param; pthread_self() is the calling thread, so only
    // this thread's policy changes, not the process's.
    let rc = unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
    if rc == 0 {
        report.fifo_priority = Some(params.priority);
    } else {
        let e = RtSetupError::Scheduler {
            priority: params.priority,
            source: std::io::Error::from_raw_os_error(rc),
        };
        fail(&mut report, e, require)?;
    }
    Ok((report, hold))
}

fn fail(report: &mut RtReport, e: RtSetupError, require: bool) -> Result<(), RtSetupError> {
    if require {
        return Err(e);
    }
    report.failures.push(e.to_string());
    Ok(())
}

/// True when the running kernel is PREEMPT_RT (`uname -v` or `/sys/kernel/realtime`).
pub fn kernel_is_preempt_rt() -> bool {
    if std::fs::read_to_string("/sys/kernel/realtime").is_ok_and(|s| s.trim() == "1") {
        return true;
    }
    std::fs::read_to_string("/proc/sys/kernel/version").is_ok_and(|v| v.contains("PREEMPT_RT"))
}
