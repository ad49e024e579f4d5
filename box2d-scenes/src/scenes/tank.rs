//! The tank (exercise 1.10), seen from above, in Box2D: its crawlers' no-slip constraint kept
//! by a lateral impulse per step.
//!
//! One chassis body of mass [`TANK_MASS`] and inertia `m·ℓ²/6`, its centre of mass at the
//! centre of the axle `(x, y)`, zero gravity. Crawler 1 touches the ground at `(0, +ℓ/2)` in the
//! chassis frame, crawler 2 at `(0, −ℓ/2)`; neither slips sideways, and every point of the axle
//! has the same lateral velocity, so the two constraints are one, at the centre of mass. Box2D
//! has no anisotropic friction: before each step (and after it, so that the state read back is
//! consistent, as a reset writes it) the scene applies the impulse `−m·(v·n)·n` that cancels the
//! lateral velocity `v·n` (`n` the chassis' left). Between impulses the chassis moves freely
//! for the whole step, so a turning tank slips by `O(v·θ̇·dt)` per step: first order in dt, as
//! the Rapier `impulse` flavour (see `rapier-scenes/src/grip.rs`).
//!
//! The motors control the crawlers' accelerations `v̇_i = R·u_i`: a force `F1 + F2 = m·R·(u1 +
//! u2)/2` along the heading and a torque `(ℓ/2)(F2 − F1) = J·R·(u2 − u1)/ℓ`, from the chassis'
//! inverse dynamics (they depend on the input only). The state is read back as
//! `v1 = v·e_θ − (ℓ/2)·θ̇`, `v2 = v·e_θ + (ℓ/2)·θ̇`. The residual is the lateral velocity at the
//! end of a step, before the impulse that cancels it.

use analytic::Clock;
use analytic::engine::UnwrappedAngle;
use analytic::systems::tank::Tank;
use analytic::{AuditFlag, EngineSettings, Flavour, Model, Params, SceneError, StepError, Stepper};

use crate::audit::Audit;
use crate::world::{Body, BodySpec, World};

/// Mass of the chassis, kg (as the Rapier scene: a small tracked robot; the book's model has
/// no mass).
pub const TANK_MASS: f64 = 20.0;

/// The tank's Box2D flavour.
pub const TANK: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: chassis whose lateral velocity is cancelled by an impulse before and after each step",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| Ok(Box::new(TankScene::new(p, s)?)),
};

/// The tank of exercise 1.10 in Box2D, state `(x, y, θ, v1, v2)`, inputs `(u1, u2)`.
pub struct TankScene {
    tank: Tank,
    settings: EngineSettings,
    world: World,
    chassis: Body,
    theta: UnwrappedAngle,
    /// Lateral velocity at the end of the last step, m/s.
    slip: Option<f64>,
    clock: Clock,
    audit: Audit,
}

impl TankScene {
    /// A scene at rest at the origin.
    pub fn new(params: &Params, settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = TankScene {
            tank: Tank::from_params(params),
            settings: *settings,
            world: World::new(settings.dt, settings.substeps, 0.0),
            chassis: Body::NONE,
            theta: UnwrappedAngle::new(0.0),
            slip: None,
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, 0.0),
        };
        scene.build(&[0.0; 5]);
        Ok(scene)
    }

    fn inertia(&self) -> f64 {
        TANK_MASS * self.tank.l * self.tank.l / 6.0
    }

    fn build(&mut self, x: &[f64]) {
        let (theta, v1, v2) = (x[2], x[3], x[4]);
        let v = 0.5 * (v1 + v2);
        let mut world = World::new(self.settings.dt, self.settings.substeps, 0.0);
        let mut audit = Audit::new(&self.settings, 0.0);
        audit.rounded("l", self.tank.l);
        self.chassis = world.create_body(BodySpec {
            angle: theta,
            velocity: (v * theta.cos(), v * theta.sin()),
            angular_velocity: (v2 - v1) / self.tank.l,
            ..BodySpec::dynamic((x[0], x[1]), TANK_MASS, self.inertia())
        });
        self.world = world;
        self.theta = UnwrappedAngle::new(theta);
        self.slip = None;
        self.audit = audit;
    }

    /// The chassis' left `n = (−sin θ, cos θ)` and its velocity along it.
    fn lateral(&self) -> ((f64, f64), f64) {
        let theta = self.theta.get();
        let n = (-theta.sin(), theta.cos());
        let v = self.world.velocity(self.chassis);
        (n, v.0 * n.0 + v.1 * n.1)
    }

    /// Cancels the lateral velocity with an impulse at the centre of mass.
    fn grip(&mut self) {
        let (n, slip) = self.lateral();
        let p = -TANK_MASS * slip;
        self.world.apply_impulse(self.chassis, (p * n.0, p * n.1));
    }
}

impl Stepper for TankScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let Tank { l, r } = self.tank;
        let theta = self.theta.get();
        let common = TANK_MASS * r * (u[0] + u[1]) / 2.0;
        let torque = self.inertia() * r * (u[1] - u[0]) / l;
        self.world
            .apply_force(self.chassis, (common * theta.cos(), common * theta.sin()));
        self.world.apply_torque(self.chassis, torque);
        self.grip();
        self.world.step();
        self.clock.tick();
        self.theta.follow(self.world.angle(self.chassis));
        self.audit.observe(&self.world);
        self.slip = Some(self.lateral().1.abs());
        self.grip();
        let mut x = [0.0; 5];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, Tank::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        let theta = self.theta.get();
        let p = self.world.position(self.chassis);
        let v = self.world.velocity(self.chassis);
        let forward = v.0 * theta.cos() + v.1 * theta.sin();
        let spin = 0.5 * self.tank.l * self.world.angular_velocity(self.chassis);
        x[0] = p.0;
        x[1] = p.1;
        x[2] = theta;
        x[3] = forward - spin;
        x[4] = forward + spin;
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        self.slip
    }

    fn residual_unit(&self) -> &'static str {
        "crawler lateral velocity −ẋ sin θ + ẏ cos θ, m/s"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::beside_reference;

    /// Turning while accelerating: first order in dt (the error halves with dt within 25 %),
    /// the slip per step too.
    #[test]
    fn turning_tank_converges_at_first_order() {
        let p = Params::defaults(&Tank::INFO);
        let model = Tank::from_params(&p);
        let run_at = |dt: f64| {
            let s = EngineSettings {
                dt,
                substeps: 4,
                ..Default::default()
            };
            let mut scene = TankScene::new(&p, &s).unwrap();
            let u = |t: f64| [0.5, 1.0 + 0.5 * t.sin()];
            let run = beside_reference(model, &mut scene, [0.0, 0.0, 0.3, 1.0, 1.5], u, 3.0);
            eprintln!("tank {dt}: {run:?}");
            run
        };
        let (a, b) = (run_at(1.0 / 120.0), run_at(1.0 / 240.0));
        let ea = a.max_error.iter().fold(0.0f64, |m, e| m.max(*e));
        let eb = b.max_error.iter().fold(0.0f64, |m, e| m.max(*e));
        assert!((ea / eb - 2.0).abs() < 0.5, "{ea:e} {eb:e}");
        assert!((a.max_residual / b.max_residual - 2.0).abs() < 0.5);
    }
}
