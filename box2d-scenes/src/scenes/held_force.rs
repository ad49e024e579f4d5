//! The second-order system (exercise 1.2) and the servomotors of section 1.3 as one Box2D body
//! with one free degree of freedom, driven by a force (or torque) computed from the state at
//! the start of each step and held over its substeps.
//!
//! * second-order `ÿ + a₁ẏ + a₀y = bu`: a unit mass on the x axis (y and rotation locked), the
//!   force `−a₀y − a₁ẏ + bu` (spring, damper and input per unit mass, times `m = 1 kg`).
//! * servos (`J·ẍ = u − αẋ`): a rotor of inertia `J` with its translation locked, the torque
//!   `u − αẋ` with `u = k(w − x)` (position), `u = k(w − ẋ)` (velocity), and for the
//!   acceleration servo the loop `u = k(w − ẍ)` solved in closed form at the step's start:
//!   the net torque `u − αẋ = J·ẍ` with `ẍ = (kw − αẋ)/(J + k)` — the ideal accelerometer. The servos run their default variant (negative feedback).
//!
//! Box2D has a revolute spring and a velocity motor, but its spring is given as a frequency
//! and damping ratio of the joint's effective mass and its motor as a speed with a torque
//! limit; neither is the book's force law with its gains, so the laws are applied as explicit
//! forces. A force held over a step is explicit Euler in the force: the flavours are first
//! order in dt whatever the substeps. The degree of freedom is kept by motion locks, held
//! exactly: the residual is 0.

use analytic::Clock;
use analytic::engine::UnwrappedAngle;
use analytic::systems::second_order::SecondOrder;
use analytic::systems::servo::{Servo, ServoAcceleration, ServoPosition, ServoVelocity};
use analytic::{
    AuditFlag, EngineSettings, Flavour, Model, Params, SceneError, StepError, Stepper, Var,
};

use crate::audit::Audit;
use crate::world::{Body, BodySpec, World};

/// The second-order system's Box2D flavour.
pub const SECOND_ORDER: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: unit mass with locked y and rotation, −a₀y − a₁ẏ + bu held per step",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| Ok(Box::new(HeldForceScene::new(Law::second_order(p), s)?)),
};

/// The position servo's Box2D flavour.
pub const SERVO_POSITION: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: rotor with locked translation, torque k(w − x) − αẋ held per step",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| {
        Ok(Box::new(HeldForceScene::new(
            Law::servo(p, Loop::Position),
            s,
        )?))
    },
};

/// The velocity servo's Box2D flavour.
pub const SERVO_VELOCITY: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: rotor with locked translation, torque k(w − ẋ) − αẋ held per step",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| {
        Ok(Box::new(HeldForceScene::new(
            Law::servo(p, Loop::Velocity),
            s,
        )?))
    },
};

/// The acceleration servo's Box2D flavour.
pub const SERVO_ACCELERATION: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: rotor with locked translation, the loop u = k(w − ẍ) solved at the step's start, held",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| {
        Ok(Box::new(HeldForceScene::new(
            Law::servo(p, Loop::Acceleration),
            s,
        )?))
    },
};

/// Which servo loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loop {
    /// `u = k(w − x)`.
    Position,
    /// `u = k(w − ẋ)`.
    Velocity,
    /// `u = k(w − ẍ)`.
    Acceleration,
}

/// The force law and the body it drives.
#[derive(Debug, Clone, Copy)]
pub enum Law {
    /// The second-order system on a unit mass.
    SecondOrder(SecondOrder),
    /// A servo on its rotor.
    Servo(Servo, Loop),
}

impl Law {
    /// The second-order system of the parameters (component form).
    pub fn second_order(p: &Params) -> Law {
        Law::SecondOrder(SecondOrder::from_params(p))
    }

    /// A servo of the parameters (negative feedback).
    pub fn servo(p: &Params, kind: Loop) -> Law {
        Law::Servo(Servo::from_params(p, 0), kind)
    }

    /// The net force (N) or torque (N·m) at state `(q, q̇)` under input `u`: the law and the
    /// friction `−αẋ` (Box2D's body has none of its own).
    fn force(&self, q: f64, qdot: f64, u: f64) -> f64 {
        match *self {
            Law::SecondOrder(s) => -s.a0 * q - s.a1 * qdot + s.b * u,
            Law::Servo(s, Loop::Position) => s.k * (u - q) - s.alpha * qdot,
            Law::Servo(s, Loop::Velocity) => s.k * (u - qdot) - s.alpha * qdot,
            Law::Servo(s, Loop::Acceleration) => s.j * s.looped_acceleration(qdot, u),
        }
    }

    fn rotates(&self) -> bool {
        matches!(self, Law::Servo(..))
    }

    fn states(&self) -> &'static [Var] {
        match self {
            Law::SecondOrder(_) => SecondOrder::INFO.states,
            Law::Servo(_, Loop::Position) => ServoPosition::INFO.states,
            Law::Servo(_, Loop::Velocity) => ServoVelocity::INFO.states,
            Law::Servo(_, Loop::Acceleration) => ServoAcceleration::INFO.states,
        }
    }
}

/// One body with one degree of freedom under a held force law, state `(q, q̇)`.
pub struct HeldForceScene {
    law: Law,
    settings: EngineSettings,
    world: World,
    body: Body,
    angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

impl HeldForceScene {
    /// A scene at rest at 0.
    pub fn new(law: Law, settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = HeldForceScene {
            law,
            settings: *settings,
            world: World::new(settings.dt, settings.substeps, 0.0),
            body: Body::NONE,
            angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, 0.0),
        };
        scene.build(0.0, 0.0);
        Ok(scene)
    }

    fn build(&mut self, q: f64, qdot: f64) {
        let mut world = World::new(self.settings.dt, self.settings.substeps, 0.0);
        let mut audit = Audit::new(&self.settings, 0.0);
        let spec = match self.law {
            Law::Servo(s, _) => {
                audit.rounded("J", s.j);
                BodySpec {
                    angle: q,
                    angular_velocity: qdot,
                    locks: (true, true, false),
                    ..BodySpec::dynamic((0.0, 0.0), 1.0, s.j)
                }
            }
            Law::SecondOrder(_) => BodySpec::carriage(q, qdot, 1.0),
        };
        self.body = world.create_body(spec);
        self.world = world;
        self.angle = UnwrappedAngle::new(q);
        self.audit = audit;
    }
}

impl Stepper for HeldForceScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x[0], x[1]);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let mut x = [0.0; 2];
        self.state(&mut x);
        let f = self.law.force(x[0], x[1], u[0]);
        if self.law.rotates() {
            self.world.apply_torque(self.body, f);
        } else {
            self.world.apply_force(self.body, (f, 0.0));
        }
        self.world.step();
        self.clock.tick();
        if self.law.rotates() {
            self.angle.follow(self.world.angle(self.body));
        }
        self.audit.observe(&self.world);
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, self.law.states())
    }

    fn state(&self, x: &mut [f64]) {
        if self.law.rotates() {
            x[0] = self.angle.get();
            x[1] = self.world.angular_velocity(self.body);
        } else {
            x[0] = self.world.position(self.body).0;
            x[1] = self.world.velocity(self.body).0;
        }
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        let p = self.world.position(self.body);
        Some(if self.law.rotates() {
            p.0.hypot(p.1)
        } else {
            p.1.abs()
        })
    }

    fn residual_unit(&self) -> &'static str {
        if self.law.rotates() {
            "rotor centre off the axis, m"
        } else {
            "mass off its line, m"
        }
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::beside_reference;

    /// Error at dt and dt/2 for a law beside its model, 4 substeps, from `x0` under `u(t)`.
    fn halving<T: Model<2, 1> + Clone>(
        model: T,
        law: Law,
        x0: [f64; 2],
        u: impl Fn(f64) -> [f64; 1] + Copy,
        t_end: f64,
    ) -> (f64, f64) {
        let err = |dt: f64| {
            let s = EngineSettings {
                dt,
                substeps: 4,
                ..Default::default()
            };
            let mut scene = HeldForceScene::new(law, &s).unwrap();
            let run = beside_reference(model.clone(), &mut scene, x0, u, t_end);
            assert_eq!(run.max_residual, 0.0);
            run.max_error[0].max(run.max_error[1])
        };
        (err(1.0 / 480.0), err(1.0 / 960.0))
    }

    /// Each law is first order in dt (the error halves with dt, within 25 %) at dt = 1/480 and
    /// 1/960 s (the velocity servo's k/J = 100/s needs k·dt/J ≪ 1 to be asymptotic).
    #[test]
    fn every_law_converges_at_first_order() {
        let p = Params::defaults(&SecondOrder::INFO);
        let so = SecondOrder::from_params(&p);
        let (a, b) = halving(so, Law::second_order(&p), [0.2, -0.1], |t| [t.sin()], 3.0);
        eprintln!("second-order {a:e} {b:e}");
        assert!((a / b - 2.0).abs() < 0.5, "second-order {a:e} {b:e}");
        let w = |t: f64| [0.5 * (2.0 * t).sin()];
        let p = Params::defaults(&ServoPosition::INFO);
        let s = Servo::from_params(&p, 0);
        let (a, b) = halving(
            ServoPosition(s),
            Law::servo(&p, Loop::Position),
            [0.1, 0.0],
            w,
            2.0,
        );
        eprintln!("position {a:e} {b:e}");
        assert!((a / b - 2.0).abs() < 0.5, "position {a:e} {b:e}");
        let p = Params::defaults(&ServoVelocity::INFO);
        let s = Servo::from_params(&p, 0);
        let (a, b) = halving(
            ServoVelocity(s),
            Law::servo(&p, Loop::Velocity),
            [0.1, 0.3],
            w,
            2.0,
        );
        eprintln!("velocity {a:e} {b:e}");
        assert!((a / b - 2.0).abs() < 0.5, "velocity {a:e} {b:e}");
        let p = Params::defaults(&ServoAcceleration::INFO);
        let s = Servo::from_params(&p, 0);
        let (a, b) = halving(
            ServoAcceleration(s),
            Law::servo(&p, Loop::Acceleration),
            [0.1, 0.3],
            w,
            2.0,
        );
        eprintln!("acceleration {a:e} {b:e}");
        assert!((a / b - 2.0).abs() < 0.5, "acceleration {a:e} {b:e}");
    }
}
