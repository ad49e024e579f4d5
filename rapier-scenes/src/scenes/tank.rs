//! The tank (exercise 1.10), seen from above.
//!
//! One chassis body of mass [`TANK_MASS`] and inertia `m·ℓ²/6`, its centre of mass at the
//! centre of the axle `(x, y)` (the idlers of the book keep it level). Crawler 1 touches the
//! ground at `(0, +ℓ/2)` in the chassis frame (left), crawler 2 at `(0, −ℓ/2)` (right); neither
//! slips sideways. Every point of the axle has the same lateral velocity, so the two
//! constraints are one [`Contact`] at the centre of the axle.
//!
//! The motors control the crawlers' accelerations `v̇_i = R·u_i`; in a dynamic scene that is a
//! force on each crawler, along the heading, from the chassis' inverse dynamics:
//! `F1 + F2 = m·R·(u1 + u2)/2` and `(ℓ/2)·(F2 − F1) = J·θ̈ = J·R·(u2 − u1)/ℓ`. The lateral
//! constraint forces act on the axle and add no moment about the centre of mass, so the
//! crawlers' speeds follow `v̇_i = R·u_i` while the contacts hold — and only while they hold:
//! the centripetal force `m·v·θ̇` comes from the grip alone. The forces depend on the input only
//! (no state-dependent explicit force).
//!
//! The state is read back as `v1 = v_G·e_θ − (ℓ/2)·θ̇`, `v2 = v_G·e_θ + (ℓ/2)·θ̇`.

use analytic::systems::tank::Tank;
use analytic::{Model, Params, Var};
use rapier2d_f64::prelude::*;

use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::grip::{Contact, GripMode};
use crate::settings::Joints;
use crate::top_view::{Vehicle, scene};
use crate::world::{UnwrappedAngle, compared_body};

/// Mass of the chassis, kg (a small tracked robot; the book's model has no mass).
pub const TANK_MASS: f64 = 20.0;

/// The tank's `impulse` flavour.
pub const TANK_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "crawlers' lateral velocity cancelled by impulses at the start of each step",
    joints: None,
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<TankRig>(p, s, GripMode::Impulse),
};

/// The tank's `rail` flavour.
pub const TANK_RAIL: Flavour = Flavour {
    name: "rail",
    doc: "each crawler pin-slotted to a rail along its heading, re-posed each step",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<TankRig>(p, s, GripMode::Rail),
};

/// The tank's chassis and crawlers.
pub struct TankRig {
    tank: Tank,
    chassis: RigidBodyHandle,
    theta: UnwrappedAngle,
}

impl TankRig {
    fn inertia(&self) -> f64 {
        TANK_MASS * self.tank.l * self.tank.l / 6.0
    }

    fn heading(&self, world: &PhysicsWorld) -> Vector {
        let rot = world.bodies[self.chassis].rotation();
        Vector::new(rot.cos(), rot.sin())
    }

    /// The crawlers' contact points in the chassis frame: left (1), right (2).
    fn crawlers(&self) -> [Vector; 2] {
        let half = 0.5 * self.tank.l;
        [Vector::new(0.0, half), Vector::new(0.0, -half)]
    }
}

impl Vehicle for TankRig {
    const STATES: &'static [Var] = Tank::INFO.states;

    fn new(params: &Params) -> Result<Self, SceneError> {
        Ok(TankRig {
            tank: Tank::from_params(params),
            chassis: RigidBodyHandle::invalid(),
            theta: UnwrappedAngle::new(0.0),
        })
    }

    fn build(&mut self, world: &mut PhysicsWorld, x: &[f64]) {
        let (theta, v1, v2) = (x[2], x[3], x[4]);
        let heading = Vector::new(theta.cos(), theta.sin());
        self.chassis = world.insert_body(
            compared_body(
                Pose::new(Vector::new(x[0], x[1]), theta),
                TANK_MASS,
                self.inertia(),
            )
            .linvel(heading * (0.5 * (v1 + v2)))
            .angvel((v2 - v1) / self.tank.l),
        );
        self.theta = UnwrappedAngle::new(theta);
    }

    fn drive(&mut self, world: &mut PhysicsWorld, u: &[f64], _dt: f64) {
        let Tank { l, r } = self.tank;
        let common = TANK_MASS * r * (u[0] + u[1]) / 4.0;
        let differential = self.inertia() * r * (u[1] - u[0]) / (l * l);
        let heading = self.heading(world);
        let points = self
            .crawlers()
            .map(|p| world.bodies[self.chassis].position() * p);
        let body = &mut world.bodies[self.chassis];
        body.add_force_at_point(heading * (common - differential), points[0], true);
        body.add_force_at_point(heading * (common + differential), points[1], true);
    }

    fn contacts(&self, world: &PhysicsWorld) -> Vec<Contact> {
        // Both crawlers sit on the axle, where every point has the same lateral velocity: their
        // two constraints are one, kept at the centre of the axle. (Two pin-slot rails, one per
        // crawler, over-constrain: two points on two fixed parallel rails cannot turn.)
        vec![Contact::no_slip(
            self.chassis,
            Vector::ZERO,
            self.heading(world),
        )]
    }

    fn follow(&mut self, world: &PhysicsWorld) {
        self.theta
            .follow(world.bodies[self.chassis].rotation().angle());
    }

    fn read(&self, world: &PhysicsWorld, x: &mut [f64]) {
        let body = &world.bodies[self.chassis];
        let forward = body.linvel().dot(self.heading(world));
        let spin = 0.5 * self.tank.l * body.angvel();
        x[0] = body.translation().x;
        x[1] = body.translation().y;
        x[2] = self.theta.get();
        x[3] = forward - spin;
        x[4] = forward + spin;
    }

    fn residual_unit(&self) -> &'static str {
        "crawler lateral velocity −ẋ sin θ + ẏ cos θ, m/s"
    }
}
