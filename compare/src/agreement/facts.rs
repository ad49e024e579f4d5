//! The named reasons a flavour's one-step field may stop falling with `dt` (or never fall):
//! engine state the book's state vector does not hold, measured once and kept here so that the
//! agreement verdict ([`crate::agreement::assess`]) and the test that keeps each fact true
//! (`tests/it/local.rs`) read the same table.
//!
//! Each fact's `floor` is the median field error `max_i |(x₁ − x₀)/dt − f(x₀, u)|` at the finest
//! rung of the modest ladder (`dt/16`) over the modest box samples, cold (`xval local <id>
//! --flavour F --json`, seed [`crate::local::DEFAULT_SEED`]); the test checks it stays within
//! [`FLOOR_MARGIN`] of that, so a fact that went stale (the floor vanished or moved) fails.

/// What a fact says about the verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Explains {
    /// A fresh scene's first step is off (no warm-start impulses); the warm step (after one
    /// warm-up step) tends to `f`, and the verdict measures that one.
    ColdStart,
    /// Engine state the book's state does not hold: the field floor is explained, and the
    /// verdict rests on the trajectory ladder.
    EngineState,
    /// The flavour is another system by design (a sampled-data law): its floor is a real
    /// disagreement with the continuous model, and the verdict says so with this reason.
    Differs,
}

/// One documented floor.
#[derive(Debug, Clone, Copy)]
pub struct Fact {
    pub system: &'static str,
    pub flavour: &'static str,
    pub explains: Explains,
    /// Median field error (max over components) at `dt/16`, cold, over the modest box samples.
    pub floor: f64,
    /// The reason explains a floor of the trajectory error too (an engine state that lags the
    /// model by a fixed time).
    pub trajectory: bool,
    pub why: &'static str,
}

/// A fact's floor holds while the measured one is within this factor of it: the samples are
/// seeded, so the value moves only when the engine or the scene changes; 25 % leaves room for
/// an engine update that does not change the reason.
pub const FLOOR_MARGIN: f64 = 1.25;

/// The fact for one system and flavour, if any.
pub fn find(system: &str, flavour: &str) -> Option<&'static Fact> {
    FACTS
        .iter()
        .find(|f| f.system == system && f.flavour == flavour)
}

/// Every documented floor (measured with `xval local <id> --flavour F [--warm]`).
pub const FACTS: &[Fact] = &[
    Fact {
        system: "integrator",
        flavour: "velocity-motor",
        explains: Explains::EngineState,
        floor: 2.690e-1,
        trajectory: true,
        why: "the body's velocity lags the motor target by τ = 1 ms: engine state the book's x \
              does not hold; one step is short by u·τ at every dt, so the field error grows as \
              u·τ/dt (2.8e-2, 1.1e-1, 2.7e-1 median at dt, dt/4, dt/16 from 1/60), and the trajectory \
              trails the model's by u·τ at every dt (7.1e-4, 7.3e-4, 7.3e-4 m over the first \
              0.27 s at dt = 1/60, 1/120, 1/240: `xval run integrator --flavour velocity-motor \
              --json`, `agreement.trajectory`)",
    },
    Fact {
        system: "servo-acceleration",
        flavour: "sampled",
        explains: Explains::Differs,
        floor: 9.069,
        trajectory: false,
        why: "the law uses the acceleration measured over the previous step: engine state, and \
              unstable by design (see the servo study); a sampled-data law, not the book's \
              continuous one (field error 8.7, 9.0, 9.1 at dt, dt/4, dt/16)",
    },
    Fact {
        system: "cart-pole-high-gain",
        flavour: "sampled",
        explains: Explains::Differs,
        floor: 1.880e3,
        trajectory: false,
        why: "the previous step's acceleration again (see the high-gain study): a sampled-data \
              law, not the book's solved loop (field error 1.88e3 at every dt)",
    },
    Fact {
        system: "cart-pole",
        flavour: "impulse",
        explains: Explains::ColdStart,
        floor: 1.129e-1,
        trajectory: false,
        why: "no warm-start impulses in a fresh scene: the first step's joint force is off by \
              O(1), its error O(dt) (field error 0.15, 0.12, 0.11 at dt/1, /4, /16, cold)",
    },
    Fact {
        system: "cart-pole-kinematic",
        flavour: "kinematic-carriage",
        explains: Explains::ColdStart,
        floor: 2.417,
        trajectory: false,
        why: "cold start of the impulse joint, as for the cart-pole (field error 2.36, 2.41, \
              2.42 cold)",
    },
    Fact {
        system: "segway",
        flavour: "contact",
        explains: Explains::EngineState,
        floor: 5.267,
        trajectory: false,
        why: "Rapier's contacts are springs (30 Hz, ζ = 10): as dt → 0 the step follows the \
              compliant contact, not rolling without slipping (field error 3.4, 3.6, 5.3 at \
              dt, dt/4, dt/16)",
    },
    Fact {
        system: "omni-robot",
        flavour: "rail",
        explains: Explains::EngineState,
        floor: 1.282,
        trajectory: false,
        why: "the wheels set the chassis velocity, so each sample's input asks the three \
              pin-slot rails for a new one, and one PGS pass per substep closes the gap by a \
              factor ≈ 7 per step whatever dt (field error in θ̇ 1.32, 0.198, 0.029, 0.0042 rad/s \
              over the first four steps from x = (0, 0, 0.3), u = (10, −5, 3) at dt = 1/960, the \
              first three within 15 % at every dt from 1/60 to 1/3840; 1.4e-2 at the first step \
              with 16 passes): median field error 1.28 cold, 0.189 to 0.194 warm, at every dt \
              from 1/60 to 1/3840 (`xval local omni-robot --flavour rail [--warm] --dt \
              …`). Engine state; the slalom still converges at first order (`xval run omni-robot \
              --flavour rail --dt …`: 2.8e-2, 7.1e-3, 1.8e-3 at dt = 1/240, 1/960, 1/3840)",
    },
    Fact {
        system: "omni-tank",
        flavour: "rail",
        explains: Explains::EngineState,
        floor: 4.365e-2,
        trajectory: false,
        why: "the omni robot's rails under the loop: each sample's turn rate u1 asks them for a \
              new chassis velocity (median field error 4.3e-2 to 4.4e-2 cold at every dt from \
              1/60 to 1/3840, 6.5e-3 to 6.6e-3 warm from 1/240 to 1/3840, `xval local \
              omni-tank --flavour rail [--warm] --dt …`); the loop's error still falls at first \
              order (`xval run omni-tank --flavour rail`: 6.0e-2, 1.5e-2, 3.8e-3 at dt = 1/240, \
              1/960, 1/3840)",
    },
    Fact {
        system: "car",
        flavour: "rail",
        explains: Explains::ColdStart,
        floor: 1.716e-2,
        trajectory: false,
        why: "the front wheel ends each step faster than its rail by a·dt m/s (the rail \
              joint's correction within the step; from x = (0, 0, 0.3, 3, 0.2), u = (0.5, 0.3): \
              a = 6.6e-3, 8.0e-3, 8.3e-3 m/s² at dt = 1/240, 1/960, 1/3840 with 4 substeps, \
              3.0e-2 with 2, 2.0e-3 with 16), which the drive's setpoint does not carry into \
              the next step: a fresh scene's first step differs from a continued one by that \
              (`xval local car --flavour rail [--warm] --dt 1/60,1/240,1/960,1/3840`: median \
              field error 2.0e-2, 1.6e-2, 1.7e-2, 1.7e-2 cold; warm 1.0e-2, 4.7e-3, 7.9e-4, \
              2.1e-4)",
    },
    Fact {
        system: "car-trailer",
        flavour: "rail",
        explains: Explains::ColdStart,
        floor: 1.636e-2,
        trajectory: false,
        why: "the car's front rail, as for the car (`xval local car-trailer --flavour rail \
              [--warm] --dt 1/60,1/240,1/960,1/3840`: median field error 1.9e-2, 1.6e-2, \
              1.6e-2, 1.6e-2 cold; warm 9.2e-3, 4.4e-3, 7.2e-4, 1.9e-4)",
    },
];

/// One documented floor of single components on the agreement's own ladders (the scenario's
/// reference trajectory, warm): engine state too small to show in `xval local`'s max over the
/// components over its box samples, so that no [`Fact`] applies (`xval local` finds the field
/// tending to `f`).
#[derive(Debug, Clone, Copy)]
pub struct ComponentFact {
    pub system: &'static str,
    pub flavour: &'static str,
    /// The components whose field floor it explains, each with its median field error at the
    /// field ladder's finest step (`xval run <id> --flavour F --json`,
    /// `agreement.field_medians`).
    pub field: &'static [(&'static str, f64)],
    /// The components whose trajectory floor it explains, each with its error at the
    /// trajectory ladder's finest step (`agreement.trajectory.errors`).
    pub trajectory: &'static [(&'static str, f64)],
    /// The test that keeps it true (`tests/it/agreement.rs`) checks each floor is still a
    /// floor of that size within [`FLOOR_MARGIN`].
    pub why: &'static str,
}

/// The component fact for one system and flavour, if any.
pub fn find_component(system: &str, flavour: &str) -> Option<&'static ComponentFact> {
    COMPONENT_FACTS
        .iter()
        .find(|f| f.system == system && f.flavour == flavour)
}

/// Every documented component floor. Measured by scaling, by hand in the scene, the car's
/// front-wheel inertia `J` ([`rapier_scenes::scenes::car::WHEEL_INERTIA`]) and steering motor
/// `K`, `D`, and the sailboat's rig fraction ([`rapier_scenes::scenes::sailboat::RIG_FRACTION`])
/// and motor damping ([`rapier_scenes::scenes::sailboat::MOTOR_DAMPING`]).
pub const COMPONENT_FACTS: &[ComponentFact] = &[
    ComponentFact {
        system: "car",
        flavour: "impulse",
        field: &[],
        trajectory: &[("theta", 1.04e-4), ("delta", 1.07e-4)],
        why: "the steering servo's spring: the front wheel's inertia J = 0.6 kg·m² follows the \
              chassis only through the steering motor (K = 1e4 N·m/rad, D = 200 N·m·s/rad), a \
              lag ∝ J/K that does not fall with dt (engine state the book's δ̇ = u2 does not \
              hold). Over the first 0.5 s at dt = 1/60, 1/120, 1/240, δ's error is 2.8e-5, \
              1.37e-4, 1.07e-4 rad and θ's 5.0e-5, 1.39e-4, 1.04e-4; with J/10: δ 2.5e-4, \
              4.1e-5, 1.2e-5 and θ 2.1e-4, 2.6e-5, 1.8e-5; with J/100: δ 2.9e-4, 7.3e-5, \
              1.6e-5 and θ 2.4e-4, 5.7e-5, 9.2e-6 (first order: agree); J, K and D all /10 \
              reproduce today's numbers to the digit; K×10 alone: δ 1.15e-3, 1.78e-4, 5.4e-5 \
              (falling) (`xval run car --flavour impulse --json`, `agreement.trajectory`)",
    },
    ComponentFact {
        system: "car-trailer",
        flavour: "impulse",
        field: &[],
        trajectory: &[("theta", 1.04e-4), ("delta", 1.07e-4)],
        why: "the car's steering servo, as for the car: δ's error 2.8e-5, 1.37e-4, 1.07e-4 rad \
              and θ's 4.9e-5, 1.39e-4, 1.04e-4 over the first 0.5 s at dt = 1/60, 1/120, \
              1/240; with the wheel's inertia J/10: δ 2.5e-4, 4.1e-5, 1.2e-5 and θ 2.1e-4, \
              2.6e-5, 1.8e-5 (`xval run car-trailer --flavour impulse --json`, \
              `agreement.trajectory`)",
    },
    ComponentFact {
        system: "sailboat",
        flavour: "rail",
        field: &[("omega", 2.245e-6)],
        trajectory: &[],
        why: "the rig's own inertia behind its velocity motors: the sail and the rudder (a \
              RIG_FRACTION = 1e-3 of the boat's mass and inertia, the book's have none) follow \
              u1, u2 through motors of damping D = 1e8 N·m·s/rad, and ω̇ misses by a floor ∝ \
              rig/D (engine state the book's state does not hold). Median ω field error over \
              the 16 trajectory states at dt = 1/60, 1/240, 1/960: 2.5e-6, 1.7e-6, 2.2e-6 rad/s²; \
              rig ×0.1: 2.5e-6, 6.5e-7, 3.7e-7; ×0.01: 2.5e-6, 6.4e-7, 1.6e-7 (falls: agree); \
              ×10: 3.1e-6, 5.8e-6, 1.6e-5; D×10: 2.5e-6, 6.4e-7, 3.8e-7; D/10: 4.2e-6, 6.7e-6, \
              1.6e-5; substeps 2, 8 and 4 PGS or stabilisation iterations change nothing \
              (`xval run sailboat --flavour rail --json`, `agreement.field_medians`)",
    },
];

/// The `f32` floor of an engine that rounds its state to `f32` each substep (Box2D v3, even in
/// double precision: velocities, rotations, masses, forces and dt are `f32`; only positions are
/// `f64`), as a fraction of `max(1, |x_i|)` per substep: a few ulps, `8·2⁻²⁴` (issue 15's
/// probe: a constant force over 10 s rounds the velocity off by 3.5e-5 relative at 1 substep,
/// 1.6e-4 at 8, i.e. 5.8e-8 and 3.3e-8 relative per step per substep at 1/60 s).
///
/// One step from `x₀` carries `substeps` such roundings, so the one-step field
/// `(x₁ − x₀)/dt − f(x₀, u)` cannot fall below [`f32_field_floor`], which *grows* as dt
/// falls, and a trajectory over `k` steps not below [`f32_trajectory_floor`]. A Box2D
/// flavour's floor at or below these is explained: `f32` state.
pub const F32_PER_SUBSTEP: f64 = 8.0 / 16_777_216.0;

/// The `f32` floor of a one-step field at step `dt` with `substeps`, for a component of size
/// `size` (`max(1, |x_i|)` over the samples), per second of its unit.
pub fn f32_field_floor(size: f64, substeps: usize, dt: f64) -> f64 {
    F32_PER_SUBSTEP * size * substeps as f64 / dt
}

/// The `f32` floor of a trajectory of `steps` steps with `substeps`, for a component of size
/// `size`, in its unit.
pub fn f32_trajectory_floor(size: f64, substeps: usize, steps: u64) -> f64 {
    F32_PER_SUBSTEP * size * (substeps as u64 * steps) as f64
}

/// Why a floor under [`f32_field_floor`] or [`f32_trajectory_floor`] is explained.
pub const F32_WHY: &str = "Box2D keeps velocities, rotations, masses, forces and dt in f32 \
    even in double precision: each substep rounds the state by up to 8·2⁻²⁴·|x| (a few f32 \
    ulps), so the one-step field cannot fall below 8·2⁻²⁴·|x|·substeps/dt and grows as dt \
    falls (facts::F32_PER_SUBSTEP)";
