//! Criterion benchmarks: one analytic RK4 step, one Rapier step of each pendulum flavour,
//! and a whole 10 s run at dt = 1 ms.

use std::hint::black_box;

use analytic::systems::pendulum::Pendulum;
use analytic::{FixedStep, Method, Stepper};
use compare::{RunOptions, Scenario, run};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector1, Vector2};
use rapier_scenes::EngineSettings;

fn pendulum() -> Pendulum {
    Pendulum {
        m: 1.0,
        l: 1.0,
        g: 9.81,
    }
}

fn analytic_rk4_step(c: &mut Criterion) {
    let mut stepper = FixedStep::new(pendulum(), Method::Rk4, 1e-3, 1);
    stepper.reset(0.0, &[0.5, 0.0]).unwrap();
    let u = Vector1::new(0.0);
    c.bench_function("pendulum/analytic-rk4-step", |b| {
        b.iter(|| stepper.advance(black_box(&u)))
    });
    let p = pendulum();
    let x = Vector2::new(0.5, 0.0);
    c.bench_function("pendulum/rk4-step-fn", |b| {
        b.iter(|| analytic::integrate::rk4(&p, 0.0, black_box(&x), &u, 1e-3))
    });
}

fn rapier_step(c: &mut Criterion) {
    let params = analytic::Params::defaults(&<Pendulum as analytic::Model<2, 1>>::INFO);
    for flavour in compare::registry::find("pendulum").unwrap().flavours {
        let mut scene = (flavour.build)(&params, &EngineSettings::with_dt(1e-3)).unwrap();
        scene.reset(0.0, &[0.5, 0.0]).unwrap();
        c.bench_function(&format!("pendulum/rapier-step-{}", flavour.name), |b| {
            b.iter(|| scene.step(black_box(&[0.0])).unwrap())
        });
    }
}

fn whole_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("pendulum/run-10s-dt-1ms");
    group.sample_size(10);
    for flavour in ["impulse", "multibody"] {
        let mut s = Scenario::default_for("pendulum").unwrap();
        s.flavour = Some(flavour.to_string());
        s.engine.dt = 1e-3;
        s.horizon = 10.0;
        let resolved = s.resolve().unwrap();
        group.bench_function(flavour, |b| {
            b.iter(|| run(black_box(&resolved), RunOptions::default()).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, analytic_rk4_step, rapier_step, whole_run);
criterion_main!(benches);
