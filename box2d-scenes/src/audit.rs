//! The Box2D audit: known Box2D v3 traps, recognised while a scene steps.
//!
//! A scene creates an [`Audit`] with its settings and the model's gravity, takes its joint
//! tuning through [`Audit::joint_tuning`] (which also decides the hertz-0 and clamp flags),
//! declares what only it knows ([`Audit::rounded`], [`Audit::inertia_ratio`]), calls
//! [`Audit::observe`] after every step and returns [`Audit::flags`] from its `Stepper::audit`.
//! Each flag says what was seen, with numbers, and the fix.

use analytic::{AuditFlag, EngineSettings, Num};

use crate::world::{DEFAULT_JOINT_DAMPING_RATIO, DEFAULT_JOINT_HERTZ, MAX_ROTATION, World};

/// Smallest point-mass inertia ratio `J / (m·ℓ²)` the audit accepts. Measured with the Box2D
/// pendulum at 1/240 × 4 over 20 s (`inertia_ladder` in the pendulum scene's tests): ratios
/// 1e-4 and 1e-5 drift 2.28e-4 and 2.22e-4 of mgℓ; 1e-6 drifts 3.8e-4; 1e-8 drifts 0.12 (the
/// joint's `f32` effective-mass matrix is ill-conditioned).
pub const MIN_INERTIA_RATIO: f64 = 1e-5;

/// What a scene saw of Box2D, step after step.
#[derive(Debug, Clone, Default)]
pub struct Audit {
    dt: f64,
    substeps: usize,
    /// The model's g, m/s².
    g: f64,
    /// The world's gravity was seen to differ from the model's (y component, m/s²).
    gravity_seen: Option<f64>,
    /// Sleep was enabled in the world or a body.
    sleep_enabled: bool,
    /// A body fell asleep.
    slept: bool,
    /// Largest |ω|·dt of a body that is *not* allowed fast rotation.
    max_capped_rotation: f64,
    /// Hertz asked for, when 0 (the joint solve would be off).
    hertz_zero: bool,
    /// Hertz asked for above Box2D's clamp 0.25/h, with the clamp.
    hertz_clamped: Option<(f64, f64)>,
    /// The joints were left at Box2D's default softness.
    default_softness: bool,
    /// Largest relative `f32` rounding of a parameter, with its name.
    rounding: Option<(&'static str, f64, f64)>,
    /// Smallest `J / (m·ℓ²)` of a point mass on a joint.
    inertia_ratio: Option<f64>,
    /// The scene has joints.
    joints: bool,
}

impl Audit {
    /// An audit for a scene stepping with `settings` under the model's gravity `g`.
    pub fn new(settings: &EngineSettings, g: f64) -> Self {
        let mut audit = Audit {
            dt: settings.dt,
            substeps: settings.substeps,
            g,
            ..Default::default()
        };
        audit.rounded("dt", settings.dt);
        audit
    }

    /// The joint tuning (Hz, damping ratio) to build joints with: the settings' or Box2D's
    /// default. Hertz 0 would switch the joint solve off (Box2D's `b2MakeSoft` returns a zero
    /// softness), so it is taken as the stiffest Box2D allows, `0.25/h`, and flagged; above
    /// `0.25/h` Box2D clamps it, which is flagged too.
    pub fn joint_tuning(&mut self, settings: &EngineSettings) -> (f64, f64) {
        self.joints = true;
        let stiffest = 0.25 * settings.substeps as f64 / settings.dt;
        let zeta = settings
            .joint_damping_ratio
            .unwrap_or(DEFAULT_JOINT_DAMPING_RATIO);
        let hz = match settings.joint_hertz {
            None => {
                self.default_softness = true;
                DEFAULT_JOINT_HERTZ
            }
            Some(0.0) => {
                self.hertz_zero = true;
                stiffest
            }
            Some(hz) => {
                if hz > stiffest * (1.0 + 1e-6) {
                    self.hertz_clamped = Some((hz, stiffest));
                }
                hz
            }
        };
        (hz, zeta)
    }

    /// Declares a parameter Box2D stores as `f32` (mass, inertia, a length in a joint frame).
    pub fn rounded(&mut self, name: &'static str, value: f64) {
        if value == 0.0 || !value.is_finite() {
            return;
        }
        let rel = ((f64::from(value as f32) - value) / value).abs();
        if self.rounding.is_none_or(|(_, _, r)| rel > r) {
            self.rounding = Some((name, value, rel));
        }
    }

    /// Declares a point mass on a joint with inertia `J` standing in for zero, as `J / (m·ℓ²)`.
    pub fn inertia_ratio(&mut self, ratio: f64) {
        self.inertia_ratio = Some(self.inertia_ratio.map_or(ratio, |r| r.min(ratio)));
    }

    /// Looks at the world and its dynamic bodies after a step.
    pub fn observe(&mut self, world: &World) {
        let (gx, gy) = world.gravity();
        if gx != 0.0 || (gy + self.g).abs() > 1e-6 * self.g.abs().max(1.0) {
            self.gravity_seen = Some(gy);
        }
        self.sleep_enabled |= world.sleep_enabled();
        for &(body, fast) in world.dynamic_bodies() {
            let (may_sleep, asleep) = world.sleep_state(body);
            self.sleep_enabled |= may_sleep;
            self.slept |= asleep;
            if !fast {
                let rotation = world.angular_velocity(body).abs() * self.dt;
                self.max_capped_rotation = self.max_capped_rotation.max(rotation);
            }
        }
    }

    /// The traps seen so far.
    pub fn flags(&self) -> Vec<AuditFlag> {
        let mut flags = Vec::new();
        if self.sleep_enabled || self.slept {
            flags.push(AuditFlag {
                code: "box2d-sleep",
                saw: format!(
                    "sleep enabled in the world or a body{} (Box2D's default is on in both)",
                    if self.slept {
                        ", and a body fell asleep"
                    } else {
                        ""
                    }
                ),
                fix: "b2WorldDef::enableSleep = false and b2BodyDef::enableSleep = false",
            });
        }
        if let Some(gy) = self.gravity_seen {
            flags.push(AuditFlag {
                code: "box2d-gravity",
                saw: format!(
                    "world gravity (0, {}) m/s² against the model's g = {} (Box2D's default is \
                     (0, −10))",
                    Num(gy),
                    Num(self.g)
                ),
                fix: "b2WorldDef::gravity = (0, −g) from the model's parameters",
            });
        }
        if self.hertz_zero {
            flags.push(AuditFlag {
                code: "box2d-hertz-zero",
                saw: format!(
                    "joint_hertz = 0 asked for: Box2D would switch the joint solve off; the \
                     stiffest allowed, 0.25/h = {} Hz, was used instead",
                    Num(0.25 * self.substeps as f64 / self.dt)
                ),
                fix: "give joint_hertz > 0 (at most 0.25·substeps/dt)",
            });
        }
        if let Some((asked, clamp)) = self.hertz_clamped {
            flags.push(AuditFlag {
                code: "box2d-hertz-clamped",
                saw: format!(
                    "joint_hertz = {} Hz is above Box2D's clamp 0.25/h = {} Hz: the joints run \
                     at the clamp",
                    Num(asked),
                    Num(clamp)
                ),
                fix: "more substeps (the clamp grows as substeps/dt), or joint_hertz at the clamp",
            });
        }
        if self.joints && self.default_softness {
            flags.push(AuditFlag {
                code: "box2d-soft-joints",
                saw: format!(
                    "joints left at Box2D's default softness, {} Hz and damping ratio {}: the \
                     constraint is a stiff spring, and it drifts",
                    Num(DEFAULT_JOINT_HERTZ),
                    Num(DEFAULT_JOINT_DAMPING_RATIO)
                ),
                fix: "joint_hertz up to 0.25·substeps/dt in the engine settings",
            });
        }
        if self.max_capped_rotation >= MAX_ROTATION * (1.0 - 1e-6) {
            flags.push(AuditFlag {
                code: "box2d-angular-cap",
                saw: format!(
                    "a body without fast rotation turned {} rad in one step: Box2D caps it at \
                     0.25π",
                    Num(self.max_capped_rotation)
                ),
                fix: "b2BodyDef::allowFastRotation = true",
            });
        }
        if let Some((name, value, rel)) = self.rounding
            && rel > 0.0
        {
            flags.push(AuditFlag {
                code: "box2d-f32",
                saw: format!(
                    "Box2D keeps {name} = {} as the f32 {} (relative {}); velocities, masses, \
                     forces and dt are f32 even in double precision",
                    Num(value),
                    Num(f64::from(value as f32)),
                    Num(rel)
                ),
                fix: "compare with a floor of a few f32 ulps per substep; choose f32-exact \
                      values (dt = 2⁻ᵏ s) where it matters",
            });
        }
        if let Some(r) = self.inertia_ratio
            && r < MIN_INERTIA_RATIO
        {
            flags.push(AuditFlag {
                code: "box2d-inertia",
                saw: format!(
                    "a point mass on a joint has J/(mℓ²) = {}, below {} (1e-8 blows up: the \
                     joint's f32 effective mass is ill-conditioned)",
                    Num(r),
                    Num(MIN_INERTIA_RATIO)
                ),
                fix: "give the point mass J ≥ 1e-5·mℓ²",
            });
        }
        flags
    }
}

#[cfg(test)]
mod tests {
    use analytic::systems::pendulum::Pendulum;
    use analytic::{Params, Stepper};

    use super::*;
    use crate::scenes::integrator::IntegratorScene;
    use crate::scenes::pendulum::PendulumScene;
    use crate::world::{BodySpec, DEFAULT_GRAVITY};

    fn settings() -> EngineSettings {
        EngineSettings {
            dt: 1.0 / 240.0,
            substeps: 4,
            ..Default::default()
        }
    }

    fn pendulum(s: &EngineSettings) -> PendulumScene {
        let p = Params::defaults(&<Pendulum as analytic::Model<2, 1>>::INFO);
        let mut scene = PendulumScene::new(&p, s).unwrap();
        scene.reset(0.0, &[0.5, 0.0]).unwrap();
        scene
    }

    fn codes(scene: &dyn Stepper) -> Vec<&'static str> {
        scene.audit().iter().map(|f| f.code).collect()
    }

    /// A compared scene as built raises only the flags of what it cannot change: soft joints
    /// and f32 parameters.
    #[test]
    fn a_scene_as_built_shows_only_soft_joints_and_f32() {
        let mut scene = pendulum(&settings());
        scene.step(&[0.0]).unwrap();
        assert_eq!(codes(&scene), ["box2d-soft-joints", "box2d-f32"]);
    }

    #[test]
    fn sleep_left_on_is_flagged() {
        let mut scene = pendulum(&settings());
        scene.world_mut().enable_sleep(true);
        scene.step(&[0.0]).unwrap();
        assert!(codes(&scene).contains(&"box2d-sleep"));
        let mut scene = pendulum(&settings());
        let bob = scene.bob();
        scene.world_mut().enable_body_sleep(bob, true);
        scene.step(&[0.0]).unwrap();
        assert!(codes(&scene).contains(&"box2d-sleep"));
    }

    #[test]
    fn default_gravity_is_flagged() {
        let mut scene = pendulum(&settings());
        scene.world_mut().set_gravity((0.0, -DEFAULT_GRAVITY));
        scene.step(&[0.0]).unwrap();
        let flags = scene.audit();
        let g = flags.iter().find(|f| f.code == "box2d-gravity").unwrap();
        assert!(g.saw.contains("(0, -10)"), "{}", g.saw);
    }

    #[test]
    fn hertz_zero_and_hertz_above_the_clamp_are_flagged() {
        let zero = pendulum(&EngineSettings {
            joint_hertz: Some(0.0),
            ..settings()
        });
        assert!(codes(&zero).contains(&"box2d-hertz-zero"));
        assert!(!codes(&zero).contains(&"box2d-soft-joints"));
        let high = pendulum(&EngineSettings {
            joint_hertz: Some(1000.0),
            ..settings()
        });
        assert!(codes(&high).contains(&"box2d-hertz-clamped"));
        let at = pendulum(&EngineSettings {
            joint_hertz: Some(240.0),
            ..settings()
        });
        assert!(!codes(&at).iter().any(|c| c.starts_with("box2d-hertz")));
    }

    /// Box2D caps |ω| at 0.25π/dt for a body without fast rotation (47.1 rad/s at 60 Hz): the
    /// audit flags it, and Box2D's cap is what the audit says.
    #[test]
    fn the_angular_speed_cap_is_flagged() {
        let s = EngineSettings::default();
        let mut world = World::new(s.dt, s.substeps, 0.0);
        let spinning = |fast| BodySpec {
            angular_velocity: 60.0,
            fast_rotation: fast,
            locks: (true, true, false),
            ..BodySpec::dynamic((0.0, 0.0), 1.0, 1.0)
        };
        let capped = world.create_body(spinning(false));
        let free = world.create_body(spinning(true));
        world.step();
        let cap = MAX_ROTATION / s.dt;
        assert!((world.angular_velocity(capped) - cap).abs() < 1e-4 * cap);
        assert!((world.angular_velocity(free) - 60.0).abs() < 1e-4);
        let mut audit = Audit::new(&s, 0.0);
        audit.observe(&world);
        assert!(audit.flags().iter().any(|f| f.code == "box2d-angular-cap"));
    }

    /// dt = 1/256 s and u = 0.5 m/s are f32-exact: no flag; u = 0.1 m/s is not.
    #[test]
    fn f32_rounding_is_flagged_only_when_a_value_rounds() {
        let s = EngineSettings {
            dt: 1.0 / 256.0,
            substeps: 4,
            ..Default::default()
        };
        let mut exact = IntegratorScene::new(&s).unwrap();
        exact.step(&[0.5]).unwrap();
        assert!(!codes(&exact).contains(&"box2d-f32"), "{:?}", exact.audit());
        let mut rounded = IntegratorScene::new(&s).unwrap();
        rounded.step(&[0.1]).unwrap();
        assert!(codes(&rounded).contains(&"box2d-f32"));
    }

    #[test]
    fn a_point_mass_below_the_inertia_floor_is_flagged() {
        let p = Params::defaults(&<Pendulum as analytic::Model<2, 1>>::INFO);
        let low = PendulumScene::with_inertia(&p, &settings(), 1e-7).unwrap();
        assert!(codes(&low).contains(&"box2d-inertia"));
        let ok = PendulumScene::with_inertia(&p, &settings(), MIN_INERTIA_RATIO).unwrap();
        assert!(!codes(&ok).contains(&"box2d-inertia"));
    }
}
