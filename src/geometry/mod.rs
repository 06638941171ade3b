//! Geometry of lifting surfaces: what the user describes ([`spec`]), its
//! spanwise discretisation in the body frame (`planform`) and its lattice
//! placed in the formation frame ([`lattice`]).
pub mod lattice;
pub(crate) mod plan_box;
pub(crate) mod planform;
pub mod spec;

use crate::InvalidValue;

/// A surface description that cannot be built.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum GeometryError {
    /// A value of surface `surface` is not allowed.
    #[error("surface `{surface}`: {value}")]
    Invalid {
        /// The surface's id.
        surface: String,
        /// The value at fault.
        value: InvalidValue,
    },
}
