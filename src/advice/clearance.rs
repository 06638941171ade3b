//! The optimiser's constraint that no wing passes through another.
//!
//! The separation constraint (`AdviceSettings::min_separation`) keeps the
//! root quarter chords of two aircraft apart; it cannot see their wings.
//! Two trailers side by side in one row, each moved inboard towards the
//! leader's tips, keep their roots a span apart while their inner tips
//! cross: on the paper's Fig. 11 V (Δx = 31, Δy = ±5, spans of 10) the
//! advice put the two at Δy = ±4.754 and Δz = 2.5, half a chord of wing
//! through wing, and a scene at that recommendation was refused.
//!
//! So the advice keeps every pair of surfaces of two aircraft inside the
//! set the scene accepts ([`crate::scene::Scene::validate`]): either apart
//! in plan view or, where they overlap, at least
//! [`crate::scene::MIN_OVERLAP_GAP_CHORDS`] root chords apart vertically.
//! The offsets move aircraft in y and z only, so a pair apart streamwise
//! stays apart, and only pairs that overlap streamwise are constrained:
//! for those, `max(gap_y, gap_z − least) ≥ 0`, each gap measured between
//! the boxes of [`crate::geometry::plan_box`] from their centres. That is
//! the scene's own test (up to its millionth-of-a-span tolerance, and
//! stricter where one box's interval holds the other's), so a scene at the
//! recommendation validates. The constraint is a maximum of two affine
//! functions of the offsets: continuous, piecewise linear, its gradient
//! the larger one's.

use crate::geometry::plan_box::PlanBox;
use crate::scene::{least_gap, overlap_tolerance};
use crate::solve::model::Formation;

/// One pair of surfaces of two aircraft that overlap streamwise.
struct Pair {
    /// The two aircraft, indices into the formation's aircraft.
    aircraft: [usize; 2],
    /// Their surfaces' boxes where the aircraft are now.
    boxes: [PlanBox; 2],
    /// The least vertical gap allowed between them, scene units.
    least: f64,
}

/// Every pair of surfaces that the offsets could put through each other.
pub(super) struct Clearance {
    pairs: Vec<Pair>,
    /// Length the constraints are divided by (the leader's span), so that
    /// they weigh like the separation's.
    scale: f64,
}

/// One constraint row: its value (`≤ 0` where the wings are clear) and
/// its derivatives in the first aircraft's (y, z); the second's are their
/// negatives.
pub(super) struct Row {
    pub(super) aircraft: [usize; 2],
    pub(super) value: f64,
    pub(super) gradient: [f64; 2],
}

impl Clearance {
    /// The pairs of `formation` (where its aircraft are now) that moves of
    /// at most `reach` (per aircraft, in y and in z, scene units) could put
    /// through each other; `scale` the leader's span. A pair that no move
    /// within reach brings closer than allowed is left out: its row would
    /// say nothing, and such rows, far from active and dependent on the
    /// separation's, left the first QP of a V short of convergence
    /// (clarabel at its iteration limit; `test_node_setpoint.py`).
    pub(super) fn new(formation: &Formation, scale: f64, reach: &[[f64; 2]]) -> Self {
        let specs = &formation.specs;
        let boxes: Vec<PlanBox> = specs.iter().map(PlanBox::of).collect();
        let mut pairs = Vec::new();
        for t in 0..specs.len() {
            for s in 0..t {
                let aircraft = [formation.aircraft_of[s], formation.aircraft_of[t]];
                let (a, b) = (&boxes[s], &boxes[t]);
                let least = least_gap(&specs[s], &specs[t]);
                // Apart along `axis` (1: y, 2: z) by `least` wherever the
                // two may move.
                let apart = |axis: usize, least: f64| {
                    let moves = reach[aircraft[0]][axis - 1] + reach[aircraft[1]][axis - 1];
                    a.centre_gap(b, axis).0 - least - moves >= 0.0
                };
                if aircraft[0] != aircraft[1]
                    && a.overlap(b, 0) > overlap_tolerance(&specs[s], &specs[t])
                    && !apart(1, 0.0)
                    && !apart(2, least)
                {
                    pairs.push(Pair {
                        aircraft,
                        boxes: [*a, *b],
                        least,
                    });
                }
            }
        }
        Self { pairs, scale }
    }

    /// Every pair's row with the aircraft moved by `shift` (per aircraft,
    /// scene units): `−max(gap_y, gap_z − least) / scale`.
    pub(super) fn rows(&self, shift: &[[f64; 3]]) -> Vec<Row> {
        self.pairs
            .iter()
            .map(|p| {
                let [a, b] = p.aircraft;
                let (here, there) = (p.boxes[0].shifted(shift[a]), p.boxes[1].shifted(shift[b]));
                let (gy, sy) = here.centre_gap(&there, 1);
                let (gz, sz) = here.centre_gap(&there, 2);
                let (value, gradient) = if gy >= gz - p.least {
                    (gy, [sy, 0.0])
                } else {
                    (gz - p.least, [0.0, sz])
                };
                Row {
                    aircraft: p.aircraft,
                    value: -value / self.scale,
                    gradient: gradient.map(|g| -g / self.scale),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    /// Rows of a leader and two trailers of span 10, chord 1, side by side
    /// at Δx = 31 (y, z of each given), their pairs' gaps scaled by 10.
    fn rows(left: [f64; 2], right: [f64; 2], shift: [[f64; 3]; 3]) -> Vec<Row> {
        let yaml = format!(
            "surfaces:\n  - {{id: lead, span: 10, root_chord: 1, panels: 12}}\n  \
             - {{id: l, span: 10, root_chord: 1, panels: 12, position: [31, {}, {}]}}\n  \
             - {{id: r, span: 10, root_chord: 1, panels: 12, position: [31, {}, {}]}}\n",
            left[0], left[1], right[0], right[1]
        );
        let f = Formation::new(&Scene::from_yaml(&yaml).unwrap().validated().unwrap());
        Clearance::new(&f, 10.0, &[[2.5; 2]; 3]).rows(&shift)
    }

    #[test]
    fn only_the_pair_in_one_row_is_constrained() {
        let r = rows([-6.0, 0.0], [6.0, 0.0], [[0.0; 3]; 3]);
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].aircraft, [1, 2]);
    }

    /// `test_node_setpoint.py`'s V: 16 apart in y, each able to move 2.5:
    /// no row, where one left clarabel at its iteration limit.
    #[test]
    fn a_pair_out_of_each_other_s_reach_is_not_constrained() {
        assert!(rows([-13.0, 1.0], [13.0, -1.0], [[0.0; 3]; 3]).is_empty());
    }

    #[test]
    fn apart_in_plan_the_gap_in_y_counts() {
        // Tips 2 apart: clear by 2 (−0.2 scaled); moving `l` outboard (−y)
        // clears them more.
        let r = &rows([-6.0, 0.0], [6.0, 0.0], [[0.0; 3]; 3])[0];
        assert!(
            (r.value + 0.2).abs() < 1e-12 && r.gradient == [0.1, 0.0],
            "{} {:?}",
            r.value,
            r.gradient
        );
    }

    #[test]
    fn overlapping_in_plan_the_height_between_counts() {
        // 4 of span through each other but 1 apart vertically: clear by
        // 1 − 0.1; `l` above, so moving it up clears them more.
        let r = &rows([-3.0, 1.0], [3.0, 0.0], [[0.0; 3]; 3])[0];
        assert!(
            (r.value + 0.09).abs() < 1e-12 && r.gradient == [0.0, -0.1],
            "{} {:?}",
            r.value,
            r.gradient
        );
        // Moved down to 0.05 apart vertically, half the least (a scene
        // would refuse it): through each other.
        let r = &rows([-3.0, 1.0], [3.0, 0.0], [[0.0; 3], [0.0, 0.0, -0.95], [0.0; 3]])[0];
        assert!(r.value > 0.0, "{}", r.value);
    }
}
