//! Vortex elements: core models, Biot–Savart kernels and horseshoe sheets.
pub mod core;
pub mod kernel;
pub(crate) mod real;
pub mod rollup;
pub(crate) mod sheet;
