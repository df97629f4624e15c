//! Everything the simulator's connections share, behind one lock in the server.

use crate::robot::Robot;
use crate::session::ConnId;
use std::collections::HashMap;

/// The shared state: the robot, and which connection owns each input variable (for IN_USE).
#[derive(Debug)]
pub struct World {
    /// The simulated controller.
    pub robot: Robot,
    /// Input variable name -> the connection whose recipe writes it.
    pub input_owners: HashMap<String, ConnId>,
}

impl World {
    /// A world around a robot.
    pub fn new(robot: Robot) -> World {
        World {
            robot,
            input_owners: HashMap::new(),
        }
    }
}
