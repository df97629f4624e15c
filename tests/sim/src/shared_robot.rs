//! [`SharedRobot`]: what the simulator's connections share, behind one lock in the server:
//! the simulated robot, and which connection owns each RTDE input variable (for IN_USE).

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
}

impl SharedRobot {
    /// A robot whose inputs nobody owns yet.
    pub fn new(robot: Robot) -> SharedRobot {
        SharedRobot {
            robot,
            input_owners: HashMap::new(),
        }
    }
}
