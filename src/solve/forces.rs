//! Near-field forces: Kutta–Joukowski on each bound vortex, with the
//! velocity induced by every horseshoe and image at its force point (the
//! paper's eq. 3, in vector form). Unlike a Trefftz-plane analysis this splits
//! the drag correctly between interacting, staggered wings.
//!
//! Units: density 1, free-stream speed 1, so a force is `F/(ρV∞²)` in
//! length² and a coefficient is `2F/S`.

use crate::geometry::lattice::Lattice;
use crate::util::cross;

use super::assembly::VortexSystem;

/// Forces and moments on one surface (formation frame, ρ = V∞ = 1).
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceLoads {
    /// Kutta–Joukowski force `Γ (V∞ x̂ + w) × b` on each strip's bound
    /// vortex, in the surface's strip order.
    pub strips: Vec<[f64; 3]>,
    /// Total force: `x` drag, `y` side force, `z` lift.
    pub force: [f64; 3],
    /// Moment of the strips' forces about a reference point (in a
    /// [`crate::solve::model::Evaluation`], the aircraft's pivot: its main
    /// surface's root quarter chord).
    pub moment: [f64; 3],
}

/// The loads of every surface, moments about `moment_points[t]`.
pub(crate) fn loads(
    system: &VortexSystem,
    lattices: &[Lattice],
    gamma: &[f64],
    moment_points: &[[f64; 3]],
) -> Vec<SurfaceLoads> {
    let v = system.station_velocities(lattices, gamma);
    loads_at(&system.offsets, lattices, gamma, &v, moment_points)
}

/// The loads of every surface from the induced velocity `v` at every
/// station (concatenated per surface, first unknown of each at `offsets`).
pub(crate) fn loads_at(
    offsets: &[usize],
    lattices: &[Lattice],
    gamma: &[f64],
    v: &[[f64; 3]],
    moment_points: &[[f64; 3]],
) -> Vec<SurfaceLoads> {
    lattices
        .iter()
        .enumerate()
        .map(|(t, l)| {
            let off = offsets[t];
            let mut force = [0.0; 3];
            let mut moment = [0.0; 3];
            let strips = (0..l.len())
                .map(|i| {
                    let w = v[off + i];
                    let f = cross([1.0 + w[0], w[1], w[2]], l.bound[i]).map(|c| c * gamma[off + i]);
                    let p = l.stations.get(i);
                    let r = std::array::from_fn(|d| p[d] - moment_points[t][d]);
                    let m = cross(r, f);
                    (0..3).for_each(|d| {
                        force[d] += f[d];
                        moment[d] += m[d];
                    });
                    f
                })
                .collect();
            SurfaceLoads { strips, force, moment }
        })
        .collect()
}
