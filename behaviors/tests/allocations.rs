//! Once running, ticking a tree allocates nothing on the heap: a counting
//! global allocator watches 1,000 ticks of the 1,000-node bench tree.
//! It counts only the test's own thread: the test harness allocates on its
//! main thread at times of its own choosing (CI once saw 4 such allocations).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use handsight_behaviors::tree::Registry;

#[path = "../benches/support/mod.rs"]
mod support;

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// Whether this thread's allocations are counted (const-initialised, so
    /// reading it never allocates).
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTED.with(Cell::get) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn ticking_a_running_tree_does_not_allocate() {
    let mut reg = Registry::with_builtins();
    support::register(&mut reg);
    let mut tree = reg
        .create_tree_from_text(&support::tree_xml(77), None)
        .unwrap();
    assert!(tree.node_count() >= 1000, "{} nodes", tree.node_count());
    for k in 0..10 {
        tree.set_time(Duration::from_millis(10 * k));
        tree.tick_once().unwrap();
    }
    let visits_before = tree.node_ticks();
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTED.with(|c| c.set(true));
    for k in 10..1010 {
        tree.set_time(Duration::from_millis(10 * k));
        tree.tick_once().unwrap();
    }
    COUNTED.with(|c| c.set(false));
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
    let visits = tree.node_ticks() - visits_before;
    assert!(visits > 100_000, "the ticks visited {visits} nodes");
    assert_eq!(
        allocations, 0,
        "{allocations} heap allocations in 1000 ticks"
    );
}
