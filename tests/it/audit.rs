//! The run-level engine audit: an energy that drifts steadily (and, with explicit forces held
//! over substeps, gains) is flagged with what was seen and the fix; a bounded one is not.
//! The scene-level flags are proven in `rapier-scenes/src/audit.rs`.

use analytic::systems::pendulum::Pendulum;
use analytic::{AuditFlag, Params, StepError, Stepper};
use compare::{RunOptions, RunReport, Scenario, run};
use rapier_scenes::audit::Audit;
use rapier_scenes::world::{compared_body, dof, new_world, set_dofs, zero_multibody_damping};
use rapier_scenes::{EngineSettings, Flavour, Joints, SceneError};
use rapier2d_f64::prelude::*;

fn codes(r: &RunReport) -> Vec<&'static str> {
    r.audit.iter().map(|f| f.code).collect()
}

fn pendulum(flavour: &str, stabilization: usize, horizon: f64) -> RunReport {
    let mut s = Scenario::default_for("pendulum").unwrap();
    s.flavour = Some(flavour.to_string());
    s.engine.stabilization_iterations = stabilization;
    s.horizon = horizon;
    run(&s.resolve().unwrap(), RunOptions::default()).unwrap()
}

#[test]
fn impulse_energy_drift_is_flagged_and_bounded_energy_is_not() {
    // Measured (`xval run pendulum --flavour F --stabilization-iterations S --t-end T`): the
    // impulse joint with one stabilisation pass loses energy steadily (max/first-half max 1.86
    // over 20 s, 1.57 over 2 s); with none, or as a multibody, the error is bounded (1.0000).
    for horizon in [2.0, 20.0] {
        let drifting = pendulum("impulse", 1, horizon);
        assert_eq!(codes(&drifting), ["energy-drift"], "T = {horizon}");
        assert!(drifting.audit[0].saw.contains("lost steadily"));
        assert!(
            drifting.audit[0]
                .fix
                .contains("num_internal_stabilization_iterations = 0")
        );
        assert!(
            codes(&pendulum("impulse", 0, horizon)).is_empty(),
            "T = {horizon}"
        );
        assert!(
            codes(&pendulum("multibody", 1, horizon)).is_empty(),
            "T = {horizon}"
        );
    }
}

/// The pendulum as a multibody link with gravity applied by hand: the torque −mgℓ·sin q is
/// computed from the state at the start of each step and held over its substeps — the
/// explicit-force trap.
struct ExplicitGravity {
    pendulum: Pendulum,
    settings: EngineSettings,
    world: PhysicsWorld,
    bob: RigidBodyHandle,
    link: MultibodyJointHandle,
    ticks: u64,
    audit: Audit,
}

impl ExplicitGravity {
    fn new(p: &Params, settings: &EngineSettings) -> Result<Self, SceneError> {
        let mut scene = ExplicitGravity {
            pendulum: Pendulum::from_params(p),
            settings: *settings,
            world: PhysicsWorld::default(),
            bob: RigidBodyHandle::invalid(),
            link: MultibodyJointHandle::invalid(),
            ticks: 0,
            audit: Audit::new(settings),
        };
        scene
            .reset(0.0, &[0.0, 0.0])
            .map_err(|_| SceneError::Setting {
                field: "state",
                value: "0".into(),
                allowed: "a pendulum state",
            })?;
        Ok(scene)
    }
}

impl Stepper for ExplicitGravity {
    fn reset(&mut self, _t: f64, x: &[f64]) -> Result<(), StepError> {
        let l = self.pendulum.l;
        let mut world = new_world(&self.settings, Vector::ZERO);
        let pivot = world.insert_body(RigidBodyBuilder::fixed());
        self.bob = world.insert_body(compared_body(
            Pose::new(Vector::new(0.0, -l), 0.0),
            self.pendulum.m,
            0.0,
        ));
        let joint = RevoluteJointBuilder::new()
            .local_anchor1(Vector::ZERO)
            .local_anchor2(Vector::new(0.0, l));
        self.link = world
            .insert_multibody_joint(pivot, self.bob, joint)
            .unwrap();
        zero_multibody_damping(&mut world, self.link);
        set_dofs(&mut world, &[(self.link, x[0], x[1])]);
        self.world = world;
        self.ticks = 0;
        self.audit = Audit::new(&self.settings);
        self.audit.uses_explicit_forces();
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let (q, _) = dof(&self.world, self.link);
        let Pendulum { m, l, g } = self.pendulum;
        let bob = &mut self.world.bodies[self.bob];
        bob.reset_torques(false);
        bob.add_torque(u[0] - m * g * l * q.sin(), false);
        self.world.step();
        self.ticks += 1;
        self.audit.observe(&self.world);
        Ok(())
    }

    fn state(&self, x: &mut [f64]) {
        let (q, qdot) = dof(&self.world, self.link);
        x[0] = q;
        x[1] = qdot;
    }

    fn time(&self) -> f64 {
        self.ticks as f64 * self.settings.dt
    }

    fn dt(&self) -> f64 {
        self.settings.dt
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

static EXPLICIT: Flavour = Flavour {
    name: "explicit-gravity",
    doc: "multibody pendulum with gravity as a user torque held over each step",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(ExplicitGravity::new(p, s)?)),
};

#[test]
fn explicit_forces_over_substeps_gaining_energy_are_flagged() {
    let mut s = Scenario::default_for("pendulum").unwrap();
    s.engine.substeps = 8;
    let mut resolved = s.resolve().unwrap();
    resolved.flavour = &EXPLICIT;
    let r = run(&resolved, RunOptions::default()).unwrap();
    let drift = r.metrics.engine.energy_drift.unwrap();
    assert!(drift.signed_final > 0.0, "{drift:?}");
    assert_eq!(
        codes(&r),
        ["explicit-force-substeps", "explicit-force-energy-gain"]
    );
    assert!(
        r.audit[1].saw.contains("gained steadily"),
        "{}",
        r.audit[1].saw
    );
    assert!(r.audit[1].fix.contains("joint motor"));
}
