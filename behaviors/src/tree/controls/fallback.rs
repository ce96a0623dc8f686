//! `Fallback`: ticks its children in order until one succeeds.

use super::ordered::Ordered;

/// Tries the children in order, remembering where it is while a child runs.
///
/// - child FAILURE: go on to the next child; after the last, FAILURE;
/// - child SUCCESS: reset every child and return SUCCESS;
/// - child RUNNING: return RUNNING (earlier children are not ticked again);
/// - child SKIPPED: go on; SKIPPED when every child was skipped.
///
/// ```xml
/// <Fallback>
///   <OpenDoor/>
///   <BreakDoor/>
/// </Fallback>
/// ```
pub type Fallback = Ordered<true>;
