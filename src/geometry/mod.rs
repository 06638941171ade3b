//! Geometry of lifting surfaces: what the user describes ([`SurfaceSpec`],
//! in `spec`), its spanwise discretisation in the body frame (`planform`)
//! and its lattice placed in the formation frame (`lattice`, with the
//! [`Wake`] its legs follow).
pub(crate) mod lattice;
pub(crate) mod plan_box;
pub(crate) mod planform;
pub(crate) mod spec;

pub use lattice::Wake;
pub use spec::{LENGTH_RANGE, MAX_POSITION, MAX_SYMMETRIC_DIHEDRAL_DEG, Planform, SectionSpec, Spacing, SurfaceSpec};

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
