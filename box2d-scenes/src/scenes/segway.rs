//! The segway (exercise 1.7) as a Box2D wheel rolling on the ground by friction, with a body
//! pinned at its axle.
//!
//! The wheel's centre is `A = (−aα, a)` and its rotation *is* `α`; the body's frame turns with
//! it, at `B = A + ℓ(−sin θ, cos θ)` (the pin's anchor on the body is `(0, −ℓ)`). The motor
//! torque `u` acts as `+u` on the wheel and `−u` on the body. Gravity is `(0, −g)`. The wheel is
//! a disk collider on a ground segment, both with friction [`FRICTION`]; the body has no
//! collider. The pin is a soft revolute joint (Box2D's default 60 Hz, ζ = 2, or the settings'
//! `joint_hertz`); the contact is soft too (Box2D's 30 Hz, ζ = 10, with a speculative margin):
//! the wheel sinks a fraction of a millimetre and rolls on a radius slightly under `a` (issue
//! 15's probe: 0.7 mm, rolling radius `a − δ/2`).
//!
//! A body with `J_p = 0` gets `J = 1e-5·mℓ²`, a wheel with `J_M = 0` gets `1e-5·Ma²` (see the
//! pendulum scene). The state is read as `α` = the wheel's unwrapped rotation, `α̇` its angular
//! velocity, `θ` and `θ̇` from the rod `B − A` (not the body's own rotation: see the pendulum
//! scene). The constraint residual is the wheel's slip `|v_A,x + a·α̇|`, m/s.

use analytic::Clock;
use analytic::engine::UnwrappedAngle;
use analytic::systems::segway::Segway;
use analytic::{AuditFlag, EngineSettings, Flavour, Model, Params, SceneError, StepError, Stepper};

use crate::audit::Audit;
use crate::scenes::pendulum::BOB_INERTIA;
use crate::world::{Body, BodySpec, World};

/// Friction coefficient of tyre and ground: 1, dry rubber on asphalt (as the Rapier scene).
pub const FRICTION: f64 = 1.0;

/// Half-length of the ground, m: far beyond where any scenario rolls.
const GROUND_HALF_LENGTH: f64 = 1.0e4;

/// The segway's Box2D flavour.
pub const SEGWAY: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: disk on a ground segment, friction 1 (soft contact), body on a soft pin",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| Ok(Box::new(SegwayScene::new(p, s)?)),
};

/// The segway of exercise 1.7 in Box2D, state `(α, θ, α̇, θ̇)`, torque `u`.
pub struct SegwayScene {
    model: Segway,
    settings: EngineSettings,
    world: World,
    wheel: Body,
    body: Body,
    wheel_angle: UnwrappedAngle,
    body_angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

impl SegwayScene {
    /// A scene upright at rest.
    pub fn new(params: &Params, settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let model = Segway::from_params(params);
        let mut scene = SegwayScene {
            model,
            settings: *settings,
            world: World::new(settings.dt, settings.substeps, model.g),
            wheel: Body::NONE,
            body: Body::NONE,
            wheel_angle: UnwrappedAngle::new(0.0),
            body_angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, model.g),
        };
        scene.build(&[0.0; 4]);
        Ok(scene)
    }

    fn build(&mut self, x: &[f64]) {
        let Segway {
            M,
            a,
            J_M,
            m,
            J_p,
            l,
            g,
            ..
        } = self.model;
        let mut audit = Audit::new(&self.settings, g);
        let tuning = audit.joint_tuning(&self.settings);
        for (name, v) in [("M", M), ("a", a), ("m", m), ("l", l), ("g", g)] {
            audit.rounded(name, v);
        }
        let wheel_inertia = J_M.max(BOB_INERTIA * M * a * a);
        let body_inertia = J_p.max(BOB_INERTIA * m * l * l);
        audit.inertia_ratio((wheel_inertia / (M * a * a)).min(body_inertia / (m * l * l)));
        let (alpha, theta, alphadot, thetadot) = (x[0], x[1], x[2], x[3]);
        let (s, c) = theta.sin_cos();
        let centre = (-a * alpha, a);
        let centre_v = (-a * alphadot, 0.0);
        let mut world = World::new(self.settings.dt, self.settings.substeps, g);
        let ground = world.create_body(BodySpec::fixed((0.0, 0.0)));
        world.segment(
            ground,
            (-GROUND_HALF_LENGTH, 0.0),
            (GROUND_HALF_LENGTH, 0.0),
            FRICTION,
        );
        let wheel = world.create_body(BodySpec {
            angle: alpha,
            velocity: centre_v,
            angular_velocity: alphadot,
            ..BodySpec::dynamic(centre, M, wheel_inertia)
        });
        world.disk(wheel, a, FRICTION);
        let body = world.create_body(BodySpec {
            angle: theta,
            velocity: (centre_v.0 - l * thetadot * c, -l * thetadot * s),
            angular_velocity: thetadot,
            ..BodySpec::dynamic((centre.0 - l * s, centre.1 + l * c), m, body_inertia)
        });
        world.revolute(wheel, body, (0.0, 0.0), (0.0, -l), tuning);
        self.world = world;
        self.wheel = wheel;
        self.body = body;
        self.wheel_angle = UnwrappedAngle::new(alpha);
        self.body_angle = UnwrappedAngle::new(theta);
        self.audit = audit;
    }

    /// The rod `B − A` and its rate.
    fn rod(&self) -> ((f64, f64), (f64, f64)) {
        self.world.relative(self.wheel, self.body)
    }
}

impl Stepper for SegwayScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.world.apply_torque(self.wheel, u[0]);
        self.world.apply_torque(self.body, -u[0]);
        self.world.step();
        self.clock.tick();
        self.wheel_angle.follow(self.world.angle(self.wheel));
        let (r, _) = self.rod();
        self.body_angle.follow((-r.0).atan2(r.1));
        self.audit.observe(&self.world);
        let mut x = [0.0; 4];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, Segway::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        let (r, v) = self.rod();
        x[0] = self.wheel_angle.get();
        x[1] = self.body_angle.get();
        x[2] = self.world.angular_velocity(self.wheel);
        x[3] = (r.0 * v.1 - r.1 * v.0) / (r.0 * r.0 + r.1 * r.1);
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    /// The contact point's velocity `v_A,x + a·ω` (zero when rolling without slipping).
    fn constraint_residual(&self) -> Option<f64> {
        let v = self.world.velocity(self.wheel);
        Some((v.0 + self.model.a * self.world.angular_velocity(self.wheel)).abs())
    }

    fn residual_unit(&self) -> &'static str {
        "wheel slip |v_A,x + a·α̇|, m/s"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::beside_reference;

    /// The default scenario (hanging 0.5 rad off, no torque, 10 s) at 1/240 × 4: the wheel
    /// rolls (the slip stays a small fraction of the wheel's speed) and the state follows the
    /// model. Measured: see the asserts (bounds 2× the measured values).
    #[test]
    fn default_swing_rolls_and_follows_the_model() {
        let p = Params::defaults(&Segway::INFO);
        let model = Segway::from_params(&p);
        let s = EngineSettings {
            dt: 1.0 / 240.0,
            substeps: 4,
            ..Default::default()
        };
        let mut scene = SegwayScene::new(&p, &s).unwrap();
        let x0 = [0.0, std::f64::consts::PI - 0.5, 0.0, 0.0];
        let run = beside_reference(model, &mut scene, x0, |_| [0.0], 10.0);
        eprintln!("{run:?}");
        assert!(run.max_error.iter().all(|e| e.is_finite()), "{run:?}");
        // Measured: θ within 0.016 rad, α within 0.21 rad (the wheel sinks into the soft
        // contact and rolls on a radius under a), slip at most 4.8e-3 m/s.
        assert!(run.max_error[1] < 0.032, "{run:?}");
        assert!(run.max_error[0] < 0.42, "{run:?}");
        assert!(run.max_residual < 9.6e-3, "{run:?}");
    }
}
