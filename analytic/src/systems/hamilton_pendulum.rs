//! The simple pendulum by Hamilton's method, seed exercise 1.8.
//!
//! With `q` the angle and `p = J·q̇ = mℓ²q̇` its kinetic moment, the Hamiltonian (the mechanical
//! energy) is
//!
//! ```text
//! H(q, p) = ½·p²/(mℓ²) + mgℓ(1 − cos q)
//! q̇ =  ∂H/∂p = p/(mℓ²)
//! ṗ = −∂H/∂q = −mgℓ·sin q
//! ```
//!
//! and `Ḣ = ∂H/∂p·ṗ + ∂H/∂q·q̇ = 0`. The book's system has no input.

use nalgebra::{SVector, Vector2};

/// The empty input vector of a system without inputs.
type Vector0 = SVector<f64, 0>;

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::error::StepError;
use crate::info::{Kind, ModelInfo, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;
use crate::stepper::{AuditFlag, Stepper};
use crate::systems::pendulum::{PENDULUM_PARAMS, Pendulum};

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<HamiltonPendulum, 2, 0>();

/// The pendulum of exercise 1.8 in canonical coordinates `(q, p)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HamiltonPendulum(pub Pendulum);

impl HamiltonPendulum {
    /// `p = mℓ²·q̇`.
    pub fn momentum(&self, qdot: f64) -> f64 {
        let Pendulum { m, l, .. } = self.0;
        m * l * l * qdot
    }

    /// `q̇ = p/(mℓ²)`.
    pub fn angular_velocity(&self, p: f64) -> f64 {
        let Pendulum { m, l, .. } = self.0;
        p / (m * l * l)
    }
}

impl Model<2, 0> for HamiltonPendulum {
    const INFO: ModelInfo = ModelInfo {
        id: "hamilton-pendulum",
        exercise: "1.8",
        title: "Simple pendulum by Hamilton's method",
        kind: Kind::Continuous,
        states: &[Var::new("q", "q", "rad"), Var::new("p", "p", "kg*m^2/s")],
        inputs: &[],
        outputs: &[],
        params: PENDULUM_PARAMS,
        variants: &[VariantSpec {
            name: "book",
            doc: "q̇ = p/(mℓ²), ṗ = −mgℓ·sin q, as printed",
        }],
        positions: &[0],
        separable: true,
        energy: Some("H"),
        linear_per_book: None,
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(HamiltonPendulum(Pendulum::from_params(params)))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, _u: &Vector0) -> Vector2<f64> {
        let Pendulum { m, l, g } = self.0;
        Vector2::new(x[1] / (m * l * l), -m * g * l * x[0].sin())
    }

    fn output(&self, _x: &Vector2<f64>, _u: &Vector0, _y: &mut [f64]) {}

    fn energy(&self, x: &SVector<f64, 2>) -> Option<f64> {
        Some(self.0.mechanical_energy(x[0], self.angular_velocity(x[1])))
    }

    fn energy_scale(&self) -> f64 {
        self.0.energy_unit()
    }
}

/// A pendulum formulation in `(q, q̇)` seen in the Hamiltonian pendulum's state `(q, p)`,
/// `p = mℓ²·q̇` (exercise 1.8): how every engine's Hamiltonian flavour reuses its pendulum
/// scene. Free: the input `u` is not the Hamiltonian pendulum's.
pub struct ThroughMomentum<S> {
    model: HamiltonPendulum,
    inner: S,
}

impl<S: Stepper> ThroughMomentum<S> {
    /// `inner`, a pendulum formulation with `params`, read through `p = mℓ²·q̇`.
    pub fn new(params: &Params, inner: S) -> Self {
        ThroughMomentum {
            model: HamiltonPendulum(Pendulum::from_params(params)),
            inner,
        }
    }
}

impl<S: Stepper> Stepper for ThroughMomentum<S> {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.inner
            .reset(t, &[x[0], self.model.angular_velocity(x[1])])
    }

    fn step(&mut self, _u: &[f64]) -> Result<(), StepError> {
        self.inner.step(&[0.0])
    }

    fn state(&self, x: &mut [f64]) {
        let mut inner = [0.0; 2];
        self.inner.state(&mut inner);
        x[0] = inner[0];
        x[1] = self.model.momentum(inner[1]);
    }

    fn time(&self) -> f64 {
        self.inner.time()
    }

    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        self.inner.constraint_residual()
    }

    fn residual_unit(&self) -> &'static str {
        self.inner.residual_unit()
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.inner.audit()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Vector1;

    #[test]
    fn hamilton_equations_give_the_pendulum_equation() {
        // q̈ = ṗ/(mℓ²) = −g·sin q/ℓ, the unforced pendulum of exercise 1.4.
        let pend = Pendulum {
            m: 2.0,
            l: 1.5,
            g: 9.81,
        };
        let ham = HamiltonPendulum(pend);
        let (q, qdot) = (0.7, -0.3);
        let dh = ham.f(0.0, &Vector2::new(q, ham.momentum(qdot)), &Vector0::zeros());
        let dp = pend.f(0.0, &Vector2::new(q, qdot), &Vector1::new(0.0));
        assert_relative_eq!(dh[0], dp[0], max_relative = 1e-15);
        assert_relative_eq!(ham.angular_velocity(dh[1]), dp[1], max_relative = 1e-15);
    }
}
