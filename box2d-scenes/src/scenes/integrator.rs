//! The integrator (exercise 1.1) as a Box2D kinematic body whose velocity is the input.
//!
//! A kinematic body moves by its velocity alone: set to `u` each step, its position advances by
//! `u·dt` per step, `ẋ = u`. Box2D keeps the velocity as `f32`, so the position gains a relative
//! error of up to 2⁻²⁴ of `u·dt` per step (the f32 floor); the position itself is `f64`. Zero
//! gravity: the rail is horizontal.

use analytic::Clock;
use analytic::systems::integrator::Integrator;
use analytic::{AuditFlag, EngineSettings, Flavour, Model, SceneError, StepError, Stepper};

use crate::audit::Audit;
use crate::world::{Body, BodySpec, Kind, World};

/// The integrator's Box2D flavour.
pub const INTEGRATOR: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: kinematic body, velocity = u (f32)",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |_, s| Ok(Box::new(IntegratorScene::new(s)?)),
};

/// The integrator of exercise 1.1 in Box2D, state `x`, input `u` (a speed).
pub struct IntegratorScene {
    settings: EngineSettings,
    world: World,
    body: Body,
    clock: Clock,
    audit: Audit,
}

impl IntegratorScene {
    /// A scene at `x = 0`.
    pub fn new(settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = IntegratorScene {
            settings: *settings,
            world: World::new(settings.dt, settings.substeps, 0.0),
            body: Body::NONE,
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, 0.0),
        };
        scene.build(0.0);
        Ok(scene)
    }

    fn build(&mut self, x: f64) {
        let mut world = World::new(self.settings.dt, self.settings.substeps, 0.0);
        self.body = world.create_body(BodySpec {
            kind: Kind::Kinematic,
            ..BodySpec::fixed((x, 0.0))
        });
        self.world = world;
        self.audit = Audit::new(&self.settings, 0.0);
    }
}

impl Stepper for IntegratorScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x[0]);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.world.set_velocity(self.body, (u[0], 0.0));
        self.audit.rounded("u", u[0]);
        self.world.step();
        self.clock.tick();
        self.audit.observe(&self.world);
        let mut x = [0.0; 1];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, Integrator::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        x[0] = self.world.position(self.body).0;
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::beside_reference;

    /// The position follows `∫u` to the f32 floor: per step `u·dt` rounded twice (u and dt to
    /// f32), so |error| ≤ 2·2⁻²⁴·Σ|u|·dt over the run.
    #[test]
    fn position_is_the_integral_of_the_input_to_f32() {
        for (dt, n) in [(1.0 / 60.0, 1), (1.0 / 240.0, 4)] {
            let s = EngineSettings {
                dt,
                substeps: n,
                ..Default::default()
            };
            let mut scene = IntegratorScene::new(&s).unwrap();
            let u = |t: f64| [1.3 * (1.7 * t).cos()];
            let run = beside_reference(Integrator, &mut scene, [0.25], u, 5.0);
            let travelled: f64 = (0..(5.0 / dt).round() as usize)
                .map(|k| u(k as f64 * dt)[0].abs() * dt)
                .sum();
            let floor = 2.0 * f64::from(f32::EPSILON) / 2.0 * travelled;
            eprintln!("{dt} x {n}: {run:?} floor {floor:e}");
            assert!(run.max_error[0] <= floor, "{run:?} floor {floor:e}");
            assert!(run.max_error[0] > 0.0, "f32 rounding seen");
        }
    }
}
