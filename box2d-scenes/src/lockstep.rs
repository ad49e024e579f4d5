//! A co-simulation scene: one Box2D body with one free degree of freedom (a rotor, a piston),
//! driven by a model whose other state components the harness advances in lockstep, one
//! exchange per engine step.
//!
//! The exchange is [`analytic::cosim::exchange`], the one the Rapier lockstep scenes and the
//! analytic twin [`analytic::cosim::Lockstep`] run: the held generalised force is applied as a
//! torque or force for the step (Box2D clears it after the step), Box2D steps, the mechanical
//! coordinates are read back, and the model advances the rest.
//!
//! The degree of freedom is kept by motion locks (`b2MotionLocks`), held exactly by Box2D's
//! solver, rather than by a soft joint: a rotor has its translation locked, a piston its y and
//! its rotation. So the constraint residual is 0 by construction (checked by the tests). The
//! rotor's mass (1 kg) is irrelevant; the piston's rotational inertia is a disc of radius 1 cm
//! (any value: its rotation is locked). The rotor may turn fast (the DC motor's no-load speed
//! 200 rad/s at 60 Hz is 3.3 rad per step, past Box2D's 0.25π cap).

use analytic::Clock;
use analytic::cosim::{CoSimulated, Dof, exchange};
use analytic::stepper::check_reached;
use analytic::{AuditFlag, EngineSettings, Flavour, Params, SceneError, StepError, Stepper};
use nalgebra::SVector;

use crate::audit::Audit;
use crate::world::{Body, BodySpec, World};

/// Mass of a rotor, kg: its centre is locked and no force acts on it, so any value does.
const ROTOR_MASS: f64 = 1.0;

/// Radius of gyration given to a piston, m (its rotation is locked).
const PISTON_GYRATION: f64 = 0.01;

/// The Box2D flavour of the co-simulated model `T` (its default variant), with its doc.
pub const fn flavour<T: CoSimulated<N, M>, const N: usize, const M: usize>(
    doc: &'static str,
) -> Flavour {
    Flavour {
        name: "box2d",
        doc,
        joints: None,
        engine: analytic::Engine::Box2d,
        build: build::<T, N, M>,
    }
}

fn build<T: CoSimulated<N, M>, const N: usize, const M: usize>(
    params: &Params,
    settings: &EngineSettings,
) -> Result<Box<dyn Stepper>, SceneError> {
    Ok(Box::new(LockstepScene::<T, N, M>::new(
        T::new(params, 0)?,
        settings,
    )?))
}

/// A body with one free degree of freedom, co-simulated with the rest of model `T`'s state.
pub struct LockstepScene<T, const N: usize, const M: usize> {
    model: T,
    settings: EngineSettings,
    world: World,
    body: Body,
    /// The book state at the current tick (its mechanical part as last read from Box2D).
    x: SVector<f64, N>,
    clock: Clock,
    audit: Audit,
}

impl<T: CoSimulated<N, M>, const N: usize, const M: usize> LockstepScene<T, N, M> {
    /// A scene of `model` at rest; [`Stepper::reset`] puts it in any state.
    pub fn new(model: T, settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = LockstepScene {
            model,
            settings: *settings,
            world: World::new(settings.dt, settings.substeps, 0.0),
            body: Body::NONE,
            x: SVector::zeros(),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings, 0.0),
        };
        let mut x = SVector::zeros();
        if let Some(p) = T::POSITION {
            // A rest state inside every domain (the piston's chamber needs z > 0).
            x[p] = 1.0;
        }
        scene.build(x);
        Ok(scene)
    }

    /// Builds the world afresh with the mechanical part of `x`.
    fn build(&mut self, x: SVector<f64, N>) {
        let mut world = World::new(self.settings.dt, self.settings.substeps, 0.0);
        let q = T::POSITION.map_or(0.0, |p| x[p]);
        let v = x[T::VELOCITY];
        let inertia = self.model.inertia();
        let mut audit = Audit::new(&self.settings, 0.0);
        audit.rounded("inertia", inertia);
        let spec = match T::DOF {
            Dof::Rotation => BodySpec {
                angle: q,
                angular_velocity: v,
                locks: (true, true, false),
                ..BodySpec::dynamic((0.0, 0.0), ROTOR_MASS, inertia)
            },
            Dof::Translation => BodySpec {
                velocity: (v, 0.0),
                locks: (false, true, true),
                ..BodySpec::dynamic(
                    (q, 0.0),
                    inertia,
                    inertia * PISTON_GYRATION * PISTON_GYRATION,
                )
            },
        };
        self.body = world.create_body(spec);
        self.world = world;
        self.x = x;
        self.audit = audit;
    }

    /// Box2D's `(position, velocity)` of the mechanical degree of freedom (the rotor's angle is
    /// not needed: no book state holds it).
    fn mechanical(&self) -> (f64, f64) {
        read(&self.world, self.body, T::DOF)
    }
}

fn read(world: &World, body: Body, kind: Dof) -> (f64, f64) {
    match kind {
        Dof::Rotation => (world.angle(body), world.angular_velocity(body)),
        Dof::Translation => (world.position(body).0, world.velocity(body).0),
    }
}

impl<T: CoSimulated<N, M>, const N: usize, const M: usize> Stepper for LockstepScene<T, N, M> {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(SVector::from_column_slice(x));
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let u = SVector::from_column_slice(u);
        let (world, body) = (&mut self.world, self.body);
        self.x = exchange(&self.model, &self.x, &u, self.settings.dt, |force| {
            match T::DOF {
                Dof::Rotation => world.apply_torque(body, force),
                Dof::Translation => world.apply_force(body, (force, 0.0)),
            }
            world.step();
            read(world, body, T::DOF)
        });
        self.clock.tick();
        self.audit.observe(&self.world);
        check_reached(&self.model, self.time(), &self.x)
    }

    fn state(&self, x: &mut [f64]) {
        x.copy_from_slice(self.x.as_slice());
        let (q, v) = self.mechanical();
        x[T::VELOCITY] = v;
        if let Some(p) = T::POSITION {
            x[p] = q;
        }
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        let p = self.world.position(self.body);
        Some(match T::DOF {
            Dof::Rotation => p.0.hypot(p.1),
            Dof::Translation => p.1.abs(),
        })
    }

    fn residual_unit(&self) -> &'static str {
        match T::DOF {
            Dof::Rotation => "rotor centre off the axis, m",
            Dof::Translation => "piston off its line, m",
        }
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

#[cfg(test)]
mod tests {
    use analytic::Params;
    use analytic::cosim::Lockstep;
    use analytic::systems::dc_motor::{DcMotor, DcMotorFan};
    use analytic::systems::pneumatic_cylinder::PneumaticCylinder;

    use super::*;

    /// `max_c max_t |scene − twin|_c / max_t |twin_c|` over `ticks`, under the input `u(t)`,
    /// and the largest constraint residual seen.
    fn apart<T: CoSimulated<N, M> + Clone, const N: usize, const M: usize>(
        x0: [f64; N],
        u: impl Fn(f64) -> [f64; M],
        dt: f64,
        substeps: usize,
        t_end: f64,
    ) -> (f64, f64) {
        let params = Params::defaults(&T::INFO);
        let model = T::new(&params, 0).unwrap();
        let s = EngineSettings {
            dt,
            substeps,
            ..Default::default()
        };
        let mut scene = LockstepScene::<T, N, M>::new(model.clone(), &s).unwrap();
        let mut twin = Lockstep::new(model, dt, substeps);
        scene.reset(0.0, &x0).unwrap();
        twin.reset(0.0, &x0).unwrap();
        let (mut a, mut b) = ([0.0; N], [0.0; N]);
        let (mut diff, mut scale, mut residual) = ([0.0f64; N], [0.0f64; N], 0.0f64);
        for k in 0..(t_end / dt).round() as usize {
            let input = u(k as f64 * dt);
            scene.step(&input).unwrap();
            twin.step(&input).unwrap();
            scene.state(&mut a);
            twin.state(&mut b);
            for c in 0..N {
                diff[c] = diff[c].max((a[c] - b[c]).abs());
                scale[c] = scale[c].max(b[c].abs());
            }
            residual = residual.max(scene.constraint_residual().unwrap());
        }
        let rel = (0..N).map(|c| diff[c] / scale[c]).fold(0.0, f64::max);
        (rel, residual)
    }

    /// A Box2D body with locked axes under a held force steps as semi-implicit Euler at the
    /// substep, in f32: the scene is the lockstep exchange to the f32 floor. Measured: see the
    /// printed values; the bound is 1e-5 relative (tens of f32 ulps after thousands of steps
    /// of accumulated rounding), and the locked axes hold exactly.
    #[test]
    fn box2d_scenes_are_the_lockstep_exchange_to_f32() {
        for (dt, n) in [(1.0 / 60.0, 4), (1.0 / 240.0, 1)] {
            let (d, r) = apart::<DcMotor, 2, 2>(
                [0.0, 0.0],
                |t| [100.0, if t < 0.5 { 0.0 } else { 20.0 }],
                dt,
                n,
                1.0,
            );
            eprintln!("dc-motor {dt} x {n}: {d:e}, residual {r:e}");
            assert!(d < 1e-5 && r == 0.0, "{d:e} {r:e}");
            let (d, r) = apart::<DcMotorFan, 2, 1>([0.0, 0.0], |_| [100.0], dt, n, 1.0);
            eprintln!("dc-motor-fan {dt} x {n}: {d:e}");
            assert!(d < 1e-5 && r == 0.0, "{d:e} {r:e}");
        }
        let (d, r) =
            apart::<PneumaticCylinder, 3, 1>([0.1, 0.0, 100000.0], |_| [0.0], 1.0 / 240.0, 1, 5.0);
        eprintln!("pneumatic-cylinder: {d:e}");
        assert!(d < 1e-5 && r == 0.0, "{d:e} {r:e}");
    }
}
