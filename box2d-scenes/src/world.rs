//! A Box2D v3 world as every compared scene needs it, over Box2D's C API.
//!
//! Box2D's defaults are traps for a comparison, so [`World::new`] overrides each of them:
//! gravity is set from the model (Box2D's default is (0, −10)), sleep is off in the world and
//! in every body, worker count is 1 (single-threaded: the same command gives the same bytes),
//! every dynamic body may rotate fast (Box2D caps angular speed at 0.25π/dt otherwise) and the
//! speed cap is lifted far above any scene's speeds.
//!
//! Much of Box2D is `f32` even in double precision: velocities, rotations, masses, inertias,
//! forces, gravity, the step and the joint frames. Only absolute positions are `f64`. The
//! wrappers here take and give `f64` and round where Box2D does, so a state written and read
//! back holds to `f32` ([`ROUND_TRIP`]).

use std::sync::Mutex;

use boxdd_sys::ffi as b2;

/// Relative bound of a book state written into a Box2D body and read straight back: velocities
/// and rotations are stored as `f32` (half an ulp, 2⁻²⁴ ≈ 6.0e-8, plus the angle's trip
/// through a cosine/sine pair), positions as `f64`. Measured in the round-trip tests of each
/// scene (the pendulum's: 2.1e-8 at worst over its states); the bound is the f32 half-ulp
/// 6e-8 with margin for a velocity rebuilt from two rounded components.
pub const ROUND_TRIP: f64 = 4e-7;

/// Box2D's default joint stiffness, Hz (`b2DefaultJointDef`).
pub const DEFAULT_JOINT_HERTZ: f64 = 60.0;
/// Box2D's default joint damping ratio.
pub const DEFAULT_JOINT_DAMPING_RATIO: f64 = 2.0;
/// Box2D's default gravity, m/s² (downward): a scene that left it would fall at 10, not `g`.
pub const DEFAULT_GRAVITY: f64 = 10.0;
/// Box2D's angular speed cap per step, rad (`B2_MAX_ROTATION`): ω ≤ 0.25π/dt unless the body
/// allows fast rotation.
pub const MAX_ROTATION: f64 = 0.25 * std::f64::consts::PI;

/// Box2D keeps its worlds in one process-global table without a lock: creating and destroying
/// worlds from several threads at once (a rayon sweep) must take turns. Stepping different
/// worlds in parallel is safe.
static WORLD_SLOTS: Mutex<()> = Mutex::new(());

fn vec2(x: f64, y: f64) -> b2::b2Vec2 {
    b2::b2Vec2 {
        x: x as f32,
        y: y as f32,
    }
}

fn rot(angle: f64) -> b2::b2Rot {
    b2::b2Rot {
        c: angle.cos() as f32,
        s: angle.sin() as f32,
    }
}

/// A dynamic, static or kinematic body of a [`World`].
#[derive(Debug, Clone, Copy)]
pub struct Body(b2::b2BodyId);

impl Body {
    /// No body (a placeholder before a scene's first build).
    pub const NONE: Body = Body(b2::b2BodyId {
        index1: 0,
        world0: 0,
        generation: 0,
    });
}

/// A joint of a [`World`].
#[derive(Debug, Clone, Copy)]
pub struct Joint(b2::b2JointId);

/// How a body is simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Never moves.
    Static,
    /// Moved by its velocity alone (set by the scene).
    Kinematic,
    /// Moved by forces and joints.
    Dynamic,
}

/// A body's initial pose and velocity, and its mass properties about its centre.
#[derive(Debug, Clone, Copy)]
pub struct BodySpec {
    /// Static, kinematic or dynamic.
    pub kind: Kind,
    /// Position of the body's origin (and centre of mass), m.
    pub position: (f64, f64),
    /// Rotation, rad.
    pub angle: f64,
    /// Linear velocity, m/s.
    pub velocity: (f64, f64),
    /// Angular velocity, rad/s.
    pub angular_velocity: f64,
    /// Mass, kg (dynamic bodies).
    pub mass: f64,
    /// Rotational inertia about the centre, kg·m² (dynamic bodies).
    pub inertia: f64,
    /// Whether the body may exceed Box2D's angular speed cap of 0.25π/dt (true for every
    /// compared body; tests turn it off to see the audit flag it).
    pub fast_rotation: bool,
    /// Motion locks (`b2MotionLocks`: x, y, rotation). A locked axis is held by the solver
    /// itself, not by a soft joint: a carriage on a rail is a body with y and rotation locked.
    pub locks: (bool, bool, bool),
}

impl BodySpec {
    /// A dynamic body at rest at `position`.
    pub fn dynamic(position: (f64, f64), mass: f64, inertia: f64) -> Self {
        BodySpec {
            kind: Kind::Dynamic,
            position,
            angle: 0.0,
            velocity: (0.0, 0.0),
            angular_velocity: 0.0,
            mass,
            inertia,
            fast_rotation: true,
            locks: (false, false, false),
        }
    }

    /// A dynamic carriage at `x` on the world's x axis: y and rotation locked.
    pub fn carriage(x: f64, velocity: f64, mass: f64) -> Self {
        BodySpec {
            velocity: (velocity, 0.0),
            locks: (false, true, true),
            ..BodySpec::dynamic((x, 0.0), mass, mass)
        }
    }

    /// A static body at `position`.
    pub fn fixed(position: (f64, f64)) -> Self {
        BodySpec {
            kind: Kind::Static,
            ..BodySpec::dynamic(position, 0.0, 0.0)
        }
    }
}

/// A Box2D world, owned: destroyed on drop.
pub struct World {
    id: b2::b2WorldId,
    dt: f64,
    substeps: usize,
    dynamic: Vec<(Body, bool)>,
}

// SAFETY: a Box2D world has no thread affinity. With one worker and no task callbacks (set in
// `World::new`), `b2World_Step` runs entirely on the calling thread, and every call into this
// world goes through `&mut self` or `&self` of this one owner; `World` is not `Sync`, so no two
// threads reach it at once. Creation and destruction, which touch Box2D's global world table,
// take `WORLD_SLOTS`.
unsafe impl Send for World {}

impl World {
    /// An empty world stepping `dt` in `substeps` substeps, gravity `(0, −g)`, sleep off, one
    /// worker, no speed cap within reach.
    pub fn new(dt: f64, substeps: usize, g: f64) -> World {
        let _slots = WORLD_SLOTS.lock().unwrap_or_else(|e| e.into_inner());
        // SAFETY: the definition comes from Box2D's own default (which sets its validity
        // cookie); only plain fields are changed.
        let id = unsafe {
            let mut def = b2::b2DefaultWorldDef();
            def.gravity = vec2(0.0, -g);
            def.enableSleep = false;
            def.workerCount = 1;
            def.enqueueTask = None;
            def.finishTask = None;
            def.maximumLinearSpeed = 1e6;
            b2::b2CreateWorld(&def)
        };
        World {
            id,
            dt,
            substeps,
            dynamic: Vec::new(),
        }
    }

    /// Advances one step of `dt` in the world's substeps (Box2D takes the step as `f32`).
    pub fn step(&mut self) {
        // SAFETY: the world is live (owned by self).
        unsafe { b2::b2World_Step(self.id, self.dt as f32, self.substeps as i32) }
    }

    /// The step length Box2D actually uses, s (`dt` rounded to `f32`).
    pub fn box2d_dt(&self) -> f64 {
        f64::from(self.dt as f32)
    }

    /// Whether the world lets bodies sleep.
    pub fn sleep_enabled(&self) -> bool {
        // SAFETY: live world; plain getter over its definition-time flag.
        unsafe { b2::b2World_IsSleepingEnabled(self.id) }
    }

    /// Turns sleeping on or off (the scenes keep it off; tests turn it on to see the audit).
    pub fn enable_sleep(&mut self, on: bool) {
        // SAFETY: live world.
        unsafe { b2::b2World_EnableSleeping(self.id, on) }
    }

    /// The world's gravity, m/s².
    pub fn gravity(&self) -> (f64, f64) {
        // SAFETY: live world.
        let g = unsafe { b2::b2World_GetGravity(self.id) };
        (f64::from(g.x), f64::from(g.y))
    }

    /// Sets the gravity, m/s².
    pub fn set_gravity(&mut self, g: (f64, f64)) {
        // SAFETY: live world.
        unsafe { b2::b2World_SetGravity(self.id, vec2(g.0, g.1)) }
    }

    /// Creates a body: never asleep, allowed fast rotation, mass properties set explicitly.
    pub fn create_body(&mut self, spec: BodySpec) -> Body {
        // SAFETY: the definition comes from Box2D's default; the world is live; mass data is
        // set on a dynamic body only.
        unsafe {
            let mut def = b2::b2DefaultBodyDef();
            def.type_ = match spec.kind {
                Kind::Static => b2::b2BodyType_b2_staticBody,
                Kind::Kinematic => b2::b2BodyType_b2_kinematicBody,
                Kind::Dynamic => b2::b2BodyType_b2_dynamicBody,
            };
            def.position = b2::b2Pos {
                x: spec.position.0,
                y: spec.position.1,
            };
            def.rotation = rot(spec.angle);
            def.linearVelocity = vec2(spec.velocity.0, spec.velocity.1);
            def.angularVelocity = spec.angular_velocity as f32;
            def.enableSleep = false;
            def.isAwake = true;
            def.allowFastRotation = spec.fast_rotation;
            def.motionLocks = b2::b2MotionLocks {
                linearX: spec.locks.0,
                linearY: spec.locks.1,
                angularZ: spec.locks.2,
            };
            let id = b2::b2CreateBody(self.id, &def);
            if spec.kind == Kind::Dynamic {
                b2::b2Body_SetMassData(
                    id,
                    b2::b2MassData {
                        mass: spec.mass as f32,
                        center: vec2(0.0, 0.0),
                        rotationalInertia: spec.inertia as f32,
                    },
                );
            }
            if spec.kind == Kind::Dynamic {
                self.dynamic.push((Body(id), spec.fast_rotation));
            }
            Body(id)
        }
    }

    /// A revolute joint between `a` and `b`, at `anchor_a` in `a`'s frame and `anchor_b` in
    /// `b`'s, with the given constraint tuning (Hz, damping ratio).
    pub fn revolute(
        &mut self,
        a: Body,
        b: Body,
        anchor_a: (f64, f64),
        anchor_b: (f64, f64),
        tuning: (f64, f64),
    ) -> Joint {
        // SAFETY: default definition; both bodies belong to this live world.
        unsafe {
            let mut def = b2::b2DefaultRevoluteJointDef();
            def.base.bodyIdA = a.0;
            def.base.bodyIdB = b.0;
            def.base.localFrameA = frame(anchor_a, 0.0);
            def.base.localFrameB = frame(anchor_b, 0.0);
            def.base.constraintHertz = tuning.0 as f32;
            def.base.constraintDampingRatio = tuning.1 as f32;
            def.base.collideConnected = false;
            Joint(b2::b2CreateRevoluteJoint(self.id, &def))
        }
    }

    /// A prismatic joint between `a` and `b` sliding along `a`'s x axis, at `anchor_a` in `a`'s
    /// frame and `anchor_b` in `b`'s, with the given constraint tuning (Hz, damping ratio).
    pub fn prismatic(
        &mut self,
        a: Body,
        b: Body,
        anchor_a: (f64, f64),
        anchor_b: (f64, f64),
        tuning: (f64, f64),
    ) -> Joint {
        // SAFETY: default definition; both bodies belong to this live world.
        unsafe {
            let mut def = b2::b2DefaultPrismaticJointDef();
            def.base.bodyIdA = a.0;
            def.base.bodyIdB = b.0;
            def.base.localFrameA = frame(anchor_a, 0.0);
            def.base.localFrameB = frame(anchor_b, 0.0);
            def.base.constraintHertz = tuning.0 as f32;
            def.base.constraintDampingRatio = tuning.1 as f32;
            Joint(b2::b2CreatePrismaticJoint(self.id, &def))
        }
    }

    /// A disk collider of `radius` centred on the body, with `friction` and no restitution; it
    /// leaves the body's mass properties as set.
    pub fn disk(&mut self, b: Body, radius: f64, friction: f64) {
        // SAFETY: default definition; live body of this world. The shape updates the body's
        // mass from its (zero) density, which Box2D requires before a step (it asserts on a
        // body whose mass is left dirty); the mass set at creation is then put back.
        unsafe {
            let mass = b2::b2Body_GetMassData(b.0);
            let def = shape_def(friction);
            let circle = b2::b2Circle {
                center: vec2(0.0, 0.0),
                radius: radius as f32,
            };
            b2::b2CreateCircleShape(b.0, &def, &circle);
            b2::b2Body_SetMassData(b.0, mass);
        }
    }

    /// A segment collider from `p1` to `p2` in the body's frame, with `friction`.
    pub fn segment(&mut self, b: Body, p1: (f64, f64), p2: (f64, f64), friction: f64) {
        // SAFETY: default definition; live body of this world.
        unsafe {
            let def = shape_def(friction);
            let segment = b2::b2Segment {
                point1: vec2(p1.0, p1.1),
                point2: vec2(p2.0, p2.1),
            };
            b2::b2CreateSegmentShape(b.0, &def, &segment);
        }
    }

    /// The joint's constraint tuning (Hz, damping ratio) as Box2D holds it.
    pub fn joint_tuning(&self, j: Joint) -> (f64, f64) {
        let (mut hz, mut zeta) = (0.0f32, 0.0f32);
        // SAFETY: live joint of this world; out-pointers to locals.
        unsafe { b2::b2Joint_GetConstraintTuning(j.0, &mut hz, &mut zeta) };
        (f64::from(hz), f64::from(zeta))
    }

    /// Position of the body's origin, m (`f64`).
    pub fn position(&self, b: Body) -> (f64, f64) {
        // SAFETY: live body of this world.
        let p = unsafe { b2::b2Body_GetPosition(b.0) };
        (p.x, p.y)
    }

    /// The body's rotation, rad in (−π, π] (from Box2D's `f32` cosine/sine pair).
    pub fn angle(&self, b: Body) -> f64 {
        // SAFETY: live body of this world.
        let q = unsafe { b2::b2Body_GetRotation(b.0) };
        f64::from(q.s).atan2(f64::from(q.c))
    }

    /// Linear velocity, m/s (`f32` inside Box2D).
    pub fn velocity(&self, b: Body) -> (f64, f64) {
        // SAFETY: live body of this world.
        let v = unsafe { b2::b2Body_GetLinearVelocity(b.0) };
        (f64::from(v.x), f64::from(v.y))
    }

    /// Where body `b` is from body `a` and how fast that changes: `(r_b − r_a, v_b − v_a)` — a
    /// rod's direction and rate from its two ends.
    pub fn relative(&self, a: Body, b: Body) -> ((f64, f64), (f64, f64)) {
        let (ra, rb) = (self.position(a), self.position(b));
        let (va, vb) = (self.velocity(a), self.velocity(b));
        ((rb.0 - ra.0, rb.1 - ra.1), (vb.0 - va.0, vb.1 - va.1))
    }

    /// Angular velocity, rad/s (`f32` inside Box2D).
    pub fn angular_velocity(&self, b: Body) -> f64 {
        // SAFETY: live body of this world.
        f64::from(unsafe { b2::b2Body_GetAngularVelocity(b.0) })
    }

    /// Sets the linear velocity, m/s (a kinematic body's motion).
    pub fn set_velocity(&mut self, b: Body, v: (f64, f64)) {
        // SAFETY: live body of this world.
        unsafe { b2::b2Body_SetLinearVelocity(b.0, vec2(v.0, v.1)) }
    }

    /// Sets the angular velocity, rad/s.
    pub fn set_angular_velocity(&mut self, b: Body, w: f64) {
        // SAFETY: live body of this world.
        unsafe { b2::b2Body_SetAngularVelocity(b.0, w as f32) }
    }

    /// Adds a force at the centre, N, for the next step (Box2D clears forces after each step
    /// and holds them constant over its substeps).
    pub fn apply_force(&mut self, b: Body, f: (f64, f64)) {
        // SAFETY: live body of this world.
        unsafe { b2::b2Body_ApplyForceToCenter(b.0, vec2(f.0, f.1), true) }
    }

    /// Adds a torque, N·m, for the next step.
    pub fn apply_torque(&mut self, b: Body, tau: f64) {
        // SAFETY: live body of this world.
        unsafe { b2::b2Body_ApplyTorque(b.0, tau as f32, true) }
    }

    /// Applies a linear impulse at the centre now, N·s.
    pub fn apply_impulse(&mut self, b: Body, p: (f64, f64)) {
        // SAFETY: live body of this world.
        unsafe { b2::b2Body_ApplyLinearImpulseToCenter(b.0, vec2(p.0, p.1), true) }
    }

    /// Applies an angular impulse now, N·m·s.
    pub fn apply_angular_impulse(&mut self, b: Body, l: f64) {
        // SAFETY: live body of this world.
        unsafe { b2::b2Body_ApplyAngularImpulse(b.0, l as f32, true) }
    }

    /// The body's mass, kg, and rotational inertia about its centre, kg·m², as Box2D holds
    /// them (`f32`).
    pub fn mass_data(&self, b: Body) -> (f64, f64) {
        // SAFETY: live body of this world.
        let m = unsafe { b2::b2Body_GetMassData(b.0) };
        (f64::from(m.mass), f64::from(m.rotationalInertia))
    }

    /// Whether the body may sleep, and whether it is asleep now.
    pub fn sleep_state(&self, b: Body) -> (bool, bool) {
        // SAFETY: live body of this world.
        unsafe { (b2::b2Body_IsSleepEnabled(b.0), !b2::b2Body_IsAwake(b.0)) }
    }

    /// Lets the body sleep or not (the scenes keep it off; tests turn it on).
    pub fn enable_body_sleep(&mut self, b: Body, on: bool) {
        // SAFETY: live body of this world.
        unsafe { b2::b2Body_EnableSleep(b.0, on) }
    }

    /// The dynamic bodies, each with whether it may exceed Box2D's angular speed cap.
    pub fn dynamic_bodies(&self) -> &[(Body, bool)] {
        &self.dynamic
    }

    /// The step length the world was built with, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Substeps per step.
    pub fn substeps(&self) -> usize {
        self.substeps
    }
}

impl Drop for World {
    fn drop(&mut self) {
        let _slots = WORLD_SLOTS.lock().unwrap_or_else(|e| e.into_inner());
        // SAFETY: the world is live and destroyed once.
        unsafe { b2::b2DestroyWorld(self.id) }
    }
}

/// A shape definition with `friction`, no restitution and no density (the body's mass is set
/// explicitly).
///
/// # Safety
/// Calls Box2D's default-definition function (no preconditions).
unsafe fn shape_def(friction: f64) -> b2::b2ShapeDef {
    // SAFETY: no preconditions.
    let mut def = unsafe { b2::b2DefaultShapeDef() };
    def.material.friction = friction as f32;
    def.material.restitution = 0.0;
    def.density = 0.0;
    def
}

fn frame(p: (f64, f64), angle: f64) -> b2::b2Transform {
    b2::b2Transform {
        p: vec2(p.0, p.1),
        q: rot(angle),
    }
}
