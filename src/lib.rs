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
//!
//! The entry points are re-exported here: read a [`SceneFile`] (or a
//! [`Scene`]) from YAML, [`solve()`] it for every surface's and aircraft's
//! loads and drag ratio ([`Solution`]), and [`advise`] the trailers where
//! to fly ([`Advice`]), cycle after cycle with [`advise_from`] and its
//! [`WarmStart`]. Sweeps ([`sweep`]) and the paper's cases ([`paper`])
//! are built on them; [`solve::trimmed`] gives the [`solve::Formation`]
//! and its [`solve::Trimmed`] state, and [`solve::flow`] the flow field
//! about it, for callers that want more than a [`Solution`].
//!
//! A wing alone, out of ground effect, is its own reference, so its ratio
//! is one. Beside a second wing at the same height, abreast (a wing-tip
//! gap of one chord), each gains from the other's upwash:
//!
//! ```
//! use formation_drag::{Scene, solve};
//!
//! let alone = Scene::from_yaml("surfaces:\n  - {id: a, span: 10, root_chord: 1, panels: 20, alpha_deg: 5}\n")?;
//! let ratio = solve(&alone)?.surfaces[0].cd_ratio.unwrap();
//! assert!((ratio - 1.0).abs() < 1e-9);
//!
//! let abreast = Scene::from_yaml(
//!     "surfaces:\n  - {id: a, span: 10, root_chord: 1, panels: 20, alpha_deg: 5}\n  \
//!      - {id: b, span: 10, root_chord: 1, panels: 20, alpha_deg: 5, position: [0, 11, 0]}\n",
//! )?;
//! let pair = solve(&abreast)?;
//! assert!(pair.surfaces.iter().all(|s| s.cd_ratio.unwrap() < 0.95));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod advice;
mod error;
pub mod geometry;
pub mod paper;
pub mod scene;
mod scene_file;
pub mod solve;
pub mod sweep;
mod util;
pub mod vortex;

pub use advice::{
    Advice, AdviceError, AdviceSettings, AdviceStatus, Objective, ValidSettings, WarmStart, advise, advise_from,
};
pub use error::InvalidValue;
pub use geometry::{Planform, SectionSpec, Spacing, SurfaceSpec, Wake};
pub use scene::{NearField, Scene, SceneError, Trim, ValidScene};
pub use scene_file::SceneFile;
pub use solve::{Solution, SolveError, TrimRotation, solve};

/// What the crate's own tests and benches reach beyond the API: the raw
/// trim and the exact derivatives the advice's optimiser is built on.
/// Not a stable interface; hidden from the documentation.
#[doc(hidden)]
pub mod internals {
    pub use crate::solve::sensitivity::{ObjectiveGradient, Sensitivity, objective_gradient, sensitivities};
    pub use crate::solve::trim::trim;

    /// [`Formation`](crate::solve::Formation)'s influence matrix as placed,
    /// row-major, and where each surface's unknowns start in it.
    pub fn influence_at_rest(f: &crate::solve::Formation) -> Result<(Vec<f64>, Vec<usize>), crate::SolveError> {
        f.influence_at_rest()
    }
}
