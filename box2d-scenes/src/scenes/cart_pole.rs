//! The inverted rod pendulum on a carriage (exercise 1.5) as a Box2D scene.
//!
//! The carriage (mass `M`) runs on a prismatic joint along x through the origin, anchored to a
//! static ground body; the rod is a revolute joint at the carriage's centre `A`; the tip `B` is
//! a body of mass `m` at `A + ℓ(−sin θ, cos θ)`, turned with the rod (the joint's anchor on the
//! tip is `(0, −ℓ)`). Gravity is `(0, −g)`. The force `u` is a force on the carriage, held over
//! the step (Box2D clears forces after each step).
//!
//! The carriage's rotation is held by the prismatic joint; it gets the inertia `Mℓ²` so that the
//! joint's effective mass is well conditioned. The tip is a point mass with `J = 1e-5·mℓ²` (see
//! the pendulum scene). Both joints are soft (Box2D's default 60 Hz, damping ratio 2, or the
//! settings' `joint_hertz`): the probe of issue 15 saw the carriage sag 8.5e-5 m off its rail.
//!
//! The state is read from the bodies' positions and velocities: `x`, `ẋ` the carriage's; `θ`
//! the unwrapped `atan2(−(B − A)_x, (B − A)_y)` and `θ̇ = ((B − A) × (v_B − v_A))/|B − A|²` — the
//! rod's angle and rate, not the tip body's own rotation (see the pendulum scene). The
//! constraint residual is the larger of `| |AB| − ℓ |` and the carriage's distance from the
//! rail, m.

use analytic::Clock;
use analytic::engine::UnwrappedAngle;
use analytic::systems::cart_pole::{CartPole, CartPoleParams};
use analytic::systems::cart_pole_kinematic::CartPoleKinematic;
use analytic::{AuditFlag, EngineSettings, Flavour, Model, Params, SceneError, StepError, Stepper};

use crate::audit::Audit;
use crate::scenes::pendulum::BOB_INERTIA;
use crate::world::{Body, BodySpec, Kind, World};

/// The dynamic cart-pole's Box2D flavour.
pub const CART_POLE: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: carriage on a soft prismatic joint, tip on a soft revolute joint (J = 1e-5·mℓ²)",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| Ok(Box::new(CartPoleScene::new(p, s)?)),
};

/// The kinematic cart-pole's Box2D flavour.
pub const KINEMATIC: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: kinematic carriage (speed ẋ + a·dt/2 per step), tip on a soft revolute joint",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| Ok(Box::new(KinematicCartPoleScene::new(p, s)?)),
};

/// The cart-pole of exercise 1.5 in Box2D, state `(x, θ, ẋ, θ̇)`, force `u` on the carriage.
pub struct CartPoleScene {
    params: CartPoleParams,
    settings: EngineSettings,
    world: World,
    carriage: Body,
    tip: Body,
    angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

impl CartPoleScene {
    /// A scene in the upright rest state; [`Stepper::reset`] puts it in any state.
    pub fn new(params: &Params, settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let p = CartPoleParams::from_params(params);
        let mut scene = CartPoleScene {
            params: p,
            settings: *settings,
            world: World::new(settings.dt, settings.substeps, p.g),
            carriage: Body::NONE,
            tip: Body::NONE,
            angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, p.g),
        };
        scene.build(&[0.0; 4]);
        Ok(scene)
    }

    fn build(&mut self, x: &[f64]) {
        let p = self.params;
        let mut audit = Audit::new(&self.settings, p.g);
        let tuning = audit.joint_tuning(&self.settings);
        for (name, v) in [("M", p.M), ("m", p.m), ("l", p.l), ("g", p.g)] {
            audit.rounded(name, v);
        }
        audit.inertia_ratio(BOB_INERTIA);
        let mut world = World::new(self.settings.dt, self.settings.substeps, p.g);
        let ground = world.create_body(BodySpec::fixed((0.0, 0.0)));
        let carriage = world.create_body(BodySpec {
            velocity: (x[2], 0.0),
            ..BodySpec::dynamic((x[0], 0.0), p.M, p.M * p.l * p.l)
        });
        let (theta, xdot, thetadot) = (x[1], x[2], x[3]);
        let (s, c) = theta.sin_cos();
        let tip = world.create_body(BodySpec {
            angle: theta,
            velocity: (xdot - p.l * thetadot * c, -p.l * thetadot * s),
            angular_velocity: thetadot,
            ..BodySpec::dynamic(
                (x[0] - p.l * s, p.l * c),
                p.m,
                BOB_INERTIA * p.m * p.l * p.l,
            )
        });
        world.prismatic(ground, carriage, (0.0, 0.0), (0.0, 0.0), tuning);
        world.revolute(carriage, tip, (0.0, 0.0), (0.0, -p.l), tuning);
        self.world = world;
        self.carriage = carriage;
        self.tip = tip;
        self.angle = UnwrappedAngle::new(theta);
        self.audit = audit;
    }

    /// The rod `B − A` and its rate `v_B − v_A`.
    fn rod(&self) -> ((f64, f64), (f64, f64)) {
        self.world.relative(self.carriage, self.tip)
    }
}

impl Stepper for CartPoleScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.world.apply_force(self.carriage, (u[0], 0.0));
        self.world.step();
        self.clock.tick();
        let (r, _) = self.rod();
        self.angle.follow((-r.0).atan2(r.1));
        self.audit.observe(&self.world);
        let mut x = [0.0; 4];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, CartPole::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        let (r, v) = self.rod();
        x[0] = self.world.position(self.carriage).0;
        x[1] = self.angle.get();
        x[2] = self.world.velocity(self.carriage).0;
        // θ̇ for r = ℓ(−sin θ, cos θ): r × ṙ = ℓ²θ̇.
        x[3] = (r.0 * v.1 - r.1 * v.0) / (r.0 * r.0 + r.1 * r.1);
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        let (r, _) = self.rod();
        let sag = self.world.position(self.carriage).1.abs();
        Some((r.0.hypot(r.1) - self.params.l).abs().max(sag))
    }

    fn residual_unit(&self) -> &'static str {
        "max(| |AB| − ℓ |, |y_A|), m"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

/// Mass of the tip in the kinematic scene, kg: the model has none (the masses drop out) and
/// the carriage is kinematic, so any positive mass gives the same motion.
const KINEMATIC_TIP_MASS: f64 = 1.0;

/// The kinematic cart-pole of exercise 1.6 (question 1) in Box2D, state `(x, θ, ẋ, θ̇)`, input
/// `a = ẍ`.
///
/// The carriage is a kinematic body whose velocity is set each step to `ẋ + a·dt/2`, so that it
/// lands on `x + ẋ·dt + ½a·dt²`, the motion under the held `a`; the tip, on its soft revolute
/// joint, feels the carriage's acceleration through the joint as one velocity jump `a·dt` per
/// step (a midpoint rule), as in the Rapier scene. The scene reports the carriage's `ẋ` as the
/// imposed one at the tick, and `θ̇` from the rod's relative velocity.
pub struct KinematicCartPoleScene {
    model: CartPoleKinematic,
    settings: EngineSettings,
    world: World,
    carriage: Body,
    tip: Body,
    /// The carriage's imposed speed at the current tick.
    speed: f64,
    angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

impl KinematicCartPoleScene {
    /// A scene upright at rest.
    pub fn new(params: &Params, settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let model = CartPoleKinematic {
            l: params.get("l"),
            g: params.get("g"),
        };
        let mut scene = KinematicCartPoleScene {
            model,
            settings: *settings,
            world: World::new(settings.dt, settings.substeps, model.g),
            carriage: Body::NONE,
            tip: Body::NONE,
            speed: 0.0,
            angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, model.g),
        };
        scene.build(&[0.0; 4]);
        Ok(scene)
    }

    fn build(&mut self, x: &[f64]) {
        let CartPoleKinematic { l, g } = self.model;
        let m = KINEMATIC_TIP_MASS;
        let mut audit = Audit::new(&self.settings, g);
        let tuning = audit.joint_tuning(&self.settings);
        audit.rounded("l", l);
        audit.rounded("g", g);
        audit.inertia_ratio(BOB_INERTIA);
        let mut world = World::new(self.settings.dt, self.settings.substeps, g);
        let carriage = world.create_body(BodySpec {
            kind: Kind::Kinematic,
            velocity: (x[2], 0.0),
            ..BodySpec::fixed((x[0], 0.0))
        });
        let (theta, xdot, thetadot) = (x[1], x[2], x[3]);
        let (s, c) = theta.sin_cos();
        let tip = world.create_body(BodySpec {
            angle: theta,
            velocity: (xdot - l * thetadot * c, -l * thetadot * s),
            angular_velocity: thetadot,
            ..BodySpec::dynamic((x[0] - l * s, l * c), m, BOB_INERTIA * m * l * l)
        });
        world.revolute(carriage, tip, (0.0, 0.0), (0.0, -l), tuning);
        self.world = world;
        self.carriage = carriage;
        self.tip = tip;
        self.speed = x[2];
        self.angle = UnwrappedAngle::new(theta);
        self.audit = audit;
    }

    /// The rod `B − A` and its rate `v_B − v_A`.
    fn rod(&self) -> ((f64, f64), (f64, f64)) {
        self.world.relative(self.carriage, self.tip)
    }
}

impl Stepper for KinematicCartPoleScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, a: &[f64]) -> Result<(), StepError> {
        let dt = self.settings.dt;
        let midpoint = self.speed + 0.5 * a[0] * dt;
        self.world.set_velocity(self.carriage, (midpoint, 0.0));
        self.world.step();
        self.clock.tick();
        self.speed += a[0] * dt;
        let (r, _) = self.rod();
        self.angle.follow((-r.0).atan2(r.1));
        self.audit.observe(&self.world);
        let mut x = [0.0; 4];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, CartPoleKinematic::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        let (r, v) = self.rod();
        x[0] = self.world.position(self.carriage).0;
        x[1] = self.angle.get();
        x[2] = self.speed;
        x[3] = (r.0 * v.1 - r.1 * v.0) / (r.0 * r.0 + r.1 * r.1);
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        let (r, _) = self.rod();
        Some((r.0.hypot(r.1) - self.model.l).abs())
    }

    fn residual_unit(&self) -> &'static str {
        "| |AB| − ℓ |, m"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::testing::{beside_reference, round_trip};
    use crate::world::ROUND_TRIP;

    fn setup() -> (Params, CartPole) {
        let p = Params::defaults(&CartPole::INFO);
        let model = CartPole {
            params: CartPoleParams::from_params(&p),
            newton_euler: false,
        };
        (p, model)
    }

    /// Issue 15's probe: M = 5, m = 1, ℓ = 1, hanging, 0.5 rad off, 10 s at 1/240 × 4: drift
    /// 7.8e-4 of the energy scale, carriage sag 8.5e-5 m. Measured here (tip J = 1e-5·mℓ²,
    /// carriage J = Mℓ²): drift 2.3e-4, residual 1.1e-4 m (the larger of the rod's stretch and
    /// the sag); bounds 2× those.
    #[test]
    fn hanging_swing_drift_and_sag_match_the_probe() {
        let (p, model) = setup();
        let s = EngineSettings {
            dt: 1.0 / 240.0,
            substeps: 4,
            ..Default::default()
        };
        let mut scene = CartPoleScene::new(&p, &s).unwrap();
        let run = beside_reference(
            model,
            &mut scene,
            [0.0, PI - 0.5, 0.0, 0.0],
            |_| [0.0],
            10.0,
        );
        eprintln!("{run:?}");
        assert!(run.max_drift < 4.6e-4, "{run:?}");
        assert!(run.max_residual < 2.2e-4, "{run:?}");
        assert!(run.max_error.iter().all(|e| *e < 2e-2), "{run:?}");
    }

    #[test]
    fn pushed_upright_follows_the_model_and_converges_with_the_substep() {
        let (p, model) = setup();
        let err = |n| {
            let s = EngineSettings {
                dt: 1.0 / 240.0,
                substeps: n,
                joint_hertz: Some(0.25 * n as f64 * 240.0),
                ..Default::default()
            };
            let mut scene = CartPoleScene::new(&p, &s).unwrap();
            let run = beside_reference(
                model,
                &mut scene,
                [0.1, 0.2, -0.3, 0.4],
                |t| [3.0 * (2.0 * t).sin()],
                1.0,
            );
            eprintln!("{n}: {run:?}");
            run.max_error[1]
        };
        let (e1, e4) = (err(1), err(4));
        assert!(e4 < e1, "{e1:e} {e4:e}");
    }

    #[test]
    fn state_round_trips_to_f32() {
        let (p, _) = setup();
        let mut scene = CartPoleScene::new(&p, &EngineSettings::default()).unwrap();
        let worst = [[0.3, 0.5, -1.2, 2.0], [-1.0, 3.0, 0.7, -0.4]]
            .iter()
            .map(|x| round_trip(&mut scene, x))
            .fold(0.0, f64::max);
        eprintln!("round trip {worst:e}");
        assert!(worst < ROUND_TRIP, "{worst:e}");
    }

    /// The kinematic model driven by a swaying carriage: θ follows the model within the soft
    /// joint's error, falling with the substep. Measured: see the printed runs; bounds 2×.
    #[test]
    fn kinematic_carriage_follows_the_model() {
        let p = Params::defaults(&CartPoleKinematic::INFO);
        let model = CartPoleKinematic {
            l: p.get("l"),
            g: p.get("g"),
        };
        let err = |n: usize| {
            let s = EngineSettings {
                dt: 1.0 / 240.0,
                substeps: n,
                ..Default::default()
            };
            let mut scene = KinematicCartPoleScene::new(&p, &s).unwrap();
            let a = |t: f64| [2.0 * (3.0 * t).cos()];
            let run = beside_reference(model, &mut scene, [0.0, PI - 0.5, 0.0, 0.0], a, 5.0);
            eprintln!("kinematic {n}: {run:?}");
            // x and ẋ are imposed: exact to the f32 velocity.
            assert!(
                run.max_error[0] < 1e-5 && run.max_error[2] < 1e-9,
                "{run:?}"
            );
            run.max_error[1]
        };
        let (e1, e4) = (err(1), err(4));
        assert!(e4 < e1, "{e1:e} {e4:e}");
        assert!(e4 < 1e-2, "{e4:e}");
    }
}
