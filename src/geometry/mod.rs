//! Geometry of lifting surfaces: what the user describes ([`spec`]), its
//! spanwise discretisation in the body frame ([`planform`]) and its lattice
//! placed in the formation frame ([`lattice`]).
pub mod lattice;
pub mod planform;
pub mod spec;

/// A surface description that cannot be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GeometryError {
    #[error("surface `{surface}`: `{key}` {why}")]
    Invalid { surface: String, key: String, why: String },
}
