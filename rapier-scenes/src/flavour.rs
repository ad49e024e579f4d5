//! What a scene module exports: its flavours (the type is shared with the Box2D scenes, see
//! [`analytic::engine`]).

pub use analytic::engine::{Build, Flavour};
