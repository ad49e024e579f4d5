//! The mass-spring system (exercise 1.3) as two Box2D carriages.
//!
//! Carriage 1 (mass `m₁`) runs at `q₁`, carriage 2 (mass `m₂`) at `D + q₂` with the rest gap
//! `D` = [`GAP`]; both are dynamic bodies with y and rotation locked (`b2MotionLocks`: held by
//! the solver exactly, no soft joint), zero gravity. The springs and frictions
//! `−k₁q₁ + k₂(q₂ − q₁) − αq̇₁` and `u − k₂(q₂ − q₁) − αq̇₂` are computed at the start of each
//! step and held as forces over its substeps (Box2D clears forces after each step), so the
//! flavour is first order in dt whatever the substeps, like Rapier's `explicit-forces`.

use analytic::Clock;
use analytic::systems::mass_spring::MassSpring;
use analytic::{AuditFlag, EngineSettings, Flavour, Model, Params, SceneError, StepError, Stepper};

use crate::audit::Audit;
use crate::world::{Body, BodySpec, World};

/// Distance between the carriages at rest, m (any positive value: only `q₂ − q₁` matters).
pub const GAP: f64 = 1.0;

/// The mass-spring system's Box2D flavour.
pub const MASS_SPRING: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: two locked-axis carriages, springs and friction as forces held per step",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| Ok(Box::new(MassSpringScene::new(p, s)?)),
};

/// The mass-spring system of exercise 1.3 in Box2D, state `(q₁, q₂, q̇₁, q̇₂)`, force `u` on
/// carriage 2.
pub struct MassSpringScene {
    model: MassSpring,
    settings: EngineSettings,
    world: World,
    carriages: [Body; 2],
    clock: Clock,
    audit: Audit,
}

impl MassSpringScene {
    /// A scene at rest at equilibrium.
    pub fn new(params: &Params, settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = MassSpringScene {
            model: MassSpring::from_params(params),
            settings: *settings,
            world: World::new(settings.dt, settings.substeps, 0.0),
            carriages: [Body::NONE; 2],
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, 0.0),
        };
        scene.build(&[0.0; 4]);
        Ok(scene)
    }

    fn build(&mut self, x: &[f64]) {
        let m = self.model;
        let mut audit = Audit::new(&self.settings, 0.0);
        for (name, v) in [("m1", m.m1), ("m2", m.m2)] {
            audit.rounded(name, v);
        }
        let mut world = World::new(self.settings.dt, self.settings.substeps, 0.0);
        self.carriages = [
            world.create_body(BodySpec::carriage(x[0], x[2], m.m1)),
            world.create_body(BodySpec::carriage(GAP + x[1], x[3], m.m2)),
        ];
        self.world = world;
        self.audit = audit;
    }
}

impl Stepper for MassSpringScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let m = self.model;
        let mut x = [0.0; 4];
        self.state(&mut x);
        let stretch = x[1] - x[0];
        let f1 = -m.k1 * x[0] + m.k2 * stretch - m.alpha * x[2];
        let f2 = u[0] - m.k2 * stretch - m.alpha * x[3];
        self.world.apply_force(self.carriages[0], (f1, 0.0));
        self.world.apply_force(self.carriages[1], (f2, 0.0));
        self.world.step();
        self.clock.tick();
        self.audit.observe(&self.world);
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, MassSpring::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        let [c1, c2] = self.carriages;
        x[0] = self.world.position(c1).0;
        x[1] = self.world.position(c2).0 - GAP;
        x[2] = self.world.velocity(c1).0;
        x[3] = self.world.velocity(c2).0;
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        let [c1, c2] = self.carriages;
        Some(
            self.world
                .position(c1)
                .1
                .abs()
                .max(self.world.position(c2).1.abs()),
        )
    }

    fn residual_unit(&self) -> &'static str {
        "largest |y| of a carriage (locked axis), m"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{beside_reference, round_trip};
    use crate::world::ROUND_TRIP;

    /// Forces held over a step: the error is first order in dt (halves when dt halves, within
    /// 20 %), and the locked axes hold exactly.
    #[test]
    fn first_order_in_dt_and_locked_axes_hold() {
        let p = Params::defaults(&MassSpring::INFO);
        let model = MassSpring::from_params(&p);
        let err = |dt: f64| {
            let s = EngineSettings {
                dt,
                substeps: 4,
                ..Default::default()
            };
            let mut scene = MassSpringScene::new(&p, &s).unwrap();
            let x0 = [0.1, -0.05, 0.0, 0.2];
            let run = beside_reference(model, &mut scene, x0, |t| [(3.0 * t).sin()], 2.0);
            eprintln!("{dt}: {run:?}");
            assert_eq!(run.max_residual, 0.0);
            run.max_error[0]
        };
        let (a, b) = (err(1.0 / 120.0), err(1.0 / 240.0));
        assert!((a / b - 2.0).abs() < 0.4, "{a:e} {b:e}");
    }

    #[test]
    fn state_round_trips_to_f32() {
        let p = Params::defaults(&MassSpring::INFO);
        let mut scene = MassSpringScene::new(&p, &EngineSettings::default()).unwrap();
        let worst = round_trip(&mut scene, &[0.1, -0.05, 0.3, 0.2]);
        assert!(worst < ROUND_TRIP, "{worst:e}");
    }
}
