//! The car (exercise 1.11) and the car with a trailer (exercise 1.12), seen from above.
//!
//! * Chassis: mass [`CAR_MASS`], a `L × `[`CAR_WIDTH`] box's inertia, centre of mass at
//!   mid-wheelbase; the rear axle (the book's `(x, y)`) at `(−L/2, 0)` in its frame.
//! * Front wheel: a body of mass [`WHEEL_MASS`] on a revolute *steering joint* at the front
//!   axle `(L/2, 0)`, whose position motor (stiffness [`STEER_STIFFNESS`], damping
//!   [`STEER_DAMPING`], Rapier's force-based model) tracks `δ_ref`, integrated from `u2 = δ̇`,
//!   with target velocity `u2`; each step starts the wheel turning at `u2` relative to the
//!   chassis ([`crate::grip::set_rates`]). The wheel's own angle gives `δ`.
//!
//!   The servo is stiff — a rate constraint (`D/J` ≈ 330/s) with a slow position correction
//!   (`K/D` = 50/s) — because the book's `δ̇ = u2` has no servo dynamics. The first scene's
//!   critically damped servo (the same `K`, `D`, acceleration-based: ω_n = 100 rad/s) was
//!   engine state no book state holds: `δ̇` reached `u2` only after each change of `u2`. With
//!   the rate set at each step's start, the slalom's max error (`xval run car --flavour F --dt
//!   …` at dt = 1/960, 1/1920, 1/3840, 1/7680) is, impulse: 9.7e-3, 4.8e-3, 2.4e-3, 1.2e-3 with
//!   this servo (9.6e-3, 4.8e-3, 2.4e-3, 1.3e-3 acceleration-based; 1.13e-3, 5.8e-4, 4.4e-4,
//!   3.7e-4 since the impulse steps start at the book's twist, see the grip below); rail:
//!   1.17e-2, 6.9e-3, 4.8e-3, 5.6e-3 (1.30e-2, 8.2e-3, 8.8e-3, 1.06e-2 acceleration-based).
//!
//!   The rail flavour's stall below dt ≈ 1/3840 is this servo's spring: the rails turn the
//!   chassis within the step (`θ̈ = (u1·sin δ + v·cos δ·u2)/L`, ±0.6 rad/s² on the slalom), and
//!   the wheel's inertia follows only through the motor, so `δ` lags by `J·θ̈/K` whatever dt
//!   (3.6e-5 rad at 0.6 rad/s²; measured `δ` error ≈ ±4.6e-5, in phase with `−u2`, at dt =
//!   1/7680: 2.3e-5, 4.7e-5, 5.0e-5 at 1/960, 1/3840, 1/7680), which the yaw rate integrates
//!   into `y`'s drift (final 5.6e-3). Measured by scaling: `J/10` or `K×10` gives `δ` 1.7e-6
//!   and 1.4e-6 at 1/7680 and max errors 1.04e-2 and 9.8e-3, 2.6e-3, 1.4e-3 at 1/960, 1/3840,
//!   1/7680 (first order again); `J/10` with `K/10` and `D/10` reproduces today's numbers to
//!   the digit; more PGS or stabilisation iterations change nothing. Neither is taken: at the
//!   default dt = 1/60 they cost `δ` 2.5e-4 (`J/10`) or 1.15e-3 (`K×10`) against 2.8e-5, the
//!   car's max error 1.2e-2 or 4.2e-2 against 7.1e-3, and the rail's warm one-step field no
//!   longer tends to f. The impulse flavour's chassis turns only at the step's start, where
//!   [`crate::grip::set_rates`] carries the wheel along: no lag (its `δ` error converges:
//!   4.4e-6 at 1/7680). Its own floor, `y` ≈ 4e-4 at 1/3840 and 1/7680 (a drift of
//!   −1.8e-5 m/s while `x`, `θ`, `δ` converge), falls to 1.0e-4 with `J/10`: the wheel's
//!   inertia again, by a path not yet traced. On the agreement's short ladder (the first
//!   0.5 s at dt = 1/60, 1/120, 1/240) the impulse flavour's `θ` and `δ` errors stop falling
//!   at 1.0e-4 rad, a floor ∝ `J` (`J/10`: `δ` 1.2e-5 at 1/240; `J`, `K`, `D` all /10: the
//!   same numbers): the wheel's inertia behind the servo, a `compare::agreement::facts`
//!   component fact.
//! * Grip: the rear axle cannot slip sideways; the front axle moves along the front wheel's
//!   heading at the front wheel's speed `v_ref`, integrated from `u1 = v̇` (a velocity-servoed
//!   drive: "the acceleration of the front wheels" is the input). Both are [`Contact`]s on the
//!   chassis at the axles; the steering joint carries the wheel along. The impulse flavour
//!   starts each step at the twist the book gives over it (mid-step `δ`, the rear axle along
//!   its chord, the free body's straight centre-of-mass path allowed for: `Vehicle::step_contacts`
//!   of [`CarRig`]) rather than at the constraints of the start pose, which cost three
//!   first-order errors of 0.06–0.09 m each on the default slalom (max error 1.73e-1 → 7.1e-3).
//!   The trailer's axle still uses its constraint at the start pose (car-trailer, impulse:
//!   2.18e-1 → 1.14e-1; the rest is mostly the hitch pulling the car within the free step:
//!   the car's `θ` error is 4.2e-3 with the trailer, 9.2e-4 without, and starting the trailer's
//!   axle along its chord as well, measured, cuts `θ_r`'s 1.19e-2 to 4.7e-3 but not the max).
//! * Trailer ([`CarTrailerRig`]): a body of mass [`TRAILER_MASS`], centre of mass halfway
//!   between the hitch and its axle, hitched at the car's rear axle by a revolute joint, its
//!   axle `L_r` behind the hitch not slipping sideways.
//!
//! The velocities of a state are not in it (the models are kinematic): the scene sets the
//! poses and lets the grip's projection find the velocities the wheels allow.
//!
//! The state is read back as: `(x, y)` the chassis point at the rear axle, `θ` the chassis
//! angle, `v` the front wheel's velocity along its heading, `δ` = wheel angle − chassis angle,
//! `θ_r` the trailer's angle (angles unwrapped).

use analytic::systems::car::Car;
use analytic::systems::car_trailer::CarTrailer;
use analytic::{Model, Params, Var};
use rapier2d_f64::prelude::*;

use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::grip::{Contact, GripMode, Link};
use crate::settings::Joints;
use crate::top_view::{Vehicle, scene};
use crate::world::{UnwrappedAngle, compared_body};

/// Mass of the chassis, kg (a compact car).
pub const CAR_MASS: f64 = 1000.0;
/// Track width used for the chassis' inertia, m.
pub const CAR_WIDTH: f64 = 1.6;
/// Mass of the front wheel (both wheels as one virtual wheel), kg.
pub const WHEEL_MASS: f64 = 30.0;
/// Angular inertia of the front wheel about the steering axis, kg·m².
pub const WHEEL_INERTIA: f64 = 0.6;
/// Steering motor: force-based stiffness, N·m/rad (position correction at
/// `STEER_STIFFNESS / STEER_DAMPING` = 50/s).
pub const STEER_STIFFNESS: f64 = 1.0e4;
/// Steering motor: force-based damping, N·m·s/rad (`D/J` ≈ 330/s for the wheel's
/// [`WHEEL_INERTIA`]: a rate constraint).
pub const STEER_DAMPING: f64 = 200.0;
/// Mass of the trailer, kg.
pub const TRAILER_MASS: f64 = 300.0;
/// Width used for the trailer's inertia, m.
pub const TRAILER_WIDTH: f64 = 1.5;

/// The car's `impulse` flavour.
pub const CAR_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "axles' lateral velocity (and the front speed) set by impulses at each step",
    joints: None,
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<CarRig>(p, s, GripMode::Impulse),
};

/// The car's `rail` flavour.
pub const CAR_RAIL: Flavour = Flavour {
    name: "rail",
    doc: "rear axle pin-slotted to a rail, front axle pinned to a rail moving at v",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<CarRig>(p, s, GripMode::Rail),
};

/// The car-trailer's `impulse` flavour.
pub const CAR_TRAILER_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "the car's impulse grip, and the trailer axle's",
    joints: None,
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<CarTrailerRig>(p, s, GripMode::Impulse),
};

/// The car-trailer's `rail` flavour.
pub const CAR_TRAILER_RAIL: Flavour = Flavour {
    name: "rail",
    doc: "the car's rails, and a pin-slot rail under the trailer axle",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| scene::<CarTrailerRig>(p, s, GripMode::Rail),
};

fn unit(angle: f64) -> Vector {
    Vector::new(angle.cos(), angle.sin())
}

/// The car's chassis, front wheel and steering joint.
pub struct CarRig {
    car: Car,
    chassis: RigidBodyHandle,
    wheel: RigidBodyHandle,
    steering: ImpulseJointHandle,
    theta: UnwrappedAngle,
    wheel_angle: UnwrappedAngle,
    /// The drive's speed setpoint, m/s.
    v_ref: f64,
    /// The steering setpoint at the start of the coming step, rad (`δ` plus `∫u2` since the
    /// reset), and its rate held over the step, rad/s.
    delta_ref: f64,
    delta_rate: f64,
}

impl CarRig {
    /// Rear axle in the chassis frame.
    fn rear(&self) -> Vector {
        Vector::new(-0.5 * self.car.l, 0.0)
    }

    /// Front axle in the chassis frame.
    fn front(&self) -> Vector {
        Vector::new(0.5 * self.car.l, 0.0)
    }

    /// Aims the steering motor over the coming step of `dt`. Rapier holds the target over the
    /// step and corrects `(K/D)·(target − δ)` at each substep `h` from the angle at the
    /// substep's start, `δ_ref + i·u2·h`: their mean, `δ_ref + u2·(dt − h)/2`, is the target
    /// whose corrections cancel while `δ` follows the setpoint, so that the servo only
    /// corrects drift. (A target at the step's end, as the drive's speed is, adds
    /// `(K/D)·u2·(dt + h)/2` to the rate on average; the mid-step target `(K/D)·u2·h/2`.)
    fn steer(&self, world: &mut PhysicsWorld, dt: f64) {
        let substep = dt / world.integration_parameters.num_solver_iterations as f64;
        if let Some(joint) = world.impulse_joints.get_mut(self.steering, true) {
            joint.data.set_motor(
                JointAxis::AngX,
                self.delta_ref + 0.5 * self.delta_rate * (dt - substep),
                self.delta_rate,
                STEER_STIFFNESS,
                STEER_DAMPING,
            );
        }
    }
}

impl Vehicle for CarRig {
    const STATES: &'static [Var] = Car::INFO.states;

    fn new(params: &Params) -> Result<Self, SceneError> {
        Ok(CarRig {
            car: Car { l: params.get("L") },
            chassis: RigidBodyHandle::invalid(),
            wheel: RigidBodyHandle::invalid(),
            steering: ImpulseJointHandle::invalid(),
            theta: UnwrappedAngle::new(0.0),
            wheel_angle: UnwrappedAngle::new(0.0),
            v_ref: 0.0,
            delta_ref: 0.0,
            delta_rate: 0.0,
        })
    }

    fn build(&mut self, world: &mut PhysicsWorld, x: &[f64]) {
        let (theta, v, delta) = (x[2], x[3], x[4]);
        let l = self.car.l;
        let rear = Vector::new(x[0], x[1]);
        let inertia = CAR_MASS * (l * l + CAR_WIDTH * CAR_WIDTH) / 12.0;
        self.chassis = world.insert_body(compared_body(
            Pose::new(rear + unit(theta) * (0.5 * l), theta),
            CAR_MASS,
            inertia,
        ));
        self.wheel = world.insert_body(compared_body(
            Pose::new(rear + unit(theta) * l, theta + delta),
            WHEEL_MASS,
            WHEEL_INERTIA,
        ));
        self.steering = world.insert_impulse_joint(
            self.chassis,
            self.wheel,
            RevoluteJointBuilder::new()
                .local_anchor1(self.front())
                .local_anchor2(Vector::ZERO)
                .motor_model(MotorModel::ForceBased),
        );
        self.theta = UnwrappedAngle::new(theta);
        self.wheel_angle = UnwrappedAngle::new(theta + delta);
        self.v_ref = v;
        self.delta_ref = delta;
        self.delta_rate = 0.0;
        self.steer(world, 0.0);
    }

    fn drive(&mut self, world: &mut PhysicsWorld, u: &[f64], dt: f64) {
        // The speed setpoint at the end of the step: the new speed drives the step
        // (semi-implicit).
        self.v_ref += u[0] * dt;
        self.delta_rate = u[1];
        self.steer(world, dt);
        self.delta_ref += u[1] * dt;
    }

    fn contacts(&self, world: &PhysicsWorld) -> Vec<Contact> {
        let heading = unit(world.bodies[self.chassis].rotation().angle());
        let wheel = unit(world.bodies[self.wheel].rotation().angle());
        vec![
            Contact::no_slip(self.chassis, self.rear(), heading),
            Contact {
                tangent_speed: Some(self.v_ref),
                ..Contact::no_slip(self.chassis, self.front(), wheel)
            },
        ]
    }

    /// In [`GripMode::Impulse`], the twist the book's kinematics gives over the coming step,
    /// as contact setpoints: the bodies then move freely for the whole step, so the projection
    /// at its start fixes what the step does, and the book's constraints at the start pose
    /// make three first-order errors, each of the size of the whole (measured on the default
    /// slalom, `xval run car --flavour impulse`: max error 1.73e-1 with the book's constraints,
    /// 7.1e-3 with all three corrected; with only the first, second or third, 8.6e-2, 8.8e-2 and
    /// 1.74e-1; at dt = 1/240 and 1/960, 3.98e-2 and 9.7e-3 before, 3.4e-3 and 1.1e-3 after):
    ///
    /// * `δ` at mid-step, `δ + u2·dt/2`, sets `θ̇ = v·sin δ/L` (at the start: explicit Euler in
    ///   `θ`, a lag of `dt/2` in the yaw rate — `θ`'s error 7.2e-3 → 9.2e-4);
    /// * the rear axle's velocity along the heading at mid-step, `θ + θ̇·dt/2`: the chord of its
    ///   arc, not the tangent at the start (which leaves it `v·θ̇·dt²/2` outside the turn each
    ///   step);
    /// * minus `(θ̇²·dt/2)·(c − p)`, `c` the chassis-and-wheel centre of mass, `p` the rear
    ///   axle: a free body's `c` moves straight while it turns about it, which carries `p`
    ///   forward by `(1 − cos θ̇dt)·|c − p|` more than the prescribed velocity does.
    ///
    /// The front axle gets the rigid chassis' velocity there. The state read back is still
    /// projected on the book's constraints ([`crate::grip::Grip::after_step`]). The rails
    /// hold their contacts at every substep instead: the book's constraints.
    fn step_contacts(&self, world: &PhysicsWorld, mode: GripMode, dt: f64) -> Vec<Contact> {
        if mode != GripMode::Impulse {
            return self.contacts(world);
        }
        let chassis = &world.bodies[self.chassis];
        let wheel_body = &world.bodies[self.wheel];
        let theta = chassis.rotation().angle();
        let heading = unit(theta);
        let wheel = unit(wheel_body.rotation().angle());
        let delta = heading.perp_dot(wheel).atan2(heading.dot(wheel)) + 0.5 * self.delta_rate * dt;
        let omega = self.v_ref * delta.sin() / self.car.l;
        let rear = chassis.position() * self.rear();
        let front = chassis.position() * self.front();
        let (mc, mw) = (chassis.mass(), wheel_body.mass());
        let com = (chassis.center_of_mass() * mc + wheel_body.center_of_mass() * mw) / (mc + mw);
        let v_rear = unit(theta + 0.5 * omega * dt) * (self.v_ref * delta.cos())
            - (com - rear) * (0.5 * omega * omega * dt);
        let v_front = v_rear + (front - rear).perp() * omega;
        let rear_contact = Contact::no_slip(self.chassis, self.rear(), heading);
        let front_contact = Contact::no_slip(self.chassis, self.front(), wheel);
        vec![
            Contact {
                speed: v_rear.dot(rear_contact.normal),
                ..rear_contact
            },
            Contact {
                speed: v_front.dot(front_contact.normal),
                tangent_speed: Some(v_front.dot(front_contact.tangent())),
                ..front_contact
            },
        ]
    }

    fn links(&self, _world: &PhysicsWorld) -> Vec<Link> {
        vec![
            Link::Pin {
                a: self.chassis,
                b: self.wheel,
                local_b: Vector::ZERO,
            },
            Link::Rate {
                a: self.chassis,
                b: self.wheel,
                rate: self.delta_rate,
            },
        ]
    }

    fn follow(&mut self, world: &PhysicsWorld) {
        self.theta
            .follow(world.bodies[self.chassis].rotation().angle());
        self.wheel_angle
            .follow(world.bodies[self.wheel].rotation().angle());
    }

    fn read(&self, world: &PhysicsWorld, x: &mut [f64]) {
        let chassis = &world.bodies[self.chassis];
        let rear = chassis.position() * self.rear();
        let wheel = &world.bodies[self.wheel];
        x[0] = rear.x;
        x[1] = rear.y;
        x[2] = self.theta.get();
        x[3] = wheel.linvel().dot(unit(self.wheel_angle.get()));
        x[4] = self.wheel_angle.get() - self.theta.get();
    }

    fn residual_unit(&self) -> &'static str {
        "axle lateral velocity |v·n|, m/s"
    }
}

/// The car of [`CarRig`] with a trailer hitched at its rear axle.
pub struct CarTrailerRig {
    car: CarRig,
    l_r: f64,
    trailer: RigidBodyHandle,
    theta_r: UnwrappedAngle,
}

impl CarTrailerRig {
    /// The hitch in the trailer's frame (its centre of mass halfway to the axle).
    fn hitch(&self) -> Vector {
        Vector::new(0.5 * self.l_r, 0.0)
    }

    /// The trailer's axle in its frame.
    fn axle(&self) -> Vector {
        Vector::new(-0.5 * self.l_r, 0.0)
    }
}

/// `(x, y, θ, θr, v, δ)` → the car's `(x, y, θ, v, δ)`.
fn car_state(x: &[f64]) -> [f64; 5] {
    [x[0], x[1], x[2], x[4], x[5]]
}

impl Vehicle for CarTrailerRig {
    const STATES: &'static [Var] = CarTrailer::INFO.states;

    fn new(params: &Params) -> Result<Self, SceneError> {
        Ok(CarTrailerRig {
            car: CarRig::new(params)?,
            l_r: params.get("L_r"),
            trailer: RigidBodyHandle::invalid(),
            theta_r: UnwrappedAngle::new(0.0),
        })
    }

    fn build(&mut self, world: &mut PhysicsWorld, x: &[f64]) {
        self.car.build(world, &car_state(x));
        let theta_r = x[3];
        let hitch = Vector::new(x[0], x[1]);
        let inertia = TRAILER_MASS * (self.l_r * self.l_r + TRAILER_WIDTH * TRAILER_WIDTH) / 12.0;
        self.trailer = world.insert_body(compared_body(
            Pose::new(hitch - unit(theta_r) * (0.5 * self.l_r), theta_r),
            TRAILER_MASS,
            inertia,
        ));
        world.insert_impulse_joint(
            self.car.chassis,
            self.trailer,
            RevoluteJointBuilder::new()
                .local_anchor1(self.car.rear())
                .local_anchor2(self.hitch()),
        );
        self.theta_r = UnwrappedAngle::new(theta_r);
    }

    fn drive(&mut self, world: &mut PhysicsWorld, u: &[f64], dt: f64) {
        self.car.drive(world, u, dt);
    }

    fn contacts(&self, world: &PhysicsWorld) -> Vec<Contact> {
        let mut contacts = self.car.contacts(world);
        let heading = unit(world.bodies[self.trailer].rotation().angle());
        contacts.push(Contact::no_slip(self.trailer, self.axle(), heading));
        contacts
    }

    fn step_contacts(&self, world: &PhysicsWorld, mode: GripMode, dt: f64) -> Vec<Contact> {
        let mut contacts = self.car.step_contacts(world, mode, dt);
        let heading = unit(world.bodies[self.trailer].rotation().angle());
        contacts.push(Contact::no_slip(self.trailer, self.axle(), heading));
        contacts
    }

    fn links(&self, world: &PhysicsWorld) -> Vec<Link> {
        let mut links = self.car.links(world);
        links.push(Link::Pin {
            a: self.car.chassis,
            b: self.trailer,
            local_b: self.hitch(),
        });
        links
    }

    fn follow(&mut self, world: &PhysicsWorld) {
        self.car.follow(world);
        self.theta_r
            .follow(world.bodies[self.trailer].rotation().angle());
    }

    fn read(&self, world: &PhysicsWorld, x: &mut [f64]) {
        let mut car = [0.0; 5];
        self.car.read(world, &mut car);
        x[..3].copy_from_slice(&car[..3]);
        x[3] = self.theta_r.get();
        x[4] = car[3];
        x[5] = car[4];
    }

    fn residual_unit(&self) -> &'static str {
        "axle lateral velocity |v·n| (car and trailer), m/s"
    }
}
