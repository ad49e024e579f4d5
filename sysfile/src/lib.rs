//! System files: a user's own state model in TOML, checked line by line, compiled, and run by
//! the harness as any built-in [`analytic::DynModel`] (issue 14).
//!
//! A file declares `[system]` (`id`, `title`, `states`, `units`, `inputs`, `default_state`),
//! `[params]` (name = default value), `[model]` (`f = ["expr", …]` one per state, optional
//! `energy`, `energy_scale`, `outputs`) and optionally `[lagrangian]` (`L`, `Q`): the
//! Lagrangian's equations of motion, derived by exact differentiation, are a third opinion on
//! the user's `f` ([`lagrangian`], [`agreement::compare_fields`]).
//!
//! ```
//! let src = r#"
//! [system]
//! id = "my-pendulum"
//! states = ["q", "qdot"]
//! units = ["rad", "rad/s"]
//! inputs = ["u"]
//! default_state = [0.5, 0.0]
//! [params]
//! m = 1.0
//! l = 1.0
//! g = 9.81
//! [model]
//! f = ["qdot", "(u - m*g*l*sin(q)) / (m*l^2)"]
//! [lagrangian]
//! L = "0.5*m*l^2*qdot^2 + m*g*l*cos(q)"
//! Q = ["u"]
//! "#;
//! use analytic::DynModel;
//! let file = sysfile::SystemFile::parse("my-pendulum.toml", src)?;
//! let model = file.build_default(0)?;
//! let mut dx = [0.0; 2];
//! model.f(0.0, &[0.5, 0.1], &[0.0], &mut dx);
//! assert_eq!(dx[0], 0.1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod agreement;
#[allow(missing_docs)]
pub mod dual;
pub mod error;
#[allow(missing_docs)]
pub mod expr;
pub mod file;
pub mod integrate;
pub mod lagrangian;
pub mod model;
pub mod tape;

pub use agreement::{FieldAgreement, FieldMismatch, compare_fields};
pub use error::{ErrorKind, FileError};
pub use file::SystemFile;
pub use model::FileModel;
