//! The direct current motor, seed exercise 1.14, alone (part 1) and driving a fan (part 2).
//!
//! With `u` the supply voltage, `i` the armature current, `R` and `L` the armature's resistance
//! and inductance, `e = K_Φ·ω` the electromotive force, `T = K_Φ·i` the motor torque, `ρ` the
//! friction coefficient and `T_r` the torque of the load, the book writes
//!
//! ```text
//! u   = R·i + L·di/dt + K_Φ·ω     (electrical part)
//! J·ω̇ = K_Φ·i − ρ·ω − T_r         (mechanical part)
//! ```
//!
//! which gives, with `x = (i, ω)` and inputs `(u, T_r)`, the linear state equations
//!
//! ```text
//! di/dt = −(R/L)·i − (K_Φ/L)·ω + u/L
//! dω/dt =  (K_Φ/J)·i − (ρ/J)·ω − T_r/J
//! ```
//!
//! Part 2 connects a ventilator, `T_r = α·ω²`; the only input left is `u` and the book calls
//! the system nonlinear:
//!
//! ```text
//! di/dt = −(R/L)·i − (K_Φ/L)·ω + u/L
//! dω/dt =  (K_Φ/J)·i − (ρ/J)·ω − α·ω²/J
//! ```
//!
//! `α·ω²` is the book's law for a fan driven forwards (`ω ≥ 0`, the book's "continuous output"
//! characteristics); for `ω < 0` it would *drive* the rotor (a drag would be `α·ω·|ω|`). The
//! default scenarios keep `ω ≥ 0`, where the two agree.
//!
//! Neither model has an energy in the harness's sense: the stored energy `½L·i² + ½J·ω²` obeys
//! the power balance `d/dt(½L·i² + ½J·ω²) = u·i − R·i² − ρ·ω² − T_r·ω` (checked below), it is
//! not conserved.
//!
//! Both are co-simulated ([`CoSimulated`]): the rotor turns in the engine under the held torque
//! `K_Φ·i − ρ·ω − T_r`; the current is advanced exactly over each step by
//! [`DcMotor::current_after`].

use nalgebra::{Vector1, Vector2};

use crate::cosim::{CoSimulated, Dof};
use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered motor of part 1.
pub static SPEC: ModelSpec = ModelSpec::of::<DcMotor, 2, 2>();
/// The registered motor with a fan of part 2.
pub static FAN_SPEC: ModelSpec = ModelSpec::of::<DcMotorFan, 2, 1>();

/// The DC motor of exercise 1.14 part 1, state `(i, ω)`, inputs `(u, T_r)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor {
    /// Armature resistance `R`, Ω.
    pub r: f64,
    /// Armature inductance `L`, H.
    pub l: f64,
    /// Torque (and back-EMF) constant `K_Φ`, N·m/A = V·s/rad.
    pub k_phi: f64,
    /// Moment of inertia of rotor and load `J`, kg·m².
    pub j: f64,
    /// Viscous friction coefficient `ρ`, N·m·s/rad.
    pub rho: f64,
}

/// Defaults: order-of-magnitude catalogue figures of a 2 kW, 100 V permanent-magnet DC motor
/// (no-load speed u/K_Φ = 200 rad/s, electrical time constant L/R = 10 ms, mechanical
/// R·J/K_Φ² = 0.1 s): fast enough that a rotor at 60 Hz turns > π/4 per step, and a
/// current that changes within an engine step.
const MOTOR_PARAMS: [ParamSpec; 5] = [
    ParamSpec {
        name: "R",
        symbol: "R",
        unit: "ohm",
        default: 0.5,
        domain: Domain::Positive,
        doc: "armature resistance; 0.5 Ω, a 2 kW 100 V motor",
    },
    ParamSpec {
        name: "L",
        symbol: "L",
        unit: "H",
        default: 5e-3,
        domain: Domain::Positive,
        doc: "armature inductance; 5 mH (L/R = 10 ms)",
    },
    ParamSpec {
        name: "K_phi",
        symbol: "KΦ",
        unit: "N*m/A",
        default: 0.5,
        domain: Domain::Positive,
        doc: "torque and back-EMF constant (constant flux, permanent magnets); 0.5 N·m/A",
    },
    ParamSpec {
        name: "J",
        symbol: "J",
        unit: "kg*m^2",
        default: 0.05,
        domain: Domain::Positive,
        doc: "moment of inertia of rotor and load; 0.05 kg·m² (R·J/K_Φ² = 0.1 s)",
    },
    ParamSpec {
        name: "rho",
        symbol: "ρ",
        unit: "N*m*s/rad",
        default: 0.01,
        domain: Domain::NonNegative,
        doc: "viscous friction in the motor; 0.01 N·m·s/rad (2 N·m at 200 rad/s)",
    },
];

const FAN_PARAMS: [ParamSpec; 6] = [
    MOTOR_PARAMS[0],
    MOTOR_PARAMS[1],
    MOTOR_PARAMS[2],
    MOTOR_PARAMS[3],
    MOTOR_PARAMS[4],
    ParamSpec {
        name: "alpha",
        symbol: "α",
        unit: "N*m*s^2",
        default: 1e-3,
        domain: Domain::NonNegative,
        doc: "fan characteristic T_r = α·ω²; 1e-3 N·m·s² (23 N·m at 150 rad/s)",
    },
];

/// States of both models.
const STATES: &[Var] = &[Var::new("i", "i", "A"), Var::new("omega", "ω", "rad/s")];

impl DcMotor {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        DcMotor {
            r: p.get("R"),
            l: p.get("L"),
            k_phi: p.get("K_phi"),
            j: p.get("J"),
            rho: p.get("rho"),
        }
    }

    /// `di/dt = −(R/L)·i − (K_Φ/L)·ω + u/L`.
    #[inline]
    pub fn current_rate(&self, i: f64, omega: f64, u: f64) -> f64 {
        -(self.r / self.l) * i - (self.k_phi / self.l) * omega + u / self.l
    }

    /// `dω/dt = (K_Φ/J)·i − (ρ/J)·ω − T_r/J`.
    #[inline]
    pub fn speed_rate(&self, i: f64, omega: f64, t_r: f64) -> f64 {
        (self.k_phi / self.j) * i - (self.rho / self.j) * omega - t_r / self.j
    }

    /// The torque on the rotor, `K_Φ·i − ρ·ω − T_r` (`J·ω̇`).
    #[inline]
    pub fn torque(&self, i: f64, omega: f64, t_r: f64) -> f64 {
        self.k_phi * i - self.rho * omega - t_r
    }

    /// The armature current after `dt` of `L·di/dt = u − R·i − K_Φ·ω(t)`, from `i0`, with `u`
    /// held and `ω` going linearly from `omega0` to `omega1`: the exact solution
    ///
    /// ```text
    /// i(dt) = E·i0 + (u − K_Φ·ω0)·φ/R − K_Φ·(ω1 − ω0)·(s − φ)/(R·s)
    /// s = R·dt/L,  E = e^(−s),  φ = 1 − E
    /// ```
    ///
    /// (exact for any `s`, so an electrical time constant shorter than an engine step costs
    /// no stability).
    pub fn current_after(&self, i0: f64, omega0: f64, omega1: f64, u: f64, dt: f64) -> f64 {
        let s = self.r * dt / self.l;
        let phi = -(-s).exp_m1();
        let ramp = (s + (-s).exp_m1()) / s; // (s − φ)/s without cancelling 1 − e^(−s)
        (1.0 - phi) * i0 + (u - self.k_phi * omega0) * phi / self.r
            - self.k_phi * (omega1 - omega0) * ramp / self.r
    }

    /// Sampling box of the formula checks: up to ±200 A, ±200 rad/s, ±100 V, ±50 N·m, the
    /// ranges of the default scenarios.
    fn sampling(inputs: Vec<(f64, f64)>) -> SamplingBox {
        SamplingBox {
            states: vec![(-200.0, 200.0), (-200.0, 200.0)],
            inputs,
        }
    }
}

impl Model<2, 2> for DcMotor {
    const INFO: ModelInfo = ModelInfo {
        id: "dc-motor",
        exercise: "1.14",
        title: "Direct current motor (inputs u and T_r)",
        kind: Kind::Continuous,
        states: STATES,
        inputs: &[Var::new("u", "u", "V"), Var::new("T_r", "T_r", "N*m")],
        outputs: &[],
        params: &MOTOR_PARAMS,
        variants: &[VariantSpec {
            name: "book",
            doc: "di/dt = −(R/L)i − (KΦ/L)ω + u/L, ω̇ = (KΦ/J)i − (ρ/J)ω − T_r/J, as printed",
        }],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: Some(true),
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Self::from_params(params))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, u: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(
            self.current_rate(x[0], x[1], u[0]),
            self.speed_rate(x[0], x[1], u[1]),
        )
    }

    fn output(&self, _x: &Vector2<f64>, _u: &Vector2<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        Self::sampling(vec![(-100.0, 100.0), (-50.0, 50.0)])
    }
}

impl CoSimulated<2, 2> for DcMotor {
    const DOF: Dof = Dof::Rotation;
    const VELOCITY: usize = 1;
    const POSITION: Option<usize> = None;

    fn inertia(&self) -> f64 {
        self.j
    }

    fn held_force(&self, x: &Vector2<f64>, u: &Vector2<f64>) -> f64 {
        self.torque(x[0], x[1], u[1])
    }

    fn advance_rest(
        &self,
        start: &Vector2<f64>,
        end: &mut Vector2<f64>,
        u: &Vector2<f64>,
        dt: f64,
    ) {
        end[0] = self.current_after(start[0], start[1], end[1], u[0], dt);
    }
}

/// The DC motor driving a fan, exercise 1.14 part 2: `T_r = α·ω²`, state `(i, ω)`, input `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotorFan {
    pub motor: DcMotor,
    /// Fan characteristic `α`, N·m·s².
    pub alpha: f64,
}

impl DcMotorFan {
    /// The fan's torque on the rotor, `T_r = α·ω²`, as printed.
    #[inline]
    pub fn fan_torque(&self, omega: f64) -> f64 {
        self.alpha * omega * omega
    }
}

impl Model<2, 1> for DcMotorFan {
    const INFO: ModelInfo = ModelInfo {
        id: "dc-motor-fan",
        exercise: "1.14",
        title: "Direct current motor driving a fan (T_r = α·ω²)",
        kind: Kind::Continuous,
        states: STATES,
        inputs: &[Var::new("u", "u", "V")],
        outputs: &[],
        params: &FAN_PARAMS,
        variants: &[VariantSpec {
            name: "book",
            doc: "part 1 with T_r = αω²: ω̇ = (KΦ/J)i − (ρ/J)ω − αω²/J, as printed",
        }],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: Some(false),
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(DcMotorFan {
            motor: DcMotor::from_params(params),
            alpha: params.get("alpha"),
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Vector2<f64> {
        let m = &self.motor;
        Vector2::new(
            m.current_rate(x[0], x[1], u[0]),
            (m.k_phi / m.j) * x[0] - (m.rho / m.j) * x[1] - self.alpha * x[1] * x[1] / m.j,
        )
    }

    fn output(&self, _x: &Vector2<f64>, _u: &Vector1<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        DcMotor::sampling(vec![(-100.0, 100.0)])
    }
}

impl CoSimulated<2, 1> for DcMotorFan {
    const DOF: Dof = Dof::Rotation;
    const VELOCITY: usize = 1;
    const POSITION: Option<usize> = None;

    fn inertia(&self) -> f64 {
        self.motor.j
    }

    fn held_force(&self, x: &Vector2<f64>, _u: &Vector1<f64>) -> f64 {
        self.motor.torque(x[0], x[1], self.fan_torque(x[1]))
    }

    fn advance_rest(
        &self,
        start: &Vector2<f64>,
        end: &mut Vector2<f64>,
        u: &Vector1<f64>,
        dt: f64,
    ) {
        end[0] = self
            .motor
            .current_after(start[0], start[1], end[1], u[0], dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::rk4_scalar;
    use approx::assert_relative_eq;

    /// `f` of the motor with `T_r` given.
    fn motor_f(m: &DcMotor, x: &Vector2<f64>, u: f64, t_r: f64) -> Vector2<f64> {
        m.f(0.0, x, &Vector2::new(u, t_r))
    }

    fn motor() -> DcMotor {
        DcMotor::from_params(&Params::defaults(&DcMotor::INFO))
    }

    #[test]
    fn f_matches_the_book_at_a_hand_computed_state() {
        // R = 0.5, L = 5e-3, K_Φ = 0.5, J = 0.05, ρ = 0.01; i = 10 A, ω = 100 rad/s,
        // u = 60 V, T_r = 2 N·m:
        // di/dt = −100·10 − 100·100 + 60/5e-3 = −1000 − 10000 + 12000 = 1000 A/s
        // dω/dt = 10·10 − 0.2·100 − 2/0.05 = 100 − 20 − 40 = 40 rad/s²
        let dx = motor().f(0.0, &Vector2::new(10.0, 100.0), &Vector2::new(60.0, 2.0));
        assert_relative_eq!(dx[0], 1000.0, max_relative = 1e-13);
        assert_relative_eq!(dx[1], 40.0, max_relative = 1e-13);
    }

    #[test]
    fn the_fan_is_the_motor_with_t_r_equal_alpha_omega_squared() {
        let fan = DcMotorFan::new(&Params::defaults(&DcMotorFan::INFO), 0).unwrap();
        for (i, w) in [(10.0, 100.0), (-3.0, 42.0), (0.0, -20.0)] {
            let x = Vector2::new(i, w);
            let a = fan.f(0.0, &x, &Vector1::new(30.0));
            let b = motor_f(&fan.motor, &x, 30.0, 1e-3 * w * w);
            assert_relative_eq!(a[0], b[0], max_relative = 1e-14);
            assert_relative_eq!(a[1], b[1], max_relative = 1e-14, epsilon = 1e-12);
        }
        // As printed, the fan pushes a reversed rotor further back: ω̇ gets −αω²/J < 0 at
        // ω < 0 (a drag α·ω·|ω| would oppose it).
        let x = Vector2::new(0.0, -20.0);
        let without_fan = motor_f(&fan.motor, &x, 0.0, 0.0)[1];
        assert!(fan.f(0.0, &x, &Vector1::new(0.0))[1] < without_fan);
    }

    #[test]
    fn stored_energy_obeys_the_power_balance() {
        // d/dt(½Li² + ½Jω²) = L·i·di/dt + J·ω·dω/dt = u·i − R·i² − ρ·ω² − T_r·ω.
        let m = motor();
        let (i, w, u, t_r) = (12.0, -35.0, 80.0, 7.0);
        let dx = m.f(0.0, &Vector2::new(i, w), &Vector2::new(u, t_r));
        let power = m.l * i * dx[0] + m.j * w * dx[1];
        assert_relative_eq!(
            power,
            u * i - m.r * i * i - m.rho * w * w - t_r * w,
            max_relative = 1e-13
        );
    }

    #[test]
    fn current_after_is_the_exact_solution_along_a_linear_speed() {
        // Against RK4 at 1e5 steps on the same linear ω(t), for a step much shorter and much
        // longer than L/R = 10 ms.
        let m = motor();
        for dt in [1e-4, 1.0 / 60.0, 0.5] {
            let (i0, w0, w1, u) = (20.0, 50.0, 80.0, 100.0);
            let omega = |t: f64| w0 + (w1 - w0) * t / dt;
            let i = rk4_scalar(|t, i| m.current_rate(i, omega(t), u), i0, dt, 100_000);
            assert_relative_eq!(m.current_after(i0, w0, w1, u, dt), i, max_relative = 1e-11);
        }
    }

    #[test]
    fn the_held_torque_is_j_omega_dot() {
        let m = motor();
        let (x, u) = (Vector2::new(10.0, 100.0), Vector2::new(60.0, 2.0));
        assert_relative_eq!(
            m.held_force(&x, &u) / m.inertia(),
            m.f(0.0, &x, &u)[1],
            max_relative = 1e-14
        );
    }
}
