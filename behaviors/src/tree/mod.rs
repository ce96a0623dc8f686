//! A BehaviorTree.CPP v4 compatible behaviour-tree engine.
//!
//! Trees are read from BT.CPP v4 XML ([`xml`]), checked against a
//! [`Registry`] of node types and their ports, and ticked by a [`Tree`] or
//! an [`Executor`] against an explicit [`Clock`]. The tick, halt, pre- and
//! post-condition semantics follow BT.CPP 4.x; where they differ it is said
//! at the item.

pub mod blackboard;
mod builtins;
pub mod clock;
pub mod controls;
pub mod decorators;
pub mod executor;
pub mod leaves;
pub mod node;
mod node_error;
pub mod observer;
pub mod ports;
pub mod registry;
pub mod render;
pub mod script;
pub mod status;
mod tick_ctx;
#[allow(clippy::module_inception)]
pub mod tree;
pub mod value;
pub mod xml;

pub use blackboard::Blackboard;
pub use clock::{Clock, SimClock, WakeUp, WallClock};
pub use executor::Executor;
pub use node::{Behavior, NodeError, NodeKind, Param, TickCtx};
pub use observer::{ConsolePrinter, Observer, Transition, TransitionLog, TransitionRecord};
pub use ports::{PortDirection, PortSpec};
pub use registry::{Arity, BuildCtx, NodeManifest, Registry};
pub use render::RenderOptions;
pub use status::NodeStatus;
pub use tree::Tree;
pub use value::{PortType, PortValue, Value};
pub use xml::{Diagnostic, TreeDocument};
