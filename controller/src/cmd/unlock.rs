//! `lava-controller unlock --confirm`: asks a running `lava-controller run` to recover from a
//! latched protective stop or operator stop (see [`lava_controller::supervisor`]), the same
//! request as the panel's Unlock button, and waits until the controller reports that it is
//! armed again (or says why not).

use anyhow::Context;
use lava_msg::operator::{next_sequence, OperatorAction, OperatorCommand};
use lava_msg::{ports, service, ControllerState, ControllerStatus, FaultCode};
use std::time::{Duration, Instant};

/// How long the controller may take to unlock and arm again.
const PATIENCE: Duration = Duration::from_secs(30);

/// Sends the unlock and waits for the outcome.
pub fn run(service_prefix: &str, confirm: bool) -> anyhow::Result<()> {
    if !confirm {
        anyhow::bail!(
            "unlock moves the arm again: check that the cause of the stop is cleared, then run it with --confirm"
        );
    }
    let node = ports::node()?;
    let status_service = service::scoped(service_prefix, service::CONTROLLER_STATUS);
    let statuses = ports::subscriber::<ControllerStatus>(&node, &status_service)?;
    let operator = ports::publisher::<OperatorCommand>(
        &node,
        &service::scoped(service_prefix, service::OPERATOR_COMMAND),
    )?;
    let latest = wait_status(&statuses, Duration::from_secs(2), |_| true).with_context(|| {
        format!("no controller status on `{status_service}`: is `lava-controller run` running?")
    })?;
    let fault = FaultCode::from_wire(latest.fault).unwrap_or(FaultCode::None);
    if fault == FaultCode::None {
        println!("unlock: the controller is not stopped; nothing to do");
        return Ok(());
    }
    let sent_at = lava_msg::clock::now_ns();
    operator
        .send_copy(OperatorCommand::new(
            OperatorAction::Unlock,
            next_sequence(0),
        ))
        .map_err(|e| anyhow::anyhow!("sending the unlock: {e:?}"))?;
    println!("unlock: sent (fault {fault:?}); waiting for the controller to arm again");
    let armed = wait_status(&statuses, PATIENCE, |s| {
        s.header.capture_ns > sent_at
            && s.fault == FaultCode::None as u32
            && s.state != ControllerState::Faulted as u32
    });
    match armed {
        Some(s) => {
            println!(
                "unlock: armed again ({}); vision's next command will be carried out",
                ControllerState::from_wire(s.state).map_or("unknown", |x| x.name())
            );
            Ok(())
        }
        None => anyhow::bail!(
            "the controller did not arm again within {} s: see its log (an emergency stop, or a fault other than a protective or operator stop, is not unlocked from here)",
            PATIENCE.as_secs()
        ),
    }
}

/// The first status that passes `want` within `patience`.
fn wait_status(
    statuses: &ports::IpcSubscriber<ControllerStatus>,
    patience: Duration,
    mut want: impl FnMut(&ControllerStatus) -> bool,
) -> Option<ControllerStatus> {
    let until = Instant::now() + patience;
    while Instant::now() < until {
        while let Ok(Some(s)) = statuses.receive() {
            let s = *s.payload();
            if want(&s) {
                return Some(s);
            }
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    None
}
