//! The sweet spots a recommendation is published with: for each trailer
//! whose recommendation has settled (its optimum converged inside the
//! allowed region), the ellipses of the local quadratic model around it
//! that keep 90 % and 50 % of its saving
//! ([`formation_drag::advice::sweet_spots`], [`Check::Ellipse`]).
//!
//! Nine trimmed solves a trailer, so they are not recomputed every cycle:
//! a trailer's spot is carried from the last recommendation while its
//! recommended offset has moved less than [`CARRY`] leader spans from the
//! one the spot was computed at, and recomputed for every settled trailer
//! when one of them has moved further or has none.

use formation_drag::advice::{Advice, AdviceStatus, Check, SweetSpot, ValidSettings, sweet_spots};
use formation_drag::scene::Scene;

/// The shares of the saving whose regions are published.
pub const KEEP: [f64; 2] = [0.9, 0.5];

/// How far a recommended offset may move, leader spans, before its sweet
/// spot is recomputed: a tenth of the 10 %-of-span position error that
/// halves the benefit (Binetti et al., JGCD 26(1), 2003), where the
/// ellipses change by a few per cent.
pub const CARRY: f64 = 0.01;

/// How far a recommended (Δy, Δz) moved from `from` to `to`, the scene's
/// unit.
pub fn moved(from: [f64; 2], to: [f64; 2]) -> f64 {
    (to[0] - from[0]).hypot(to[1] - from[1])
}

/// A spot, with the recommended (Δy, Δz) it was computed at (the scene's
/// unit).
#[derive(Clone, Debug, PartialEq)]
pub struct Spot {
    /// The recommended (Δy, Δz) the spot was computed at: starboard and up from
    /// the leader, in the leader's flight-path frame, m (the scene's unit).
    pub at: [f64; 2],
    /// The trailer's regions that keep each share in [`KEEP`] of its saving.
    pub spot: SweetSpot,
}

/// The sweet spots of `advice` (for `scene` under `settings`): carried
/// from `last` (the last recommendation's) where they still hold, else
/// computed. A failed solve leaves
/// the spots out (logged): they are advice about advice, and the ratios and
/// offsets are published regardless.
pub fn spots(scene: &Scene, settings: &ValidSettings, advice: &Advice, last: &[Spot]) -> Vec<Spot> {
    let span = scene.main_surface(scene.leader_id()).map_or(1.0, |s| s.span);
    let settled: Vec<_> = (advice.trailers.iter())
        .filter(|t| t.status == AdviceStatus::Converged)
        .collect();
    let carried: Vec<Spot> = settled
        .iter()
        .filter_map(|t| {
            let old = last.iter().find(|s| s.spot.id == t.id)?;
            (moved(old.at, t.recommended) < CARRY * span).then(|| old.clone())
        })
        .collect();
    if carried.len() == settled.len() {
        return carried;
    }
    match sweet_spots(scene, settings, advice, &KEEP, Check::Ellipse) {
        Ok(all) => all
            .into_iter()
            .filter_map(|spot| {
                let t = settled.iter().find(|t| t.id == spot.id)?;
                Some(Spot {
                    at: t.recommended,
                    spot,
                })
            })
            .collect(),
        Err(e) => {
            tracing::debug!("the sweet spots could not be computed: {e}");
            Vec::new()
        }
    }
}
