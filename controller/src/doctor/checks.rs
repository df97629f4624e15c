//! The individual checks of `lava-controller doctor`.

use super::{Check, Level};
use lava_config::ControllerConfig;
use std::net::{SocketAddr, TcpStream};
use std::path::Path;
use std::time::Duration;

fn read(path: &str) -> Option<String> {
    std::fs::read_to_string(path)
        .ok()
        .map(|s| s.trim().to_owned())
}

fn kernel() -> Check {
    let version = read("/proc/sys/kernel/version").unwrap_or_default();
    let realtime = read("/sys/kernel/realtime").is_some_and(|v| v == "1");
    if realtime || version.contains("PREEMPT_RT") {
        Check::new("PREEMPT_RT kernel", Level::Ok, version, "")
    } else {
        Check::new(
            "PREEMPT_RT kernel",
            Level::Warn,
            format!("not a PREEMPT_RT kernel ({version})"),
            "install a real-time kernel (Debian: linux-image-rt-amd64) and boot it; without it wake-ups jitter by up to milliseconds",
        )
    }
}

fn limit(resource: libc::__rlimit_resource_t) -> Option<(u64, u64)> {
    let mut r = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit(2) writes one rlimit into the struct we own; no other memory is touched.
    let rc = unsafe { libc::getrlimit(resource, &mut r) };
    (rc == 0).then_some((r.rlim_cur, r.rlim_max))
}

fn is_root() -> bool {
    // SAFETY: geteuid(2) has no arguments and cannot fail.
    unsafe { libc::geteuid() == 0 }
}

fn rtprio(priority: i32) -> Check {
    match limit(libc::RLIMIT_RTPRIO) {
        _ if is_root() => Check::new("real-time priority", Level::Ok, "running as root", ""),
        Some((cur, _)) if cur >= priority.max(0) as u64 => {
            Check::new("real-time priority", Level::Ok, format!("RLIMIT_RTPRIO {cur} >= {priority}"), "")
        }
        Some((cur, _)) => Check::new(
            "real-time priority",
            Level::Fail,
            format!("RLIMIT_RTPRIO is {cur}, the loop asks for SCHED_FIFO {priority}"),
            "run under the systemd unit (LimitRTPRIO=95), or add `lava - rtprio 95` to /etc/security/limits.d/lava.conf",
        ),
        None => Check::new("real-time priority", Level::Warn, "getrlimit failed", "check the service user's limits"),
    }
}

fn memlock() -> Check {
    match limit(libc::RLIMIT_MEMLOCK) {
        _ if is_root() => Check::new("locked memory", Level::Ok, "running as root", ""),
        Some((cur, _)) if cur == libc::RLIM_INFINITY => {
            Check::new("locked memory", Level::Ok, "RLIMIT_MEMLOCK unlimited", "")
        }
        Some((cur, _)) => Check::new(
            "locked memory",
            Level::Warn,
            format!("RLIMIT_MEMLOCK is {} KiB: mlockall will fail, page faults can stall a tick", cur / 1024),
            "run under the systemd unit (LimitMEMLOCK=infinity), or `lava - memlock unlimited` in limits.d",
        ),
        None => Check::new("locked memory", Level::Warn, "getrlimit failed", ""),
    }
}

fn governor() -> Check {
    let mut governors: Vec<String> = (0..256)
        .map_while(|i| {
            read(&format!(
                "/sys/devices/system/cpu/cpu{i}/cpufreq/scaling_governor"
            ))
        })
        .collect();
    governors.dedup();
    match governors.as_slice() {
        [] => Check::new(
            "CPU governor",
            Level::Warn,
            "no cpufreq in /sys (a VM, or frequency scaling off)",
            "on a real box: `cpupower frequency-set -g performance`",
        ),
        [g] if g == "performance" => {
            Check::new("CPU governor", Level::Ok, "performance on every CPU", "")
        }
        g => Check::new(
            "CPU governor",
            Level::Warn,
            format!("governors {}", g.join(", ")),
            "`cpupower frequency-set -g performance` (frequency changes add wake-up latency)",
        ),
    }
}

fn isolated(cpu: Option<usize>) -> Check {
    let isolated = read("/sys/devices/system/cpu/isolated").unwrap_or_default();
    if isolated.is_empty() {
        return Check::new(
            "isolated cores",
            Level::Warn,
            "no isolated CPU (isolcpus) on this kernel's command line",
            "boot with `isolcpus=N nohz_full=N` for the loop's core and set `[rt] cpu = N`",
        );
    }
    match cpu {
        Some(c) => Check::new(
            "isolated cores",
            Level::Ok,
            format!("isolated: {isolated}, loop pinned to CPU {c}"),
            "",
        ),
        None => Check::new(
            "isolated cores",
            Level::Warn,
            format!("isolated: {isolated}, loop not pinned ([rt] cpu = -1)"),
            "set `[rt] cpu` to an isolated core",
        ),
    }
}

fn camera(device: Option<u32>) -> Check {
    let Some(index) = device else {
        return Check::new(
            "camera",
            Level::Ok,
            "the configured source is not a V4L2 device",
            "",
        );
    };
    let path = format!("/dev/video{index}");
    if !Path::new(&path).exists() {
        let found: Vec<String> = (0..64)
            .map(|i| format!("/dev/video{i}"))
            .filter(|p| Path::new(p).exists())
            .collect();
        return Check::new(
            "camera",
            Level::Fail,
            format!("{path} does not exist (video devices here: {})", if found.is_empty() { "none".to_owned() } else { found.join(", ") }),
            "plug the D435i in (USB 3), and set `[camera] device` to its colour node (`v4l2-ctl --list-devices`)",
        );
    }
    match std::fs::File::open(&path) {
        Ok(_) => Check::new("camera", Level::Ok, format!("{path} opens"), ""),
        Err(e) => Check::new(
            "camera",
            Level::Fail,
            format!("{path}: {e}"),
            "add the service user to the `video` group",
        ),
    }
}

fn reachable(host: std::net::Ipv4Addr, port: u16, name: &'static str, timeout: Duration) -> Check {
    let addr = SocketAddr::from((host, port));
    match TcpStream::connect_timeout(&addr, timeout) {
        Ok(_) => Check::new(name, Level::Ok, format!("{addr} answers"), ""),
        Err(e) => Check::new(
            name,
            Level::Fail,
            format!("{addr}: {e}"),
            "check the cable and `[robot] host`; the arm must be powered on and on the same network",
        ),
    }
}

fn remote_control(cfg: &ControllerConfig) -> Check {
    let r = &cfg.robot;
    let addr = SocketAddr::from((r.host, r.dashboard_port));
    match crate::link::dashboard::Dashboard::connect(addr, r.timeout)
        .and_then(|mut d| d.command(crate::link::dashboard::DashboardCommand::IsInRemoteControl))
    {
        Ok(reply) if reply.trim() == "true" => Check::new("remote control", Level::Ok, "the arm is in remote control", ""),
        Ok(reply) => Check::new(
            "remote control",
            Level::Fail,
            format!("the dashboard says {reply:?}"),
            "on the teach pendant: switch to Remote Control (top right), so that the control program can be started",
        ),
        Err(e) => Check::new("remote control", Level::Fail, format!("dashboard: {e}"), "see the robot checks above"),
    }
}

/// Every check, for the controller configuration `cfg` and (if the camera is a V4L2 device)
/// its index.
pub fn run_checks(cfg: &ControllerConfig, v4l2_device: Option<u32>) -> Vec<Check> {
    let r = &cfg.robot;
    let mut checks = vec![
        kernel(),
        rtprio(cfg.rt.priority),
        memlock(),
        governor(),
        isolated(cfg.rt.cpu),
        camera(v4l2_device),
    ];
    let rtde = reachable(r.host, r.rtde_port, "robot RTDE", r.timeout);
    let reached = rtde.level == Level::Ok;
    checks.push(rtde);
    checks.push(reachable(
        r.host,
        r.dashboard_port,
        "robot dashboard",
        r.timeout,
    ));
    if reached {
        checks.push(remote_control(cfg));
    }
    checks
}
