//! Why a scene could not be built (the type is shared with the Box2D scenes, see
//! [`analytic::engine`]).

pub use analytic::engine::SceneError;
