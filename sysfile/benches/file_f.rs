//! Cost of `f` from a system file against the compiled Rust model (issue 14: at most 3×), for
//! the pendulum and the cart-pole, both through the erased `DynModel::f` the harness calls and
//! over one RK4 tick of the integrators.
//!
//! `cargo bench -p sysfile --bench file_f`

use analytic::{DynModel, Method, Params};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

/// The built-in model of `id` (the three the example files reproduce).
fn spec(id: &str) -> &'static analytic::ModelSpec {
    match id {
        "pendulum" => &analytic::systems::pendulum::SPEC,
        "cart-pole" => &analytic::systems::cart_pole::SPEC,
        "segway" => &analytic::systems::segway::SPEC,
        other => panic!("no built-in model '{other}' in these tests"),
    }
}

fn models(name: &str, id: &str) -> (Box<dyn DynModel>, Box<dyn DynModel>, Vec<f64>) {
    let path = format!(
        "{}/../examples/systems/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let file = sysfile::SystemFile::load(&path).unwrap();
    let spec = spec(id);
    let values: Vec<(String, f64)> = file
        .info()
        .params
        .iter()
        .map(|p| (p.name.to_string(), p.default))
        .collect();
    let book = spec
        .build(&Params::resolve(spec.info, &values).unwrap(), 0)
        .unwrap();
    let x0 = file.default_state().to_vec();
    (Box::new(file.build_default(0).unwrap()), book, x0)
}

fn bench(c: &mut Criterion) {
    for (name, id) in [("pendulum", "pendulum"), ("cart-pole", "cart-pole")] {
        let (file, book, x0) = models(name, id);
        let n = x0.len();
        let mut g = c.benchmark_group(format!("f/{name}"));
        for (side, model) in [("rust", &book), ("file", &file)] {
            let mut dx = vec![0.0; n];
            let mut x = x0.clone();
            g.bench_function(side, |b| {
                b.iter(|| {
                    x[1] += 1e-9;
                    model.f(0.0, black_box(&x), black_box(&[0.1]), &mut dx);
                    black_box(&dx);
                })
            });
        }
        g.finish();
        let mut g = c.benchmark_group(format!("rk4-tick/{name}"));
        for (side, model) in [("rust", &book), ("file", &file)] {
            let mut s = model.integrator(Method::Rk4, 0.01, 1);
            s.reset(0.0, &x0).unwrap();
            g.bench_function(side, |b| b.iter(|| s.step(black_box(&[0.0])).unwrap()));
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
