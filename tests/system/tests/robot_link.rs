//! LAVA's RTDE client against a real `lava-sim` process over real TCP.

use lava_config::ControllerConfig;
use lava_controller::link::{rtde_client, LinkError, RobotLink, ServoCommand};
use lava_controller::servo_test;
use lava_rtde::RecipeError;
use lava_system_tests::{eventually, SimProcess};
use std::io::{Read, Write};
use std::net::{Ipv4Addr, SocketAddr, TcpStream};
use std::time::{Duration, Instant};

fn config(host: Ipv4Addr) -> ControllerConfig {
    let mut cfg = ControllerConfig::default();
    cfg.robot.host = host;
    // A shared, noisy CI machine: allow the stream a few late packages before calling it
    // stale, and the control program's watchdog 100 periods.
    cfg.robot.stale_after = Duration::from_millis(250);
    cfg.servo.watchdog_periods = 100;
    cfg
}

#[test]
fn servo_stream_at_500_hz_for_10_seconds() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 101), &[]);
    let cfg = config(sim.host);
    let r = servo_test::run(&cfg, Duration::from_secs(10))
        .unwrap_or_else(|e| panic!("servo test: {e}; simulator: {}", sim.dashboard("sim stats")));
    println!(
        "servo stream: {} cycles, {} late, {} missed, worst wake-up {:.0} us late, {} state packages, max tracking error {:.4} rad",
        r.cycles, r.late, r.missed, r.worst_late_us, r.packages, r.max_tracking_error
    );
    assert_eq!(
        r.cycles, 5000,
        "every target of the 10 s trajectory is sent, late or not"
    );
    assert!(
        r.packages >= 4000,
        "only {} state packages in 10 s",
        r.packages
    );
    assert!(r.moved > 0.1, "the arm did not follow: moved {}", r.moved);
    assert!(
        r.max_tracking_error < 0.01,
        "tracking error {}",
        r.max_tracking_error
    );
    assert_eq!(sim.stat("violations"), 0);
    assert_eq!(sim.stat("targets"), r.cycles);
    assert_eq!(sim.dashboard("programState"), "STOPPED <unnamed>");
}

#[test]
fn unknown_variable_is_an_error_naming_it() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 102), &[]);
    let addr = SocketAddr::from((sim.host, 30004));
    let err = rtde_client::probe_outputs(
        addr,
        Duration::from_secs(2),
        "timestamp,actual_q,warp_factor",
    )
    .expect_err("warp_factor is not a controller variable");
    match &err {
        LinkError::Recipe(RecipeError::NotFound { name }) => assert_eq!(name, "warp_factor"),
        other => panic!("wrong error: {other}"),
    }
    assert!(err.to_string().contains("warp_factor"));
    let ok =
        rtde_client::probe_outputs(addr, Duration::from_secs(2), "timestamp,actual_q").unwrap();
    assert_eq!(ok.payload_len(), 56);
}

/// Connects a raw TCP client that has negotiated v2 and started an output stream.
fn raw_streaming_client(host: Ipv4Addr) -> TcpStream {
    let mut s = TcpStream::connect((host, 30004)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
    s.write_all(&[0, 5, b'V', 0, 2]).unwrap();
    let mut reply = [0u8; 4];
    s.read_exact(&mut reply).unwrap();
    assert_eq!(reply, [0, 4, b'V', 1]);
    s
}

fn read_until_text_message(s: &mut TcpStream) -> Option<String> {
    let mut buf = Vec::new();
    let mut chunk = [0u8; 4096];
    let deadline = Instant::now() + Duration::from_secs(3);
    while Instant::now() < deadline {
        match s.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
            Err(_) => break,
        }
    }
    let mut at = 0;
    while at + 3 <= buf.len() {
        let size = usize::from(u16::from_be_bytes([buf[at], buf[at + 1]]));
        if buf[at + 2] == b'M' && at + size <= buf.len() {
            let p = &buf[at + 3..at + size];
            let len = usize::from(p[0]);
            return Some(String::from_utf8_lossy(&p[1..1 + len]).into_owned());
        }
        at += size.max(3);
    }
    None
}

fn connection_closed(s: &mut TcpStream) -> bool {
    s.set_read_timeout(Some(Duration::from_millis(100)))
        .unwrap();
    let mut b = [0u8; 1024];
    eventually(Duration::from_secs(2), || {
        matches!(s.read(&mut b), Ok(0))
            || matches!(s.read(&mut b), Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset)
    })
}

/// Holds the arm with servo targets in a thread, counting state packages, until told to stop.
fn hold_in_background(
    mut link: RobotLink,
) -> (
    std::sync::mpsc::Sender<()>,
    std::thread::JoinHandle<(RobotLink, u64)>,
) {
    let (stop, stopped) = std::sync::mpsc::channel::<()>();
    let handle = std::thread::spawn(move || {
        let q = link.rtde.state().actual_q;
        let before = link.rtde.packages();
        while stopped.try_recv().is_err() {
            link.rtde
                .send_servo(&ServoCommand {
                    q,
                    t: 0.002,
                    lookahead: 0.1,
                    gain: 300.0,
                })
                .unwrap();
            std::thread::sleep(Duration::from_millis(2));
            link.rtde.poll().unwrap();
        }
        let received = link.rtde.packages() - before;
        (link, received)
    });
    (stop, handle)
}

#[test]
fn malformed_package_gets_a_text_message_and_only_that_connection_closes() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 103), &[]);
    let cfg = config(sim.host);
    let link = RobotLink::open(&cfg).expect("open link");
    let (stop, holder) = hold_in_background(link);
    let started = Instant::now();

    // A header with an unknown package type.
    let mut bad = raw_streaming_client(sim.host);
    bad.write_all(&[0, 4, b'X', 1]).unwrap();
    let text = read_until_text_message(&mut bad).expect("a text message");
    assert!(text.contains("unknown package type"), "{text}");
    assert!(connection_closed(&mut bad));

    // A setup-outputs package too short for its frequency.
    let mut short = raw_streaming_client(sim.host);
    short.write_all(&[0, 6, b'O', 0x40, 0x7f, 0x40]).unwrap();
    let text = read_until_text_message(&mut short).expect("a text message");
    assert!(text.contains("truncated"), "{text}");

    // A package whose header promises more than ever arrives.
    let mut truncated = raw_streaming_client(sim.host);
    truncated.write_all(&[0, 40, b'I', b'i', b'n']).unwrap();
    let text = read_until_text_message(&mut truncated).expect("a text message");
    assert!(text.contains("truncated package"), "{text}");
    assert!(connection_closed(&mut truncated));

    // Meanwhile the well-behaved client kept receiving state and servoing.
    stop.send(()).unwrap();
    let (link, received) = holder.join().unwrap();
    let expected = started.elapsed().as_secs_f64() * 500.0;
    assert!(
        received as f64 > 0.5 * expected,
        "the other client's stream stalled: {received} of ~{expected:.0}"
    );
    assert!(
        link.rtde.state().is_operational(),
        "{:?}",
        link.rtde.state()
    );
    link.close(Duration::from_secs(2)).unwrap();
}

#[test]
fn dropped_connection_is_a_typed_error_not_a_hang() {
    let mut sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 104), &[]);
    let cfg = config(sim.host);
    let mut link = RobotLink::open(&cfg).expect("open link");
    sim.kill();
    let started = Instant::now();
    let err = loop {
        let q = link.rtde.state().actual_q;
        let step = (|| -> Result<(), LinkError> {
            link.rtde.poll()?;
            link.rtde.send_servo(&ServoCommand {
                q,
                t: 0.002,
                lookahead: 0.1,
                gain: 300.0,
            })?;
            link.rtde
                .check_fresh(Instant::now(), cfg.robot.stale_after)?;
            Ok(())
        })();
        if let Err(e) = step {
            break e;
        }
        assert!(
            started.elapsed() < Duration::from_secs(2),
            "no error 2 s after the robot died"
        );
        std::thread::sleep(Duration::from_millis(2));
    };
    assert!(
        matches!(
            err,
            LinkError::Closed { .. } | LinkError::Io { .. } | LinkError::Stale { .. }
        ),
        "unexpected error: {err}"
    );
    println!(
        "dropped connection reported after {:?}: {err}",
        started.elapsed()
    );
}

#[test]
fn connecting_to_nothing_is_a_connect_error() {
    let addr = SocketAddr::from((Ipv4Addr::new(127, 0, 0, 105), 30004));
    let err = lava_controller::link::RtdeClient::connect(addr, Duration::from_millis(500), 500.0)
        .unwrap_err();
    assert!(matches!(err, LinkError::Connect { .. }), "{err}");
    assert!(err.to_string().contains("127.0.0.105:30004"));
}

#[test]
fn a_jump_servoj_cannot_follow_protective_stops_until_unlocked() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 106), &[]);
    let cfg = config(sim.host);
    let mut link = RobotLink::open(&cfg).expect("open link");
    let mut q = link.rtde.state().actual_q;
    q[2] += 1.5; // 1.5 rad in 2 ms = 750 rad/s: no servo law follows that
    link.rtde
        .send_servo(&ServoCommand {
            q,
            t: 0.002,
            lookahead: 0.1,
            gain: 300.0,
        })
        .unwrap();
    link.rtde
        .wait_for(Duration::from_secs(1), "protective stop", None, |s| {
            s.safety_mode == 3
        })
        .expect("protective stop");
    assert_eq!(sim.stat("protective_stops"), 1);
    assert_eq!(
        sim.dashboard("safetystatus"),
        "Safetystatus: PROTECTIVE_STOP"
    );
    link.dashboard.unlock_protective_stop().unwrap();
    link.rtde
        .wait_for(Duration::from_secs(1), "normal", None, |s| {
            s.safety_mode == 1
        })
        .expect("unlocked");
    drop(link);
    // The program ended with the stop: a new link uploads it again and works.
    let link = RobotLink::open(&cfg).expect("reopen after unlock");
    link.close(Duration::from_secs(2)).unwrap();
}

#[test]
fn an_unknown_script_is_refused_and_the_program_stays_stopped() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 107), &[]);
    let mut s = TcpStream::connect((sim.host, 30002)).unwrap();
    s.write_all(b"def dance():\n  movej([0,0,0,0,0,0])\nend\n")
        .unwrap();
    s.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
    let mut reply = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(s), &mut reply).unwrap();
    assert!(
        reply.contains("script refused") && reply.contains("def dance()"),
        "{reply}"
    );
    assert_eq!(sim.stat("scripts_refused"), 1);
    assert_eq!(sim.dashboard("programState"), "STOPPED <unnamed>");
}

#[test]
fn the_watchdog_stops_the_program_when_commands_stop() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 108), &[]);
    let cfg = config(sim.host);
    let mut link = RobotLink::open(&cfg).expect("open link");
    // Stop sending: within the watchdog's 10 periods (20 ms) the program stops by itself.
    let stopped = link
        .rtde
        .wait_for(Duration::from_secs(1), "watchdog stop", None, |s| {
            s.runtime_state == 1
        });
    assert!(stopped.is_ok(), "the program kept running without commands");
    assert_eq!(sim.stat("watchdog_stops"), 1);
}

#[test]
fn a_protocol_v1_controller_is_driven_through_the_fallback() {
    let dir = std::env::temp_dir().join(format!("lava-v1-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sim-v1.toml");
    std::fs::write(&file, "[controller]\nmax_protocol_version = 1\n").unwrap();
    let sim = SimProcess::start(
        Ipv4Addr::new(127, 0, 0, 109),
        &["--config", file.to_str().unwrap()],
    );
    let cfg = config(sim.host);
    let link = RobotLink::open(&cfg).expect("open link over protocol v1");
    assert_eq!(link.rtde.version(), lava_rtde::ProtocolVersion::V1);
    assert!(link.rtde.state().is_operational());
    link.close(Duration::from_secs(2)).unwrap();
}

#[test]
fn an_emergency_stopped_robot_is_refused_until_released_powered_and_braked_off() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 111), &[]);
    let cfg = config(sim.host);
    assert_eq!(
        sim.dashboard("sim emergency stop"),
        "Emergency stop pressed"
    );
    assert_eq!(
        sim.dashboard("safetymode"),
        "Safetymode: ROBOT_EMERGENCY_STOP"
    );
    assert_eq!(sim.dashboard("robotmode"), "Robotmode: POWER_OFF");
    let err = RobotLink::open(&cfg).unwrap_err();
    assert!(
        matches!(
            err,
            LinkError::RobotNotReady {
                robot_mode: 3,
                safety_mode: 7,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("release it"), "{err}");
    // Unlocking a protective stop or powering on does nothing while the button is pressed.
    assert!(sim
        .dashboard("unlock protective stop")
        .contains("emergency stopped"));
    assert!(sim.dashboard("power on").starts_with("Failed"));
    assert_eq!(sim.dashboard("robotmode"), "Robotmode: POWER_OFF");
    sim.dashboard("sim release emergency stop");
    let err = RobotLink::open(&cfg).unwrap_err();
    assert!(err.to_string().contains("power on"), "{err}");
    assert_eq!(sim.dashboard("power on"), "Powering on");
    assert_eq!(sim.dashboard("robotmode"), "Robotmode: IDLE");
    assert_eq!(sim.dashboard("brake release"), "Brake releasing");
    assert_eq!(sim.dashboard("robotmode"), "Robotmode: RUNNING");
    let link = RobotLink::open(&cfg).expect("open after the recovery");
    link.close(Duration::from_secs(2)).unwrap();
    assert_eq!(sim.stat("emergency_stops"), 1);
}
