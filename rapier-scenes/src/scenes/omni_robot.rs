//! The omni robot (exercise 1.9) and its tank loop, seen from above.
//!
//! One chassis body (a disc of mass [`OMNI_MASS`] and radius `a`; the kinematic model does not
//! depend on it) with three omni wheels. Wheel `i` touches the ground at
//! `p_i = −a·(cos φ_i, sin φ_i)` in the chassis frame, `φ = (0, −π/3, π/3)`, and drives the
//! velocity of that point along `i_i = (−sin(θ + φ_i), cos(θ + φ_i))` to `r·ω_i`; its rollers
//! leave the perpendicular direction free. This is the layout the book's `A(θ)` implies (see
//! [`analytic::systems::omni_robot`]): the scene computes each constraint from its own geometry,
//! `(v + θ̇·ẑ × p_i)·i_i`, not from `A(θ)`.
//!
//! The tank loop ([`OmniTankRig`]) is the same robot driven by the book's controller with the
//! `1/r` of the derived relation: its state `v` integrates `v̇ = u2` exactly (the input is held),
//! and at each step the wheels are commanded `ω = (1/r)·A(θ)·(v cos θ, v sin θ, u1)` from the
//! measured heading — a controller sampled at the engine's rate.

use analytic::systems::omni_robot::{DRIVE_OFFSETS, OmniGeometry, OmniRobot};
use analytic::systems::omni_tank::{Loop, OmniTank};
use analytic::{Model, Params, Var};
use nalgebra::Vector3;
use rapier2d_f64::prelude::*;

use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::grip::{Contact, GripMode};
use crate::settings::Joints;
use crate::top_view::{TopView, Vehicle, scene};
use crate::world::{UnwrappedAngle, compared_body};

/// Mass of the chassis, kg (a small robot; the kinematic model has no mass).
pub const OMNI_MASS: f64 = 5.0;

/// The omni robot's `impulse` flavour.
pub const OMNI_ROBOT_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "wheel drive velocities set by impulses at the start of each step",
    joints: None,
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<OmniRig>(p, s, GripMode::Impulse),
};

/// The omni robot's `rail` flavour.
pub const OMNI_ROBOT_RAIL: Flavour = Flavour {
    name: "rail",
    doc: "each wheel pin-slotted to a kinematic rail moving at r·ω_i·i_i, re-posed each step",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<OmniRig>(p, s, GripMode::Rail),
};

/// The tank loop's `impulse` flavour: the omni robot's, under the controller.
pub const OMNI_TANK_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "the omni robot (impulse flavour) under the loop ω = (1/r)·A(θ)·(v cos θ, v sin θ, u1)",
    joints: None,
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<OmniTankRig>(p, s, GripMode::Impulse),
};

/// The tank loop's `rail` flavour: the omni robot's, under the controller.
pub const OMNI_TANK_RAIL: Flavour = Flavour {
    name: "rail",
    doc: "the omni robot (rail flavour) under the loop ω = (1/r)·A(θ)·(v cos θ, v sin θ, u1)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<OmniTankRig>(p, s, GripMode::Rail),
};

/// The omni robot's chassis and wheels.
pub struct OmniRig {
    geometry: OmniGeometry,
    chassis: RigidBodyHandle,
    theta: UnwrappedAngle,
    /// Wheel speeds held over the current step.
    omega: Vector3<f64>,
}

impl OmniRig {
    fn heading(&self, world: &PhysicsWorld) -> f64 {
        world.bodies[self.chassis].rotation().angle()
    }
}

impl Vehicle for OmniRig {
    const STATES: &'static [Var] = OmniRobot::INFO.states;

    fn new(params: &Params) -> Result<Self, SceneError> {
        Ok(OmniRig {
            geometry: OmniGeometry::from_params(params)?,
            chassis: RigidBodyHandle::invalid(),
            theta: UnwrappedAngle::new(0.0),
            omega: Vector3::zeros(),
        })
    }

    fn build(&mut self, world: &mut PhysicsWorld, x: &[f64]) {
        let a = self.geometry.a;
        self.chassis = world.insert_body(compared_body(
            Pose::new(Vector::new(x[0], x[1]), x[2]),
            OMNI_MASS,
            0.5 * OMNI_MASS * a * a,
        ));
        self.theta = UnwrappedAngle::new(x[2]);
        self.omega = Vector3::zeros();
    }

    fn drive(&mut self, _world: &mut PhysicsWorld, u: &[f64], _dt: f64) {
        self.omega = Vector3::new(u[0], u[1], u[2]);
    }

    fn contacts(&self, world: &PhysicsWorld) -> Vec<Contact> {
        let (a, r) = (self.geometry.a, self.geometry.r);
        let theta = self.heading(world);
        DRIVE_OFFSETS
            .iter()
            .zip(self.omega.iter())
            .map(|(&phi, &omega)| Contact {
                body: self.chassis,
                local_point: Vector::new(-a * phi.cos(), -a * phi.sin()),
                normal: Vector::new(-(theta + phi).sin(), (theta + phi).cos()),
                speed: r * omega,
                tangent_speed: None,
            })
            .collect()
    }

    fn follow(&mut self, world: &PhysicsWorld) {
        self.theta.follow(self.heading(world));
    }

    fn read(&self, world: &PhysicsWorld, x: &mut [f64]) {
        let p = world.bodies[self.chassis].translation();
        x[0] = p.x;
        x[1] = p.y;
        x[2] = self.theta.get();
    }

    fn residual_unit(&self) -> &'static str {
        "omni-wheel drive velocity error |v·i_i − r·ω_i|, m/s"
    }
}

/// The omni robot's scene under the book's *printed* controller `ω = A(θ)·(v cos θ, v sin θ,
/// u1)` (no `1/r`): what the book's loop does to a real robot.
pub fn under_printed_controller(
    params: &Params,
    settings: &crate::EngineSettings,
    mode: GripMode,
) -> Result<TopView<OmniTankRig>, SceneError> {
    let mut rig = OmniTankRig::new(params)?;
    rig.controller.formula = Loop::PrintedController;
    TopView::with_vehicle(rig, settings, mode)
}

/// The omni robot under the tank loop of exercise 1.9, part 2.
pub struct OmniTankRig {
    robot: OmniRig,
    controller: OmniTank,
    /// The controller's state `v`.
    v: f64,
}

impl Vehicle for OmniTankRig {
    const STATES: &'static [Var] = OmniTank::INFO.states;

    fn new(params: &Params) -> Result<Self, SceneError> {
        let robot = OmniRig::new(params)?;
        Ok(OmniTankRig {
            controller: OmniTank {
                geometry: robot.geometry,
                formula: Loop::Derived,
            },
            robot,
            v: 0.0,
        })
    }

    fn build(&mut self, world: &mut PhysicsWorld, x: &[f64]) {
        self.robot.build(world, &x[..3]);
        self.v = x[3];
        // Moving at v along θ from the start: the wheel speeds the loop commands with u1 = 0.
        self.robot.omega = self.controller.controller(x[2], self.v, 0.0);
    }

    fn drive(&mut self, world: &mut PhysicsWorld, u: &[f64], dt: f64) {
        // Semi-implicit, as the engine: the new v drives the coming step.
        self.v += u[1] * dt;
        let theta = self.robot.theta.get();
        let omega = self.controller.controller(theta, self.v, u[0]);
        self.robot.drive(world, omega.as_slice(), dt);
    }

    fn contacts(&self, world: &PhysicsWorld) -> Vec<Contact> {
        self.robot.contacts(world)
    }

    fn follow(&mut self, world: &PhysicsWorld) {
        self.robot.follow(world);
    }

    fn read(&self, world: &PhysicsWorld, x: &mut [f64]) {
        self.robot.read(world, &mut x[..3]);
        x[3] = self.v;
    }

    fn residual_unit(&self) -> &'static str {
        self.robot.residual_unit()
    }
}
