//! Allocations per 100 Hz frame in steady state (two hands sweeping among ten
//! objects), counted by a wrapping global allocator. Reported, and bounded
//! loosely so that a per-cell or per-ray allocation (88+ per frame) fails.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::*;
use handsight_robot::{Command, HandCommand, Observation, Robot, Twist};
use handsight_sim::{Scene, SimConfig, SimRobot};
use nalgebra::Vector3;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_steady_frame_allocates_little() {
    let config = SimConfig::with_seed(1);
    let scene = Scene::load(
        &configs().join("scenes/clutter_10.toml"),
        &catalogue(),
        config.scene_area(),
    )
    .unwrap();
    let mut robot = SimRobot::new(config, &scene).unwrap();
    let mut cmd = Command::hold();
    cmd.hands.left =
        HandCommand::Twist(Twist::new(Vector3::new(0.1, -0.02, 0.0), Vector3::zeros()));
    cmd.hands.right =
        HandCommand::Twist(Twist::new(Vector3::new(0.1, 0.02, 0.0), Vector3::zeros()));
    robot.command(&cmd).unwrap();
    let mut obs = Observation::default();
    for _ in 0..100 {
        robot.step(DT_S).unwrap();
        robot.observe_into(&mut obs).unwrap();
    }
    let frames = 200;
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..frames {
        robot.step(DT_S).unwrap();
        robot.observe_into(&mut obs).unwrap();
    }
    let per_frame = (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / frames as f64;
    eprintln!("allocations per frame (5 physics steps, 88 rays, observe_into): {per_frame:.1}");
    // 52.7 on clutter_10's first draw, 73.8 since its scatter keeps the
    // hands' start clear (the hands now sweep into objects, and rapier's
    // contact bookkeeping allocates per touching pair); one allocation per
    // skin ray would add 88.
    assert!(per_frame < 100.0, "{per_frame} allocations per frame");
    // The same with an empty table and still hands: what is left is rapier's
    // own per-step bookkeeping.
    let mut empty = SimRobot::new(SimConfig::with_seed(1), &Scene::default()).unwrap();
    for _ in 0..100 {
        empty.step(DT_S).unwrap();
    }
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..frames {
        empty.step(DT_S).unwrap();
        empty.observe_into(&mut obs).unwrap();
    }
    let idle = (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / frames as f64;
    eprintln!("allocations per frame, empty table, hands still: {idle:.1}");
}
