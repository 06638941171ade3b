//! The optimiser's model of a formation where its aircraft are now: the
//! scene with the advice's core and trim, placed (its frame of influence
//! coefficients built), trimmed and solved, far field checked.
//!
//! Every advice starts there: the ratios it reports as "now", the first
//! iterate of a cold optimisation, the bounds around the trailers'
//! offsets. A live node computes the same state twice a cycle unless it is
//! handed on: once for the ratios it publishes, once more in the optimiser
//! beside the cycles, the placement of every aircraft and the trim from
//! scratch. [`ratios_from`](super::ratios_from) returns it, and
//! [`advise_placed`](super::advise_placed) starts from it instead of placing
//! the formation again: a copy shares the frame (the same positions), and
//! only the trim's state and the solution are copied.

use std::sync::Arc;

use super::settings::ValidSettings;
use super::{AdviceError, WarmStart, trim_near};
use crate::scene::{Scene, ValidScene};
use crate::solve::model::Formation;
use crate::solve::target::Target;
use crate::solve::trim::{TRIM_TOLERANCE, Trimmed, trim};
use crate::solve::{FarField, Solution, SolveError, solution, targets};

/// The advice's model of a scene: its core (`settings.core_radius` leader
/// chords) and its trim rotation.
pub(crate) fn advice_model(scene: &Scene, settings: &ValidSettings) -> Scene {
    let lead_chord = scene.main_surface(scene.leader_id()).map_or(1.0, |s| s.root_chord);
    Scene {
        core_radius: settings.core_radius * lead_chord,
        trim_rotation: settings.trim_rotation,
        ..scene.clone()
    }
}

/// A formation where its aircraft are now, in the optimiser's model: the
/// cored scene, its formation, the trim there and its solution (see the
/// module head). Shared between threads: a cycle's is handed to the
/// optimiser beside it.
pub struct Placed {
    pub(super) cored: Arc<ValidScene>,
    pub(super) base: Formation,
    pub(super) targets: Vec<Target>,
    pub(super) trailers: Vec<usize>,
    pub(super) pivots: Vec<[f64; 3]>,
    /// The trailers' offsets now, `[Δy₀, Δz₀, Δy₁, …]`, lengths.
    pub(super) x0: Vec<f64>,
    /// The number of horseshoes.
    pub(super) unknowns: usize,
    pub(super) now_trim: Trimmed,
    pub(super) now: Solution,
}

impl std::fmt::Debug for Placed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Placed")
            .field("aircraft", &self.base.aircraft_ids)
            .field("x0", &self.x0)
            .field("delta", &self.now_trim.delta)
            .finish_non_exhaustive()
    }
}

impl Placed {
    /// `scene` in the model of `settings`, trimmed from `warm` when it fits
    /// (the same aircraft and horseshoes, [`Placed::fitting`]).
    pub(super) fn new(scene: &Scene, settings: &ValidSettings, warm: Option<&WarmStart>) -> Result<Self, AdviceError> {
        let cored = advice_model(scene, settings).validated().map_err(SolveError::from)?;
        let base = Formation::new(&cored);
        let targets = targets(&cored, &base);
        let trailers: Vec<usize> = (0..base.aircraft_count()).filter(|&a| a != base.leader).collect();
        let pivots: Vec<[f64; 3]> = (0..base.aircraft_count()).map(|a| base.pivot(a)).collect();
        let leader_at = pivots[base.leader];
        let x0: Vec<f64> = trailers
            .iter()
            .flat_map(|&a| [pivots[a][1] - leader_at[1], pivots[a][2] - leader_at[2]])
            .collect();
        let unknowns = base.bodies.iter().map(|b| b.len()).sum();
        let warm = warm.filter(|w| w.fits(&base.aircraft_ids, unknowns, x0.len()));
        let now_trim = match warm {
            Some(w) => trim_near(&base, &targets, &x0, Some(w.near()), TRIM_TOLERANCE)?,
            None => trim(&base, &targets)?,
        };
        let now = solution(&cored, &base, &now_trim, FarField::Checked)?;
        Ok(Placed {
            cored: Arc::new(cored),
            base,
            targets,
            trailers,
            pivots,
            x0,
            unknowns,
            now_trim,
            now,
        })
    }

    /// `warm` when it was made for this formation's aircraft, horseshoes
    /// and trailers' offsets (the trim here started from it).
    pub(super) fn fitting<'w>(&self, warm: Option<&'w WarmStart>) -> Option<&'w WarmStart> {
        warm.filter(|w| w.fits(&self.base.aircraft_ids, self.unknowns, self.x0.len()))
    }

    /// This state for an advice in the model of `settings`: a copy when it
    /// is that model (its frame shared), else the scene placed again in it,
    /// trimmed from `warm`.
    pub(super) fn for_settings(&self, settings: &ValidSettings, warm: Option<&WarmStart>) -> Result<Self, AdviceError> {
        if advice_model(&self.cored, settings) != **self.cored {
            return Placed::new(&self.cored, settings, warm);
        }
        Ok(Placed {
            cored: self.cored.clone(),
            base: self.base.shared_copy(),
            targets: self.targets.clone(),
            trailers: self.trailers.clone(),
            pivots: self.pivots.clone(),
            x0: self.x0.clone(),
            unknowns: self.unknowns,
            now_trim: self.now_trim.clone(),
            now: self.now.clone(),
        })
    }

    /// Every aircraft's trimmed drag ratio where it is, far field checked.
    pub fn solution(&self) -> &Solution {
        &self.now
    }
}
