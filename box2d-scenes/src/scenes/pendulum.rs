//! The simple pendulum (exercise 1.4) as a point mass on a Box2D revolute joint, and the
//! Hamiltonian pendulum (exercise 1.8) through the same scene.
//!
//! The pivot is a static body at the origin; the bob is a dynamic body of mass `m` at
//! `ℓ·(sin q, −cos q)`, turned with the rod (rotation `q`), so the joint's anchor on the bob is
//! `(0, ℓ)` in the bob's frame. The torque `u` is applied to the bob as a pure torque (a couple
//! has the same moment about the pivot as about the bob). Box2D's joints are soft springs
//! (default 60 Hz, damping ratio 2; `joint_hertz` and `joint_damping_ratio` in the settings).
//!
//! A point mass needs a small positive inertia: the bob gets `J = 1e-5·mℓ²`
//! ([`BOB_INERTIA`]). The probe of issue 15 used 5e-5; 1e-6 drifts 1.7× more and 1e-8 blows up (the joint's `f32`
//! effective-mass matrix is ill-conditioned, see [`crate::audit::MIN_INERTIA_RATIO`]).
//!
//! The state is read back from the bob's centre `r` and velocity `v`, as in the Rapier impulse
//! scene: `q` = the unwrapped `atan2(r_x, −r_y)`, `q̇ = (r × v)/|r|²`. The constraint residual is
//! `| |r| − ℓ |`, the joint's drift.

use analytic::Clock;
use analytic::engine::UnwrappedAngle;
use analytic::systems::{hamilton_pendulum::ThroughMomentum, pendulum::Pendulum};
use analytic::{AuditFlag, EngineSettings, Flavour, Params, SceneError, StepError, Stepper};

use crate::audit::Audit;
use crate::world::{Body, BodySpec, World};

/// Angular inertia of the bob about its centre, as a fraction of `mℓ²`.
pub const BOB_INERTIA: f64 = 1e-5;

/// The pendulum's Box2D flavour.
pub const PENDULUM: Flavour = Flavour {
    name: "box2d",
    doc: "Box2D v3: bob on a soft revolute joint (J = 1e-5·mℓ²)",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| Ok(Box::new(PendulumScene::new(p, s)?)),
};

/// The Hamiltonian pendulum's Box2D flavour: the pendulum's, through `p = mℓ²q̇`.
pub const HAMILTON: Flavour = Flavour {
    name: "box2d",
    doc: "the pendulum's Box2D scene through p = mℓ²q̇",
    joints: None,
    engine: analytic::Engine::Box2d,
    build: |p, s| Ok(Box::new(hamilton_scene(p, s)?)),
};

/// The pendulum of exercise 1.4 in Box2D, state `(q, q̇)`, input torque `u`.
pub struct PendulumScene {
    pendulum: Pendulum,
    settings: EngineSettings,
    /// The bob's inertia as a fraction of `mℓ²` (tests vary it).
    inertia_ratio: f64,
    world: World,
    bob: Body,
    angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

impl PendulumScene {
    /// A scene in the pendulum's rest state; [`Stepper::reset`] puts it in any state.
    pub fn new(params: &Params, settings: &EngineSettings) -> Result<Self, SceneError> {
        Self::with_inertia(params, settings, BOB_INERTIA)
    }

    /// [`PendulumScene::new`] with the bob's inertia `ratio·mℓ²`.
    pub fn with_inertia(
        params: &Params,
        settings: &EngineSettings,
        ratio: f64,
    ) -> Result<Self, SceneError> {
        settings.validate()?;
        let pendulum = Pendulum::from_params(params);
        let mut scene = PendulumScene {
            pendulum,
            settings: *settings,
            inertia_ratio: ratio,
            world: World::new(settings.dt, settings.substeps, pendulum.g),
            bob: crate::world::Body::NONE,
            angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, pendulum.g),
        };
        scene.build(0.0, 0.0);
        Ok(scene)
    }

    /// Builds the world afresh with the bob at angle `q`, turning at `qdot`.
    fn build(&mut self, q: f64, qdot: f64) {
        let Pendulum { m, l, g } = self.pendulum;
        let mut audit = Audit::new(&self.settings, g);
        let tuning = audit.joint_tuning(&self.settings);
        let inertia = self.inertia_ratio * m * l * l;
        audit.rounded("m", m);
        audit.rounded("l", l);
        audit.rounded("g", g);
        audit.rounded("J", inertia);
        audit.inertia_ratio(self.inertia_ratio);
        let mut world = World::new(self.settings.dt, self.settings.substeps, g);
        let pivot = world.create_body(BodySpec::fixed((0.0, 0.0)));
        let r = (l * q.sin(), -l * q.cos());
        // v = ω × r for a bob at r from the pivot.
        let bob = world.create_body(BodySpec {
            angle: q,
            velocity: (-qdot * r.1, qdot * r.0),
            angular_velocity: qdot,
            ..BodySpec::dynamic(r, m, inertia)
        });
        world.revolute(pivot, bob, (0.0, 0.0), (0.0, l), tuning);
        self.world = world;
        self.bob = bob;
        self.angle = UnwrappedAngle::new(q);
        self.audit = audit;
    }

    /// The world (for tests and the audit).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The bob.
    pub fn bob(&self) -> Body {
        self.bob
    }
}

impl Stepper for PendulumScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x[0], x[1]);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.world.apply_torque(self.bob, u[0]);
        self.world.step();
        self.clock.tick();
        let r = self.world.position(self.bob);
        self.angle.follow(r.0.atan2(-r.1));
        self.audit.observe(&self.world);
        let mut x = [0.0; 2];
        self.state(&mut x);
        analytic::stepper::check_finite(
            self.time(),
            &x,
            <Pendulum as analytic::Model<2, 1>>::INFO.states,
        )
    }

    fn state(&self, x: &mut [f64]) {
        let (r, v) = (self.world.position(self.bob), self.world.velocity(self.bob));
        x[0] = self.angle.get();
        x[1] = (r.0 * v.1 - r.1 * v.0) / (r.0 * r.0 + r.1 * r.1);
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        let r = self.world.position(self.bob);
        Some((r.0.hypot(r.1) - self.pendulum.l).abs())
    }

    fn residual_unit(&self) -> &'static str {
        "| |r| − ℓ |, m"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

/// The Hamiltonian pendulum of exercise 1.8, state `(q, p)`: the pendulum scene seen through
/// `p = mℓ²·q̇`.
pub type HamiltonPendulumScene = ThroughMomentum<PendulumScene>;

/// The Hamiltonian pendulum's scene in the rest state.
pub fn hamilton_scene(
    params: &Params,
    settings: &EngineSettings,
) -> Result<HamiltonPendulumScene, SceneError> {
    Ok(ThroughMomentum::new(
        params,
        PendulumScene::new(params, settings)?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{beside_reference, round_trip};
    use crate::world::ROUND_TRIP;

    fn params() -> Params {
        Params::defaults(&<Pendulum as analytic::Model<2, 1>>::INFO)
    }

    fn settings(dt: f64, substeps: usize) -> EngineSettings {
        EngineSettings {
            dt,
            substeps,
            ..Default::default()
        }
    }

    /// Issue 15's probe: m = 1, ℓ = 1, θ₀ = 0.5, 20 s, default softness. Its drift
    /// max |ΔE|/mgℓ was 9.32e-4 at 1/240 × 1 and 2.83e-4 at 1/240 × 4, its residual 1.51e-4 m
    /// at h = 1/240 (bob J = 5e-5·mℓ²). Measured here (J = 1e-5·mℓ²): drift 8.74e-4 at
    /// 1/60 × 4, 9.26e-4 at 1/240 × 1, 2.22e-4 at 1/240 × 4; residual 1.513e-4 m at both
    /// h = 1/240. The residual depends on h alone to 1e-3; the drift to 6 %.
    #[test]
    fn drift_matches_the_probe_and_falls_with_the_substep() {
        let p = params();
        let model = Pendulum::from_params(&p);
        let (mut drift, mut residual) = (Vec::new(), Vec::new());
        for (dt, n) in [(1.0 / 60.0, 4), (1.0 / 240.0, 1), (1.0 / 240.0, 4)] {
            let mut scene = PendulumScene::new(&p, &settings(dt, n)).unwrap();
            let run = beside_reference(model, &mut scene, [0.5, 0.0], |_| [0.0], 20.0);
            eprintln!("{dt} x {n}: {run:?}");
            drift.push(run.max_drift);
            residual.push(run.max_residual);
        }
        assert!(
            (residual[0] / residual[1] - 1.0).abs() < 1e-2,
            "{residual:?}"
        );
        assert!((residual[1] / 1.51e-4 - 1.0).abs() < 0.02, "{residual:?}");
        assert!((drift[0] / drift[1] - 1.0).abs() < 0.1, "{drift:?}");
        assert!((drift[1] / 9.32e-4 - 1.0).abs() < 0.05, "{drift:?}");
        assert!((drift[2] / 2.22e-4 - 1.0).abs() < 0.1, "{drift:?}");
    }

    #[test]
    fn the_stiffest_joint_drifts_less_and_hertz_zero_is_not_off() {
        let p = params();
        let model = Pendulum::from_params(&p);
        let run_at = |hz: Option<f64>| {
            let s = EngineSettings {
                joint_hertz: hz,
                ..settings(1.0 / 240.0, 4)
            };
            let mut scene = PendulumScene::new(&p, &s).unwrap();
            let run = beside_reference(model, &mut scene, [0.5, 0.0], |_| [0.0], 20.0);
            (run, scene.audit())
        };
        let (soft, soft_flags) = run_at(None);
        let (stiff, _) = run_at(Some(240.0));
        let (zero, zero_flags) = run_at(Some(0.0));
        eprintln!("soft {soft:?}\nstiff {stiff:?}\nzero {zero:?}");
        assert!(soft_flags.iter().any(|f| f.code == "box2d-soft-joints"));
        assert!(zero_flags.iter().any(|f| f.code == "box2d-hertz-zero"));
        // The probe: 240 Hz at 1/240 × 4 drifts 2.0e-4 with residual 8e-6 m; hertz 0 taken
        // literally drifts 1.4e-2 with ℓ wandering 0.13 m. Here 0 is the stiffest joint.
        assert!(stiff.max_drift < soft.max_drift, "{stiff:?} {soft:?}");
        assert!(stiff.max_residual < soft.max_residual);
        assert_eq!(zero.max_drift, stiff.max_drift);
        assert!(zero.max_residual < 1e-4, "{zero:?}");
    }

    #[test]
    fn state_round_trips_to_f32() {
        let p = params();
        let mut scene = PendulumScene::new(&p, &settings(1.0 / 240.0, 4)).unwrap();
        let worst = [[0.5, 0.0], [0.5, 1.3], [-2.9, -7.1], [1e-3, 3.3]]
            .iter()
            .map(|x| round_trip(&mut scene, x))
            .fold(0.0, f64::max);
        eprintln!("round trip {worst:e}");
        assert!(worst < ROUND_TRIP, "{worst:e}");
    }

    /// The bob's inertia, measured at 1/240 × 4 over 20 s: J/(mℓ²) = 1e-4 and 1e-5 drift
    /// 2.28e-4 and 2.22e-4; 1e-6 drifts 3.8e-4 (1.7×); 1e-8 drifts 0.12 (the joint's f32
    /// effective mass is ill-conditioned). So the audit's floor is 1e-5
    /// ([`crate::audit::MIN_INERTIA_RATIO`]).
    #[test]
    fn inertia_ladder() {
        let p = params();
        let model = Pendulum::from_params(&p);
        let mut drifts = Vec::new();
        for ratio in [1e-4, 1e-5, 1e-6, 1e-8] {
            let mut scene =
                PendulumScene::with_inertia(&p, &settings(1.0 / 240.0, 4), ratio).unwrap();
            scene.reset(0.0, &[0.5, 0.0]).unwrap();
            let flagged = scene.audit().iter().any(|f| f.code == "box2d-inertia");
            assert_eq!(flagged, ratio < crate::audit::MIN_INERTIA_RATIO);
            let run = beside_reference(model, &mut scene, [0.5, 0.0], |_| [0.0], 20.0);
            eprintln!("J/(ml²) = {ratio:e}: {run:?}");
            drifts.push(if run.max_drift.is_finite() {
                run.max_drift
            } else {
                f64::INFINITY
            });
        }
        assert!((drifts[1] / drifts[0] - 1.0).abs() < 0.05, "{drifts:?}");
        assert!(
            drifts[2] > 1.3 * drifts[0] && drifts[2] < 3.0 * drifts[0],
            "{drifts:?}"
        );
        assert!(drifts[3] >= 100.0 * drifts[0], "{drifts:?}");
    }

    #[test]
    fn hamilton_momentum_is_ml2_qdot() {
        let p = params();
        let model =
            analytic::systems::hamilton_pendulum::HamiltonPendulum(Pendulum::from_params(&p));
        let mut scene = hamilton_scene(&p, &settings(1.0 / 240.0, 4)).unwrap();
        let run = beside_reference(model, &mut scene, [0.5, 0.0], |_| [], 5.0);
        eprintln!("{run:?}");
        // Same physics as the pendulum scene: at ml² = 1 the errors are the pendulum's.
        assert!(
            run.max_error[0] < 2e-3 && run.max_error[1] < 2e-3,
            "{run:?}"
        );
    }
}
