//! Security of the box: the iceoryx2 services are per deployment. A controller started with one
//! `--service-prefix` takes no command published under another prefix (a second instance on the
//! box, a test, a stray tool), and takes one published under its own.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_msg::ControllerState as S;
use lava_system_tests::controller::{ControllerProcess, PublisherProcess, Watch};
use lava_system_tests::SimProcess;
use std::net::Ipv4Addr;
use std::time::Duration;

const DIRECT: u32 = 3;

#[test]
fn a_command_under_another_prefix_never_reaches_the_controller() {
    let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, 201), &[]);
    let ours = format!("lava-prefix-{}-a", std::process::id());
    let theirs = format!("lava-prefix-{}-b", std::process::id());
    let mut watch = Watch::new(&ours);
    let ctl = ControllerProcess::start(sim.host, &ours, "");
    assert!(
        watch.until(Duration::from_secs(30), |s| s.state
            == S::WaitCommand as u32),
        "never waited: {watch:?}\n{}",
        ctl.log_text()
    );
    let mut stranger = PublisherProcess::start(&theirs);
    stranger.send(DIRECT, [0.03, 0.0, 0.0]);
    watch.until(Duration::from_secs(3), |_| false);
    let last = watch.last.unwrap();
    assert_eq!(
        (
            last.executing,
            last.last_finished,
            last.last_refused,
            last.scoops
        ),
        (0, 0, 0, 0),
        "a command from another prefix reached the controller: {last:?}"
    );
    assert_eq!(last.state, S::WaitCommand as u32);
    assert_eq!(sim.stat("violations"), 0);
    // Under its own prefix a command is taken.
    let mut own = PublisherProcess::start(&ours);
    let seq = own.send(DIRECT, [0.03, 0.0, 0.0]);
    assert!(
        watch.until(Duration::from_secs(10), |s| s.executing == seq
            || s.last_finished == seq
            || s.last_refused == seq),
        "its own command was not taken: {watch:?}"
    );
}
