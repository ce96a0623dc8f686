//! Decorators: nodes with exactly one child that change how it runs or
//! what it returns.

mod delay;
mod force;
mod inverter;
mod keep_running_until_failure;
mod looping;
mod repeat;
mod retry;
mod run_once;
mod subtree;
mod timeout;

pub use delay::Delay;
pub use force::{ForceFailure, ForceSuccess};
pub use inverter::Inverter;
pub use keep_running_until_failure::KeepRunningUntilFailure;
pub use looping::Looping;
pub use repeat::Repeat;
pub use retry::RetryUntilSuccessful;
pub use run_once::RunOnce;
pub use subtree::SubTreeNode;
pub use timeout::Timeout;
