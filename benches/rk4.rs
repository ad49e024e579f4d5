//! The harness's generic RK4 (`FixedStep::advance` over a system's `Model::f`) against a
//! hand-written RK4 specialised to the same system, for the pendulum (1.4), the cart-pole (1.5)
//! and the segway (1.7).
//!
//! *Specialised* means: scalars on arrays, the book's formula written out in place, every
//! product of parameters alone computed once per step — and the same floating-point operations
//! in the same order, so both sides compute the same trajectory **bit for bit** (checked before
//! timing). What differs is only the abstraction: the typed `Model` trait, `SVector`, the
//! `Stepper` bookkeeping. Dividing by `mℓ²` is not replaced by multiplying by `1/(mℓ²)`: that
//! would be another formula (other round-off), not the same one specialised.
//!
//! Both step their own state tick after tick (each step needs the one before, as in a run),
//! from parameters and a step the compiler cannot fold (dt = 1 ms, a run-time value on both
//! sides, as the harness's comes from a scenario). After the criterion groups the bench
//! measures both again interleaved, prints `generic / hand-written` per system and the largest,
//! against the target of 1.1 (issue 8). Run with `cargo bench --bench rk4`.
//!
//! Measured (2-core machine): pendulum 1.005, cart-pole 1.05–1.07, segway 1.07–1.08. The
//! pendulum was at 1.32 (65 against 50 ns) while `FixedStep` ran a one-substep tick through its
//! substep loop: `perf annotate` showed `f` inlined and the parameter products hoisted, and the
//! difference in scheduling. In RK4 on `q̈ = F(q)` the second stage's `sin` does not depend on
//! the first stage's division, so a tick's critical path is two `sin` and two divisions when
//! each stage's division issues on its own, as in the hand-written step; inside the loop LLVM's
//! SLP vectoriser packed the divisions of stages 2 and 3 into one `divpd` after the third
//! `sin`, so stage 2 waited for stage 3. A one-substep tick is now straight-line code
//! (`FixedStep::substeps`). Tried and not adopted: a barrier on `k2` (`std::hint::black_box`;
//! pendulum 1.14, cart-pole 1.07, segway 1.11) and the generic step on component arrays (no
//! change).
//!

use std::hint::black_box;
use std::time::Instant;

use analytic::systems::cart_pole::{CartPole, CartPoleParams};
use analytic::systems::pendulum::Pendulum;
use analytic::systems::segway::Segway;
use analytic::{FixedStep, Method, Model, Params, Stepper};
use criterion::Criterion;
use nalgebra::{SVector, Vector1};

/// The step, read through `black_box` by both sides (see the module doc).
const DT: f64 = 1e-3;

/// The target of issue 8: generic RK4 at most this many times the hand-written one.
const TARGET: f64 = 1.1;

/// A hand-written RK4 stepper of one system: its state and one tick.
trait Hand {
    fn tick(&mut self, u: f64);
    fn state(&self) -> [f64; 4];
}

/// `x + h·k`, componentwise.
#[inline(always)]
fn axpy<const N: usize>(x: &[f64; N], h: f64, k: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| x[i] + h * k[i])
}

/// One classic RK4 step of `f`, on arrays.
#[inline(always)]
fn rk4<const N: usize>(x: &[f64; N], h: f64, f: impl Fn(&[f64; N]) -> [f64; N]) -> [f64; N] {
    let k1 = f(x);
    let k2 = f(&axpy(x, 0.5 * h, &k1));
    let k3 = f(&axpy(x, 0.5 * h, &k2));
    let k4 = f(&axpy(x, h, &k3));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Pendulum, `q̈ = (u − ℓmg·sin q)/(mℓ²)` (exercise 1.4).
struct HandPendulum {
    p: Pendulum,
    dt: f64,
    x: [f64; 2],
}

impl Hand for HandPendulum {
    fn tick(&mut self, u: f64) {
        let Pendulum { m, l, g } = self.p;
        let (lmg, ml2) = (l * m * g, m * l * l);
        self.x = rk4(&self.x, self.dt, |x| [x[1], (u - lmg * x[0].sin()) / ml2]);
    }
    fn state(&self) -> [f64; 4] {
        [self.x[0], self.x[1], 0.0, 0.0]
    }
}

/// Cart-pole, the book's closed form (exercise 1.5).
struct HandCartPole {
    p: CartPoleParams,
    dt: f64,
    x: [f64; 4],
}

impl Hand for HandCartPole {
    fn tick(&mut self, u: f64) {
        let CartPoleParams { M, m, l, g } = self.p;
        let (weight, ml) = ((M + m) * g, m * l);
        self.x = rk4(&self.x, self.dt, |x| {
            let (s, c) = x[1].sin_cos();
            let w = x[3];
            let den = M + m * s * s;
            let xddot = (-m * s * (l * w * w - g * c) + u) / den;
            let thetaddot = (s * (weight - ml * w * w * c) + c * u) / (l * den);
            [x[2], x[3], xddot, thetaddot]
        });
    }
    fn state(&self) -> [f64; 4] {
        self.x
    }
}

/// Segway, the book's `(α, θ)` closed form (exercise 1.7), in `μ₁, μ₂, μ₃, μ_g`.
struct HandSegway {
    mu: [f64; 4],
    dt: f64,
    x: [f64; 4],
}

impl Hand for HandSegway {
    fn tick(&mut self, u: f64) {
        let [mu1, mu2, mu3, mug] = self.mu;
        let (mu12, mu33, mu1g) = (mu1 * mu2, mu3 * mu3, mu1 * mug);
        self.x = rk4(&self.x, self.dt, |x| {
            let (s, c) = x[1].sin_cos();
            let w = x[3];
            let det = mu12 - mu33 * c * c;
            let alphaddot = (mu3 * (mu2 * w * w - mug * c) * s + (mu2 + mu3 * c) * u) / det;
            let thetaddot = ((mu1g - mu33 * w * w * c) * s - (mu1 + mu3 * c) * u) / det;
            [x[2], x[3], alphaddot, thetaddot]
        });
    }
    fn state(&self) -> [f64; 4] {
        self.x
    }
}

/// The generic side: `FixedStep` over the model.
struct Generic<T: Model<N, 1>, const N: usize>(FixedStep<T, N, 1>);

impl<T: Model<N, 1>, const N: usize> Generic<T, N> {
    fn new(model: T, x0: &[f64]) -> Self {
        let mut s = FixedStep::new(model, Method::Rk4, black_box(DT), 1);
        s.reset(0.0, x0).expect("a finite state");
        Generic(s)
    }
}

impl<T: Model<N, 1>, const N: usize> Hand for Generic<T, N> {
    fn tick(&mut self, u: f64) {
        self.0.advance(&Vector1::new(u));
    }
    fn state(&self) -> [f64; 4] {
        let x: &SVector<f64, N> = self.0.x();
        std::array::from_fn(|i| x.get(i).copied().unwrap_or(0.0))
    }
}

/// A system's two sides, from its default parameters (through `black_box`: not constants).
fn sides(id: &str) -> (Box<dyn Hand>, Box<dyn Hand>) {
    let spec = compare::registry::model(id).expect("a registered system");
    let p = black_box(Params::defaults(spec.info));
    match id {
        "pendulum" => {
            let x0 = [0.5, 0.0];
            let model = Pendulum::from_params(&p);
            let hand = HandPendulum {
                p: model,
                dt: black_box(DT),
                x: x0,
            };
            (Box::new(Generic::new(model, &x0)), Box::new(hand))
        }
        "cart-pole" => {
            let x0 = [0.0, 0.2, 0.0, 0.0];
            let model = CartPole {
                params: CartPoleParams::from_params(&p),
                newton_euler: false,
            };
            let hand = HandCartPole {
                p: model.params,
                dt: black_box(DT),
                x: x0,
            };
            (Box::new(Generic::new(model, &x0)), Box::new(hand))
        }
        "segway" => {
            let x0 = [0.0, 0.2, 0.0, 0.0];
            let model = Segway::from_params(&p);
            let mu = model.mu();
            let hand = HandSegway {
                mu: [mu.mu1, mu.mu2, mu.mu3, mu.mug],
                dt: black_box(DT),
                x: x0,
            };
            (Box::new(Generic::new(model, &x0)), Box::new(hand))
        }
        _ => unreachable!("only the three systems of the target"),
    }
}

const SYSTEMS: [&str; 3] = ["pendulum", "cart-pole", "segway"];

/// Both sides compute the same trajectory, bit for bit, over 10 000 ticks with a torque.
fn check_same_system(id: &str) {
    let (mut generic, mut hand) = sides(id);
    for k in 0..10_000 {
        let u = (k as f64 * 1e-3).sin();
        generic.tick(u);
        hand.tick(u);
        assert_eq!(
            generic.state().map(f64::to_bits),
            hand.state().map(f64::to_bits),
            "{id}: generic and hand-written differ at tick {k}"
        );
    }
}

fn criterion_groups(c: &mut Criterion) {
    for id in SYSTEMS {
        check_same_system(id);
        let mut group = c.benchmark_group(format!("rk4/{id}"));
        let (mut generic, mut hand) = sides(id);
        group.bench_function("generic", |b| b.iter(|| generic.tick(black_box(0.0))));
        group.bench_function("hand-written", |b| b.iter(|| hand.tick(black_box(0.0))));
        group.finish();
    }
}

/// ns per tick of `side` over `ticks` ticks.
fn time(side: &mut dyn Hand, ticks: u32) -> f64 {
    let start = Instant::now();
    for _ in 0..ticks {
        side.tick(black_box(0.0));
    }
    black_box(side.state());
    start.elapsed().as_secs_f64() * 1e9 / f64::from(ticks)
}

/// Generic over hand-written, interleaved: the median over rounds of each round's ratio.
fn ratios() {
    let mut worst = 0.0f64;
    for id in SYSTEMS {
        let (mut generic, mut hand) = sides(id);
        let mut rounds: Vec<(f64, f64)> = (0..21)
            .map(|_| {
                (
                    time(generic.as_mut(), 200_000),
                    time(hand.as_mut(), 200_000),
                )
            })
            .collect();
        rounds.sort_by(|a, b| (a.0 / a.1).total_cmp(&(b.0 / b.1)));
        let (g, h) = rounds[rounds.len() / 2];
        worst = worst.max(g / h);
        println!(
            "rk4/{id}: generic {g:.1} ns/step, hand-written {h:.1} ns/step, ratio {:.3}",
            g / h
        );
    }
    println!(
        "rk4: worst ratio {worst:.3} (target ≤ {TARGET}): {}",
        if worst <= TARGET { "met" } else { "NOT met" }
    );
}

fn main() {
    // No plots: criterion's plotters backend finds no system font here.
    let mut c = Criterion::default().without_plots().configure_from_args();
    criterion_groups(&mut c);
    c.final_summary();
    ratios();
}
