//! The hot paths allocate nothing: every variant of every model's `f`, and a tick of every
//! harness integrator, counted by a global allocator that tallies per thread (the other tests
//! of this binary run beside these and allocate as they please).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use analytic::sample::{SplitMix64, draw};
use analytic::{Kind, Method, Params};

/// The system allocator, counting the allocations of each thread.
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator; the count is a
// thread-local `Cell` with a const initialiser, which itself never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: as for `dealloc`, and `new_size` is the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// Allocations made by `work` on this thread.
fn allocations(work: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.with(Cell::get);
    work();
    ALLOCATIONS.with(Cell::get) - before
}

/// Sampled states and inputs of a model, drawn before counting.
fn samples(model: &dyn analytic::DynModel, n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
    let bounds = model.sampling_box();
    let mut rng = SplitMix64::new(8);
    (0..n)
        .filter_map(|_| draw(model, &bounds, &mut rng))
        .collect()
}

#[test]
fn f_of_every_variant_of_every_model_allocates_nothing() {
    for spec in compare::SYSTEMS.iter().map(|s| s.model) {
        let params = Params::defaults(spec.info);
        for (variant, v) in spec.info.variants.iter().enumerate() {
            let model = spec.build(&params, variant).unwrap();
            let points = samples(model.as_ref(), 50);
            assert!(!points.is_empty(), "{}: no sampled state", spec.info.id);
            let mut dx = vec![0.0; spec.info.n()];
            let counted = allocations(|| {
                for (x, u) in &points {
                    model.f(0.0, x, u, &mut dx);
                }
            });
            assert_eq!(counted, 0, "{} ({}): f allocated", spec.info.id, v.name);
        }
    }
}

#[test]
fn a_tick_of_every_harness_integrator_allocates_nothing() {
    for spec in compare::SYSTEMS.iter().map(|s| s.model) {
        let params = Params::defaults(spec.info);
        let model = spec.build(&params, 0).unwrap();
        let (x0, u) = samples(model.as_ref(), 1).remove(0);
        let methods: &[Method] = match spec.info.kind {
            Kind::Discrete => &[Method::ExplicitEuler],
            Kind::Continuous => &Method::ALL,
        };
        for &method in methods {
            let mut stepper = model.integrator(method, 1e-3, 4);
            stepper.reset(0.0, &x0).unwrap();
            let mut counted = 0;
            for _ in 0..10 {
                let mut stepped = Ok(());
                let n = allocations(|| stepped = stepper.step(&u));
                // A tick may leave the domain (a sampled state near its edge): its error is a
                // result with a message, not the hot path.
                if stepped.is_err() {
                    break;
                }
                counted += n;
            }
            assert_eq!(
                counted,
                0,
                "{} ({}): a tick allocated",
                spec.info.id,
                method.name()
            );
        }
    }
}
