//! [`SharedRobot`]: what the simulator's connections share, behind one lock in the server:
//! the simulated robot, which connection owns each RTDE input variable (for IN_USE), and the
//! state-stream fault a test injected (`sim pause state`, `sim garble state`).

use crate::robot::Robot;
use crate::session::ConnId;
use std::collections::HashMap;

/// The robot plus the owners of its input variables.
#[derive(Debug)]
pub struct SharedRobot {
    /// The simulated controller.
    pub robot: Robot,
    /// Input variable name -> the connection whose recipe writes it.
    pub input_owners: HashMap<String, ConnId>,
    /// An injected fault of the RTDE state stream.
    pub state_fault: StateFault,
}

/// A fault of the RTDE state stream, injected from the dashboard for the fault tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum StateFault {
    /// Data packages flow.
    #[default]
    None,
    /// The robot stops sending state (the socket stays open): `sim pause state`.
    Paused,
    /// The next state package is replaced by bytes that are not RTDE: `sim garble state`.
    GarbleOnce,
}

/// The bytes `sim garble state` sends: a package header of a type RTDE does not have.
pub const GARBLED_PACKAGE: [u8; 7] = [0x00, 0x07, b'Z', 0xde, 0xad, 0xbe, 0xef];

impl SharedRobot {
    /// A robot whose inputs nobody owns yet.
    pub fn new(robot: Robot) -> SharedRobot {
        SharedRobot {
            robot,
            input_owners: HashMap::new(),
            state_fault: StateFault::None,
        }
    }
}
