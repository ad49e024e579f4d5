//! The sailboat (exercise 1.13), seen from above, in the geometry the book's equations imply
//! (derived in [`analytic::systems::sailboat`]).
//!
//! * Sail: a light body ([`RigMasses`]: mass and inertia a [`RIG_FRACTION`] of the boat's —
//!   the book's sail has none) on a revolute joint at the mast, `r_v` ahead of `G`; its angle
//!   to the hull is `δv`.
//!   The wind's force `f_v·n_v`, `n_v = (sin(θ + δv), −cos(θ + δv))`, acts at the centre of
//!   pressure `ℓ` behind the mast along the sail.
//! * Rudder: the same, at `r_g` behind `G`, angle `δg`; the water's force `f_g·n_g`,
//!   `n_g = (−sin(θ + δg), cos(θ + δg))`, acts at the rudder's pivot.
//! * Both joints are driven by velocity motors at `u1 = δ̇v` and `u2 = δ̇g` (Rapier's
//!   force-based model, damping [`MOTOR_DAMPING`] N·m·s: a velocity servo of high gain; the
//!   wind's moment about the mast, `ℓ·f_v`, makes it lag by `ℓ·f_v/D`).
//! * Hull: the rest, so that hull, sail and rudder together have the book's mass `m`, centre
//!   of mass `G` and inertia `J` about it (the hull's own centre of mass sits a little off `G`
//!   to balance the rig). A hull of mass `m` with the rig added was a boat `2·`[`RIG_FRACTION`]
//!   heavier than the book's: its field `v̇` missed by that fraction at every dt (measured:
//!   4.2e-2 m/s² of v̇ ≈ −21 m/s² at x = (6.18, 7.31, −1.91, 2.00, 1.57, 2.89, 0.44),
//!   u = (0.5, −0.3), at every dt from 1/240 to 1/3840; median field error 1.21e-2 and
//!   1.17e-2 at dt = 1/960 and 1/3840, `xval local sailboat --dt 1/60,1/240,1/960,1/3840
//!   --samples 64`). Now that error falls with dt (−1.6e-4 m/s² at 1/3840; median field error
//!   4.4e-3 and 1.1e-3).
//! * Water: `−α_f·v²` along the axis at `G` and `−α_θ·ω` about it, as the book writes them.
//! * Keel ("perfect drift"): `G` cannot move across the axis relative to the water, which
//!   drifts at `(0, −βV)` — a [`Contact`] whose lateral speed is the drift's.
//!
//! `f_v` and `f_g` are computed each step from the scene's own state (`v` relative to the
//! drift, the bodies' angles) and held over the step: state-dependent explicit forces, which
//! the audit flags with substeps.

use analytic::systems::sailboat::Sailboat;
use analytic::{Model, Params, Var};
use rapier2d_f64::prelude::*;

use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::grip::{Contact, GripMode, Link};
use crate::settings::Joints;
use crate::top_view::{TopView, Vehicle, scene};
use crate::world::{UnwrappedAngle, compared_body, compared_body_with};

/// Mass and inertia of the sail and of the rudder, as a fraction of the boat's (see
/// [`RigMasses`]).
pub const RIG_FRACTION: f64 = 1e-3;
/// Damping of the sail's and rudder's velocity motors (force-based), N·m·s/rad.
pub const MOTOR_DAMPING: f64 = 1e8;

/// The sailboat's `impulse` flavour.
pub const SAILBOAT_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "keel: lateral velocity (relative to the drift) cancelled by impulses each step",
    joints: None,
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<SailboatRig>(p, s, GripMode::Impulse),
};

/// The sailboat's `rail` flavour.
pub const SAILBOAT_RAIL: Flavour = Flavour {
    name: "rail",
    doc: "keel: G pin-slotted to a rail drifting at (0, −βV), re-posed each step",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<SailboatRig>(p, s, GripMode::Rail),
};

/// A sailboat scene whose motors have damping `motor_damping` (for a gain sweep).
pub fn with_motor_damping(
    params: &Params,
    settings: &crate::EngineSettings,
    mode: GripMode,
    motor_damping: f64,
) -> Result<TopView<SailboatRig>, SceneError> {
    if !(motor_damping.is_finite() && motor_damping > 0.0) {
        return Err(SceneError::Setting {
            field: "motor damping",
            value: analytic::Num(motor_damping).to_string(),
            allowed: "must be a finite number > 0 (N·m·s/rad)",
        });
    }
    let mut rig = SailboatRig::new(params)?;
    rig.motor_damping = motor_damping;
    TopView::with_vehicle(rig, settings, mode)
}

/// The mass properties of the hull, sail and rudder, chosen so that the three together have
/// the book's mass `m`, centre of mass `G` and inertia `J` about `G`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigMasses {
    /// Mass of the sail and of the rudder, each, kg: [`RIG_FRACTION`] of `m`, or less where
    /// the rig's arms are long (the two point masses add `m_r·(r_v² + r_g²)` to the inertia
    /// about `G`, kept ≤ [`RIG_FRACTION`]`·J`).
    pub rig_mass: f64,
    /// Inertia of the sail and of the rudder about their pivots, each: [`RIG_FRACTION`] of `J`.
    pub rig_inertia: f64,
    /// `m − 2·m_r`, kg.
    pub hull_mass: f64,
    /// The hull's centre of mass, ahead of `G` along the axis, m: `m_r·(r_g − r_v)/m_h`, so
    /// that the rig's mass at the mast and the rudder balances about `G`.
    pub hull_com: f64,
    /// The hull's inertia about its centre of mass: `J` less the rig's (own and point-mass)
    /// and the hull's offset's, kg·m² (≥ `(1 − 4·`[`RIG_FRACTION`]`)·J` > 0).
    pub hull_inertia: f64,
}

impl RigMasses {
    /// The masses for `boat`.
    pub fn of(boat: &Sailboat) -> Self {
        let arms = boat.r_v * boat.r_v + boat.r_g * boat.r_g;
        let rig_mass = RIG_FRACTION
            * if arms > 0.0 {
                boat.m.min(boat.j / arms)
            } else {
                boat.m
            };
        let rig_inertia = RIG_FRACTION * boat.j;
        let hull_mass = boat.m - 2.0 * rig_mass;
        let hull_com = rig_mass * (boat.r_g - boat.r_v) / hull_mass;
        let hull_inertia =
            boat.j - 2.0 * rig_inertia - rig_mass * arms - hull_mass * hull_com * hull_com;
        RigMasses {
            rig_mass,
            rig_inertia,
            hull_mass,
            hull_com,
            hull_inertia,
        }
    }
}

fn unit(angle: f64) -> Vector {
    Vector::new(angle.cos(), angle.sin())
}

/// The hull, sail and rudder.
pub struct SailboatRig {
    boat: Sailboat,
    motor_damping: f64,
    hull: RigidBodyHandle,
    sail: RigidBodyHandle,
    rudder: RigidBodyHandle,
    joints: [ImpulseJointHandle; 2],
    angles: [UnwrappedAngle; 3],
    rates: [f64; 2],
}

impl SailboatRig {
    fn drift(&self) -> Vector {
        let (x, y) = self.boat.drift();
        Vector::new(x, y)
    }

    /// `(θ, δv, δg, v, ω)` from the bodies.
    fn kinematics(&self, world: &PhysicsWorld) -> [f64; 5] {
        let [hull, sail, rudder] = self.angles.map(UnwrappedAngle::get);
        let body = &world.bodies[self.hull];
        // The hull's centre of mass is on the axis: its velocity along the axis is `G`'s.
        let v = (body.linvel() - self.drift()).dot(unit(hull));
        [hull, sail - hull, rudder - hull, v, body.angvel()]
    }

    /// A sail or rudder body at hull-frame point `at`, turning with the hull. (The velocity of
    /// the point is written out: the hull's world centre of mass is not computed before the
    /// first step.)
    fn rig_body(
        &self,
        world: &mut PhysicsWorld,
        hull: RigidBodyHandle,
        at: Vector,
        angle: f64,
    ) -> RigidBodyHandle {
        let masses = RigMasses::of(&self.boat);
        let body = &world.bodies[hull];
        let p = body.position() * at;
        let com = body.position() * Vector::new(masses.hull_com, 0.0);
        let (omega, r) = (body.angvel(), p - com);
        let velocity = body.linvel() + r.perp() * omega;
        world.insert_body(
            compared_body(Pose::new(p, angle), masses.rig_mass, masses.rig_inertia)
                .linvel(velocity)
                .angvel(omega),
        )
    }

    fn motor(&self, at: Vector) -> RevoluteJointBuilder {
        RevoluteJointBuilder::new()
            .local_anchor1(at)
            .local_anchor2(Vector::ZERO)
            .motor_model(MotorModel::ForceBased)
            .motor_velocity(0.0, self.motor_damping)
    }
}

impl Vehicle for SailboatRig {
    const STATES: &'static [Var] = Sailboat::INFO.states;

    fn new(params: &Params) -> Result<Self, SceneError> {
        Ok(SailboatRig {
            boat: Sailboat::from_params(params),
            motor_damping: MOTOR_DAMPING,
            hull: RigidBodyHandle::invalid(),
            sail: RigidBodyHandle::invalid(),
            rudder: RigidBodyHandle::invalid(),
            joints: [ImpulseJointHandle::invalid(); 2],
            angles: [UnwrappedAngle::new(0.0); 3],
            rates: [0.0; 2],
        })
    }

    fn build(&mut self, world: &mut PhysicsWorld, x: &[f64]) {
        let (theta, delta_v, delta_g, v, omega) = (x[2], x[3], x[4], x[5], x[6]);
        let masses = RigMasses::of(&self.boat);
        // Rapier's linear velocity is the centre of mass's: `G`'s plus `ω × (com − G)`.
        let com = unit(theta) * masses.hull_com;
        self.hull = world.insert_body(
            compared_body_with(
                Pose::new(Vector::new(x[0], x[1]), theta),
                MassProperties::new(
                    Vector::new(masses.hull_com, 0.0),
                    masses.hull_mass,
                    masses.hull_inertia,
                ),
            )
            .linvel(unit(theta) * v + self.drift() + com.perp() * omega)
            .angvel(omega),
        );
        let (mast, pivot) = (
            Vector::new(self.boat.r_v, 0.0),
            Vector::new(-self.boat.r_g, 0.0),
        );
        self.sail = self.rig_body(world, self.hull, mast, theta + delta_v);
        self.rudder = self.rig_body(world, self.hull, pivot, theta + delta_g);
        self.joints = [
            world.insert_impulse_joint(self.hull, self.sail, self.motor(mast)),
            world.insert_impulse_joint(self.hull, self.rudder, self.motor(pivot)),
        ];
        self.angles = [theta, theta + delta_v, theta + delta_g].map(UnwrappedAngle::new);
        self.rates = [0.0; 2];
    }

    fn drive(&mut self, world: &mut PhysicsWorld, u: &[f64], _dt: f64) {
        self.rates = [u[0], u[1]];
        for (h, rate) in self.joints.iter().zip(self.rates) {
            if let Some(joint) = world.impulse_joints.get_mut(*h, true) {
                joint
                    .data
                    .set_motor_velocity(JointAxis::AngX, rate, self.motor_damping);
            }
        }
        let [theta, delta_v, delta_g, v, omega] = self.kinematics(world);
        let (f_v, f_g) = self.boat.forces(theta, delta_v, delta_g, v);
        let sail_angle = theta + delta_v;
        let n_v = Vector::new(sail_angle.sin(), -sail_angle.cos());
        let pressure = world.bodies[self.sail].position() * Vector::new(-self.boat.l, 0.0);
        world.bodies[self.sail].add_force_at_point(n_v * f_v, pressure, true);
        let rudder_angle = theta + delta_g;
        let n_g = Vector::new(-rudder_angle.sin(), rudder_angle.cos());
        world.bodies[self.rudder].add_force(n_g * f_g, true);
        let hull = &mut world.bodies[self.hull];
        hull.add_force(unit(theta) * (-self.boat.alpha_f * v * v), true);
        hull.add_torque(-self.boat.alpha_theta * omega, true);
    }

    fn contacts(&self, world: &PhysicsWorld) -> Vec<Contact> {
        let heading = unit(world.bodies[self.hull].rotation().angle());
        let keel = Contact::no_slip(self.hull, Vector::ZERO, heading);
        vec![Contact {
            speed: self.drift().dot(keel.normal),
            ..keel
        }]
    }

    fn links(&self, _world: &PhysicsWorld) -> Vec<Link> {
        let mut links = Vec::new();
        for (b, rate) in [self.sail, self.rudder].into_iter().zip(self.rates) {
            links.push(Link::Pin {
                a: self.hull,
                b,
                local_b: Vector::ZERO,
            });
            links.push(Link::Rate {
                a: self.hull,
                b,
                rate,
            });
        }
        links
    }

    fn follow(&mut self, world: &PhysicsWorld) {
        for (angle, h) in self
            .angles
            .iter_mut()
            .zip([self.hull, self.sail, self.rudder])
        {
            angle.follow(world.bodies[h].rotation().angle());
        }
    }

    fn read(&self, world: &PhysicsWorld, x: &mut [f64]) {
        let p = world.bodies[self.hull].translation();
        x[0] = p.x;
        x[1] = p.y;
        x[2..].copy_from_slice(&self.kinematics(world));
    }

    fn explicit_forces(&self) -> bool {
        true
    }

    fn residual_unit(&self) -> &'static str {
        "keel lateral velocity relative to the drift, m/s"
    }
}
