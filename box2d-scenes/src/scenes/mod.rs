//! One file per system of the chapter.

pub mod pendulum;
