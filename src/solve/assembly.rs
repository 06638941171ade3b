//! Assembly of the influence matrix and evaluation of induced velocities,
//! over all surfaces and their ground images, on both cores.

use rayon::prelude::*;

use crate::geometry::lattice::Lattice;
use crate::vortex::core::Core;
use crate::vortex::sheet::{Points, Scratch, Sheet};

/// Below this many kernel evaluations a job runs on one thread.
const PARALLEL_THRESHOLD: usize = 40_000;

/// The vortex system of a formation: one sheet per surface, and its ground
/// image when there is a ground.
pub struct VortexSystem {
    pub sheets: Vec<Sheet>,
    pub images: Vec<Sheet>,
    pub core: Core,
    /// First unknown of each surface, and the total at the end.
    pub offsets: Vec<usize>,
}

impl VortexSystem {
    pub fn new(sheets: Vec<Sheet>, ground_z: Option<f64>, core: Core) -> Self {
        let images = match ground_z {
            Some(z) => sheets.iter().map(|s| s.mirrored(z)).collect(),
            None => Vec::new(),
        };
        let mut offsets = vec![0];
        for s in &sheets {
            offsets.push(offsets.last().unwrap() + s.len());
        }
        VortexSystem {
            sheets,
            images,
            core,
            offsets,
        }
    }

    /// Total number of horseshoes.
    pub fn unknowns(&self) -> usize {
        *self.offsets.last().unwrap()
    }

    /// Kernel evaluations of one field point (for the parallel threshold).
    fn cost_per_point(&self) -> usize {
        let per: usize = self.sheets.iter().map(|s| 2 * s.len() + 1).sum();
        per * if self.images.is_empty() { 1 } else { 2 }
    }

    fn parallel(&self, points: usize) -> bool {
        points * self.cost_per_point() >= PARALLEL_THRESHOLD
    }

    /// Writes into `row` the normal velocity at `p` (component along
    /// `normal`) induced by every unit horseshoe, images included.
    fn normal_row(&self, p: [f64; 3], normal: [f64; 3], s: &mut Scratch, tmp: &mut Vec<f64>, row: &mut [f64]) {
        for (k, sheet) in self.sheets.iter().enumerate() {
            let out = &mut row[self.offsets[k]..self.offsets[k + 1]];
            sheet.normal_row(p, normal, self.core, s, out);
            if let Some(img) = self.images.get(k) {
                tmp.resize(out.len(), 0.0);
                img.normal_row(p, normal, self.core, s, tmp);
                out.iter_mut().zip(tmp.iter()).for_each(|(o, t)| *o += t);
            }
        }
    }

    /// The row-major influence matrix: entry `(i, j)` is the normal velocity
    /// at control point `i` induced by unit circulation on horseshoe `j`.
    pub fn influence_matrix(&self, lattices: &[Lattice]) -> Vec<f64> {
        let n = self.unknowns();
        let rows: Vec<(usize, usize)> = lattices
            .iter()
            .enumerate()
            .flat_map(|(t, l)| (0..l.len()).map(move |i| (t, i)))
            .collect();
        let mut a = vec![0.0; n * n];
        let fill = |(s, tmp): &mut (Scratch, Vec<f64>), (r, row): (usize, &mut [f64])| {
            let (t, i) = rows[r];
            let l = &lattices[t];
            self.normal_row(l.control.get(i), l.normals[i], s, tmp, row);
        };
        if self.parallel(n) {
            a.par_chunks_mut(n)
                .enumerate()
                .for_each_init(|| (Scratch::default(), Vec::new()), fill);
        } else {
            let mut st = (Scratch::default(), Vec::new());
            a.chunks_mut(n).enumerate().for_each(|x| fill(&mut st, x));
        }
        a
    }

    /// Induced velocity at `p` for the circulations `gamma` (all surfaces,
    /// concatenated), images included.
    pub fn velocity(&self, p: [f64; 3], gamma: &[f64], s: &mut Scratch) -> [f64; 3] {
        let mut v = [0.0; 3];
        for (k, sheet) in self.sheets.iter().enumerate() {
            let g = &gamma[self.offsets[k]..self.offsets[k + 1]];
            let mut add = |w: [f64; 3]| (0..3).for_each(|d| v[d] += w[d]);
            add(sheet.velocity(p, g, self.core, s));
            if let Some(img) = self.images.get(k) {
                add(img.velocity(p, g, self.core, s));
            }
        }
        v
    }

    /// Induced velocities at many points.
    pub fn velocities(&self, points: &Points, gamma: &[f64]) -> Vec<[f64; 3]> {
        let idx: Vec<usize> = (0..points.len()).collect();
        if self.parallel(points.len()) {
            idx.par_iter()
                .map_init(Scratch::default, |s, &i| self.velocity(points.get(i), gamma, s))
                .collect()
        } else {
            let mut s = Scratch::default();
            idx.iter()
                .map(|&i| self.velocity(points.get(i), gamma, &mut s))
                .collect()
        }
    }
}
