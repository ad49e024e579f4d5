//! What every engine's scenes share: the engine settings a scenario can vary, the flavours a
//! system's second formulation comes in, and why a scene could not be built.
//!
//! These types live here, beside the [`Stepper`] interface, so that the Rapier
//! scenes and the Box2D scenes use one flavour type without either crate knowing the other.
//! Each engine crate turns [`EngineSettings`] into its own parameters (Rapier's
//! `IntegrationParameters`, Box2D's step and joint tuning) and ignores what it has no use for.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::{Params, Stepper};

/// Which engine (or independent formulation) stands behind a flavour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Engine {
    /// Rapier 2D (rapier2d-f64).
    Rapier,
    /// Box2D v3 in double precision (boxdd-sys, vendored C source).
    Box2d,
    /// An independent formulation the workspace writes itself (Kirchhoff equations, a token
    /// simulation, a co-simulation).
    Formulation,
}

impl Engine {
    /// Kebab-case name, as in `xval list`.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Rapier => "rapier",
            Engine::Box2d => "box2d",
            Engine::Formulation => "formulation",
        }
    }
}

/// How a scene's joints are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Joints {
    /// Impulse joints between free bodies: maximal coordinates, constraints solved each substep
    /// (soft, with drift).
    Impulse,
    /// Multibody joints: reduced coordinates, the constraint holds exactly by construction.
    Multibody,
}

impl Joints {
    /// Both kinds, impulse first.
    pub const ALL: [Joints; 2] = [Joints::Impulse, Joints::Multibody];

    /// Kebab-case name, as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Joints::Impulse => "impulse",
            Joints::Multibody => "multibody",
        }
    }

    /// Parses a kebab-case name.
    pub fn parse(name: &str) -> Option<Joints> {
        Joints::ALL.into_iter().find(|j| j.name() == name)
    }
}

/// The smallest step a scene accepts. Below ~1.5e-154 s, `1/dt²` overflows an f64, and Rapier's
/// impulse solver then loses the bodies' velocities: one step of the impulse pendulum at
/// dt = 1e-170 s is off by 1.99 rad/s, at 1e-160 s by 2.2e-16 (`xval local pendulum --dt
/// 1e-170 --flavour impulse`).
pub const MIN_DT: f64 = 1e-150;

/// The engine settings a scenario can set; the rest stay at each engine's defaults.
///
/// The defaults are Rapier's own (`IntegrationParameters::default()`; rapier-scenes checks
/// they still are). Box2D reads `dt`, `substeps` and the joint tuning; Rapier reads all but the
/// joint tuning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EngineSettings {
    /// Length of one engine step, s (`IntegrationParameters::dt`).
    pub dt: f64,
    /// Substeps per step (`num_solver_iterations`): each step is that many substeps of
    /// semi-implicit Euler of length `dt / substeps`.
    pub substeps: usize,
    /// `num_internal_stabilization_iterations`: position-correction passes per substep.
    pub stabilization_iterations: usize,
    /// `num_internal_pgs_iterations`: velocity-solver passes per substep.
    pub pgs_iterations: usize,
    /// Box2D joint stiffness, Hz (`b2JointDef::constraintHertz`); `None` is Box2D's default,
    /// 60 Hz. Box2D clamps it to `0.25/h` (h = dt/substeps), and 0 switches the joint solve
    /// *off*: the Box2D scenes clamp a value above `0.25/h`, refuse 0, and flag both.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_hertz: Option<f64>,
    /// Box2D joint damping ratio (`b2JointDef::constraintDampingRatio`); `None` is Box2D's
    /// default, 2.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_damping_ratio: Option<f64>,
}

impl Default for EngineSettings {
    /// Rapier's own defaults: what a user gets out of the box.
    fn default() -> Self {
        EngineSettings {
            dt: 1.0 / 60.0,
            substeps: 4,
            stabilization_iterations: 1,
            pgs_iterations: 1,
            joint_hertz: None,
            joint_damping_ratio: None,
        }
    }
}

impl EngineSettings {
    /// The defaults with another `dt`.
    pub fn with_dt(dt: f64) -> Self {
        EngineSettings {
            dt,
            ..Default::default()
        }
    }

    /// Refuses a non-positive, non-finite or vanishing `dt` ([`MIN_DT`]), zero substeps and
    /// joint tuning that is negative or not finite.
    pub fn validate(&self) -> Result<(), SceneError> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(SceneError::Setting {
                field: "dt",
                value: crate::Num(self.dt).to_string(),
                allowed: "must be a finite number > 0 (s)",
            });
        }
        if self.dt < MIN_DT {
            return Err(SceneError::Setting {
                field: "dt",
                value: crate::Num(self.dt).to_string(),
                allowed: "must be at least 1e-150 s (below ~1e-154 s Rapier's 1/dt² overflows)",
            });
        }
        if self.substeps == 0 {
            return Err(SceneError::Setting {
                field: "substeps",
                value: "0".to_string(),
                allowed: "must be >= 1",
            });
        }
        if self.pgs_iterations == 0 {
            return Err(SceneError::Setting {
                field: "pgs_iterations",
                value: "0".to_string(),
                allowed: "must be >= 1",
            });
        }
        for (field, value) in [
            ("joint_hertz", self.joint_hertz),
            ("joint_damping_ratio", self.joint_damping_ratio),
        ] {
            if let Some(v) = value
                && !(v.is_finite() && v >= 0.0)
            {
                return Err(SceneError::Setting {
                    field,
                    value: crate::Num(v).to_string(),
                    allowed: "must be a finite number >= 0",
                });
            }
        }
        Ok(())
    }

    /// The settings as Rust a user can paste into their own (Rapier) program.
    pub fn as_rust(&self) -> String {
        format!(
            "IntegrationParameters {{\n    dt: {:?},\n    num_solver_iterations: {},\n    \
             num_internal_stabilization_iterations: {},\n    num_internal_pgs_iterations: {},\n    \
             ..Default::default()\n}}",
            self.dt, self.substeps, self.stabilization_iterations, self.pgs_iterations
        )
    }
}

/// Builds a second formulation from a model's parameters and the engine settings.
pub type Build = fn(&Params, &EngineSettings) -> Result<Box<dyn Stepper>, SceneError>;

/// One way of building a system's second formulation.
#[derive(Clone, Copy)]
pub struct Flavour {
    /// Kebab-case name (`impulse`, `multibody`, `motor-spring`, `box2d`).
    pub name: &'static str,
    /// What differs in this flavour, in one line.
    pub doc: &'static str,
    /// Joint kind, for `--joints`.
    pub joints: Option<Joints>,
    /// The engine (or independent formulation) behind it, for `xval list`.
    pub engine: Engine,
    /// Builds the formulation.
    pub build: Build,
}

/// Why a scene could not be built from the given parameters and settings.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SceneError {
    /// An engine setting out of range.
    #[error("{field} = {value}: {allowed}")]
    Setting {
        /// The setting's name (`dt`, `substeps`).
        field: &'static str,
        /// Its value, as given.
        value: String,
        /// What is allowed, in words.
        allowed: &'static str,
    },
    /// The system has no flavour with this name.
    #[error("unknown flavour '{name}' for {system} (flavours: {allowed})")]
    UnknownFlavour {
        /// The system's id.
        system: String,
        /// The name as given.
        name: String,
        /// The system's flavour names, comma-separated.
        allowed: String,
    },
    /// A model refused its parameters or state.
    #[error(transparent)]
    Model(#[from] crate::ModelError),
}

/// An angle that keeps counting past ±π: engines report a body's rotation in (−π, π].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnwrappedAngle(f64);

impl UnwrappedAngle {
    /// Starts at `angle` (any real number).
    pub fn new(angle: f64) -> Self {
        UnwrappedAngle(angle)
    }

    /// Follows the wrapped reading `wrapped` by the shortest way (the body turns less than π
    /// per step; Rapier's and Box2D's own caps are π/4 unless fast rotation is allowed).
    pub fn follow(&mut self, wrapped: f64) {
        let delta = (wrapped - self.0 + PI).rem_euclid(TAU) - PI;
        self.0 += delta;
    }

    /// The unwrapped angle.
    pub fn get(self) -> f64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_tuning_out_of_range_is_refused_naming_the_field() {
        let s = EngineSettings::default();
        assert!(s.validate().is_ok());
        for (bad, field) in [
            (
                EngineSettings {
                    joint_hertz: Some(-1.0),
                    ..s
                },
                "joint_hertz = -1",
            ),
            (
                EngineSettings {
                    joint_damping_ratio: Some(f64::NAN),
                    ..s
                },
                "joint_damping_ratio = ",
            ),
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.starts_with(field), "{e}");
        }
    }

    #[test]
    fn unwrapped_angle_counts_turns() {
        let mut a = UnwrappedAngle::new(3.0);
        a.follow(-3.0); // crossed +π
        assert!((a.get() - (TAU - 3.0)).abs() < 1e-15);
        a.follow(3.0); // back
        assert!((a.get() - 3.0).abs() < 1e-15);
        let mut b = UnwrappedAngle::new(10.0);
        b.follow((10.1f64 + PI).rem_euclid(TAU) - PI);
        assert!((b.get() - 10.1).abs() < 1e-12);
    }
}
