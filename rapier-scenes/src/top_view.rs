//! The driver shared by the vehicles seen from above (exercises 1.9–1.13): a world with zero
//! gravity, the vehicle's bodies and joints, its wheels' [`Contact`]s kept by a [`Grip`], and
//! the [`Stepper`] plumbing (time, audit, constraint residual) written once.
//!
//! A system implements [`Vehicle`] — how to build its bodies from a book state, how the input
//! drives them, where its wheels touch the ground, how to read the book state back — and gets a
//! scene per [`GripMode`] with [`scene`].

use analytic::stepper::Clock;
use analytic::{AuditFlag, Params, StepError, Stepper, Var};
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::grip::{Contact, Grip, GripMode, Link, project, set_rates};
use crate::settings::EngineSettings;
use crate::world::{new_world, ready_mass_properties};

/// A vehicle's bodies, joints, actuators and wheels, seen from above.
pub trait Vehicle: Send + Sized + 'static {
    /// The book's state components, in order.
    const STATES: &'static [Var];

    /// The vehicle for these (validated) parameters, before any world exists.
    fn new(params: &Params) -> Result<Self, SceneError>;

    /// Inserts the bodies and joints for book state `x` into an empty world, with every velocity
    /// the state gives; velocities the state leaves to the constraints (a car's, set by its
    /// wheels) may be left at zero: the driver projects them onto the constraints afterwards.
    fn build(&mut self, world: &mut PhysicsWorld, x: &[f64]);

    /// Applies the input held over the coming step of `dt`: adds forces (the driver has reset
    /// every body's), sets motor targets, advances the actuators' setpoints.
    fn drive(&mut self, world: &mut PhysicsWorld, u: &[f64], dt: f64);

    /// The wheels' contacts at the current pose, with their current setpoints.
    fn contacts(&self, world: &PhysicsWorld) -> Vec<Contact>;

    /// The contacts the coming step of `dt` starts from in `mode` (see [`Grip::before_step`]):
    /// by default [`Vehicle::contacts`], the model's constraints at the start pose; a vehicle
    /// may prescribe the velocities its model gives over the step instead (in
    /// [`GripMode::Impulse`] the bodies then move freely). [`Vehicle::contacts`] still gives the
    /// residual and the projection after the step.
    fn step_contacts(&self, world: &PhysicsWorld, _mode: GripMode, _dt: f64) -> Vec<Contact> {
        self.contacts(world)
    }

    /// The vehicle's Rapier joints as velocity rows (see [`Link`]); none by default.
    fn links(&self, _world: &PhysicsWorld) -> Vec<Link> {
        Vec::new()
    }

    /// Follows the angles that keep counting past ±π, after each step.
    fn follow(&mut self, world: &PhysicsWorld);

    /// Writes the book state.
    fn read(&self, world: &PhysicsWorld, x: &mut [f64]);

    /// Whether the vehicle applies state-dependent forces as user forces (for the audit).
    fn explicit_forces(&self) -> bool {
        false
    }

    /// What [`Contact::residual`] measures for this vehicle.
    fn residual_unit(&self) -> &'static str {
        "wheel lateral velocity |v·n|, m/s"
    }
}

/// A vehicle in a world, stepped as a [`Stepper`].
pub struct TopView<V: Vehicle> {
    vehicle: V,
    mode: GripMode,
    settings: EngineSettings,
    world: PhysicsWorld,
    grip: Grip,
    clock: Clock,
    residual: Option<f64>,
    audit: Audit,
}

/// The scene of vehicle `V` for these parameters, settings and grip mode.
pub fn scene<V: Vehicle>(
    params: &Params,
    settings: &EngineSettings,
    mode: GripMode,
) -> Result<Box<dyn Stepper>, SceneError> {
    Ok(Box::new(TopView::<V>::new(params, settings, mode)?))
}

impl<V: Vehicle> TopView<V> {
    /// A scene at the zero state; [`Stepper::reset`] puts it in any state.
    pub fn new(
        params: &Params,
        settings: &EngineSettings,
        mode: GripMode,
    ) -> Result<Self, SceneError> {
        Self::with_vehicle(V::new(params)?, settings, mode)
    }

    /// A scene of a vehicle built by hand (a study varying an actuator's gain).
    pub fn with_vehicle(
        mut vehicle: V,
        settings: &EngineSettings,
        mode: GripMode,
    ) -> Result<Self, SceneError> {
        settings.validate()?;
        if let GripMode::Servo { gain } = mode
            && !(gain.is_finite() && gain > 0.0)
        {
            return Err(SceneError::Setting {
                field: "servo gain",
                value: analytic::Num(gain).to_string(),
                allowed: "must be a finite number > 0 (1/s)",
            });
        }
        let (world, grip) = assemble(&mut vehicle, settings, mode, &vec![0.0; V::STATES.len()]);
        Ok(TopView {
            audit: audit_for(&vehicle, settings),
            vehicle,
            mode,
            settings: *settings,
            world,
            grip,
            clock: Clock::new(0.0, settings.dt),
            residual: None,
        })
    }

    /// The world (for tests and studies).
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }
}

/// A world holding `vehicle` in book state `x`, its velocities projected onto its contacts
/// and joints, and the grip of `mode`.
fn assemble<V: Vehicle>(
    vehicle: &mut V,
    settings: &EngineSettings,
    mode: GripMode,
    x: &[f64],
) -> (PhysicsWorld, Grip) {
    let mut world = new_world(settings, Vector::ZERO);
    vehicle.build(&mut world, x);
    ready_mass_properties(&mut world);
    let contacts = vehicle.contacts(&world);
    let links = vehicle.links(&world);
    project(&mut world, &contacts, &links);
    let grip = Grip::new(&mut world, mode, &contacts);
    (world, grip)
}

fn audit_for<V: Vehicle>(vehicle: &V, settings: &EngineSettings) -> Audit {
    let mut audit = Audit::new(settings);
    if vehicle.explicit_forces() {
        audit.uses_explicit_forces();
    }
    audit
}

impl<V: Vehicle> Stepper for TopView<V> {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        (self.world, self.grip) = assemble(&mut self.vehicle, &self.settings, self.mode, x);
        self.residual = None;
        self.audit = audit_for(&self.vehicle, &self.settings);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        // User forces persist from step to step in Rapier: start each step from none.
        for (_, body) in self.world.bodies.iter_mut() {
            body.reset_forces(false);
            body.reset_torques(false);
        }
        self.vehicle.drive(&mut self.world, u, self.settings.dt);
        let contacts = self
            .vehicle
            .step_contacts(&self.world, self.mode, self.settings.dt);
        let links = self.vehicle.links(&self.world);
        set_rates(&mut self.world, &links);
        self.grip.before_step(&mut self.world, &contacts, &links);
        self.world.step();
        self.clock.tick();
        self.vehicle.follow(&self.world);
        self.audit.observe(&self.world);
        let contacts = self.vehicle.contacts(&self.world);
        self.residual = Some(Grip::residual(&self.world, &contacts));
        let links = self.vehicle.links(&self.world);
        self.grip.after_step(&mut self.world, &contacts, &links);
        let mut x = vec![0.0; V::STATES.len()];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, V::STATES)
    }

    fn state(&self, x: &mut [f64]) {
        self.vehicle.read(&self.world, x);
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.settings.dt
    }

    fn constraint_residual(&self) -> Option<f64> {
        self.residual
    }

    fn residual_unit(&self) -> &'static str {
        self.vehicle.residual_unit()
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}
