//! The box a surface fills, unpitched: what decides whether two wings pass
//! through each other.
//!
//! A lattice cannot resolve one wing through another: two surfaces that
//! overlap in plan view need a vertical gap between them
//! ([`crate::scene::MIN_OVERLAP_GAP_CHORDS`] root chords of the smaller).
//! The scene refuses such a pair, and the advice keeps its recommendation
//! clear of one; both test the same boxes, from this module, so that a
//! scene at a recommendation always validates.

use super::planform::BodyStrips;
use super::spec::SurfaceSpec;

/// A surface's extent in the scene frame, unpitched, as `[min, max]` per
/// axis, scene units: leading to trailing edge in x, tip to tip in y, the
/// quarter-chord line's heights in z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PlanBox(pub(crate) [[f64; 2]; 3]);

impl PlanBox {
    /// The box of `spec` where its `position` puts it.
    pub(crate) fn of(spec: &SurfaceSpec) -> Self {
        let body = BodyStrips::new(spec);
        let mut b = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
        for (n, c) in body.nodes.iter().zip(&body.node_chords) {
            let ends = [[n[0] - 0.25 * c, n[0] + 0.75 * c], [n[1], n[1]], [n[2], n[2]]];
            for d in 0..3 {
                b[d][0] = b[d][0].min(ends[d][0] + spec.position[d]);
                b[d][1] = b[d][1].max(ends[d][1] + spec.position[d]);
            }
        }
        Self(b)
    }

    /// This box moved by `shift`, scene units.
    pub(crate) fn shifted(&self, shift: [f64; 3]) -> Self {
        Self(std::array::from_fn(|d| {
            [self.0[d][0] + shift[d], self.0[d][1] + shift[d]]
        }))
    }

    /// How far the two boxes overlap along `axis` (negative: the gap
    /// between them), scene units.
    pub(crate) fn overlap(&self, other: &Self, axis: usize) -> f64 {
        let (a, b) = (self.0[axis], other.0[axis]);
        a[1].min(b[1]) - a[0].max(b[0])
    }

    /// The gap between the two boxes along `axis` measured from their
    /// centres, `|cₐ − c_b| − (hₐ + h_b)` (`h` the half-widths), and its
    /// derivative in this box's position along `axis` (±1; +1 when the
    /// centres coincide). It equals `−overlap` unless one interval holds
    /// the other, where it is smaller: it is an affine function of the
    /// two positions on each side of coincident centres, so an optimiser
    /// has a gradient to follow even inside an overlap.
    pub(crate) fn centre_gap(&self, other: &Self, axis: usize) -> (f64, f64) {
        let (a, b) = (self.0[axis], other.0[axis]);
        let dc = 0.5 * (a[0] + a[1]) - 0.5 * (b[0] + b[1]);
        let h = 0.5 * (a[1] - a[0]) + 0.5 * (b[1] - b[0]);
        (dc.abs() - h, if dc < 0.0 { -1.0 } else { 1.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wing(position: [f64; 3]) -> PlanBox {
        let mut s = SurfaceSpec::rectangular("w", 10.0, 1.0, 4);
        s.position = position;
        PlanBox::of(&s)
    }

    #[test]
    fn a_rectangular_wing_fills_its_chord_and_span() {
        assert_eq!(wing([3.0, 1.0, 2.0]).0, [[2.75, 3.75], [-4.0, 6.0], [2.0, 2.0]]);
    }

    #[test]
    fn gaps_from_the_centres_are_the_overlap_unless_nested() {
        let (a, b) = (wing([0.0, 0.0, 0.0]), wing([0.0, 4.0, 0.5]));
        assert_eq!(a.overlap(&b, 1), 6.0);
        assert_eq!(a.centre_gap(&b, 1), (-6.0, -1.0));
        assert_eq!(b.centre_gap(&a, 1), (-6.0, 1.0));
        assert_eq!(a.centre_gap(&b, 2), (0.5, -1.0));
        let shifted = a.shifted([0.0, 11.0, 0.0]);
        assert_eq!(shifted.centre_gap(&a, 1), (1.0, 1.0));
        // A tail of span 4 inside the wing's span: overlap 4, centre gap −7.
        let mut t = SurfaceSpec::rectangular("t", 4.0, 1.0, 4);
        t.position = [0.0, 0.0, 0.0];
        let tail = PlanBox::of(&t);
        assert_eq!(tail.overlap(&a, 1), 4.0);
        assert_eq!(tail.centre_gap(&a, 1).0, -7.0);
    }
}
