//! Wheels that grip the ground in a top view (zero gravity): the velocity of a body point is
//! prescribed across the wheel (it cannot slip sideways), along it (a driven or omni wheel), or
//! both.
//!
//! Rapier has no anisotropic friction, so the scenes impose these non-holonomic constraints
//! themselves, in one of three ways — the flavours of every wheeled scene ([`GripMode`]):
//!
//! * [`GripMode::Impulse`] — before each step, the impulses that make every [`Contact`] hold
//!   exactly, solved jointly with the [`Link`]s (the scene's Rapier joints) so that the step
//!   starts consistent: `K·λ = b − J·v`, `K = J·M⁻¹·Jᵀ`, by a pseudo-inverse (redundant rows
//!   share the impulse). Between impulses the bodies move freely for the whole step, so a
//!   turning vehicle slips by `O(v·θ̇·dt)` per step: first order in dt — unless the scene
//!   prescribes, instead of the constraints at the start pose, the twist its model gives over
//!   the step ([`crate::top_view::Vehicle::step_contacts`]; the car does:
//!   [`crate::scenes::car::CarRig`]).
//!   The impulses are also what makes a freshly built scene's velocities consistent — and,
//!   applied again after each step ([`Grip::after_step`]), what makes the state read back
//!   consistent like the state a reset writes. Without them the car's front wheel, moving
//!   freely, ends each step slower by `(1 − 1/substeps)·ω²·(r·ŵ)·dt` (`r` from the composite
//!   centre of mass to the wheel) than the setpoint the next step restores: a step from a
//!   fresh scene and a step from the state read back differed by that (measured: field error
//!   −5.1e-2 m/s² in `v` at `x = (0, 0, 0.3, 3, 0.2)`, 4 substeps, any dt).
//! * [`GripMode::Rail`] — a solver-handled joint: a kinematic *rail* body under each contact,
//!   re-posed at the contact point each step, moving at the prescribed velocity, holding the
//!   point by a `PinSlotJoint` (slot along the free direction) or a revolute pin (both
//!   directions prescribed). Rapier enforces it at every substep, along the direction frozen at
//!   the start of the step: first order in dt too. With one contact at the centre of mass and
//!   no force across it (the tank), the first substep does what the impulse does and the rest
//!   nothing: the two flavours agree to round-off. Two rails that constrain the same velocity
//!   at two points of one body over-constrain it positionally (two points on two fixed parallel
//!   rails cannot turn): give a body one contact per independent constraint.
//! * [`GripMode::Servo`] — the book's high-gain idea (§1.3, a velocity servo
//!   `F = K·(w − ẋ)`): a force `gain·m_eff·(speed − v·n)` along `n` at the contact, held over the
//!   step, `m_eff = 1/(1/m + (r × n)²/J)` the contact's own effective mass. Stable for
//!   `gain·dt < 2`; at `gain·dt = 1` it cancels the error of the start of the step by its end.

use nalgebra::{DMatrix, DVector};
use rapier2d_f64::prelude::*;

/// How a scene enforces its contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GripMode {
    /// Impulses at the start of each step that make every contact hold.
    Impulse,
    /// A kinematic rail per contact, re-posed each step, jointed to the body.
    Rail,
    /// A high-gain velocity servo force, `gain` in 1/s.
    Servo {
        /// The servo's gain `K`, 1/s: the force is `gain·m_eff·(speed − v·n)`.
        gain: f64,
    },
}

/// A body point whose velocity is prescribed along `normal` (and, with `tangent_speed`, along
/// the [`Contact::tangent`] as well).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The body the point belongs to.
    pub body: RigidBodyHandle,
    /// The point, in the body's frame.
    pub local_point: Vector,
    /// Unit direction of the prescribed component, in world axes (computed by the scene from
    /// the current pose: a wheel's lateral direction, an omni wheel's drive direction).
    pub normal: Vector,
    /// Prescribed velocity of the point along `normal`, m/s.
    pub speed: f64,
    /// Prescribed velocity along the tangent, m/s (a driven wheel); `None`: free (it rolls).
    pub tangent_speed: Option<f64>,
}

impl Contact {
    /// A wheel at `local_point` heading along `heading` (world, unit) that cannot slip sideways.
    pub fn no_slip(body: RigidBodyHandle, local_point: Vector, heading: Vector) -> Self {
        Contact {
            body,
            local_point,
            normal: heading.perp(),
            speed: 0.0,
            tangent_speed: None,
        }
    }

    /// The tangent: `normal` turned by −90°, so that `tangent.perp() = normal` (for a wheel
    /// made by [`Contact::no_slip`], the heading).
    pub fn tangent(&self) -> Vector {
        Vector::new(self.normal.y, -self.normal.x)
    }

    /// The point in world axes.
    pub fn world_point(&self, world: &PhysicsWorld) -> Vector {
        world.bodies[self.body].position() * self.local_point
    }

    /// `|v·n − speed|` at the point: the violation of the non-holonomic constraint, m/s.
    pub fn residual(&self, world: &PhysicsWorld) -> f64 {
        let body = &world.bodies[self.body];
        let v = body.velocity_at_point(self.world_point(world));
        (v.dot(self.normal) - self.speed).abs()
    }
}

/// A Rapier joint of the scene, as velocity rows for [`GripMode::Impulse`]: the impulses must
/// leave it satisfied, or the joint solver would undo them at the first substep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Link {
    /// `b`'s point `local_b` (in `b`'s frame) moves with the coincident point of `a` (a
    /// revolute joint: the steering pivot, a hitch, a mast).
    Pin {
        /// The body that carries the pivot.
        a: RigidBodyHandle,
        /// The body pinned to it.
        b: RigidBodyHandle,
        /// The pivot, in `b`'s frame.
        local_b: Vector,
    },
    /// `ω_b − ω_a = rate` (a joint motor turning at a commanded rate).
    Rate {
        /// The body the motor turns against.
        a: RigidBodyHandle,
        /// The body the motor turns.
        b: RigidBodyHandle,
        /// The commanded relative angular rate `ω_b − ω_a`, rad/s.
        rate: f64,
    },
}

/// A contact's rail: a kinematic body and the joint that holds the contact to it.
#[derive(Debug, Clone, Copy)]
struct Rail {
    body: RigidBodyHandle,
}

/// The contacts of a scene and the machinery of its [`GripMode`].
#[derive(Debug, Clone)]
pub struct Grip {
    mode: GripMode,
    rails: Vec<Rail>,
}

/// One velocity row `Σ_b J_b·(v_b, ω_b) = target` over at most two bodies.
struct Row {
    terms: [(RigidBodyHandle, [f64; 3]); 2],
    count: usize,
    target: f64,
}

/// Jacobian of the velocity of the world point `p` of `body` along `n`: `(n, (p − com) × n)`.
fn point_jacobian(world: &PhysicsWorld, body: RigidBodyHandle, p: Vector, n: Vector) -> [f64; 3] {
    let r = p - world.bodies[body].center_of_mass();
    [n.x, n.y, r.perp_dot(n)]
}

impl Grip {
    /// Sets up `contacts` (the scene's, at its initial pose) in `mode`: for [`GripMode::Rail`],
    /// inserts one rail body and joint per contact.
    pub fn new(world: &mut PhysicsWorld, mode: GripMode, contacts: &[Contact]) -> Self {
        let mut rails = Vec::new();
        if mode == GripMode::Rail {
            for c in contacts {
                let body = world.insert_body(
                    RigidBodyBuilder::kinematic_velocity_based()
                        .pose(rail_pose(world, c))
                        .can_sleep(false),
                );
                let joint: GenericJoint = match c.tangent_speed {
                    None => PinSlotJointBuilder::new(Vector::X)
                        .local_anchor1(Vector::ZERO)
                        .local_anchor2(c.local_point)
                        .into(),
                    Some(_) => RevoluteJointBuilder::new()
                        .local_anchor1(Vector::ZERO)
                        .local_anchor2(c.local_point)
                        .into(),
                };
                world.insert_impulse_joint(body, c.body, joint);
                rails.push(Rail { body });
            }
        }
        Grip { mode, rails }
    }

    /// The mode.
    pub fn mode(&self) -> GripMode {
        self.mode
    }

    /// Enforces `contacts` (same order as at [`Grip::new`]) for the coming step: applies the
    /// impulses, re-poses the rails, or adds the servo forces (after the scene's own
    /// `reset_forces` and input forces). `links` matter only to the impulses.
    pub fn before_step(&mut self, world: &mut PhysicsWorld, contacts: &[Contact], links: &[Link]) {
        match self.mode {
            GripMode::Impulse => project(world, contacts, links),
            GripMode::Rail => {
                for (rail, c) in self.rails.iter().zip(contacts) {
                    let pose = rail_pose(world, c);
                    let velocity =
                        c.normal * c.speed + c.tangent() * c.tangent_speed.unwrap_or(0.0);
                    let body = &mut world.bodies[rail.body];
                    body.set_position(pose, true);
                    body.set_linvel(velocity, true);
                }
            }
            GripMode::Servo { gain } => {
                for c in contacts {
                    let p = c.world_point(world);
                    let body = &mut world.bodies[c.body];
                    let v = body.velocity_at_point(p);
                    let mut push = |n: Vector, speed: f64| {
                        let r = p - body.center_of_mass();
                        let props = body.mass_properties();
                        let inv = props.effective_inv_mass.x
                            + props.effective_world_inv_inertia * r.perp_dot(n).powi(2);
                        let force = gain / inv * (speed - v.dot(n));
                        body.add_force_at_point(n * force, p, true);
                    };
                    push(c.normal, c.speed);
                    if let Some(s) = c.tangent_speed {
                        push(c.tangent(), s);
                    }
                }
            }
        }
    }

    /// Re-imposes `contacts` and `links` (the scene's, at its pose after the step) in
    /// [`GripMode::Impulse`], so that the state read back satisfies them; the other modes
    /// enforce them within the step. Measure [`Grip::residual`] before this.
    pub fn after_step(&self, world: &mut PhysicsWorld, contacts: &[Contact], links: &[Link]) {
        if self.mode == GripMode::Impulse {
            project(world, contacts, links);
        }
    }

    /// Largest [`Contact::residual`] of `contacts` (the scene's, at its current pose), m/s.
    pub fn residual(world: &PhysicsWorld, contacts: &[Contact]) -> f64 {
        contacts
            .iter()
            .map(|c| c.residual(world))
            .fold(0.0, f64::max)
    }
}

/// The rail under contact `c`: at its world point, its x axis along the free direction.
fn rail_pose(world: &PhysicsWorld, c: &Contact) -> Pose {
    let t = c.tangent();
    Pose::new(c.world_point(world), t.y.atan2(t.x))
}

/// Starts every [`Link::Rate`] at its commanded rate: `b` turns at `a`'s angular velocity plus
/// `rate`, set directly. The book's input is the rate itself (`δ̇ = u`), so an actuator that
/// had to accelerate `b` towards it would lag by engine state no book state holds (the car's
/// steering servo, ω_n = 100 rad/s: δ̇ reached u2 only ~5 ms after each change of u2), and an
/// impulse between `a` and `b` would make `a` recoil by `J_b/J_a` of the change (the sailboat's
/// hull, whose `ω` is a state). The book's wheel and sail have no inertia: neither happens.
/// `b`'s centre of mass is on the joint's axis in every scene, so its linear velocity, and the
/// pin, are untouched; the joint's motor holds the rate within the step.
pub fn set_rates(world: &mut PhysicsWorld, links: &[Link]) {
    for link in links {
        if let Link::Rate { a, b, rate } = *link {
            let omega = world.bodies[a].angvel() + rate;
            world.bodies[b].set_angvel(omega, true);
        }
    }
}

/// The impulses of [`GripMode::Impulse`]: rows of every contact and link, `K·λ = b − J·v`
/// solved by SVD (least squares, so redundant rows share), applied through Rapier. Also makes
/// a scene's initial velocities consistent with its constraints.
pub fn project(world: &mut PhysicsWorld, contacts: &[Contact], links: &[Link]) {
    let mut rows: Vec<Row> = Vec::new();
    let single = |h, j, target| Row {
        terms: [(h, j), (h, [0.0; 3])],
        count: 1,
        target,
    };
    for c in contacts {
        let p = c.world_point(world);
        rows.push(single(
            c.body,
            point_jacobian(world, c.body, p, c.normal),
            c.speed,
        ));
        if let Some(s) = c.tangent_speed {
            rows.push(single(
                c.body,
                point_jacobian(world, c.body, p, c.tangent()),
                s,
            ));
        }
    }
    for link in links {
        match *link {
            Link::Pin { a, b, local_b } => {
                let p = world.bodies[b].position() * local_b;
                for n in [Vector::X, Vector::Y] {
                    let ja = point_jacobian(world, a, p, n);
                    rows.push(Row {
                        terms: [(b, point_jacobian(world, b, p, n)), (a, ja.map(|v| -v))],
                        count: 2,
                        target: 0.0,
                    });
                }
            }
            Link::Rate { a, b, rate } => rows.push(Row {
                terms: [(b, [0.0, 0.0, 1.0]), (a, [0.0, 0.0, -1.0])],
                count: 2,
                target: rate,
            }),
        }
    }
    let inv_mass = |h: RigidBodyHandle| {
        let props = world.bodies[h].mass_properties();
        [
            props.effective_inv_mass.x,
            props.effective_inv_mass.y,
            props.effective_world_inv_inertia,
        ]
    };
    let velocity = |h: RigidBodyHandle| {
        let b = &world.bodies[h];
        [b.linvel().x, b.linvel().y, b.angvel()]
    };
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let k = rows.len();
    let mut lhs = DMatrix::zeros(k, k);
    let mut rhs = DVector::zeros(k);
    for (i, ri) in rows.iter().enumerate() {
        rhs[i] = ri.target
            - ri.terms[..ri.count]
                .iter()
                .map(|(h, j)| dot(j, &velocity(*h)))
                .sum::<f64>();
        for (l, rl) in rows.iter().enumerate() {
            let mut sum = 0.0;
            for (hi, ji) in &ri.terms[..ri.count] {
                for (hl, jl) in &rl.terms[..rl.count] {
                    if hi == hl {
                        let w = inv_mass(*hi);
                        sum += ji[0] * w[0] * jl[0] + ji[1] * w[1] * jl[1] + ji[2] * w[2] * jl[2];
                    }
                }
            }
            lhs[(i, l)] = sum;
        }
    }
    let eps = 1e-12 * lhs.amax();
    let Ok(lambda) = lhs.svd(true, true).solve(&rhs, eps) else {
        return;
    };
    for (row, l) in rows.iter().zip(lambda.iter()) {
        for (h, j) in &row.terms[..row.count] {
            let body = &mut world.bodies[*h];
            body.apply_impulse(Vector::new(j[0], j[1]) * *l, true);
            body.apply_torque_impulse(j[2] * *l, true);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::EngineSettings;
    use crate::world::{compared_body, new_world, ready_mass_properties};

    fn world_with_body() -> (PhysicsWorld, RigidBodyHandle) {
        let mut world = new_world(&EngineSettings::default(), Vector::ZERO);
        let body = world.insert_body(
            compared_body(Pose::new(Vector::new(1.0, 2.0), 0.3), 3.0, 0.7)
                .linvel(Vector::new(0.4, -1.1))
                .angvel(0.9),
        );
        (world, body)
    }

    #[test]
    fn impulses_make_every_contact_hold() {
        let (mut world, body) = world_with_body();
        let heading = Vector::new(0.3f64.cos(), 0.3f64.sin());
        let contacts = [
            Contact::no_slip(body, Vector::new(0.0, 0.25), heading),
            Contact::no_slip(body, Vector::new(0.0, -0.25), heading),
        ];
        let mut grip = Grip::new(&mut world, GripMode::Impulse, &contacts);
        ready_mass_properties(&mut world);
        assert!(Grip::residual(&world, &contacts) > 0.1);
        grip.before_step(&mut world, &contacts, &[]);
        assert!(Grip::residual(&world, &contacts) < 1e-14);
        // The velocity along the heading is untouched: the impulses act across it only.
        let v = world.bodies[body].linvel();
        assert!((v.dot(heading) - Vector::new(0.4, -1.1).dot(heading)).abs() < 1e-14);
    }

    #[test]
    fn impulses_respect_a_pin_between_two_bodies() {
        let (mut world, a) = world_with_body();
        let b = world.insert_body(compared_body(
            Pose::new(Vector::new(2.0, 2.0), 0.0),
            0.5,
            0.01,
        ));
        let local_b = Vector::ZERO;
        let drive = Contact {
            body: b,
            local_point: local_b,
            normal: Vector::Y,
            speed: 0.2,
            tangent_speed: Some(1.5),
        };
        let links = [Link::Pin { a, b, local_b }, Link::Rate { a, b, rate: 0.3 }];
        let mut grip = Grip::new(&mut world, GripMode::Impulse, &[drive]);
        ready_mass_properties(&mut world);
        grip.before_step(&mut world, &[drive], &links);
        let p = world.bodies[b].translation();
        let (va, vb) = (
            world.bodies[a].velocity_at_point(p),
            world.bodies[b].velocity_at_point(p),
        );
        assert!((va - vb).length() < 1e-13, "{va:?} vs {vb:?}");
        assert!(
            (vb.y - 0.2).abs() < 1e-13 && (vb.x - 1.5).abs() < 1e-13,
            "{vb:?}"
        );
        let rate = world.bodies[b].angvel() - world.bodies[a].angvel();
        assert!((rate - 0.3).abs() < 1e-13);
    }
}
