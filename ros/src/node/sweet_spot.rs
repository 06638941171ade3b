//! The sweet spots a recommendation is published with: for each trailer
//! whose recommendation has settled (its optimum converged inside the
//! allowed region), the ellipses of the local quadratic model around it
//! that keep 90 % and 50 % of its saving
//! ([`formation_drag::advice::sweet_spots`], [`Check::Ellipse`]).
//!
//! Nine trimmed solves a trailer, so they are not recomputed every cycle:
//! a trailer's spot is carried from the last recommendation while its
//! recommended offset has moved less than [`CARRY`] leader spans from the
//! one the spot was computed at, and computed only for the settled
//! trailers that have moved further or have none (at 20 aircraft, every
//! settled trailer's nine solves each time one more settled held the
//! optimiser's next step for a second).

use formation_drag::advice::{Advice, AdviceStatus, Check, SweetSpot, TrailerAdvice, ValidSettings, sweet_spots};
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
/// computed, in `advice`'s order. A failed solve leaves the spots it was
/// to compute out (logged): they are advice about advice, and the ratios
/// and offsets are published regardless.
pub fn spots(scene: &Scene, settings: &ValidSettings, advice: &Advice, last: &[Spot]) -> Vec<Spot> {
    let span = scene.main_surface(scene.leader_id()).map_or(1.0, |s| s.span);
    let settled = (advice.trailers.iter()).filter(|t| t.status == AdviceStatus::Converged);
    let carried = |t: &TrailerAdvice| {
        let old = last.iter().find(|s| s.spot.id == t.id)?;
        (moved(old.at, t.recommended) < CARRY * span).then(|| old.clone())
    };
    // Each settled trailer's spot, carried, or (`Err`: its id and offset)
    // to compute.
    let wanted: Vec<Result<Spot, (&str, [f64; 2])>> = settled
        .map(|t| carried(t).ok_or((t.id.as_str(), t.recommended)))
        .collect();
    let due: Vec<&str> = wanted
        .iter()
        .filter_map(|w| w.as_ref().err().map(|(id, _)| *id))
        .collect();
    let fresh = match due.is_empty() {
        true => Vec::new(),
        false => sweet_spots(scene, settings, advice, Some(&due), &KEEP, Check::Ellipse).unwrap_or_else(|e| {
            tracing::debug!("the sweet spots could not be computed: {e}");
            Vec::new()
        }),
    };
    (wanted.into_iter())
        .filter_map(|w| match w {
            Ok(spot) => Some(spot),
            Err((id, at)) => {
                let spot = fresh.iter().find(|s| s.id == id)?.clone();
                Some(Spot { at, spot })
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::config::NodeConfig;
    use formation_drag::advice::advise;

    /// A leader and two trailers near their optimum, advised to convergence.
    fn converged_v() -> (Scene, ValidSettings, Advice) {
        let c = NodeConfig::default();
        let scene = c.scene(
            &[
                ("lead", [0.0; 3]),
                ("left1", [11.0, -9.2, 0.0]),
                ("right1", [11.0, 9.2, 0.0]),
            ],
            None,
        );
        let settings = c.advice_settings().unwrap();
        let advice = advise(&scene, &settings).unwrap();
        assert!(advice.trailers.iter().all(|t| t.status == AdviceStatus::Converged));
        (scene, settings, advice)
    }

    /// A spot is carried while its trailer's recommendation stays within
    /// [`CARRY`]; only the others are computed, each as it would be with
    /// every trailer's.
    #[test]
    fn only_the_spots_not_carried_are_computed() {
        let (scene, settings, advice) = converged_v();
        let fresh = spots(&scene, &settings, &advice, &[]);
        assert_eq!(
            fresh.iter().map(|s| s.spot.id.as_str()).collect::<Vec<_>>(),
            ["left1", "right1"]
        );
        // A spot no computation gives, for the first trailer where it is
        // advised: carried, and the second computed afresh.
        let mut marked = fresh[0].clone();
        marked.spot.levels[0].ellipse = [42.0, 42.0];
        assert_eq!(
            spots(&scene, &settings, &advice, &[marked.clone()]),
            [marked.clone(), fresh[1].clone()]
        );
        // Its recommendation moved further than CARRY: computed again.
        let span = scene.main_surface(scene.leader_id()).unwrap().span;
        marked.at[0] += 2.0 * CARRY * span;
        assert_eq!(spots(&scene, &settings, &advice, &[marked]), fresh);
    }
}
