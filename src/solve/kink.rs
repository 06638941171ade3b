//! The kink check: a surface whose quarter-chord line bends (dihedral, a
//! V, sweep, winglets, any kink that `sections` make) and whose own
//! near-field drag departs from its own Trefftz-plane figure is flagged.
//!
//! **Why.** Kutta–Joukowski on a bound vortex takes the wash of every
//! vortex at its midpoint. On a straight lifting line a surface's own bound
//! vortices are collinear and induce nothing on each other; across a kink
//! each half's bound vortex induces on the other a velocity along the chord
//! that grows like 1/distance from the kink. The near field turns it into a
//! spurious normal force, which inflates the lift, and geometric incidence
//! tilts it into drag (ΔC_D/ΔC_L ≈ tan α). It grows like log N: AVL's near
//! field has it too (21.7 / 28.6 / 33.0 % above its Trefftz figure at N =
//! 40 / 120 / 240 on a 60° V at α 5°, `tests/avl/avl_trefftz.json`, which
//! this check reproduces to 1e-4), while the Trefftz figure converges. A flat wing, or incidence applied as a normal rotation, shows
//! none. Over 1 % it is no longer mesh noise: a flat plate at geometric
//! incidence shows 0.4 % between the two, from the tilt of the legs.
//!
//! The comparison is of each surface with *itself*: its own sheet, image
//! and rolled-up pair on it, near field against Trefftz plane. Between
//! surfaces the two figures split the drag differently by design (Munk's
//! stagger theorem), so a formation's per-surface figures are no check.

use super::assembly::VortexSystem;
use super::trefftz::TrefftzDrag;
use crate::geometry::lattice::Lattice;
use crate::util::cross;
use crate::vortex::sheet::Scratch;

/// Relative departure of a kinked surface's own near-field drag from its
/// own Trefftz figure beyond which it is flagged.
pub const KINK_TOLERANCE: f64 = 0.01;

/// Surface `t`'s near-field drag `D/(ρV∞²)` from its own vortices alone.
fn own_near_field_drag(system: &VortexSystem, lattices: &[Lattice], t: usize, gamma: &[f64]) -> f64 {
    let mut s = Scratch::default();
    let off = system.offsets[t];
    (0..lattices[t].len())
        .map(|i| {
            let w = system.own_station_velocity(lattices, t, i, gamma, &mut s);
            gamma[off + i] * cross(w, lattices[t].bound[i])[0]
        })
        .sum()
}

/// Each surface's kink excess: for a kinked surface, its own near-field
/// drag over its own Trefftz figure, less one (`None` for a straight
/// surface, or one whose own Trefftz drag is nil).
pub(crate) fn kink_excess(
    system: &VortexSystem,
    lattices: &[Lattice],
    gamma: &[f64],
    trefftz: &TrefftzDrag,
) -> Vec<Option<f64>> {
    (0..lattices.len())
        .map(|t| {
            let own = trefftz.own[t];
            (lattices[t].is_kinked() && own.abs() > 0.0)
                .then(|| own_near_field_drag(system, lattices, t, gamma) / own - 1.0)
        })
        .collect()
}
