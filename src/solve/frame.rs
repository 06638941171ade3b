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
//! [`TrimRotation::Normals`]: crate::solve::trim_rotation::TrimRotation::Normals

use std::sync::Arc;

use rayon::prelude::*;

use super::assembly::{Site, VortexSystem};
use crate::geometry::lattice::Lattice;
use crate::util::dot;

/// Matrix–vector products of at least this many multiply-adds run on both
/// cores.
const PARALLEL_WORK: usize = 30_000;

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
    /// `system`, grouped for the block solver into `blocks`.
    pub fn new(lattices: Vec<Lattice>, system: VortexSystem, blocks: Vec<Vec<usize>>) -> Self {
        let (control, station) = rayon::join(
            || system.velocity_matrices(&lattices, Site::Control),
            || system.velocity_matrices(&lattices, Site::Station),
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
