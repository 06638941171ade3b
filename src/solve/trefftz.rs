//! Trefftz-plane induced drag of every surface, the far-field cross-check
//! of the near-field forces.
//!
//! Far downstream the trailing legs are infinite lines, and the drag is the
//! kinetic energy of the cross flow they induce per unit length. The wake of
//! every surface is projected on one plane normal to the legs: the trace of
//! the leg leaving node `k` is a 2-D point vortex of strength `Γ_{k−1} − Γ_k`
//! (ground images mirrored, of opposite strength), and the drag of strip
//! `i` is `D_i = −(ρ/2) Γ_i (V·n)_i |Δs_i|`, its normal wash `V·n` taken at
//! its station's trace, where its control point and force point lie. This
//! is AVL's TPFORC (`atpforc.f`): its normal wash is taken at the strip's
//! projected control point, not at the middle of the trace segment, which
//! with cosine spacing lies elsewhere and biased the figure low by O(1/N).
//!
//! **Where the traces are.** Each trace is the point where a leg crosses the
//! plane, projected *along its own leg*:
//! - `chord`: the legs run along each surface's chord from its nodes. The
//!   plane is normal to the surfaces' mean leg direction (AVL's body `x`
//!   when every surface has one incidence, as in AVL), through the most
//!   downstream node: each trailer's traces then sit `Δx·sin α` above where
//!   its nodes' `(y, z)` would put it, as its legs do at that plane. Legs of
//!   different incidences are not parallel, and a plane that every leg
//!   crosses at its own height is then the nearest one behind the formation.
//! - `freestream`: the legs run along the free stream from the trailing
//!   edge, so the traces are the trailing-edge points (exact).
//! - `rollup`: the same traces, those of the flat sheet the wake rolls up
//!   from. In inviscid flow the roll-up conserves the cross flow's kinetic
//!   energy, so this is the far-field drag of the formation's shed loading;
//!   but a trailer's near field in the leader's rolled-up pair is not that
//!   of the flat sheet, so the total is then no check of the near field.
//!
//! **Per surface.** Each surface's figure is its strips' sum (AVL's strip
//! sum), with the wash of every trace: the surfaces' figures add up to the
//! formation's, but split between staggered surfaces as the far field does
//! (Munk's stagger theorem: the total is invariant, the split is not). Each
//! surface's *own* figure takes the wash of its own wake and image only:
//! that is the figure its own near-field drag (its own sheet and image on
//! it) must equal, and the kink check ([`super::kink`]) compares the two.
//!
//! Vortex cores as in the near field: a surface's own traces singular on
//! itself, every other trace and every image on the formation's core.

use rayon::prelude::*;

use super::assembly::VortexSystem;
use crate::geometry::lattice::Lattice;
use crate::util::{cross, dot};
use crate::vortex::core::Core;
use crate::vortex::sheet::{Legs, Sheet};

/// Trefftz-plane drags `D/(ρV∞²)` of every surface, in the scene's order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TrefftzDrag {
    /// Each surface's strip sum with the wash of every wake (images
    /// included): the figures add up to the formation's.
    pub surface: Vec<f64>,
    /// Each surface's strip sum with the wash of its own wake and image
    /// only.
    pub own: Vec<f64>,
}

impl TrefftzDrag {
    /// The formation's Trefftz-plane drag.
    pub fn total(&self) -> f64 {
        self.surface.iter().sum()
    }
}

/// The trace plane: unit normal `d` (the legs' mean direction), the
/// in-plane axes `e_y`, `e_z` (`d × e_y = e_z`) and its offset along `d`.
struct Plane {
    d: [f64; 3],
    ey: [f64; 3],
    ez: [f64; 3],
    offset: f64,
}

/// Where a sheet's far legs start, and their direction.
fn legs_of(sheet: &Sheet) -> (&crate::vortex::sheet::Points, [f64; 3]) {
    match sheet.legs() {
        Legs::Straight { dir } => (sheet.nodes(), *dir),
        Legs::Kinked { te, dir } => (te, *dir),
        // The flat sheet before it rolls up: along the free stream from the
        // trailing edge; an image's along the free stream too.
        Legs::Rolled { te, .. } => (te, [1.0, 0.0, 0.0]),
        Legs::Bare => (sheet.nodes(), [1.0, 0.0, 0.0]),
    }
}

fn normalized(v: [f64; 3]) -> [f64; 3] {
    let n = dot(&v, &v).sqrt();
    v.map(|c| c / n)
}

impl Plane {
    /// The plane normal to the real sheets' mean leg direction, through
    /// their most downstream leg start.
    fn of(sheets: &[Sheet]) -> Plane {
        let mut mean = [0.0; 3];
        for s in sheets {
            let dir = legs_of(s).1;
            (0..3).for_each(|k| mean[k] += dir[k]);
        }
        let d = normalized(mean);
        let ey = normalized(std::array::from_fn(|k| [0.0, 1.0, 0.0][k] - d[1] * d[k]));
        let ez = cross(d, ey);
        let offset = sheets
            .iter()
            .flat_map(|s| {
                let p = legs_of(s).0;
                (0..p.len()).map(move |k| dot(&p.get(k), &d))
            })
            .fold(f64::NEG_INFINITY, f64::max);
        Plane { d, ey, ez, offset }
    }

    /// The in-plane coordinates of the point where the line through `p`
    /// along `dir` crosses the plane.
    fn trace(&self, p: [f64; 3], dir: [f64; 3]) -> [f64; 2] {
        let t = (self.offset - dot(&p, &self.d)) / dot(&dir, &self.d);
        let q: [f64; 3] = std::array::from_fn(|k| p[k] + t * dir[k]);
        [dot(&q, &self.ey), dot(&q, &self.ez)]
    }

    /// The traces of a sheet's legs.
    fn traces(&self, sheet: &Sheet) -> Vec<[f64; 2]> {
        let (p, dir) = legs_of(sheet);
        (0..p.len()).map(|k| self.trace(p.get(k), dir)).collect()
    }
}

/// The point vortices of one sheet's traces: `(y, z, strength)`.
fn vortices(traces: &[[f64; 2]], gamma: &[f64], sign: f64) -> Vec<[f64; 3]> {
    (0..traces.len())
        .map(|k| {
            let before = if k > 0 { gamma[k - 1] } else { 0.0 };
            let after = gamma.get(k).copied().unwrap_or(0.0);
            [traces[k][0], traces[k][1], sign * (before - after)]
        })
        .collect()
}

/// The cross-flow velocity `(v, w)` at `p` of point vortices on `core`.
fn wash(p: [f64; 2], vortices: &[[f64; 3]], core: Core) -> [f64; 2] {
    let (mut v, mut w) = (0.0, 0.0);
    for &[yv, zv, s] in vortices {
        let (ry, rz) = (p[0] - yv, p[1] - zv);
        let r2 = ry * ry + rz * rz;
        if r2 > 0.0 {
            let f = s * core.ratio(r2) / (r2 * 2.0 * std::f64::consts::PI);
            v -= f * rz;
            w += f * ry;
        }
    }
    [v, w]
}

/// Where each strip's station lies along its bound vortex, as a fraction
/// from its first node.
fn station_fractions(lattice: &Lattice) -> Vec<f64> {
    (0..lattice.len())
        .map(|i| {
            let (a, s, b) = (lattice.nodes.get(i), lattice.stations.get(i), lattice.bound[i]);
            let r: [f64; 3] = std::array::from_fn(|k| s[k] - a[k]);
            dot(&r, &b) / dot(&b, &b)
        })
        .collect()
}

/// The Trefftz-plane drags of a vortex system (images included) placed as
/// `lattices`, carrying `gamma` (concatenated per surface).
pub(crate) fn trefftz_drag(system: &VortexSystem, lattices: &[Lattice], gamma: &[f64]) -> TrefftzDrag {
    let (sheets, images, offsets, core) = (&system.sheets, &system.images, &system.offsets, system.core);
    let plane = Plane::of(sheets);
    let gamma_of = |k: usize| &gamma[offsets[k]..offsets[k + 1]];
    let traces: Vec<Vec<[f64; 2]>> = sheets.iter().map(|s| plane.traces(s)).collect();
    let own: Vec<Vec<[f64; 3]>> = (0..sheets.len())
        .map(|k| vortices(&traces[k], gamma_of(k), sheets[k].sign()))
        .collect();
    let image: Vec<Vec<[f64; 3]>> = (images.iter().enumerate())
        .map(|(k, s)| vortices(&plane.traces(s), gamma_of(k), s.sign()))
        .collect();
    let none = Vec::new();
    // Each surface's strip sums on its own (in the same order on any
    // thread count: the same bits), the surfaces on both cores.
    let per_surface = |(k, lattice): (usize, &Lattice)| {
        let (g, t, own_image) = (gamma_of(k), &traces[k], image.get(k).unwrap_or(&none));
        let (mut own_sum, mut surface_sum) = (0.0, 0.0);
        for (i, frac) in station_fractions(lattice).into_iter().enumerate() {
            let (a, b) = (t[i], t[i + 1]);
            let p = [a[0] + frac * (b[0] - a[0]), a[1] + frac * (b[1] - a[1])];
            let add = |acc: [f64; 2], w: [f64; 2]| [acc[0] + w[0], acc[1] + w[1]];
            let self_wash = add(wash(p, &own[k], Core::Singular), wash(p, own_image, core));
            let others = (0..sheets.len())
                .filter(|&j| j != k)
                .map(|j| wash(p, &own[j], core))
                .chain((0..image.len()).filter(|&j| j != k).map(|j| wash(p, &image[j], core)))
                .fold(self_wash, add);
            // n |Δs| = d × Δs = (−Δz, Δy) in the plane.
            let (dy, dz) = (b[0] - a[0], b[1] - a[1]);
            let drag = |[v, w]: [f64; 2]| -0.5 * g[i] * (-v * dz + w * dy);
            own_sum += drag(self_wash);
            surface_sum += drag(others);
        }
        (own_sum, surface_sum)
    };
    let sums: Vec<(f64, f64)> = lattices.par_iter().enumerate().map(per_surface).collect();
    TrefftzDrag {
        surface: sums.iter().map(|s| s.1).collect(),
        own: sums.iter().map(|s| s.0).collect(),
    }
}
