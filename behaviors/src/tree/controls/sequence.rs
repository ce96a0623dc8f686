//! `Sequence`: ticks its children in order until one fails.

use super::ordered::Ordered;

/// Ticks the children in order, remembering where it is while a child runs.
///
/// - child SUCCESS: go on to the next child; after the last, SUCCESS;
/// - child FAILURE: reset every child and return FAILURE (the next tick
///   starts again from the first child);
/// - child RUNNING: return RUNNING (earlier children are not ticked again);
/// - child SKIPPED: go on; SKIPPED when every child was skipped.
///
/// ```xml
/// <Sequence>
///   <IsDoorOpen/>
///   <PassThroughDoor/>
/// </Sequence>
/// ```
pub type Sequence = Ordered<false>;
