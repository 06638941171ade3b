//! formation_drag: induced drag of formations of wings in and out of ground
//! effect, by the horseshoe-vortex lifting-line model of the paper
//! *Induced-drag reduction of wing–wings and wings–ground configurations*.
//!
//! Frames and units: the **formation frame** has `x` downstream along the
//! free stream, `y` to starboard and `z` up. Lengths are in one consistent
//! unit of the caller's choosing (the paper's: the leader's root chord); the
//! free-stream speed is 1, so circulations are in length units and every
//! coefficient is dimensionless. Angles are in degrees at the API surface
//! and radians inside.
pub mod advice;
mod error;
pub mod geometry;
pub mod paper;
pub mod scene;
pub mod solve;
pub mod sweep;
mod util;
pub mod vortex;

pub use error::InvalidValue;
