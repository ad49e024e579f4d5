//! Evaluating a file's `f` allocates nothing (issue 14: parse once, evaluate without
//! allocating): a counting global allocator around 10⁴ evaluations.

// A `GlobalAlloc` is `unsafe` by its contract: the one place the sysfile package allows it.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use analytic::{DynModel, Method};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as ours.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as ours.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn f_lagrangian_and_integrators_allocate_nothing() {
    for name in ["pendulum", "cart-pole", "segway"] {
        let path = format!(
            "{}/../examples/systems/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let file = sysfile::SystemFile::load(&path).unwrap();
        for variant in [0, 1] {
            let model = file.build_default(variant).unwrap();
            let n = model.info().n();
            let mut x = file.default_state().to_vec();
            let mut dx = vec![0.0; n];
            let mut stepper = model.integrator(Method::Rk4, 0.01, 2);
            stepper.reset(0.0, &x).unwrap();
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            for k in 0..10_000 {
                x[0] = k as f64 * 1e-4;
                model.f(0.0, &x, &[0.1], &mut dx);
                stepper.step(&[0.1]).unwrap();
            }
            let allocated = ALLOCATIONS.load(Ordering::Relaxed) - before;
            assert_eq!(
                allocated, 0,
                "{name} variant {variant}: {allocated} allocations in 10⁴ evaluations"
            );
            std::hint::black_box(&dx);
        }
    }
}
