//! A formation's lattices held at one placement, for the trim that turns
//! only the normals ([`TrimRotation::Normals`]).
//!
//! With the geometry fixed, the velocity that unit circulation on horseshoe
//! `j` induces at control point `i` or station `i` no longer depends on the
//! trim rotations. A frame computes those velocities once, as three `n × n`
//! matrices per set of points; then every evaluation at any trim rotations
//! is linear algebra on them:
//!
//! - the boundary condition of control point `i` of aircraft `a` is
//!   `n_i(δ_a) · (x̂ + Σ_j V_ij Γ_j) = 0`, with `n_i(δ) ` the normal pitched
//!   by `δ` (AVL's incidence change): `A(δ)_ij = n_i(δ) · V_ij`;
//! - the loads come from `w_i = Σ_j W_ij Γ_j` at the stations, whose
//!   positions and bound vectors the trim does not move.
//!
//! The kernels then cost one evaluation per placement instead of one per
//! trim iteration, and the trim's derivatives are exact: the row of
//! control point `i` changes with its aircraft's `δ` by
//! `t_i · (x̂ + V_i Γ)`, `t_i = ∂n_i/∂δ`, and the loads not at all.
//!
//! A placement that moves only some surfaces of an earlier one (a sweet
//! spot's scan moves one trailer at a time; an aircraft minimising its own
//! drag moves alone) keeps the earlier frame's blocks between surfaces
//! that did not move: the same kernels on the same points would give them
//! again to the bit, so only the moved surfaces' rows and columns are
//! computed, a fraction `1 − (1 − m/n)²` of the kernels for `m` of `n`
//! unknowns moved.
//!
//! [`TrimRotation::Normals`]: crate::solve::trim_rotation::TrimRotation::Normals

use std::sync::Arc;

use rayon::prelude::*;

use super::assembly::{Reuse, Site, VortexSystem};
use crate::geometry::lattice::Lattice;
use crate::util::dot;

/// Matrix–vector products of at least this many multiply-adds run on both
/// cores.
const PARALLEL_WORK: usize = 30_000;

/// An earlier frame is reused when at least this share of the entries
/// holds: below it, copying the rest costs about what computing it saves.
const REUSE_SHARE: f64 = 0.25;

/// The fixed-geometry influence of one placement of a formation.
pub struct Frame {
    /// The lattices at zero trim rotation.
    pub lattices: Vec<Lattice>,
    /// Their sheets, images and self blocks.
    pub system: Arc<VortexSystem>,
    /// Row-major `n × n` per component: velocity at control point `i`
    /// induced by unit circulation on horseshoe `j`, images included.
    pub control: [Vec<f64>; 3],
    /// The same at the stations.
    pub station: [Vec<f64>; 3],
    /// The block solver's groups of unknowns, upstream first.
    pub blocks: Vec<Vec<usize>>,
}

impl Frame {
    /// The velocity matrices of `lattices` (at zero trim rotation) in
    /// `system`, grouped for the block solver into `blocks`, with the
    /// blocks of `earlier` between surfaces that have not moved since.
    pub fn new(lattices: Vec<Lattice>, system: VortexSystem, blocks: Vec<Vec<usize>>, earlier: Option<&Frame>) -> Self {
        let held = earlier.and_then(|e| Some((e, e.unmoved(&lattices, &system)?)));
        let reuse = |site| {
            held.as_ref().map(|(e, same)| Reuse {
                matrices: match site {
                    Site::Control => &e.control,
                    Site::Station => &e.station,
                },
                same,
            })
        };
        let (control, station) = rayon::join(
            || system.velocity_matrices(&lattices, Site::Control, reuse(Site::Control)),
            || system.velocity_matrices(&lattices, Site::Station, reuse(Site::Station)),
        );
        Frame {
            lattices,
            system: Arc::new(system),
            control,
            station,
            blocks,
        }
    }

    /// Number of horseshoes.
    pub fn unknowns(&self) -> usize {
        self.system.unknowns()
    }

    /// Which of this frame's blocks hold for `lattices` in `system`:
    /// `same[t][k]` when surface `t`'s lattice is this frame's and surface
    /// `k`'s sources (sheet, image, rolled-up pair, and for `t = k` its
    /// self block) are too. `None` when the systems differ in shape or core,
    /// or less than [`REUSE_SHARE`] of the entries would hold.
    fn unmoved(&self, lattices: &[Lattice], system: &VortexSystem) -> Option<Vec<Vec<bool>>> {
        let old = &self.system;
        if old.offsets != system.offsets || old.core != system.core || lattices.len() != self.lattices.len() {
            return None;
        }
        let points: Vec<bool> = lattices.iter().zip(&self.lattices).map(|(a, b)| a == b).collect();
        let sources: Vec<bool> = (0..lattices.len())
            .map(|k| {
                old.sheets[k] == system.sheets[k]
                    && old.images.get(k) == system.images.get(k)
                    && old.far[k] == system.far[k]
                    && old.far_images[k] == system.far_images[k]
            })
            .collect();
        let same: Vec<Vec<bool>> = (0..lattices.len())
            .map(|t| {
                (0..lattices.len())
                    .map(|k| {
                        points[t] && sources[k] && (t != k || Arc::ptr_eq(&old.self_blocks[t], &system.self_blocks[t]))
                    })
                    .collect()
            })
            .collect();
        let size = |s: usize| (system.offsets[s + 1] - system.offsets[s]) as f64;
        let held: f64 = (same.iter().enumerate())
            .flat_map(|(t, row)| {
                row.iter()
                    .enumerate()
                    .filter(|(_, s)| **s)
                    .map(move |(k, _)| size(t) * size(k))
            })
            .sum();
        let n = system.unknowns() as f64;
        (held >= REUSE_SHARE * n * n).then_some(same)
    }

    /// The row-major influence matrix for the (turned) normals of
    /// `lattices`: entry `(i, j)` is `n_i · V_ij`.
    pub fn influence(&self, lattices: &[Lattice]) -> Vec<f64> {
        let n = self.unknowns();
        let normals: Vec<[f64; 3]> = lattices.iter().flat_map(|l| l.normals.iter().copied()).collect();
        let mut a = vec![0.0; n * n];
        let fill = |(i, row): (usize, &mut [f64])| {
            let nrm = normals[i];
            let [vx, vy, vz] = &self.control;
            let (vx, vy, vz) = (
                &vx[i * n..(i + 1) * n],
                &vy[i * n..(i + 1) * n],
                &vz[i * n..(i + 1) * n],
            );
            for j in 0..n {
                row[j] = nrm[0] * vx[j] + nrm[1] * vy[j] + nrm[2] * vz[j];
            }
        };
        if n * n >= PARALLEL_WORK {
            a.par_chunks_mut(n).enumerate().for_each(fill);
        } else {
            a.chunks_mut(n).enumerate().for_each(fill);
        }
        a
    }

    /// `M Γ` for each of three velocity matrices `m`: the induced velocity
    /// at every point.
    fn apply(&self, m: &[Vec<f64>; 3], gamma: &[f64]) -> Vec<[f64; 3]> {
        let n = self.unknowns();
        let row = |i: usize| -> [f64; 3] { std::array::from_fn(|d| dot(&m[d][i * n..(i + 1) * n], gamma)) };
        if n * n >= PARALLEL_WORK {
            (0..n).into_par_iter().map(row).collect()
        } else {
            (0..n).map(row).collect()
        }
    }

    /// Induced velocity at every station for the circulations `gamma`.
    pub fn station_velocities(&self, gamma: &[f64]) -> Vec<[f64; 3]> {
        self.apply(&self.station, gamma)
    }

    /// Induced velocity at every control point for the circulations `gamma`.
    pub fn control_velocities(&self, gamma: &[f64]) -> Vec<[f64; 3]> {
        self.apply(&self.control, gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;
    use crate::solve::model::Formation;

    /// A V of three wings over a ground, with a fin on the leader, so that
    /// an aircraft of two surfaces and the images are in the blocks; the
    /// aircraft `moved` (if any) shifted by `by`.
    fn v(moved: &str, by: [f64; 3]) -> Scene {
        let yaml = "ground_height: 3\ncore_radius: 0.1\nsurfaces:\n  \
            - {id: lead, span: 10, root_chord: 1, panels: 12, alpha_deg: 5}\n  \
            - {id: fin, aircraft: lead, span: 1.5, root_chord: 0.8, panels: 6, alpha_deg: 0, dihedral_deg: 90, symmetric: false, position: [0.5, 0, 0]}\n  \
            - {id: left, span: 10, root_chord: 1, panels: 12, alpha_deg: 5, position: [4, -9.5, 0.2]}\n  \
            - {id: right, span: 10, root_chord: 1, panels: 12, alpha_deg: 5, position: [4, 9.5, -0.1]}\n";
        let mut s = Scene::from_yaml(yaml).unwrap();
        for spec in s.surfaces.iter_mut().filter(|s| s.aircraft_id() == moved) {
            (0..3).for_each(|d| spec.position[d] += by[d]);
        }
        s
    }

    /// The formation of `scene`, with its frame built.
    fn built(scene: Scene) -> (Formation, Arc<Frame>) {
        let f = Formation::new(&scene.validated().unwrap());
        let frame = f.frame().unwrap();
        (f, frame)
    }

    fn positions(s: &Scene) -> Vec<[f64; 3]> {
        s.surfaces.iter().map(|s| s.position).collect()
    }

    #[test]
    fn a_placement_moved_from_another_keeps_its_unmoved_blocks_to_the_bit() {
        let (base, first) = built(v("", [0.0; 3]));
        let there = v("right", [0.0, 0.37, -0.21]);
        let kept = base.with_positions(&positions(&there)).frame().unwrap();
        let (_, fresh) = built(there);
        assert!(kept.control == fresh.control && kept.station == fresh.station);
        assert!(kept.control != first.control);
        // And it kept them: every block but the right wing's row and column.
        let same = first.unmoved(&kept.lattices, &kept.system).unwrap();
        for (t, row) in same.iter().enumerate() {
            for (k, s) in row.iter().enumerate() {
                assert_eq!(*s, t != 3 && k != 3, "block ({t}, {k})");
            }
        }
    }

    #[test]
    fn a_placement_where_most_moved_is_built_afresh() {
        let (base, first) = built(v("", [0.0; 3]));
        let mut there = v("right", [0.0, 0.3, 0.0]);
        there.surfaces[2].position[1] -= 0.2;
        let (_, moved) = built(there);
        let f = base.with_positions(&moved.lattices.iter().map(|l| l.root).collect::<Vec<_>>());
        assert!(f.frame().unwrap().control == moved.control);
        assert_eq!(first.unmoved(&moved.lattices, &moved.system), None);
    }
}
