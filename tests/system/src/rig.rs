//! The fault matrix's rig: a `lava-sim` process, a `lava-controller run` process, a command
//! publisher standing in for vision, and a status watch, all under one service prefix, with
//! the controller waiting for its first command when [`Rig::start`] returns.

use crate::controller::{scratch, ControllerProcess, PublisherProcess, Watch};
use crate::SimProcess;
use lava_msg::ControllerState as S;
use std::net::Ipv4Addr;
use std::path::Path;
use std::time::Duration;

/// The direct scoop's wire kind (the fault matrix's usual primitive).
pub const DIRECT: u32 = 3;

/// Simulator, controller, publisher and watch.
#[derive(Debug)]
pub struct Rig {
    /// The simulator.
    pub sim: SimProcess,
    /// The controller.
    pub ctl: ControllerProcess,
    /// Publishes primitive commands.
    pub publisher: PublisherProcess,
    /// The controller's status and telemetry.
    pub watch: Watch,
    /// The iceoryx2 service prefix.
    pub prefix: String,
}

impl Rig {
    /// Starts everything on 127.0.0.`last_octet` with the tests' controller configuration
    /// plus `extra_config`.
    pub fn start(last_octet: u8, extra_config: &str) -> Rig {
        let telemetry = scratch(&Rig::prefix_for(last_octet)).join("telemetry.csv");
        Rig::start_with_telemetry(last_octet, extra_config, &telemetry)
    }

    /// [`Rig::start`] with the controller's telemetry written to `telemetry`.
    pub fn start_with_telemetry(last_octet: u8, extra_config: &str, telemetry: &Path) -> Rig {
        let sim = SimProcess::start(Ipv4Addr::new(127, 0, 0, last_octet), &[]);
        let prefix = Rig::prefix_for(last_octet);
        let mut watch = Watch::new(&prefix);
        let ctl =
            ControllerProcess::start_with_telemetry(sim.host, &prefix, extra_config, telemetry);
        let publisher = PublisherProcess::start(&prefix);
        assert!(
            watch.until(Duration::from_secs(30), |s| s.state
                == S::WaitCommand as u32),
            "never waited for a command: {watch:?}\n{}",
            ctl.log_text()
        );
        Rig {
            sim,
            ctl,
            publisher,
            watch,
            prefix,
        }
    }

    fn prefix_for(last_octet: u8) -> String {
        format!("lava-fm-{}-{last_octet}", std::process::id())
    }

    /// Sends a direct scoop and waits until the arm is a second into it; returns its sequence.
    pub fn mid_primitive(&mut self) -> u64 {
        let seq = self.publisher.send(DIRECT, [0.03, 0.0, 0.0]);
        assert!(
            self.watch
                .until(Duration::from_secs(10), |st| st.state == S::Execute as u32),
            "never executed: {:?}",
            self.watch
        );
        std::thread::sleep(Duration::from_secs(1));
        seq
    }

    /// The last step of an operator's recovery: start a new controller (the faulted one has
    /// exited), wait until it holds at the observation pose, and check that the next command
    /// is carried out. Returns the new controller.
    pub fn restart_and_carry_out_next(&mut self) -> ControllerProcess {
        let mut watch = Watch::new(&self.prefix);
        let again = ControllerProcess::start(self.sim.host, &self.prefix, "");
        Rig::carry_out_next_on(&mut self.publisher, &mut watch, &again);
        again
    }

    /// Waits until the (re-armed) controller holds at the observation pose, then checks that
    /// the next command is carried out.
    pub fn carry_out_next(&mut self) {
        Rig::carry_out_next_on(&mut self.publisher, &mut self.watch, &self.ctl);
    }

    fn carry_out_next_on(
        publisher: &mut PublisherProcess,
        watch: &mut Watch,
        ctl: &ControllerProcess,
    ) {
        assert!(
            watch.until(Duration::from_secs(30), |s| s.state
                == S::WaitCommand as u32
                && s.fault == 0),
            "the controller never waited again: {watch:?}\n{}",
            ctl.log_text()
        );
        let seq = publisher.send(DIRECT, [0.03, 0.0, 0.0]);
        assert!(
            watch.until(Duration::from_secs(90), |s| s.last_finished == seq
                && s.state == S::WaitCommand as u32),
            "the next command was not carried out: {watch:?}\n{}",
            ctl.log_text()
        );
    }

    /// True when the simulator runs no program.
    pub fn program_stopped(&self) -> bool {
        self.sim.dashboard("programState").starts_with("STOPPED")
    }
}
