//! The bowl world on the robot's virtual clock: the spoon follows the simulated arm's joints
//! as servoj targets move it, and the physics keeps the robot's time.

use lava_config::{FoodKind, SimConfig, WorldConfig};
use lava_kinematics::Ur5e;
use lava_rtde::register_protocol::cmd;
use lava_sim::program::ProgramKind;
use lava_sim::robot::ServoTarget;
use lava_sim::scene::{BowlWorld, SceneDriver};
use lava_sim::Robot;

/// A LAVA control program: its header is all the simulator reads.
const LAVA_SCRIPT: &str = "# lava-control-program v1 period=0.002000 lookahead=0.100000 gain=300.000000 watchdog_periods=25 stop_deceleration=4.000000\ndef lava_control():\nend\n";

#[test]
fn the_spoon_follows_the_arm_on_the_virtual_clock() {
    let mut robot = Robot::new(SimConfig::default());
    assert!(matches!(
        robot.load_script(LAVA_SCRIPT),
        Ok(ProgramKind::Lava(_))
    ));
    let mut cfg = WorldConfig::default();
    cfg.food.kind = FoodKind::Fruit;
    cfg.food.chunks = 2;
    let world = BowlWorld::new(&cfg).unwrap();
    let mut d = SceneDriver::new(robot, world);
    d.step(); // the program arms: the command register holds "none"
    let q0 = d.robot.arm().q();
    let tool = Ur5e::with_tool_length(cfg.spoon.length);
    for k in 0..500 {
        let mut q = q0;
        // A smooth start: the arm refuses a target that needs a jump in speed.
        let s = 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / 500.0).cos());
        q[5] += 0.2 * s;
        q[0] += 0.1 * s;
        d.robot.registers.input.int[0] = cmd::SERVOJ;
        d.robot.note_command_written();
        d.robot.queue_servo_target(ServoTarget {
            q,
            t: 0.002,
            lookahead: 0.1,
            gain: 300.0,
        });
        d.step();
        assert!((d.world.time() - d.robot.time()).abs() < 1e-9);
    }
    let q = d.robot.arm().q();
    assert!(
        (q[0] - q0[0]).abs() > 0.05,
        "the arm did not move: {q:?}, safety {}, {:?}",
        d.robot.safety_mode(),
        d.robot.counters()
    );
    let want = tool.tool_pose(&q);
    let got = d.world.spoon().pose;
    let err = (want.translation.vector - got.translation.vector).norm();
    assert!(err < 1e-9, "spoon {got:?} is not at the arm's tip {want:?}");
    assert_eq!(d.world.steps(), 501, "one step to arm, 500 servoing");
}
