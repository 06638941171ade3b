//! What a trim rotation turns: the lattice, or its normals only. A choice
//! of the solve, which the scene and the advice's settings both name.

use serde::{Deserialize, Serialize};

/// How a trim rotation acts on a surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimRotation {
    /// The lattice turns about the aircraft's pivot: bound vortices,
    /// control points and legs move with the pitch (the paper's trim).
    #[default]
    Geometry,
    /// The lattice stays at its incidence and only the control-point
    /// normals turn, as AVL applies an incidence change (`AINC`): the
    /// boundary condition pitches, the geometry does not. With the geometry
    /// fixed, every influence coefficient is computed once per placement
    /// and the trim is a Newton iteration on values already known; the
    /// model differs from [`TrimRotation::Geometry`] by the lattice's
    /// displacement under the trim angle (a few tenths of a degree), well
    /// below the mesh error (docs/model.md, "Trim").
    Normals,
}
