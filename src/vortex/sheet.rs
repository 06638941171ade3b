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
use super::core::{CoreFn, dispatch_core};
use super::kernel::{Parts, SegLen, finish, seg_parts, semi_parts};
use super::real::{Dual, Real};
use crate::util::dot;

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
    /// A finite segment from each node to its trailing-edge point, then one
    /// from there to the node's merge point, where the rolled-up wake's line
    /// of its side takes its vorticity on (see [`super::rollup`]).
    Rolled { te: Points, merge: Points },
    /// No legs: the row of bound segments alone, a vortex polyline when
    /// every circulation is the same (a rolled-up wake's line).
    Bare,
}

/// One spanwise row of `N` horseshoes (`N + 1` nodes), possibly a ground
/// image, whose circulations are multiplied by `sign` (−1 for an image).
#[derive(Clone, Debug, PartialEq)]
pub struct Sheet {
    nodes: Points,
    legs: Legs,
    sign: f64,
    /// Lengths of the bound segments, `N` and one of padding.
    bound_len: Lengths,
    /// Lengths of the finite legs of a kinked or rolled wake, `N + 1` (else
    /// empty).
    leg_len: Lengths,
    /// Lengths of a rolled wake's legs from the trailing edge to the merge
    /// points, `N + 1` (else empty).
    tail_len: Lengths,
}

/// Scratch space reused between evaluations, to keep the hot loop free of
/// allocation.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    /// `p − node_k` and its norm, one entry of padding at the end.
    rx: Vec<f64>,
    ry: Vec<f64>,
    rz: Vec<f64>,
    rn: Vec<f64>,
    /// Velocity of each leg (unit circulation, downstream).
    lx: Vec<f64>,
    ly: Vec<f64>,
    lz: Vec<f64>,
    /// Velocity of each bound segment (unit circulation).
    bx: Vec<f64>,
    by: Vec<f64>,
    bz: Vec<f64>,
    /// Derivatives of each horseshoe's weighted velocity, see
    /// [`gradient_elements`].
    grad: [Vec<f64>; 6],
    /// Leg strengths of the circulations of a weighted sum.
    rows: [Vec<f64>; 1],
}

impl Scratch {
    /// Sizes the arrays for a sheet of `n_nodes` nodes. Every entry is
    /// overwritten before it is read, so nothing is cleared.
    #[inline(always)]
    fn prepare(&mut self, n_nodes: usize) {
        for v in [
            &mut self.lx,
            &mut self.ly,
            &mut self.lz,
            &mut self.bx,
            &mut self.by,
            &mut self.bz,
        ] {
            if v.len() != n_nodes {
                v.resize(n_nodes, 0.0);
            }
        }
    }
}

/// Squared lengths of segments and their reciprocals, as two arrays so
/// that the kernel loops read them with unit stride.
#[derive(Clone, Debug, Default, PartialEq)]
struct Lengths {
    l2: Vec<f64>,
    inv_l2: Vec<f64>,
}

impl Lengths {
    fn push(&mut self, l: SegLen) {
        self.l2.push(l.l2);
        self.inv_l2.push(l.inv_l2);
    }
    /// Segment `k`'s.
    #[inline(always)]
    fn at(&self, k: usize) -> SegLen {
        SegLen {
            l2: self.l2[k],
            inv_l2: self.inv_l2[k],
        }
    }
}

/// Segment `k`'s length from its slices of squared lengths and their
/// reciprocals.
#[inline(always)]
fn length_at(l: [&[f64]; 2], k: usize) -> SegLen {
    SegLen {
        l2: l[0][k],
        inv_l2: l[1][k],
    }
}

fn lengths(a: &Points, b: &Points, from: usize) -> Lengths {
    let mut out = Lengths::default();
    for k in 0..a.len() - from {
        let (p, q) = (a.get(k + from), b.get(k));
        out.push(SegLen::new((0..3).map(|d| (p[d] - q[d]).powi(2)).sum()));
    }
    out
}

impl Sheet {
    /// A sheet of horseshoes on `nodes` (at least two) with legs `legs`,
    /// circulations multiplied by `sign`.
    pub fn new(nodes: Points, legs: Legs, sign: f64) -> Self {
        assert!(nodes.len() >= 2, "a sheet needs two nodes");
        let mut bound_len = lengths(&nodes, &nodes, 1);
        // Padding for the node past the last strip, whose bound is unused.
        bound_len.push(SegLen::new(1.0));
        let (leg_len, tail_len) = match &legs {
            Legs::Straight { .. } | Legs::Bare => Default::default(),
            Legs::Kinked { te, .. } => (lengths(&nodes, te, 0), Lengths::default()),
            Legs::Rolled { te, merge } => (lengths(&nodes, te, 0), lengths(te, merge, 0)),
        };
        Sheet {
            nodes,
            legs,
            sign,
            bound_len,
            leg_len,
            tail_len,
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
                Legs::Rolled { te, merge } => Legs::Rolled {
                    te: te.mirrored(z_ground),
                    merge: merge.mirrored(z_ground),
                },
                Legs::Bare => Legs::Bare,
            },
            sign: -self.sign,
            bound_len: self.bound_len.clone(),
            leg_len: self.leg_len.clone(),
            tail_len: self.tail_len.clone(),
        }
    }

    /// Writes into `out[i]` the velocity component along the unit vector
    /// `normal` that horseshoe `i` of unit circulation (times `sign`)
    /// induces at `p`. `out.len()` must be [`Sheet::len`].
    pub fn normal_row(&self, p: [f64; 3], normal: [f64; 3], core: Core, s: &mut Scratch, out: &mut [f64]) {
        assert_eq!(out.len(), self.len(), "normal_row: output length");
        dispatch_core!(core, elements, self, p, s);
        normal_combine(self.sign, normal, s, out);
    }

    /// The velocity at `p` of unit-circulation horseshoe `i` of this sheet,
    /// times `sign`, as three rows: `out[d][i]` is component `d`.
    pub fn velocity_rows(&self, p: [f64; 3], core: Core, s: &mut Scratch, out: [&mut [f64]; 3]) {
        dispatch_core!(core, elements, self, p, s);
        let [ox, oy, oz] = out;
        let m = self.len();
        for (d, o) in [ox, oy, oz].into_iter().enumerate() {
            let (b, l) = match d {
                0 => (&s.bx, &s.lx),
                1 => (&s.by, &s.ly),
                _ => (&s.bz, &s.lz),
            };
            horseshoe_combine(self.sign, &b[..m], &l[..m], &l[1..=m], &mut o[..m]);
        }
    }

    /// The derivatives of [`Sheet::velocity`] along `y` and `z` of the
    /// field point `p`: `out[d][e] = ∂v_d/∂p_{1+e}`. A rigid translation
    /// `t` of the sheet in the `y`–`z` plane changes the velocity at a fixed
    /// point by `−out · (t_y, t_z)`.
    pub fn velocity_gradient(&self, p: [f64; 3], gamma: &[f64], core: Core, s: &mut Scratch) -> [[f64; 2]; 3] {
        assert_eq!(gamma.len(), self.len(), "velocity_gradient: circulation length");
        let mut legs = std::mem::take(&mut s.rows[0]);
        leg_strengths(gamma, &mut legs);
        dispatch_core!(core, gradient_elements, self, p, gamma, &legs, s);
        s.rows[0] = legs;
        std::array::from_fn(|d| std::array::from_fn(|e| self.sign * s.grad[2 * d + e].iter().sum::<f64>()))
    }

    /// The velocity at `p` of the whole sheet carrying the circulations
    /// `gamma` (one per strip, times `sign`): `Σ Γᵢ boundᵢ + Σ γₖ legₖ`
    /// with the leg strengths `γₖ = Γₖ₋₁ − Γₖ`, as vectorisable dot products.
    pub fn velocity(&self, p: [f64; 3], gamma: &[f64], core: Core, s: &mut Scratch) -> [f64; 3] {
        let m = self.len();
        assert_eq!(gamma.len(), m, "velocity: circulation length");
        dispatch_core!(core, elements, self, p, s);
        let legs = leg_strengths(gamma, &mut s.rows[0]);
        [
            self.sign * (dot(&s.bx[..m], gamma) + dot(&s.lx[..=m], legs)),
            self.sign * (dot(&s.by[..m], gamma) + dot(&s.ly[..=m], legs)),
            self.sign * (dot(&s.bz[..m], gamma) + dot(&s.lz[..=m], legs)),
        ]
    }
}

/// The strengths `γₖ = Γₖ₋₁ − Γₖ` of the legs, in `out`.
fn leg_strengths<'a>(gamma: &[f64], out: &'a mut Vec<f64>) -> &'a [f64] {
    let m = gamma.len();
    out.clear();
    out.extend((0..=m).map(|k| if k > 0 { gamma[k - 1] } else { 0.0 } - if k < m { gamma[k] } else { 0.0 }));
    out
}

/// `out[i] = sign · n·(bound_i + leg_{i+1} − leg_i)`.
#[cfg_attr(
    not(feature = "generic-kernels"),
    multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))
)]
fn normal_combine(sign: f64, n: [f64; 3], s: &Scratch, out: &mut [f64]) {
    let m = out.len();
    let (bx, by, bz) = (&s.bx[..m], &s.by[..m], &s.bz[..m]);
    let (ax, ay, az) = (&s.lx[..m], &s.ly[..m], &s.lz[..m]);
    let (cx, cy, cz) = (&s.lx[1..=m], &s.ly[1..=m], &s.lz[1..=m]);
    for i in 0..m {
        let vx = bx[i] + cx[i] - ax[i];
        let vy = by[i] + cy[i] - ay[i];
        let vz = bz[i] + cz[i] - az[i];
        out[i] = sign * (n[0] * vx + n[1] * vy + n[2] * vz);
    }
}

/// `out[i] = sign · (bound_i + next_i − leg_i)` for one component.
#[cfg_attr(
    not(feature = "generic-kernels"),
    multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))
)]
fn horseshoe_combine(sign: f64, bound: &[f64], leg: &[f64], next: &[f64], out: &mut [f64]) {
    let m = out.len();
    let (bound, leg, next) = (&bound[..m], &leg[..m], &next[..m]);
    for i in 0..m {
        out[i] = sign * (bound[i] + next[i] - leg[i]);
    }
}

/// Fills the scratch with the velocity of every bound segment and every leg
/// at `p` (unit circulations). One square root per point a node is seen
/// from, and one division per node shared by its bound segment and its
/// leg(s).
#[cfg_attr(
    not(feature = "generic-kernels"),
    multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))
)]
fn elements<C: CoreFn>(c: C, sh: &Sheet, p: [f64; 3], s: &mut Scratch) {
    let m = sh.nodes.len();
    s.prepare(m);
    node_offsets(sh, p, s);
    let (ax, ay, az, an) = (&s.rx[..m], &s.ry[..m], &s.rz[..m], &s.rn[..m]);
    let (bx, by, bz, bn) = (&s.rx[1..=m], &s.ry[1..=m], &s.rz[1..=m], &s.rn[1..=m]);
    let (bl2, bil2) = (&sh.bound_len.l2[..m], &sh.bound_len.inv_l2[..m]);
    let out = [&mut s.bx[..m], &mut s.by[..m], &mut s.bz[..m]];
    let legs = [&mut s.lx[..m], &mut s.ly[..m], &mut s.lz[..m]];
    let (a, b, bound) = ([ax, ay, az, an], [bx, by, bz, bn], [bl2, bil2]);
    match &sh.legs {
        Legs::Straight { dir } => straight(c, a, b, bound, *dir, out, legs),
        Legs::Bare => bare(c, a, b, bound, out, legs),
        Legs::Kinked { te, dir } => {
            let (e, lens) = chord_legs(te, &sh.leg_len, m);
            kinked(
                c,
                p,
                a,
                b,
                bound,
                e,
                lens,
                |_, t, tn| semi_parts(c, t, tn, *dir),
                out,
                legs,
            );
        }
        Legs::Rolled { te, merge } => {
            let (e, lens) = chord_legs(te, &sh.leg_len, m);
            let (mx, my, mz) = (&merge.x[..m], &merge.y[..m], &merge.z[..m]);
            let to_merge = |k: usize, t, tn| {
                let q = [p[0] - mx[k], p[1] - my[k], p[2] - mz[k]];
                let qn = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
                seg_parts(c, t, tn, q, qn, sh.tail_len.at(k))
            };
            kinked(c, p, a, b, bound, e, lens, to_merge, out, legs);
        }
    }
}

/// The chord legs of a kinked or rolled wake, to the trailing-edge points
/// `te`: those points and the legs' lengths, `m` of each.
#[inline(always)]
fn chord_legs<'a>(te: &'a Points, lens: &'a Lengths, m: usize) -> ([&'a [f64]; 3], [&'a [f64]; 2]) {
    ([&te.x[..m], &te.y[..m], &te.z[..m]], [&lens.l2[..m], &lens.inv_l2[..m]])
}

/// Fills `s.r*` with `p − node_k` and its norm, and one entry of padding.
#[inline(always)]
fn node_offsets(sh: &Sheet, p: [f64; 3], s: &mut Scratch) {
    let m = sh.nodes.len();
    for v in [&mut s.rx, &mut s.ry, &mut s.rz, &mut s.rn] {
        if v.len() != m + 1 {
            v.resize(m + 1, 0.0);
        }
    }
    let (qx, qy, qz) = (&sh.nodes.x[..m], &sh.nodes.y[..m], &sh.nodes.z[..m]);
    let (rx, ry, rz, rn) = (&mut s.rx[..m], &mut s.ry[..m], &mut s.rz[..m], &mut s.rn[..m]);
    for k in 0..m {
        let (dx, dy, dz) = (p[0] - qx[k], p[1] - qy[k], p[2] - qz[k]);
        rx[k] = dx;
        ry[k] = dy;
        rz[k] = dz;
        rn[k] = (dx * dx + dy * dy + dz * dz).sqrt();
    }
    // Padding: the "next node" of the last one is itself (zero bound).
    let (x, y, z, n) = (rx[m - 1], ry[m - 1], rz[m - 1], rn[m - 1]);
    s.rx[m] = x;
    s.ry[m] = y;
    s.rz[m] = z;
    s.rn[m] = n;
}

/// The loop of [`elements`] for straight legs. Its slices are separate
/// arguments so that the compiler knows they do not alias, and vectorises.
#[inline(always)]
fn straight<C: CoreFn>(
    c: C,
    [ax, ay, az, an]: [&[f64]; 4],
    [bx, by, bz, bn]: [&[f64]; 4],
    [bl2, bil2]: [&[f64]; 2],
    dir: [f64; 3],
    [ox, oy, oz]: [&mut [f64]; 3],
    [lx, ly, lz]: [&mut [f64]; 3],
) {
    let m = ax.len();
    let (ay, az, an, bx, by, bz, bn) = (&ay[..m], &az[..m], &an[..m], &bx[..m], &by[..m], &bz[..m], &bn[..m]);
    let (bl2, bil2, ox, oy, oz) = (&bl2[..m], &bil2[..m], &mut ox[..m], &mut oy[..m], &mut oz[..m]);
    let (lx, ly, lz) = (&mut lx[..m], &mut ly[..m], &mut lz[..m]);
    for k in 0..m {
        let r1 = [ax[k], ay[k], az[k]];
        let len = SegLen {
            l2: bl2[k],
            inv_l2: bil2[k],
        };
        let (vb, vl) = straight_at(c, r1, an[k], [bx[k], by[k], bz[k]], bn[k], len, dir);
        ox[k] = vb[0];
        oy[k] = vb[1];
        oz[k] = vb[2];
        lx[k] = vl[0];
        ly[k] = vl[1];
        lz[k] = vl[2];
    }
}

/// The loop of [`elements`] without legs: the bound segments alone, the
/// legs' velocities zero.
#[inline(always)]
fn bare<C: CoreFn>(
    c: C,
    [ax, ay, az, an]: [&[f64]; 4],
    [bx, by, bz, bn]: [&[f64]; 4],
    [bl2, bil2]: [&[f64]; 2],
    [ox, oy, oz]: [&mut [f64]; 3],
    [lx, ly, lz]: [&mut [f64]; 3],
) {
    let m = ax.len();
    let (ay, az, an, bx, by, bz, bn) = (&ay[..m], &az[..m], &an[..m], &bx[..m], &by[..m], &bz[..m], &bn[..m]);
    let (bl2, bil2, ox, oy, oz) = (&bl2[..m], &bil2[..m], &mut ox[..m], &mut oy[..m], &mut oz[..m]);
    for k in 0..m {
        let len = SegLen {
            l2: bl2[k],
            inv_l2: bil2[k],
        };
        let b = seg_parts(c, [ax[k], ay[k], az[k]], an[k], [bx[k], by[k], bz[k]], bn[k], len);
        let v = finish(b, 1.0 / b.den);
        ox[k] = v[0];
        oy[k] = v[1];
        oz[k] = v[2];
    }
    lx.fill(0.0);
    ly.fill(0.0);
    lz.fill(0.0);
}

/// The loop of [`elements`] for kinked or rolled legs (chord, then `tail`:
/// the parts of what follows the trailing-edge point of node `k`, seen at
/// `t = p − te_k`, `tn = |t|`).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn kinked<C: CoreFn, F: Fn(usize, [f64; 3], f64) -> Parts<f64>>(
    c: C,
    p: [f64; 3],
    [ax, ay, az, an]: [&[f64]; 4],
    [bx, by, bz, bn]: [&[f64]; 4],
    [bl2, bil2]: [&[f64]; 2],
    [ex, ey, ez]: [&[f64]; 3],
    [ll2, lil2]: [&[f64]; 2],
    tail: F,
    [ox, oy, oz]: [&mut [f64]; 3],
    [lx, ly, lz]: [&mut [f64]; 3],
) {
    let m = ax.len();
    let (ay, az, an, bx, by, bz, bn) = (&ay[..m], &az[..m], &an[..m], &bx[..m], &by[..m], &bz[..m], &bn[..m]);
    let (bl2, bil2, ex, ey, ez, ll2, lil2) = (
        &bl2[..m],
        &bil2[..m],
        &ex[..m],
        &ey[..m],
        &ez[..m],
        &ll2[..m],
        &lil2[..m],
    );
    let (ox, oy, oz, lx, ly, lz) = (
        &mut ox[..m],
        &mut oy[..m],
        &mut oz[..m],
        &mut lx[..m],
        &mut ly[..m],
        &mut lz[..m],
    );
    for k in 0..m {
        let r1 = [ax[k], ay[k], az[k]];
        let t = [p[0] - ex[k], p[1] - ey[k], p[2] - ez[k]];
        let tn = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        let blen = SegLen {
            l2: bl2[k],
            inv_l2: bil2[k],
        };
        let llen = SegLen {
            l2: ll2[k],
            inv_l2: lil2[k],
        };
        let (vb, vl) = kinked_at(
            c,
            [r1, [bx[k], by[k], bz[k]], t],
            [an[k], bn[k], tn],
            [blen, llen],
            tail(k, t, tn),
        );
        ox[k] = vb[0];
        oy[k] = vb[1];
        oz[k] = vb[2];
        lx[k] = vl[0];
        ly[k] = vl[1];
        lz[k] = vl[2];
    }
}

/// The bound segment from a node to the next and the straight leg of the
/// node, seen at `r = p − node` with `n = |r|`: their velocities, with one
/// division.
#[inline(always)]
fn straight_at<T: Real, C: CoreFn>(
    c: C,
    r1: [T; 3],
    n1: T,
    r2: [T; 3],
    n2: T,
    len: SegLen,
    dir: [f64; 3],
) -> ([T; 3], [T; 3]) {
    let b = seg_parts(c, r1, n1, r2, n2, len);
    let l = semi_parts(c, r1, n1, dir);
    let inv = (b.den * l.den).recip();
    (finish(b, l.den * inv), finish(l, b.den * inv))
}

/// The bound segment and the kinked leg (chord to the trailing-edge point
/// seen at `r[2]`, then `tail`) of a node: `r` and `n` are of the node,
/// the next node and the trailing-edge point; `len` of the bound and the
/// chord. One division.
#[inline(always)]
fn kinked_at<T: Real, C: CoreFn>(
    c: C,
    r: [[T; 3]; 3],
    n: [T; 3],
    [blen, llen]: [SegLen; 2],
    tail: Parts<T>,
) -> ([T; 3], [T; 3]) {
    let b = seg_parts(c, r[0], n[0], r[1], n[1], blen);
    let chord = seg_parts(c, r[0], n[0], r[2], n[2], llen);
    let inv = (b.den * chord.den * tail.den).recip();
    let vb = finish(b, chord.den * tail.den * inv);
    let vc = finish(chord, b.den * tail.den * inv);
    let vt = finish(tail, b.den * chord.den * inv);
    (vb, std::array::from_fn(|d| vc[d] + vt[d]))
}

/// A node's offset `r` from the field point and its norm `n` (computed
/// once by [`node_offsets`]) as duals in the point's `y` and `z`:
/// `∂r/∂p` is the identity, `∂n/∂p = r/n`.
#[inline(always)]
fn node_dual(r: [f64; 3], n: f64) -> ([Dual; 3], Dual) {
    let inv = 1.0 / n;
    let r: [Dual; 3] = std::array::from_fn(|d| Dual::coordinate(r[d], d));
    (
        r,
        Dual {
            v: n,
            d: [r[1].v * inv, r[2].v * inv],
        },
    )
}

/// `r` as an offset of the field point, with its gradient in the point,
/// and its norm.
#[inline(always)]
fn dual_offset(r: [f64; 3]) -> ([Dual; 3], Dual) {
    let r: [Dual; 3] = std::array::from_fn(|d| Dual::coordinate(r[d], d));
    let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    (r, n)
}

/// Fills the scratch with the derivatives along `y` and `z` of the field
/// point of every horseshoe's velocity at `p` weighted by its circulation
/// (bound segment times `Γₖ` plus leg times `γₖ`, see
/// [`Sheet::velocity_gradient`]), entry `2d + e` for component `d`.
#[cfg_attr(
    not(feature = "generic-kernels"),
    multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))
)]
fn gradient_elements<C: CoreFn>(c: C, sh: &Sheet, p: [f64; 3], gamma: &[f64], legs: &[f64], s: &mut Scratch) {
    let m = sh.nodes.len();
    for v in &mut s.grad {
        if v.len() != m {
            v.resize(m, 0.0);
        }
    }
    node_offsets(sh, p, s);
    let a = [&s.rx[..m], &s.ry[..m], &s.rz[..m], &s.rn[..m]];
    let b = [&s.rx[1..=m], &s.ry[1..=m], &s.rz[1..=m], &s.rn[1..=m]];
    let bl = [&sh.bound_len.l2[..m], &sh.bound_len.inv_l2[..m]];
    // Γ of the padding past the last strip is zero.
    let (gamma, legs) = (&gamma[..m - 1], &legs[..m]);
    let [g0, g1, g2, g3, g4, g5] = &mut s.grad;
    let out = [
        &mut g0[..m],
        &mut g1[..m],
        &mut g2[..m],
        &mut g3[..m],
        &mut g4[..m],
        &mut g5[..m],
    ];
    let weigh = [gamma, legs];
    match &sh.legs {
        Legs::Straight { dir } => gradient_loop(a, b, weigh, out, |k, r1, n1, r2, n2| {
            straight_at(c, r1, n1, r2, n2, length_at(bl, k), *dir)
        }),
        Legs::Kinked { te, dir } => {
            let (ex, ey, ez) = (&te.x[..m], &te.y[..m], &te.z[..m]);
            let ll = [&sh.leg_len.l2[..m], &sh.leg_len.inv_l2[..m]];
            gradient_loop(a, b, weigh, out, |k, r1, n1, r2, n2| {
                let (t, tn) = dual_offset([p[0] - ex[k], p[1] - ey[k], p[2] - ez[k]]);
                let tail = semi_parts(c, t, tn, *dir);
                kinked_at(c, [r1, r2, t], [n1, n2, tn], [length_at(bl, k), length_at(ll, k)], tail)
            })
        }
        Legs::Bare => gradient_loop(a, b, weigh, out, |k, r1, n1, r2, n2| {
            let b = seg_parts(c, r1, n1, r2, n2, length_at(bl, k));
            (finish(b, b.den.recip()), [Dual::cst(0.0); 3])
        }),
        Legs::Rolled { te, merge } => {
            let ll = [&sh.leg_len.l2[..m], &sh.leg_len.inv_l2[..m]];
            gradient_loop(a, b, weigh, out, |k, r1, n1, r2, n2| {
                let (t, tn) = dual_offset([p[0] - te.x[k], p[1] - te.y[k], p[2] - te.z[k]]);
                let (q, qn) = dual_offset([p[0] - merge.x[k], p[1] - merge.y[k], p[2] - merge.z[k]]);
                let tail = seg_parts(c, t, tn, q, qn, sh.tail_len.at(k));
                kinked_at(c, [r1, r2, t], [n1, n2, tn], [length_at(bl, k), length_at(ll, k)], tail)
            })
        }
    }
}

/// The loop of [`gradient_elements`] over the nodes, `element` giving the
/// bound segment's and the leg's velocity of one from the offsets of the
/// point from it and the next.
#[inline(always)]
fn gradient_loop<F>(a: [&[f64]; 4], b: [&[f64]; 4], [gamma, legs]: [&[f64]; 2], out: [&mut [f64]; 6], element: F)
where
    F: Fn(usize, [Dual; 3], Dual, [Dual; 3], Dual) -> ([Dual; 3], [Dual; 3]),
{
    let m = legs.len();
    for k in 0..m {
        let (r1, n1) = node_dual([a[0][k], a[1][k], a[2][k]], a[3][k]);
        let (r2, n2) = node_dual([b[0][k], b[1][k], b[2][k]], b[3][k]);
        let (vb, vl) = element(k, r1, n1, r2, n2);
        let g = if k < gamma.len() { gamma[k] } else { 0.0 };
        for d in 0..3 {
            for e in 0..2 {
                out[2 * d + e][k] = g * vb[d].d[e] + legs[k] * vl[d].d[e];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vortex::kernel::{segment, semi_infinite};
    use nalgebra::Vector3;

    /// A sheet of 4 strips with straight (0), kinked (1), rolled (2) or no
    /// (3) legs.
    fn sheet(kind: u8) -> Sheet {
        let mut nodes = Points::default();
        let mut te = Points::default();
        let mut merge = Points::default();
        for k in 0..5 {
            let y = -1.0 + 0.5 * k as f64 + 0.03 * (k * k) as f64;
            nodes.push([0.1 * y.abs(), y, 0.05 * y]);
            te.push([0.1 * y.abs() + 0.6, y, 0.05 * y - 0.05]);
            merge.push([3.0, if k <= 2 { -0.7 } else { 0.75 }, -0.2]);
        }
        let dir = [0.996_194_698_091_745_5, 0.0, -0.087_155_742_747_658_17];
        let legs = match kind {
            0 => Legs::Straight { dir },
            1 => Legs::Kinked {
                te,
                dir: [1.0, 0.0, 0.0],
            },
            2 => Legs::Rolled { te, merge },
            _ => Legs::Bare,
        };
        Sheet::new(nodes, legs, 1.0)
    }

    /// The batched evaluation equals the sum of the scalar vector kernels
    /// over separate horseshoes.
    #[test]
    fn batched_equals_separate_horseshoes() {
        for kind in [0, 1, 2, 3] {
            let sh = sheet(kind);
            let p = [0.4, 0.2, -0.1];
            let pv = Vector3::from(p);
            let mut s = Scratch::default();
            let mut rows = [vec![0.0; 4], vec![0.0; 4], vec![0.0; 4]];
            let [a, b, c] = &mut rows;
            sh.velocity_rows(p, Core::Singular, &mut s, [a, b, c]);
            #[allow(clippy::needless_range_loop)]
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
                    Legs::Rolled { te, merge } => {
                        let (t, m) = (Vector3::from(te.get(k)), Vector3::from(merge.get(k)));
                        segment(&pv, &n, &t, Core::Singular) + segment(&pv, &t, &m, Core::Singular)
                    }
                    Legs::Bare => Vector3::zeros(),
                };
                let v = segment(&pv, &n0, &n1, Core::Singular) + leg(n1, i + 1) - leg(n0, i);
                for d in 0..3 {
                    assert!((rows[d][i] - v[d]).abs() < 1e-15, "kind={kind} i={i} d={d}");
                }
            }
        }
    }

    /// Weighted velocity equals the rows times the circulations, and the
    /// image of a sheet cancels its normal velocity on the ground plane.
    #[test]
    fn weighted_velocity_and_image_cancel() {
        let sh = sheet(1);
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

    /// The velocity's derivatives equal Richardson-extrapolated central
    /// differences of the velocity, to 1e-8 of its size, at random points
    /// and at points close to a bound segment and to its extension, for
    /// both kinds of legs and every core.
    #[test]
    fn gradient_equals_differences_of_the_velocity() {
        use crate::vortex::core::CoreKind;
        use rand::{Rng, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let gamma = [0.3, 0.7, 0.9, 0.4];
        let cores = [
            Core::Singular,
            Core::new(CoreKind::Vatistas, 0.25),
            Core::new(CoreKind::LambOseen, 0.25),
        ];
        for kind in [0, 1, 2, 3] {
            let sh = sheet(kind);
            let (a, b) = (sh.nodes.get(1), sh.nodes.get(2));
            let along: [f64; 3] = std::array::from_fn(|d| b[d] - a[d]);
            let mut points: Vec<([f64; 3], f64)> = (0..40)
                .map(|_| (std::array::from_fn(|_| rng.random_range(-2.0..2.0)), 1.0))
                .collect();
            for off in [1e-2, 1e-3] {
                // Beside the middle of the bound segment, and on its
                // extension beyond node 2.
                points.push((std::array::from_fn(|d| a[d] + 0.5 * along[d] + [0.0, 0.0, off][d]), off));
                points.push((std::array::from_fn(|d| a[d] + 1.7 * along[d] + [off, 0.0, 0.0][d]), off));
            }
            let mut s = Scratch::default();
            for core in cores {
                for &(p, scale) in &points {
                    let g = sh.velocity_gradient(p, &gamma, core, &mut s);
                    let mut v = |q: [f64; 3]| sh.velocity(q, &gamma, core, &mut s);
                    let size = g.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
                    for e in 1..3 {
                        let mut central = |h: f64| {
                            let (mut q, mut r) = (p, p);
                            q[e] += h;
                            r[e] -= h;
                            let (vq, vr) = (v(q), v(r));
                            std::array::from_fn::<f64, 3, _>(|d| (vq[d] - vr[d]) / (2.0 * h))
                        };
                        let h = 1e-4 * scale;
                        let (coarse, fine) = (central(2.0 * h), central(h));
                        for d in 0..3 {
                            let reference = (4.0 * fine[d] - coarse[d]) / 3.0;
                            assert!(
                                (g[d][e - 1] - reference).abs() < 1e-8 * size,
                                "kind={kind} {core:?} p={p:?} d={d} e={e}: {} vs {reference}",
                                g[d][e - 1]
                            );
                        }
                    }
                }
            }
        }
    }
}
