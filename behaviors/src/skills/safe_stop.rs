//! Safe stop: what a halted node or an aborted mission commands.

use handsight_robot::{Command, HandCommand, Twist};

/// Both hands commanded to zero twist: they stop where they are and hold
/// their pose. A grip is neither tightened nor opened (the hands do not
/// move apart), so a lifted object stays held; a later move releases it.
pub fn safe_stop() -> Command {
    let mut c = Command::hold();
    c.hands.left = HandCommand::Twist(Twist::zero());
    c.hands.right = HandCommand::Twist(Twist::zero());
    c
}
