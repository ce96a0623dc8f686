//! A robot without physics, for unit tests of the layers above.

use crate::{
    check_step_dt, Command, EePose, Hand, HandCommand, HandObservation, Observation, PerHand,
    Robot, RobotError, SkinLayout, Twist,
};

/// A robot whose hands follow their commands exactly and whose sensors read
/// what the test puts in them. Twist commands are integrated over each step;
/// pose commands are reached at once. Skins, F/T and everything else read
/// the values in [`DummyRobot::sensors`], which a test may script.
#[derive(Clone, Debug)]
pub struct DummyRobot {
    layout: SkinLayout,
    time_s: f64,
    command: Command,
    /// Number of commands accepted so far.
    pub commands_received: usize,
    /// What the sensors read; the poses and twists in it are overwritten by
    /// the motion each step, the rest is left as the test set it.
    pub sensors: Observation,
}

impl DummyRobot {
    /// A robot with both hands at `start` poses, touching nothing.
    pub fn new(layout: SkinLayout, start: PerHand<EePose>) -> Self {
        let hands = start.map(|_, p| HandObservation::idle(p, &layout));
        Self {
            layout,
            time_s: 0.0,
            command: Command::hold(),
            commands_received: 0,
            sensors: Observation::new(0.0, hands),
        }
    }

    /// The command in force.
    pub fn current_command(&self) -> &Command {
        &self.command
    }
}

impl Robot for DummyRobot {
    fn name(&self) -> &str {
        "dummy"
    }

    fn skin_layout(&self, _hand: Hand) -> &SkinLayout {
        &self.layout
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn observe_into(&mut self, out: &mut Observation) -> Result<(), RobotError> {
        out.clone_from(&self.sensors);
        out.time_s = self.time_s;
        Ok(())
    }

    fn command(&mut self, command: &Command) -> Result<(), RobotError> {
        command.validate()?;
        self.command = *command;
        self.commands_received += 1;
        Ok(())
    }

    fn step(&mut self, dt_s: f64) -> Result<(), RobotError> {
        check_step_dt(dt_s)?;
        for hand in Hand::BOTH {
            let obs = &mut self.sensors.hands[hand];
            match self.command.hands[hand] {
                HandCommand::Hold => obs.twist = Twist::zero(),
                HandCommand::Twist(t) => {
                    obs.pose.position_m += t.linear * dt_s;
                    let turn = nalgebra::UnitQuaternion::from_scaled_axis(t.angular * dt_s);
                    obs.pose.orientation = turn * obs.pose.orientation;
                    obs.twist = t;
                }
                HandCommand::Pose(p) => {
                    let linear = (p.position_m - obs.pose.position_m) / dt_s;
                    let angular =
                        (p.orientation * obs.pose.orientation.inverse()).scaled_axis() / dt_s;
                    obs.twist = Twist::new(linear, angular);
                    obs.pose = p;
                }
            }
        }
        self.time_s += dt_s;
        self.sensors.time_s = self.time_s;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn twists_integrate_and_bad_input_is_refused() {
        let layout = SkinLayout::tomm_hand();
        let mut robot = DummyRobot::new(layout, PerHand::default());
        let mut cmd = Command::hold();
        cmd.hands.left =
            HandCommand::Twist(Twist::new(Vector3::new(0.1, 0.0, 0.0), Vector3::zeros()));
        robot.command(&cmd).unwrap();
        for _ in 0..10 {
            robot.step(0.01).unwrap();
        }
        let obs = robot.observe().unwrap();
        obs.validate(44).unwrap();
        assert!((obs.hands.left.pose.position_m.x - 0.01).abs() < 1e-12);
        assert_eq!(obs.hands.right.pose.position_m, Vector3::zeros());
        assert!((obs.time_s - 0.1).abs() < 1e-12);
        assert!(robot.step(0.0).is_err());
        assert!(robot.step(f64::NAN).is_err());
        cmd.gripper_width_m = Some(f64::NAN);
        assert!(robot.command(&cmd).is_err());
        assert_eq!(robot.commands_received, 1);
        // A scripted reading comes back out.
        robot.sensors.hands.right.skin.cells[3].forces_n = [0.1, 0.2, 0.3];
        let obs = robot.observe().unwrap();
        assert!((obs.hands.right.skin.cells[3].total_force_n() - 0.6).abs() < 1e-12);
    }
}
