//! Stepping the dynamics allocates nothing: a counting global allocator sees zero
//! allocations across 20 000 communication steps (with breakpoints, pit edges, torque
//! changes, snapshots and outputs).
mod dynamics_common;

use dynamics_common::*;
use pitted_gear_pair::dynamics::DynamicsParams;
use pitted_gear_pair::pitting::PittingLevel;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

struct Counting;

static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::SeqCst) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.load(Ordering::SeqCst) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_allocates_nothing() {
    let healthy_mean = table(PittingLevel::Healthy).mean_stiffness();
    let mut d = paper_scenario(
        PittingLevel::Severe,
        healthy_mean,
        DynamicsParams::default(),
    );
    let t2 = balanced_gear_torque(PINION_TORQUE);
    let mut checksum = 0.0;
    // The only test in this binary, so no other thread allocates while counting.
    COUNTING.store(true, Ordering::SeqCst);
    for i in 0..20_000 {
        if i % 1000 == 0 {
            d.set_torques(PINION_TORQUE * (1.0 + 0.01 * (i / 1000) as f64), t2)
                .unwrap();
        }
        d.advance(if i % 3 == 0 { 1.0 / 51_200.0 } else { 7.3e-6 })
            .unwrap();
        let o = d.outputs();
        checksum += o.sensor_a_y + o.mesh_force;
        if i % 5000 == 0 {
            let s = d.state();
            d.set_state(&s);
        }
    }
    COUNTING.store(false, Ordering::SeqCst);
    let count = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(checksum.is_finite());
    assert!(d.stats().events > 100);
    assert_eq!(count, 0, "{count} allocations while stepping");
}
