//! The book's closed-form state models, the input signals that drive them, the fixed-step
//! integrators the harness owns and a converged reference.
//!
//! Each system of the seed chapter (a robotics textbook's chapter 1, "Modeling") is a
//! [`Model`]: the book's state, input, output and parameter names in the book's order, its
//! vector field `f`, its output `g` and, where the book gives one, its energy. Each file of
//! [`systems`] exports its [`ModelSpec`]; the one table of systems is `compare::registry`
//! (this crate cannot see it: it lists the flavours too); the command line and the comparator
//! see a model through [`DynModel`].
//!
//! ```
//! use analytic::Params;
//!
//! let spec = &analytic::systems::pendulum::SPEC;
//! let params = Params::resolve(spec.info, &[("m".into(), 2.0), ("l".into(), 1.5)])?;
//! let pendulum = spec.build(&params, 0)?;
//! let mut dx = [0.0; 2];
//! pendulum.f(0.0, &[1.0, 0.5], &[0.2], &mut dx);
//! assert_eq!(dx[0], 0.5); // q̇
//! # Ok::<(), analytic::ModelError>(())
//! ```

pub mod checks;
pub mod cosim;
pub mod engine;
pub mod erased;
pub mod error;
pub mod evaluate;
pub mod formulations;
pub mod info;
pub mod integrate;
pub mod maxplus;
pub mod model;
pub mod num;
pub mod params;
pub mod reference;
pub mod sample;
pub mod signal;
pub mod stepper;
pub mod systems;

pub use engine::{Build, Engine, EngineSettings, Flavour, Joints, SceneError};
pub use erased::{DynModel, Erased, ModelSpec};
pub use error::{ModelError, StepError};
pub use evaluate::{Evaluation, evaluate};
pub use info::{
    Domain, Kind, ModelInfo, PARAM_SPAN, ParamSpec, PlanarPath, SamplingBox, StateDomain, Var,
    VariantSpec,
};
pub use integrate::{FixedStep, Method};
pub use model::Model;
pub use num::Num;
pub use params::Params;
pub use reference::{Reference, Tolerance};
pub use signal::{Signal, SignalError};
pub use stepper::{AuditFlag, Clock, Stepper};
