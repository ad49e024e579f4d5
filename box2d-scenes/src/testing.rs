//! Test helpers: a scene run beside the converged reference of its model.

use analytic::{Model, Reference, Stepper, Tolerance};
use nalgebra::SVector;

/// What a run beside the reference measured.
#[derive(Debug, Clone)]
pub struct Run {
    /// Largest |scene − reference| per state component.
    pub max_error: Vec<f64>,
    /// Final scene − reference per state component.
    pub final_error: Vec<f64>,
    /// Largest |E(scene) − E(x₀)| over the model's energy scale (0 without an energy).
    pub max_drift: f64,
    /// Largest constraint residual (0 without one).
    pub max_residual: f64,
    /// The scene's final state.
    pub last: Vec<f64>,
}

/// Runs `scene` and the reference of `model` from `x0` for `t_end`, both driven by `u(t)`
/// held over each tick.
pub fn beside_reference<T: Model<N, M> + Clone, const N: usize, const M: usize>(
    model: T,
    scene: &mut dyn Stepper,
    x0: [f64; N],
    u: impl Fn(f64) -> [f64; M],
    t_end: f64,
) -> Run {
    let dt = scene.dt();
    let mut reference = Reference::new(model.clone(), dt, Tolerance::TIGHT);
    reference.reset(0.0, &x0).unwrap();
    scene.reset(0.0, &x0).unwrap();
    let e0 = model.energy(&SVector::from(x0));
    let scale = model.energy_scale();
    let mut run = Run {
        max_error: vec![0.0; N],
        final_error: vec![0.0; N],
        max_drift: 0.0,
        max_residual: 0.0,
        last: vec![0.0; N],
    };
    let ticks = (t_end / dt).round() as usize;
    let (mut xs, mut xr) = ([0.0; N], [0.0; N]);
    for k in 0..ticks {
        let input = u(k as f64 * dt);
        scene.step(&input).unwrap();
        reference.step(&input).unwrap();
        scene.state(&mut xs);
        reference.state(&mut xr);
        for i in 0..N {
            run.final_error[i] = xs[i] - xr[i];
            run.max_error[i] = run.max_error[i].max((xs[i] - xr[i]).abs());
        }
        if let (Some(e0), Some(e)) = (e0, model.energy(&SVector::from(xs))) {
            run.max_drift = run.max_drift.max((e - e0).abs() / scale);
        }
        run.max_residual = run
            .max_residual
            .max(scene.constraint_residual().unwrap_or(0.0));
    }
    run.last = xs.to_vec();
    run
}

/// The largest relative difference between `x` written into `scene` and read straight back.
pub fn round_trip(scene: &mut dyn Stepper, x: &[f64]) -> f64 {
    scene.reset(0.0, x).unwrap();
    let mut back = vec![0.0; x.len()];
    scene.state(&mut back);
    x.iter()
        .zip(&back)
        .map(|(a, b)| (a - b).abs() / a.abs().max(1e-300))
        .fold(0.0, f64::max)
}
