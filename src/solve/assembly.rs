//! Assembly of the influence matrix and evaluation of induced velocities,
//! over all surfaces and their ground images, on both cores.

use std::sync::Arc;

use rayon::prelude::*;

use super::self_block::SelfBlock;
use crate::geometry::lattice::Lattice;
use crate::util::dot;
use crate::vortex::core::Core;
use crate::vortex::rollup::FarPair;
use crate::vortex::sheet::{Points, Scratch, Sheet};

/// Below this many kernel evaluations a job runs on one thread.
const PARALLEL_THRESHOLD: usize = 40_000;

/// `(surface, strip)` of every unknown, in order.
fn owners(lattices: &[Lattice]) -> Vec<(usize, usize)> {
    lattices
        .iter()
        .enumerate()
        .flat_map(|(t, l)| (0..l.len()).map(move |i| (t, i)))
        .collect()
}

/// An earlier placement's velocity matrices, and which of their blocks
/// hold in this one: `same[t][k]` when surface `t`'s points and surface
/// `k`'s sheet, image and rolled-up pair are what they were.
#[derive(Clone, Copy)]
pub struct Reuse<'a> {
    pub matrices: &'a [Vec<f64>; 3],
    pub same: &'a [Vec<bool>],
}

/// Which points of the lattices a velocity matrix is of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Site {
    /// The force points (bound-vortex midpoints).
    Station,
    /// The control points (three-quarter chord).
    Control,
}

/// The vortex system of a formation: one sheet per surface, its ground
/// image when there is a ground, each surface's influence on itself, and,
/// with a `rollup` wake, each surface's rolled-up pair beyond its merge
/// points (and its image), which every point sees, the surface's own
/// included.
pub struct VortexSystem {
    pub sheets: Vec<Sheet>,
    pub images: Vec<Sheet>,
    /// Each surface's rolled-up pair, if its wake rolls up.
    pub far: Vec<Option<Arc<FarPair>>>,
    /// Their ground images.
    pub far_images: Vec<Option<FarPair>>,
    /// Each surface's own sheet on itself (see [`SelfBlock`]).
    pub self_blocks: Vec<Arc<SelfBlock>>,
    pub core: Core,
    /// First unknown of each surface, and the total at the end.
    pub offsets: Vec<usize>,
}

impl VortexSystem {
    pub fn new(
        sheets: Vec<Sheet>,
        far: Vec<Option<Arc<FarPair>>>,
        self_blocks: Vec<Arc<SelfBlock>>,
        ground_z: Option<f64>,
        core: Core,
    ) -> Self {
        let images = match ground_z {
            Some(z) => sheets.iter().map(|s| s.mirrored(z)).collect(),
            None => Vec::new(),
        };
        let far_images = match ground_z {
            Some(z) => far.iter().map(|f| f.as_ref().map(|f| f.mirrored(z))).collect(),
            None => vec![None; far.len()],
        };
        let mut offsets = vec![0];
        for s in &sheets {
            offsets.push(offsets.last().unwrap() + s.len());
        }
        VortexSystem {
            sheets,
            images,
            far,
            far_images,
            self_blocks,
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
        let far: usize = self.far.iter().flatten().map(|f| f.cost()).sum();
        (per + far) * if self.images.is_empty() { 1 } else { 2 }
    }

    /// The velocity at `p` of surface `k`'s rolled-up pair and its image
    /// per unit circulation of the strip they carry, with that strip's
    /// index in the surface.
    fn far_velocity(&self, k: usize, p: [f64; 3], s: &mut Scratch) -> Option<(usize, [f64; 3])> {
        let pair = self.far[k].as_ref()?;
        let mut v = pair.velocity(p, s);
        if let Some(img) = &self.far_images[k] {
            let w = img.velocity(p, s);
            (0..3).for_each(|d| v[d] += w[d]);
        }
        Some((pair.column, v))
    }

    fn parallel(&self, points: usize) -> bool {
        points * self.cost_per_point() >= PARALLEL_THRESHOLD
    }

    /// Runs `f(scratch, k, item)` over `items`, on both cores when the job
    /// is large enough.
    fn for_each<T: Send, F>(&self, points: usize, items: Vec<(usize, T)>, f: F)
    where
        F: Fn(&mut Scratch, usize, T) + Sync + Send,
    {
        if self.parallel(points) {
            items
                .into_par_iter()
                .for_each_init(Scratch::default, |s, (k, t)| f(s, k, t));
        } else {
            let mut s = Scratch::default();
            items.into_iter().for_each(|(k, t)| f(&mut s, k, t));
        }
    }

    /// The row-major influence matrix: entry `(i, j)` is the normal velocity
    /// at control point `i` induced by unit circulation on horseshoe `j`.
    pub fn influence_matrix(&self, lattices: &[Lattice]) -> Vec<f64> {
        let n = self.unknowns();
        let rows = owners(lattices);
        let mut a = vec![0.0; n * n];
        let items: Vec<(usize, &mut [f64])> = a.chunks_mut(n).enumerate().collect();
        self.for_each(n, items, |s, r, row| {
            let (t, i) = rows[r];
            let l = &lattices[t];
            let (p, normal) = (l.control.get(i), l.normals[i]);
            let mut tmp = Vec::new();
            for (k, sheet) in self.sheets.iter().enumerate() {
                let out = &mut row[self.offsets[k]..self.offsets[k + 1]];
                if k == t {
                    let b = &self.self_blocks[t];
                    out.copy_from_slice(&b.normal[i * b.n..(i + 1) * b.n]);
                } else {
                    sheet.normal_row(p, normal, self.core, s, out);
                }
                if let Some(img) = self.images.get(k) {
                    tmp.resize(out.len(), 0.0);
                    img.normal_row(p, normal, self.core, s, &mut tmp);
                    out.iter_mut().zip(tmp.iter()).for_each(|(o, t)| *o += t);
                }
                if let Some((c, v)) = self.far_velocity(k, p, s) {
                    out[c] += (0..3).map(|d| normal[d] * v[d]).sum::<f64>();
                }
            }
        });
        a
    }

    /// Corrects the rows of `a` (as [`Self::influence_matrix`] built it) of
    /// the control points `rows` (`(surface, strip)`), whose normals were
    /// turned after their self blocks were made (a trim's aileron): their
    /// own sheet's part, taken from the block's normals, is taken again
    /// from its velocities with the lattice's normals.
    pub fn renormal_own_rows(&self, a: &mut [f64], lattices: &[Lattice], rows: &[(usize, usize)]) {
        let n = self.unknowns();
        for &(t, i) in rows {
            let (b, off, nrm) = (&self.self_blocks[t], self.offsets[t], lattices[t].normals[i]);
            let r = (off + i) * n + off;
            for j in 0..b.n {
                let k = i * b.n + j;
                let turned: f64 = (0..3).map(|d| nrm[d] * b.control[d][k]).sum();
                a[r + j] += turned - b.normal[k];
            }
        }
    }

    /// Induced velocity at `p` for the circulations `gamma` (all surfaces,
    /// concatenated), images included; `skip` leaves one surface's own sheet
    /// out.
    fn velocity_except(&self, p: [f64; 3], gamma: &[f64], skip: Option<usize>, s: &mut Scratch) -> [f64; 3] {
        let mut v = [0.0; 3];
        let mut add = |w: [f64; 3]| (0..3).for_each(|d| v[d] += w[d]);
        for (k, sheet) in self.sheets.iter().enumerate() {
            let g = &gamma[self.offsets[k]..self.offsets[k + 1]];
            if skip != Some(k) {
                add(sheet.velocity(p, g, self.core, s));
            }
            if let Some(img) = self.images.get(k) {
                add(img.velocity(p, g, self.core, s));
            }
            if let Some((c, w)) = self.far_velocity(k, p, s) {
                add(w.map(|w| w * g[c]));
            }
        }
        v
    }

    /// Induced velocity at `p`, images included.
    pub fn velocity(&self, p: [f64; 3], gamma: &[f64], s: &mut Scratch) -> [f64; 3] {
        self.velocity_except(p, gamma, None, s)
    }

    /// Induced velocities at many points.
    pub fn velocities(&self, points: &Points, gamma: &[f64]) -> Vec<[f64; 3]> {
        let mut out = vec![[0.0; 3]; points.len()];
        let items: Vec<(usize, &mut [f64; 3])> = out.iter_mut().enumerate().collect();
        self.for_each(points.len(), items, |s, i, v| {
            *v = self.velocity(points.get(i), gamma, s)
        });
        out
    }

    /// Induced velocity at every station (force point) or control point
    /// (`at`) of every surface, concatenated, each surface's own sheet taken
    /// from its self block.
    pub fn site_velocities(&self, lattices: &[Lattice], gamma: &[f64], at: Site) -> Vec<[f64; 3]> {
        let n = self.unknowns();
        let owner = owners(lattices);
        let mut out = vec![[0.0; 3]; n];
        let items: Vec<(usize, &mut [f64; 3])> = out.iter_mut().enumerate().collect();
        self.for_each(n, items, |s, r, v| {
            let (t, i) = owner[r];
            *v = self.site_velocity(lattices, (t, i), gamma, at, s);
        });
        out
    }

    /// Induced velocity at every station of every surface (see
    /// [`Self::site_velocities`]).
    pub fn station_velocities(&self, lattices: &[Lattice], gamma: &[f64]) -> Vec<[f64; 3]> {
        self.site_velocities(lattices, gamma, Site::Station)
    }

    /// Induced velocity at station `i` of surface `t`, its own sheet taken
    /// from its self block.
    pub fn station_velocity(
        &self,
        lattices: &[Lattice],
        t: usize,
        i: usize,
        gamma: &[f64],
        s: &mut Scratch,
    ) -> [f64; 3] {
        self.site_velocity(lattices, (t, i), gamma, Site::Station, s)
    }

    /// Induced velocity at strip `i` of surface `t`'s station or control
    /// point (`at`), its own sheet taken from its self block.
    pub fn site_velocity(
        &self,
        lattices: &[Lattice],
        (t, i): (usize, usize),
        gamma: &[f64],
        at: Site,
        s: &mut Scratch,
    ) -> [f64; 3] {
        let b = &self.self_blocks[t];
        let (p, own) = match at {
            Site::Station => (lattices[t].stations.get(i), &b.velocity),
            Site::Control => (lattices[t].control.get(i), &b.control),
        };
        let mut w = self.velocity_except(p, gamma, Some(t), s);
        let own = self.own_sheet_velocity(t, i, own, gamma);
        (0..3).for_each(|d| w[d] += own[d]);
        w
    }

    /// The velocity surface `t`'s own sheet induces at its point `i`, from
    /// the rows `rows` of its self block (its stations' or control points').
    fn own_sheet_velocity(&self, t: usize, i: usize, rows: &[Vec<f64>; 3], gamma: &[f64]) -> [f64; 3] {
        let n = self.self_blocks[t].n;
        let g = &gamma[self.offsets[t]..self.offsets[t + 1]];
        std::array::from_fn(|d| dot(&rows[d][i * n..(i + 1) * n], g))
    }

    /// Induced velocity at station `i` of surface `t` of its own vortices
    /// alone: its sheet (from its self block), its ground image and its
    /// rolled-up pair.
    pub fn own_station_velocity(
        &self,
        lattices: &[Lattice],
        t: usize,
        i: usize,
        gamma: &[f64],
        s: &mut Scratch,
    ) -> [f64; 3] {
        let p = lattices[t].stations.get(i);
        let g = &gamma[self.offsets[t]..self.offsets[t + 1]];
        let mut w = self.own_sheet_velocity(t, i, &self.self_blocks[t].velocity, gamma);
        let mut add = |v: [f64; 3]| (0..3).for_each(|d| w[d] += v[d]);
        if let Some(img) = self.images.get(t) {
            add(img.velocity(p, g, self.core, s));
        }
        if let Some((c, v)) = self.far_velocity(t, p, s) {
            add(v.map(|v| v * g[c]));
        }
        w
    }

    /// Induced normal velocity at control point `i` of surface `t`: row
    /// `i` of the influence matrix times `gamma`.
    pub fn control_velocity(&self, lattices: &[Lattice], t: usize, i: usize, gamma: &[f64], s: &mut Scratch) -> f64 {
        let l = &lattices[t];
        let (v, normal) = (self.velocity_except(l.control.get(i), gamma, Some(t), s), l.normals[i]);
        let b = &self.self_blocks[t];
        let own = dot(
            &b.normal[i * b.n..(i + 1) * b.n],
            &gamma[self.offsets[t]..self.offsets[t + 1]],
        );
        (0..3).map(|d| normal[d] * v[d]).sum::<f64>() + own
    }

    /// Induced velocity at `p` of the sheets of `surfaces` and their images.
    pub fn velocity_from(&self, p: [f64; 3], gamma: &[f64], surfaces: &[usize], s: &mut Scratch) -> [f64; 3] {
        let mut v = [0.0; 3];
        for &k in surfaces {
            let w = self.surface_velocity(k, p, gamma, self.core, s);
            (0..3).for_each(|d| v[d] += w[d]);
        }
        v
    }

    /// Induced velocity at `p` of surface `k`: its sheet (on the core
    /// `sheet_core`: singular on the surface itself), its rolled-up pair and
    /// their images.
    pub fn surface_velocity(
        &self,
        k: usize,
        p: [f64; 3],
        gamma: &[f64],
        sheet_core: Core,
        s: &mut Scratch,
    ) -> [f64; 3] {
        let g = &gamma[self.offsets[k]..self.offsets[k + 1]];
        let mut v = self.sheets[k].velocity(p, g, sheet_core, s);
        if let Some(img) = self.images.get(k) {
            let w = img.velocity(p, g, self.core, s);
            (0..3).for_each(|d| v[d] += w[d]);
        }
        if let Some((c, w)) = self.far_velocity(k, p, s) {
            (0..3).for_each(|d| v[d] += w[d] * g[c]);
        }
        v
    }

    /// The derivatives along `y` and `z` of `p` of the velocity that each surface's sheet and
    /// its ground image induce at `p` (see [`Sheet::velocity_gradient`]),
    /// `[sheet, image]` per surface; zero for surface `skip` (whose own
    /// sheet moves with the point) and for a missing image.
    pub fn velocity_gradients(
        &self,
        p: [f64; 3],
        gamma: &[f64],
        skip: usize,
        s: &mut Scratch,
    ) -> Vec<[[[f64; 2]; 3]; 2]> {
        (0..self.sheets.len())
            .map(|k| {
                let g = &gamma[self.offsets[k]..self.offsets[k + 1]];
                // A rolled-up pair's gradient, times the circulation it
                // carries, added to its sheet's.
                let with_far = |mut grad: [[f64; 2]; 3], far: Option<&FarPair>, s: &mut Scratch| {
                    if let Some(f) = far {
                        let (gf, c) = (f.velocity_gradient(p, s), g[f.column]);
                        (0..3).for_each(|d| (0..2).for_each(|e| grad[d][e] += gf[d][e] * c));
                    }
                    grad
                };
                let sheet = if k == skip {
                    [[0.0; 2]; 3]
                } else {
                    let own = self.sheets[k].velocity_gradient(p, g, self.core, s);
                    with_far(own, self.far[k].as_deref(), s)
                };
                let image = (self.images.get(k)).map_or([[0.0; 2]; 3], |i| i.velocity_gradient(p, g, self.core, s));
                [sheet, with_far(image, self.far_images[k].as_ref(), s)]
            })
            .collect()
    }

    /// The row-major velocity matrices at the stations or the control
    /// points of every surface (`at`), one per component: entry `(i, j)` of
    /// matrix `d` is component `d` of the velocity at point `i` induced by
    /// unit circulation on horseshoe `j`, images included; each surface's
    /// own sheet from its self block. The blocks `reuse` marks are copied
    /// from its matrices instead: the same kernels on the same points and
    /// sheets would give them again, to the bit.
    pub fn velocity_matrices(&self, lattices: &[Lattice], at: Site, reuse: Option<Reuse>) -> [Vec<f64>; 3] {
        let n = self.unknowns();
        let rows = owners(lattices);
        let mut w = [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]];
        let [wx, wy, wz] = &mut w;
        let items: Vec<(usize, [&mut [f64]; 3])> = wx
            .chunks_mut(n)
            .zip(wy.chunks_mut(n))
            .zip(wz.chunks_mut(n))
            .map(|((x, y), z)| [x, y, z])
            .enumerate()
            .collect();
        self.for_each(n, items, |s, r, mut row| {
            let (t, i) = rows[r];
            let b = &self.self_blocks[t];
            let (p, own) = match at {
                Site::Station => (lattices[t].stations.get(i), &b.velocity),
                Site::Control => (lattices[t].control.get(i), &b.control),
            };
            let mut tmp = [Vec::new(), Vec::new(), Vec::new()];
            for (k, sheet) in self.sheets.iter().enumerate() {
                let range = self.offsets[k]..self.offsets[k + 1];
                let [ox, oy, oz] = &mut row;
                let mut out = [&mut ox[range.clone()], &mut oy[range.clone()], &mut oz[range.clone()]];
                if let Some(old) = reuse.as_ref().filter(|u| u.same[t][k]) {
                    let from = r * n + range.start..r * n + range.end;
                    out.iter_mut()
                        .zip(old.matrices)
                        .for_each(|(o, m)| o.copy_from_slice(&m[from.clone()]));
                    continue;
                }
                if k == t {
                    out.iter_mut()
                        .zip(own)
                        .for_each(|(o, v)| o.copy_from_slice(&v[i * b.n..(i + 1) * b.n]));
                } else {
                    let [x, y, z] = &mut out;
                    sheet.velocity_rows(p, self.core, s, [x, y, z]);
                }
                if let Some(img) = self.images.get(k) {
                    tmp.iter_mut().for_each(|t| t.resize(out[0].len(), 0.0));
                    let [x, y, z] = &mut tmp;
                    img.velocity_rows(p, self.core, s, [x, y, z]);
                    out.iter_mut()
                        .zip(&tmp)
                        .for_each(|(o, t)| o.iter_mut().zip(t).for_each(|(o, t)| *o += t));
                }
                if let Some((c, v)) = self.far_velocity(k, p, s) {
                    out.iter_mut().zip(v).for_each(|(o, v)| o[c] += v);
                }
            }
        });
        w
    }
}
