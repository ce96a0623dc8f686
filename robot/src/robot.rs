//! The trait every robot backend implements.

use crate::{Command, Hand, Observation, RobotError, SkinLayout};

/// A robot handsight can drive: the simulator, the real robot over ROS 2, or
/// [`crate::DummyRobot`] in unit tests. Nothing above `robot/` knows which.
///
/// One control cycle is `observe`, then `command`, then `step(dt_s)`. Time is
/// explicit: `step` advances the backend's clock by `dt_s` (the simulator
/// simulates that long, a real robot waits until that much wall time has
/// passed since the previous step). A command holds until the next one.
pub trait Robot {
    /// The backend's name for logs and errors, e.g. `sim`.
    fn name(&self) -> &str;

    /// The skin layout of `hand`: the order and poses of its cells.
    fn skin_layout(&self, hand: Hand) -> &SkinLayout;

    /// The backend's clock, s.
    fn time_s(&self) -> f64;

    /// Writes the current frame into `out`, reusing its buffers (no
    /// allocation once `out` has the right sizes).
    fn observe_into(&mut self, out: &mut Observation) -> Result<(), RobotError>;

    /// The current frame.
    fn observe(&mut self) -> Result<Observation, RobotError> {
        let mut out = Observation::default();
        self.observe_into(&mut out)?;
        Ok(out)
    }

    /// Sets what the robot does from now until the next command. Refuses
    /// commands with non-finite numbers; limits (workspace, speed, force)
    /// are the backend's to enforce, not errors.
    fn command(&mut self, command: &Command) -> Result<(), RobotError>;

    /// Advances the clock by `dt_s`, which must be in `(0, 1] s`.
    fn step(&mut self, dt_s: f64) -> Result<(), RobotError>;
}

/// Checks a step length: finite and in `(0, 1] s`.
pub fn check_step_dt(dt_s: f64) -> Result<(), RobotError> {
    if dt_s.is_finite() && dt_s > 0.0 && dt_s <= 1.0 {
        Ok(())
    } else {
        Err(RobotError::OutOfRange {
            what: "step dt_s".into(),
            value: dt_s,
            range: "(0, 1] s",
        })
    }
}
