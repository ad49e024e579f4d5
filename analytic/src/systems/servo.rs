//! The servomotors of seed section 1.3: position, velocity and acceleration servos.
//!
//! The book: a servomotor is a DC motor with a control circuit and a sensor; the circuit computes
//! the motor's input `u` from the measured position `x`, velocity `ẋ` or acceleration `ẍ` and
//! the setpoint `w`, with the rule `u = k(x − w)`, `u = k(ẋ − w)` or `u = k(ẍ − w)`; "if `k` is
//! large, `x ≃ w`" (resp. `ẋ ≃ w`, `ẍ ≃ w`).
//!
//! **The plant.** The book leaves the motor unmodelled. A DC motor (exercise 1.14) with
//! negligible inductance has `i = (v − K_φ·ẋ)/R`, so its rotor obeys
//! `J·ẍ = K_φ·i − ρ·ẋ = (K_φ/R)·v − (ρ + K_φ²/R)·ẋ`: an inertia with viscous friction, driven by
//! a torque proportional to the voltage. We write `u` for that torque (`K_φ/R` is folded into the
//! gain `k`) and `α` for the whole viscous coefficient (mechanical friction plus back-EMF):
//!
//! ```text
//! J·ẍ = u − α·ẋ,          state (x, ẋ), setpoint w
//! ```
//!
//! **The sign.** With `k > 0` the printed rule is positive feedback. For the position servo,
//! `u = k(x − w)` gives `Jẍ + αẋ − kx = −kw`, whose characteristic polynomial `Js² + αs − k`
//! has the root `(−α + √(α² + 4kJ))/(2J) > 0`: `x` runs away from `w`. The velocity servo's
//! `Jẍ = (k − α)ẋ − kw` runs away as soon as `k > α`. The acceleration servo's printed rule gives
//! `(J − k)ẍ = −αẋ − kw`: singular at `k = J`, and for `k > J` the velocity pole `α/(k − J)` is
//! unstable (slowly, so `ẍ → w` still holds for a while as `k` grows). The stable loops, for
//! `k > 0`, are the negative-feedback rules `u = k(w − x)`, `u = k(w − ẋ)`, `u = k(w − ẍ)` — the
//! book's rules with `k < 0`. They are the default variant; the printed sign is the variant
//! `as-printed`. The closed loops are
//!
//! ```text
//! position:      ẍ = (k(w − x) − αẋ)/J                 x → w as k → ∞
//! velocity:      ẍ = (k(w − ẋ) − αẋ)/J                 ẋ → kw/(k + α) → w
//! acceleration:  ẍ = (kw − αẋ)/(J + k)                 (the loop u = k(w − ẍ) solved for ẍ)
//! ```
//!
//! and the error against the kinematic ideal (`x = w`, `ẋ = w`, `ẍ = w`) falls as `1/k`.

use nalgebra::{Vector1, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered models.
pub static POSITION_SPEC: ModelSpec = ModelSpec::of::<ServoPosition, 2, 1>();
pub static VELOCITY_SPEC: ModelSpec = ModelSpec::of::<ServoVelocity, 2, 1>();
pub static ACCELERATION_SPEC: ModelSpec = ModelSpec::of::<ServoAcceleration, 2, 1>();

/// The motor and its control law, shared by the three servos.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// Inertia of rotor and load, `J`, kg·m².
    pub j: f64,
    /// Viscous friction (mechanical and back-EMF), `α`, N·m·s/rad.
    pub alpha: f64,
    /// Gain `k` (N·m per unit of error).
    pub k: f64,
    /// `+1`: negative feedback `u = k(w − ·)`; `−1`: the printed `u = k(· − w)`.
    pub sign: f64,
}

impl Servo {
    /// From validated parameters and a variant index (0: negative feedback, 1: as printed).
    pub fn from_params(p: &Params, variant: usize) -> Self {
        Servo {
            j: p.get("J"),
            alpha: p.get("alpha"),
            k: p.get("k"),
            sign: if variant == 0 { 1.0 } else { -1.0 },
        }
    }

    /// `ẍ = (u − αẋ)/J` with `u = ±k(w − measured)`.
    #[inline]
    fn acceleration(&self, xdot: f64, measured: f64, w: f64) -> f64 {
        (self.sign * self.k * (w - measured) - self.alpha * xdot) / self.j
    }

    /// The acceleration servo's loop `u = ±k(w − ẍ)`, `Jẍ = u − αẋ`, solved for `ẍ`.
    #[inline]
    pub fn looped_acceleration(&self, xdot: f64, w: f64) -> f64 {
        (self.sign * self.k * w - self.alpha * xdot) / (self.j + self.sign * self.k)
    }
}

const VARIANTS: &[VariantSpec] = &[
    VariantSpec {
        name: "negative-feedback",
        doc: "u = k(w − ·) with k > 0: the stable sign (the book's rule with k < 0)",
    },
    VariantSpec {
        name: "as-printed",
        doc: "u = k(· − w) as printed: positive feedback for k > 0, unstable",
    },
];

const STATES: &[Var] = &[Var::new("x", "x", "rad"), Var::new("xdot", "ẋ", "rad/s")];

const J_PARAM: ParamSpec = ParamSpec {
    name: "J",
    symbol: "J",
    unit: "kg*m^2",
    default: 0.01,
    domain: Domain::Positive,
    doc: "inertia of rotor and load; 0.01 kg·m², with α a mechanical time constant J/α = 0.1 s",
};

const ALPHA_PARAM: ParamSpec = ParamSpec {
    name: "alpha",
    symbol: "α",
    unit: "N*m*s/rad",
    default: 0.1,
    domain: Domain::NonNegative,
    doc: "viscous friction, mechanical plus back-EMF K_φ²/R; 0.1 N·m·s/rad",
};

/// The position servo: `J·ẍ = k(w − x) − α·ẋ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoPosition(pub Servo);

impl Model<2, 1> for ServoPosition {
    const INFO: ModelInfo = ModelInfo {
        id: "servo-position",
        exercise: "§1.3",
        title: "Position servomotor",
        kind: Kind::Continuous,
        states: STATES,
        inputs: &[Var::new("w", "w", "rad")],
        outputs: &[Var::new("x", "x", "rad")],
        params: &[
            J_PARAM,
            ALPHA_PARAM,
            ParamSpec {
                name: "k",
                symbol: "k",
                unit: "N*m/rad",
                default: 1.0,
                domain: Domain::Positive,
                doc: "gain; 1 N·m/rad: natural frequency √(k/J) = 10 rad/s, damping ratio 0.5",
            },
        ],
        variants: VARIANTS,
        positions: &[0],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        Ok(ServoPosition(Servo::from_params(params, variant)))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, w: &Vector1<f64>) -> Vector2<f64> {
        Vector2::new(x[1], self.0.acceleration(x[1], x[0], w[0]))
    }

    fn output(&self, x: &Vector2<f64>, _w: &Vector1<f64>, y: &mut [f64]) {
        y[0] = x[0];
    }
}

/// The velocity servo: `J·ẍ = k(w − ẋ) − α·ẋ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoVelocity(pub Servo);

impl Model<2, 1> for ServoVelocity {
    const INFO: ModelInfo = ModelInfo {
        id: "servo-velocity",
        exercise: "§1.3",
        title: "Velocity servomotor",
        kind: Kind::Continuous,
        states: STATES,
        inputs: &[Var::new("w", "w", "rad/s")],
        outputs: &[Var::new("xdot", "ẋ", "rad/s")],
        params: &[
            J_PARAM,
            ALPHA_PARAM,
            ParamSpec {
                name: "k",
                symbol: "k",
                unit: "N*m*s/rad",
                default: 1.0,
                domain: Domain::Positive,
                doc: "gain; 1 N·m·s/rad: closed-loop time constant J/(k + α) = 9.1 ms, \
                      static error α/(k + α) = 9 %",
            },
        ],
        variants: VARIANTS,
        positions: &[0],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        Ok(ServoVelocity(Servo::from_params(params, variant)))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, w: &Vector1<f64>) -> Vector2<f64> {
        Vector2::new(x[1], self.0.acceleration(x[1], x[1], w[0]))
    }

    fn output(&self, x: &Vector2<f64>, _w: &Vector1<f64>, y: &mut [f64]) {
        y[0] = x[1];
    }
}

/// The acceleration servo: `J·ẍ = k(w − ẍ) − α·ẋ`, solved: `ẍ = (kw − αẋ)/(J + k)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoAcceleration(pub Servo);

impl Model<2, 1> for ServoAcceleration {
    const INFO: ModelInfo = ModelInfo {
        id: "servo-acceleration",
        exercise: "§1.3",
        title: "Acceleration servomotor",
        kind: Kind::Continuous,
        states: STATES,
        inputs: &[Var::new("w", "w", "rad/s^2")],
        outputs: &[Var::new("xddot", "ẍ", "rad/s^2")],
        params: &[
            J_PARAM,
            ALPHA_PARAM,
            ParamSpec {
                name: "k",
                symbol: "k",
                unit: "N*m*s^2/rad",
                default: 0.1,
                domain: Domain::Positive,
                doc: "gain; 0.1 N·m·s²/rad = 10·J: ẍ = (kw − αẋ)/(J + k), a 9 % error at rest",
            },
        ],
        variants: VARIANTS,
        positions: &[0],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        let servo = Servo::from_params(params, variant);
        if servo.j + servo.sign * servo.k == 0.0 {
            return Err(ModelError::OutOfDomain {
                field: "parameter k".to_string(),
                value: servo.k,
                allowed: format!(
                    "must differ from J = {} for the printed rule u = k(ẍ − w): \
                     (J − k)·ẍ = −αẋ − kw has no solution at k = J",
                    servo.j
                ),
            });
        }
        Ok(ServoAcceleration(servo))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, w: &Vector1<f64>) -> Vector2<f64> {
        Vector2::new(x[1], self.0.looped_acceleration(x[1], w[0]))
    }

    fn output(&self, x: &Vector2<f64>, w: &Vector1<f64>, y: &mut [f64]) {
        y[0] = self.0.looped_acceleration(x[1], w[0]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const SERVO: Servo = Servo {
        j: 0.02,
        alpha: 0.1,
        k: 3.0,
        sign: 1.0,
    };

    #[test]
    fn closed_loops_by_hand() {
        let (x, w) = (Vector2::new(0.5, -2.0), Vector1::new(1.5));
        // position: (3·(1.5 − 0.5) − 0.1·(−2))/0.02 = (3 + 0.2)/0.02 = 160
        assert_relative_eq!(
            ServoPosition(SERVO).f(0.0, &x, &w)[1],
            160.0,
            epsilon = 1e-12
        );
        // velocity: (3·(1.5 + 2) + 0.2)/0.02 = 10.7/0.02 = 535
        assert_relative_eq!(
            ServoVelocity(SERVO).f(0.0, &x, &w)[1],
            535.0,
            epsilon = 1e-12
        );
        // acceleration: (3·1.5 + 0.2)/(0.02 + 3) = 4.7/3.02
        let xddot = ServoAcceleration(SERVO).f(0.0, &x, &w)[1];
        assert_relative_eq!(xddot, 4.7 / 3.02, max_relative = 1e-15);
        // ... which satisfies the loop it solves: Jẍ = k(w − ẍ) − αẋ.
        assert_relative_eq!(
            SERVO.j * xddot,
            SERVO.k * (1.5 - xddot) - SERVO.alpha * -2.0,
            max_relative = 1e-14
        );
    }

    #[test]
    fn printed_sign_pushes_away_from_the_setpoint() {
        let printed = Servo {
            sign: -1.0,
            ..SERVO
        };
        // At rest below the setpoint the stable loop accelerates towards it, the printed away.
        let (x, w) = (Vector2::new(0.0, 0.0), Vector1::new(1.0));
        assert!(ServoPosition(SERVO).f(0.0, &x, &w)[1] > 0.0);
        assert!(ServoPosition(printed).f(0.0, &x, &w)[1] < 0.0);
        // Acceleration servo, printed: ẍ = (kw + αẋ)/(k − J).
        let xddot = ServoAcceleration(printed).f(0.0, &Vector2::new(0.0, 2.0), &w)[1];
        assert_relative_eq!(xddot, (3.0 + 0.2) / (3.0 - 0.02), max_relative = 1e-15);
    }
}
