//! Pins that a servo tick allocates nothing on the heap, in every mode: a counting global allocator
//! counts the allocations made on this thread while the lab steps (native only; the allocator is the
//! process's, so this file holds this one test).
#![allow(unsafe_code)]
#![cfg(not(target_arch = "wasm32"))]

use puma_core::control::modes::Mode;
use puma_core::{Joints, Lab, Settings, Vec3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards every call to the system allocator unchanged; it only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        // SAFETY: the caller upholds `alloc`'s contract, which is passed on as is.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        // SAFETY: as for `alloc` and `dealloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Heap allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNT.with(Cell::get)
}

#[test]
fn a_servo_tick_allocates_nothing_in_any_mode() {
    assert!(allocations(|| drop(vec![1u8; 16])) == 1, "the counting allocator does not count");
    for settings in [
        Settings::default(),
        Settings { torque_limit: true, singularity_handling: false, ..Settings::default() },
    ] {
        for mode in Mode::ALL {
            let mut lab = Lab::new(settings).unwrap();
            lab.reset(Some(Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2))).unwrap();
            lab.set_mode(mode);
            lab.set_joint_goal(Joints::new(0.65, -0.45, 0.85, 0.15, -1.05, 0.55)).unwrap();
            lab.set_goal(Vec3::new(0.45, 0.05, 0.55), Some([0.9, 0.1, 0.3, -0.2])).unwrap();
            lab.step(10).unwrap();
            let n = allocations(|| {
                lab.step(2000).unwrap();
            });
            assert_eq!(n, 0, "{}: {n} heap allocations in 2000 ticks", mode.name());
        }
    }
}
