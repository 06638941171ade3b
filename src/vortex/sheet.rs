//! A spanwise row of horseshoe vortices in structure-of-arrays form, and the
//! batched kernels that evaluate all of them at one point.
//!
//! Adjacent horseshoes share their trailing legs: strip `i` is bounded by
//! nodes `i` and `i + 1`, its bound vortex runs from node `i` to node `i + 1`,
//! and the trailing leg that leaves node `k` carries `Γ_{k−1} − Γ_k` (with
//! `Γ_{−1} = Γ_N = 0`). Evaluating the `N + 1` legs once, instead of the
//! `2N` legs of separate horseshoes, and sharing `|p − node_k|` between the
//! bound segments and the leg of a node, is what makes assembly cheap.

use super::core::Core;
use super::kernel::{CoreFn, SegLen, inv_norm, seg, semi};
use crate::dispatch_core;
use crate::solve::linear::dot;

/// Points in structure-of-arrays form.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Points {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
}

impl Points {
    pub fn with_capacity(n: usize) -> Self {
        Self {
            x: Vec::with_capacity(n),
            y: Vec::with_capacity(n),
            z: Vec::with_capacity(n),
        }
    }
    pub fn push(&mut self, p: [f64; 3]) {
        self.x.push(p[0]);
        self.y.push(p[1]);
        self.z.push(p[2]);
    }
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    pub fn get(&self, i: usize) -> [f64; 3] {
        [self.x[i], self.y[i], self.z[i]]
    }
    /// The mirror image in the horizontal plane `z = z_ground`.
    pub fn mirrored(&self, z_ground: f64) -> Self {
        Self {
            x: self.x.clone(),
            y: self.y.clone(),
            z: self.z.iter().map(|z| 2.0 * z_ground - z).collect(),
        }
    }
}

/// How the trailing legs of a sheet leave its nodes.
#[derive(Clone, Debug, PartialEq)]
pub enum Legs {
    /// One semi-infinite line per node along the unit vector `dir`.
    Straight { dir: [f64; 3] },
    /// A finite segment from each node to its trailing-edge point, then a
    /// semi-infinite line from there along the unit vector `dir`.
    Kinked { te: Points, dir: [f64; 3] },
}

/// One spanwise row of `N` horseshoes (`N + 1` nodes), possibly a ground
/// image, whose circulations are multiplied by `sign` (−1 for an image).
#[derive(Clone, Debug, PartialEq)]
pub struct Sheet {
    nodes: Points,
    legs: Legs,
    sign: f64,
    /// Lengths of the bound segments, `N`.
    bound_len: Vec<SegLen>,
    /// Lengths of the finite legs of a kinked wake, `N + 1` (else empty).
    leg_len: Vec<SegLen>,
}

/// Scratch space reused between evaluations, to keep the hot loop free of
/// allocation.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    rx: Vec<f64>,
    ry: Vec<f64>,
    rz: Vec<f64>,
    ir: Vec<f64>,
    /// Normal component (or x, y, z components) of each leg's velocity.
    lx: Vec<f64>,
    ly: Vec<f64>,
    lz: Vec<f64>,
    /// Per-horseshoe velocity components, for weighted sums.
    rows: [Vec<f64>; 3],
}

impl Scratch {
    #[inline(always)]
    fn prepare(&mut self, n_nodes: usize) {
        for v in [
            &mut self.rx,
            &mut self.ry,
            &mut self.rz,
            &mut self.ir,
            &mut self.lx,
            &mut self.ly,
            &mut self.lz,
        ] {
            v.clear();
            v.resize(n_nodes, 0.0);
        }
    }
}

/// Fills `rx, ry, rz, ir` with `p − q_k` and `1/|p − q_k|` for the points `q`.
#[inline(always)]
fn relative(p: [f64; 3], q: &Points, rx: &mut [f64], ry: &mut [f64], rz: &mut [f64], ir: &mut [f64]) {
    let n = rx.len();
    let (qx, qy, qz) = (&q.x[..n], &q.y[..n], &q.z[..n]);
    for k in 0..n {
        let dx = p[0] - qx[k];
        let dy = p[1] - qy[k];
        let dz = p[2] - qz[k];
        rx[k] = dx;
        ry[k] = dy;
        rz[k] = dz;
        ir[k] = inv_norm(dx * dx + dy * dy + dz * dz);
    }
}

fn lengths(a: &Points, b: &Points, from: usize) -> Vec<SegLen> {
    (0..a.len() - from)
        .map(|k| {
            let (p, q) = (a.get(k + from), b.get(k));
            SegLen::new((0..3).map(|d| (p[d] - q[d]).powi(2)).sum())
        })
        .collect()
}

impl Sheet {
    /// A sheet of horseshoes on `nodes` (at least two) with legs `legs`,
    /// circulations multiplied by `sign`.
    pub fn new(nodes: Points, legs: Legs, sign: f64) -> Self {
        assert!(nodes.len() >= 2, "a sheet needs two nodes");
        let bound_len = lengths(&nodes, &nodes, 1);
        let leg_len = match &legs {
            Legs::Straight { .. } => Vec::new(),
            Legs::Kinked { te, .. } => lengths(&nodes, te, 0),
        };
        Sheet {
            nodes,
            legs,
            sign,
            bound_len,
            leg_len,
        }
    }

    pub fn nodes(&self) -> &Points {
        &self.nodes
    }
    pub fn legs(&self) -> &Legs {
        &self.legs
    }
    pub fn sign(&self) -> f64 {
        self.sign
    }

    /// Number of horseshoes (strips).
    pub fn len(&self) -> usize {
        self.nodes.len().saturating_sub(1)
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The ground image of this sheet in the plane `z = z_ground`, with
    /// opposite circulation.
    pub fn mirrored(&self, z_ground: f64) -> Sheet {
        let flip = |d: [f64; 3]| [d[0], d[1], -d[2]];
        Sheet {
            nodes: self.nodes.mirrored(z_ground),
            legs: match &self.legs {
                Legs::Straight { dir } => Legs::Straight { dir: flip(*dir) },
                Legs::Kinked { te, dir } => Legs::Kinked {
                    te: te.mirrored(z_ground),
                    dir: flip(*dir),
                },
            },
            sign: -self.sign,
            bound_len: self.bound_len.clone(),
            leg_len: self.leg_len.clone(),
        }
    }

    /// Leg velocities (unit circulation along the leg, downstream) into
    /// `s.lx/ly/lz`, after `s.rx..s.ir` hold `p − node`.
    #[inline(always)]
    fn legs_into<C: CoreFn>(&self, c: C, p: [f64; 3], s: &mut Scratch) {
        let m = self.nodes.len();
        let (rx, ry, rz, ir) = (&s.rx[..m], &s.ry[..m], &s.rz[..m], &s.ir[..m]);
        let (lx, ly, lz) = (&mut s.lx[..m], &mut s.ly[..m], &mut s.lz[..m]);
        match &self.legs {
            Legs::Straight { dir } => {
                for k in 0..m {
                    let v = semi(c, rx[k], ry[k], rz[k], ir[k], *dir);
                    lx[k] = v[0];
                    ly[k] = v[1];
                    lz[k] = v[2];
                }
            }
            Legs::Kinked { te, dir } => {
                let (ex, ey, ez) = (&te.x[..m], &te.y[..m], &te.z[..m]);
                let len = &self.leg_len[..m];
                for k in 0..m {
                    let (tx, ty, tz) = (p[0] - ex[k], p[1] - ey[k], p[2] - ez[k]);
                    let it = inv_norm(tx * tx + ty * ty + tz * tz);
                    let a = seg(c, rx[k], ry[k], rz[k], ir[k], tx, ty, tz, it, len[k]);
                    let b = semi(c, tx, ty, tz, it, *dir);
                    lx[k] = a[0] + b[0];
                    ly[k] = a[1] + b[1];
                    lz[k] = a[2] + b[2];
                }
            }
        }
    }

    /// Writes into `out[i]` the velocity component along the unit vector
    /// `normal` that horseshoe `i` of unit circulation (times `sign`)
    /// induces at `p`. `out.len()` must be [`Sheet::len`].
    pub fn normal_row(&self, p: [f64; 3], normal: [f64; 3], core: Core, s: &mut Scratch, out: &mut [f64]) {
        dispatch_core!(core, normal_row_impl, self, p, normal, s, out)
    }

    /// The velocity at `p` of the whole sheet carrying the circulations
    /// `gamma` (one per strip, times `sign`).
    pub fn velocity(&self, p: [f64; 3], gamma: &[f64], core: Core, s: &mut Scratch) -> [f64; 3] {
        dispatch_core!(core, velocity_impl, self, p, gamma, s)
    }

    /// The velocity at `p` of unit-circulation horseshoe `i` of this sheet,
    /// times `sign`, as three rows: `out[d][i]` is component `d`.
    pub fn velocity_rows(&self, p: [f64; 3], core: Core, s: &mut Scratch, out: [&mut [f64]; 3]) {
        dispatch_core!(core, velocity_rows_impl, self, p, s, out)
    }
}

#[inline(always)]
fn prepare_at(sheet: &Sheet, p: [f64; 3], s: &mut Scratch) {
    s.prepare(sheet.nodes.len());
    relative(p, &sheet.nodes, &mut s.rx, &mut s.ry, &mut s.rz, &mut s.ir);
}

#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn normal_row_impl<C: CoreFn>(c: C, sh: &Sheet, p: [f64; 3], n: [f64; 3], s: &mut Scratch, out: &mut [f64]) {
    let strips = sh.len();
    assert_eq!(out.len(), strips, "normal_row: output length");
    prepare_at(sh, p, s);
    sh.legs_into(c, p, s);
    // Project the legs on the normal once.
    {
        let m = strips + 1;
        let (lx, ly, lz) = (&mut s.lx[..m], &s.ly[..m], &s.lz[..m]);
        for k in 0..m {
            lx[k] = n[0] * lx[k] + n[1] * ly[k] + n[2] * lz[k];
        }
    }
    let m = strips;
    let (ax, ay, az, ai, al) = (&s.rx[..m], &s.ry[..m], &s.rz[..m], &s.ir[..m], &s.lx[..m]);
    let (bx, by, bz, bi, bl) = (&s.rx[1..=m], &s.ry[1..=m], &s.rz[1..=m], &s.ir[1..=m], &s.lx[1..=m]);
    let out = &mut out[..m];
    let len = &sh.bound_len[..m];
    for i in 0..m {
        let b = seg(c, ax[i], ay[i], az[i], ai[i], bx[i], by[i], bz[i], bi[i], len[i]);
        let nb = n[0] * b[0] + n[1] * b[1] + n[2] * b[2];
        out[i] = sh.sign * (nb + bl[i] - al[i]);
    }
}

#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn velocity_rows_impl<C: CoreFn>(c: C, sh: &Sheet, p: [f64; 3], s: &mut Scratch, out: [&mut [f64]; 3]) {
    let strips = sh.len();
    prepare_at(sh, p, s);
    sh.legs_into(c, p, s);
    let m = strips;
    let [ox, oy, oz] = out;
    let (ox, oy, oz) = (&mut ox[..m], &mut oy[..m], &mut oz[..m]);
    let (ax, ay, az, ai) = (&s.rx[..m], &s.ry[..m], &s.rz[..m], &s.ir[..m]);
    let (bx, by, bz, bi) = (&s.rx[1..=m], &s.ry[1..=m], &s.rz[1..=m], &s.ir[1..=m]);
    let (lax, lay, laz) = (&s.lx[..m], &s.ly[..m], &s.lz[..m]);
    let (lbx, lby, lbz) = (&s.lx[1..=m], &s.ly[1..=m], &s.lz[1..=m]);
    let len = &sh.bound_len[..m];
    for i in 0..m {
        let b = seg(c, ax[i], ay[i], az[i], ai[i], bx[i], by[i], bz[i], bi[i], len[i]);
        ox[i] = sh.sign * (b[0] + lbx[i] - lax[i]);
        oy[i] = sh.sign * (b[1] + lby[i] - lay[i]);
        oz[i] = sh.sign * (b[2] + lbz[i] - laz[i]);
    }
}

fn velocity_impl<C: CoreFn>(c: C, sh: &Sheet, p: [f64; 3], gamma: &[f64], s: &mut Scratch) -> [f64; 3] {
    let strips = sh.len();
    assert_eq!(gamma.len(), strips, "velocity: circulation length");
    // Σ Γᵢ vᵢ from the per-horseshoe rows, with vectorisable dot products
    // (a running sum in one loop would not vectorise).
    let mut rows = std::mem::take(&mut s.rows);
    rows.iter_mut().for_each(|r| r.resize(strips, 0.0));
    let [x, y, z] = &mut rows;
    velocity_rows_impl(c, sh, p, s, [x, y, z]);
    let v = [dot(x, gamma), dot(y, gamma), dot(z, gamma)];
    s.rows = rows;
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vortex::kernel::{segment, semi_infinite};
    use nalgebra::Vector3;

    fn sheet(kinked: bool) -> Sheet {
        let mut nodes = Points::default();
        let mut te = Points::default();
        for k in 0..5 {
            let y = -1.0 + 0.5 * k as f64 + 0.03 * (k * k) as f64;
            nodes.push([0.1 * y.abs(), y, 0.05 * y]);
            te.push([0.1 * y.abs() + 0.6, y, 0.05 * y - 0.05]);
        }
        let dir = [0.996_194_698_091_745_5, 0.0, -0.087_155_742_747_658_17];
        let legs = if kinked {
            Legs::Kinked {
                te,
                dir: [1.0, 0.0, 0.0],
            }
        } else {
            Legs::Straight { dir }
        };
        Sheet::new(nodes, legs, 1.0)
    }

    /// The batched evaluation equals the sum of the scalar vector kernels
    /// over separate horseshoes.
    #[test]
    fn batched_equals_separate_horseshoes() {
        for kinked in [false, true] {
            let sh = sheet(kinked);
            let p = [0.4, 0.2, -0.1];
            let pv = Vector3::from(p);
            let mut s = Scratch::default();
            let mut rows = [vec![0.0; 4], vec![0.0; 4], vec![0.0; 4]];
            let [a, b, c] = &mut rows;
            sh.velocity_rows(p, Core::Singular, &mut s, [a, b, c]);
            for i in 0..4 {
                let n0 = Vector3::from(sh.nodes.get(i));
                let n1 = Vector3::from(sh.nodes.get(i + 1));
                let leg = |n: Vector3<f64>, k: usize| match &sh.legs {
                    Legs::Straight { dir } => semi_infinite(&pv, &n, &Vector3::from(*dir), Core::Singular),
                    Legs::Kinked { te, dir } => {
                        let t = Vector3::from(te.get(k));
                        segment(&pv, &n, &t, Core::Singular)
                            + semi_infinite(&pv, &t, &Vector3::from(*dir), Core::Singular)
                    }
                };
                let v = segment(&pv, &n0, &n1, Core::Singular) + leg(n1, i + 1) - leg(n0, i);
                for d in 0..3 {
                    assert!((rows[d][i] - v[d]).abs() < 1e-15, "kinked={kinked} i={i} d={d}");
                }
            }
        }
    }

    /// Weighted velocity equals the rows times the circulations, and the
    /// image of a sheet cancels its normal velocity on the ground plane.
    #[test]
    fn weighted_velocity_and_image_cancel() {
        let sh = sheet(true);
        let gamma = [0.3, 0.7, 0.9, 0.4];
        let mut s = Scratch::default();
        let p = [0.7, -0.3, 0.2];
        let mut rows = [vec![0.0; 4], vec![0.0; 4], vec![0.0; 4]];
        let [a, b, c] = &mut rows;
        sh.velocity_rows(p, Core::Singular, &mut s, [a, b, c]);
        let v = sh.velocity(p, &gamma, Core::Singular, &mut s);
        for d in 0..3 {
            let expect: f64 = (0..4).map(|i| rows[d][i] * gamma[i]).sum();
            assert!((v[d] - expect).abs() < 1e-15);
        }
        let zg = -0.8;
        let img = sh.mirrored(zg);
        for q in [[0.0, 0.1, zg], [3.0, -2.0, zg], [0.5, 0.9, zg]] {
            let w =
                sh.velocity(q, &gamma, Core::Singular, &mut s)[2] + img.velocity(q, &gamma, Core::Singular, &mut s)[2];
            assert!(w.abs() < 1e-15, "w on ground = {w}");
        }
    }
}
