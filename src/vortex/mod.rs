//! Vortex elements: core models, Biot–Savart kernels and horseshoe sheets.
pub(crate) mod core;
pub(crate) mod kernel;
pub(crate) mod real;
pub(crate) mod rollup;
pub(crate) mod sheet;

pub use core::{Core, CoreKind, ON_LINE_TOLERANCE};
pub use kernel::{segment, semi_infinite};
pub use rollup::{MAX_DISTANCE, RollupSettings, SPREITER_SACKS};
