//! The rolled-up wake (`wake: rollup`): the trailing vortex sheet of each
//! surface rolls up into two concentrated vortices that sink, and spread
//! over a ground, under their own induction.
//!
//! Behind a lifting surface the sheet of trailing vorticity does not stay
//! where the legs of a lifting line put it. It rolls up from the tips
//! inward, and within a few spans its two halves are two concentrated
//! vortices (Betz 1932; Spreiter & Sacks 1951). Each carries its half's
//! trailing circulation, `Γ₀` for a symmetric loading, and sits at the
//! centroid of that half's vorticity, which the roll-up conserves (the
//! impulse): `b′ = (π/4)·b` apart for elliptic loading. The pair then
//! sinks at `w = Γ₀/(2π b′)`; over a ground each vortex's image pushes it
//! outward and the pair levels off, on the classical path of a pair and
//! its images (Lamb, *Hydrodynamics*, §155), on which
//! `1/y² + 1/h²` is constant (`y` the half spacing, `h` the height). The
//! rebound seen in flight tests is viscous (the ground's boundary layer
//! separates) and is not modelled.
//!
//! The model, per surface:
//! - **Halves.** The sheet splits at the root: the first side takes the
//!   nodes `0..=split`, `split` the strip nearest the root (the lower of two
//!   equally near), and carries `Γ_{−1} − Γ_split = −Γ_split`; the second the
//!   rest, `+Γ_split`. A surface modelled from its root to its tip (a fin)
//!   splits after its root strip. The split is fixed by the geometry, not
//!   by the loading, so that nothing jumps when the loading changes.
//! - **Strength and place from a design loading.** The surface's own
//!   loading alone in free air at its incidence (its freestream-wake self
//!   block, solved once per incidence) gives each side's centroid at the
//!   trailing edge, and the design `Γ_split` that drives the pair's
//!   motion. Where the scene fixes the lift an aircraft is trimmed to (its
//!   `cl_target`, or the leader's), the design loading is scaled to it, by
//!   the target over its main surface's design `C_L`: a trim that turns
//!   only the normals leaves the lattice, and so the design, at the rest
//!   incidence, while the wake's strength is the trimmed lift's. The
//!   geometry is thus *prescribed*, as in Spreiter and Sacks's analysis: it
//!   does not depend on the solved circulations, which keeps the model
//!   linear in them. What the vortices carry is the solved circulation:
//!   `∓Γ_split` of the formation's solution.
//! - **The path.** The two centroids move from the trailing edge under the
//!   pair's and the ground images' 2-D induction (point vortices of the
//!   design strength, RK4 in `x = V∞ t`); in free air that is the straight
//!   descent at `w`, exactly.
//! - **Roll-up over a distance.** Each trailing leg runs along the chord to
//!   the trailing edge, as in the `freestream` wake, then straight to its
//!   side's point of the path at the roll-up distance `d` (the merge point).
//!   Linear convergence conserves each side's centroid (weighted by the
//!   design leg strengths) all along, and the legs' vorticity is continued
//!   at the merge point by one line per side following the path (100 spans,
//!   then straight on). Nothing switches at `d`: the vortex lines are
//!   continuous curves, so the velocity anywhere off them (a trailer's drag,
//!   its optimum) is continuous in the trailer's `Δx`.
//! - **The roll-up distance** is Spreiter and Sacks's estimate for
//!   elliptic loading, `d = 0.28 · A/C_L` spans behind the trailing edge
//!   (J. Aero. Sci. 18(1), 1951, pp. 21–32), with the surface's `A` and
//!   design `C_L` (from the design circulation's force magnitude, so a
//!   fin's side force counts), at most 100 spans; or the scene's
//!   `rollup.distance`.
//! - **The core** of the rolled-up lines is the scene's core model with
//!   the radius `rollup.core` (spans; default 0.05). Measured tip-vortex
//!   cores are a few percent of the span; Spreiter and Sacks's
//!   energy-equivalent core for elliptic loading, 0.155 of the semispan
//!   (0.0775 span), is an upper bound.
//!
//! Left out: the pairs of different aircraft do not move each other (they
//! matter where wakes of many aircraft merge, well beyond a few spans), a
//! wing and its tail roll up separately, and each side rolls up into one
//! vortex (a loading far from elliptic, with flaps, would roll up into
//! several).

use serde::{Deserialize, Serialize};

use super::core::Core;
use super::core::{CoreFn, dispatch_core};
use super::kernel::{finish, semi_parts};
use super::real::{Dual, Real};
use super::sheet::{Legs, Points, Scratch, Sheet};
use crate::InvalidValue;

/// Spreiter and Sacks's roll-up distance for elliptic loading, spans per
/// unit `A/C_L`.
pub const SPREITER_SACKS: f64 = 0.28;

/// The longest roll-up distance, spans (a lightly loaded surface).
pub const MAX_DISTANCE: f64 = 100.0;

/// The rolled-up wake's settings (the scene's `rollup` section).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RollupSettings {
    /// Distance behind each surface's trailing edge over which its sheet
    /// rolls up, in spans of that surface; absent: Spreiter and Sacks's
    /// `0.28 · A/C_L` (see the module head).
    pub distance: Option<f64>,
    /// Core radius of the rolled-up vortices, in spans of their surface.
    pub core: f64,
}

impl Default for RollupSettings {
    fn default() -> Self {
        RollupSettings {
            distance: None,
            core: 0.05,
        }
    }
}

impl RollupSettings {
    /// Checks the values; the error names the key (`rollup.distance`).
    pub fn validate(&self) -> Result<(), InvalidValue> {
        self.validate_as(["rollup.distance", "rollup.core"])
    }

    /// [`RollupSettings::validate`], the error naming `distance` or `core`
    /// by the keys a caller spells them with (a node's flat parameters).
    pub fn validate_as(&self, [distance, core]: [&str; 2]) -> Result<(), InvalidValue> {
        if let Some(d) = self.distance
            && !(d.is_finite() && d > 0.0 && d <= MAX_DISTANCE)
        {
            return Err(InvalidValue::new(
                distance,
                format!("must be in (0, {MAX_DISTANCE}] spans, got {d}"),
            ));
        }
        if !(self.core.is_finite() && (0.0..0.5).contains(&self.core)) {
            return Err(InvalidValue::new(
                core,
                format!("must be in [0, 0.5) spans, got {}", self.core),
            ));
        }
        Ok(())
    }
}

/// How one surface's wake rolls up, from its design loading, in the
/// surface's local frame (root quarter chord at the origin, the formation's
/// axes).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Design {
    /// The last node of the first side.
    pub split: usize,
    /// The centroid of each side's trailing vorticity at the trailing edge.
    pub centroids: [[f64; 3]; 2],
    /// The design `Γ_split` (length, V∞ = 1): the second side's vortex
    /// carries `+Γ`, the first `−Γ`.
    pub strength: f64,
    /// The design loading's force coefficient, `2 Σ |Γ| Δs / S` (a fin's
    /// side force counts): what the roll-up distance goes by.
    pub cl: f64,
    /// Its lift coefficient, `2 Σ Γ Δy / S`, signed: what a lift target
    /// scales.
    pub lift: f64,
    /// The surface's aspect ratio `b²/S`.
    pub aspect: f64,
    /// The roll-up distance set by the scene, spans (else Spreiter and
    /// Sacks's).
    pub set_distance: Option<f64>,
    /// The rolled-up lines' core radius (length).
    pub core_radius: f64,
    /// The surface's span (length): the scale of the far path's spacing.
    pub span: f64,
}

/// The 2-D velocity `(v, w)` at `(y, z)` of a point vortex of strength `s`
/// (about `+x`) at `(yv, zv)`; zero on the vortex itself (its principal
/// value).
fn induced(y: f64, z: f64, yv: f64, zv: f64, s: f64) -> [f64; 2] {
    let (dy, dz) = (y - yv, z - zv);
    let r2 = dy * dy + dz * dz;
    if r2 == 0.0 {
        return [0.0; 2];
    }
    let f = s / (2.0 * std::f64::consts::PI * r2);
    [-f * dz, f * dy]
}

/// The velocity of each vortex of a pair (`(y, z)` and strengths `s`),
/// from the other and from the images of both in the ground `z = zg`.
fn pair_velocity(at: [[f64; 2]; 2], s: [f64; 2], ground: Option<f64>) -> [[f64; 2]; 2] {
    std::array::from_fn(|i| {
        let j = 1 - i;
        let [y, z] = at[i];
        let mut v = induced(y, z, at[j][0], at[j][1], s[j]);
        if let Some(zg) = ground {
            for k in 0..2 {
                let w = induced(y, z, at[k][0], 2.0 * zg - at[k][1], -s[k]);
                v = [v[0] + w[0], v[1] + w[1]];
            }
        }
        v
    })
}

/// The path of a pair: each side's points, `x` increasing by `step` from
/// the first, and the direction `(1, v, w)/|…|` in which each goes on
/// after its last.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Path {
    pub points: [Vec<[f64; 3]>; 2],
    pub tail: [[f64; 3]; 2],
}

/// The path of a pair of strengths `s` from `start` (formation frame),
/// `steps` RK4 steps of `step` in `x`, over a ground at `zg` or in free air.
pub(crate) fn path(start: [[f64; 3]; 2], s: [f64; 2], ground: Option<f64>, step: f64, steps: usize) -> Path {
    let mut at: [[f64; 2]; 2] = start.map(|p| [p[1], p[2]]);
    let mut points = start.map(|p| vec![p]);
    let x0 = start.map(|p| p[0]);
    let shift = |at: [[f64; 2]; 2], k: [[f64; 2]; 2], h: f64| -> [[f64; 2]; 2] {
        std::array::from_fn(|i| [at[i][0] + h * k[i][0], at[i][1] + h * k[i][1]])
    };
    for n in 1..=steps {
        let k1 = pair_velocity(at, s, ground);
        let k2 = pair_velocity(shift(at, k1, 0.5 * step), s, ground);
        let k3 = pair_velocity(shift(at, k2, 0.5 * step), s, ground);
        let k4 = pair_velocity(shift(at, k3, step), s, ground);
        at = std::array::from_fn(|i| {
            std::array::from_fn(|d| at[i][d] + step / 6.0 * (k1[i][d] + 2.0 * (k2[i][d] + k3[i][d]) + k4[i][d]))
        });
        for i in 0..2 {
            points[i].push([x0[i] + n as f64 * step, at[i][0], at[i][1]]);
        }
    }
    let v = pair_velocity(at, s, ground);
    let tail = v.map(|[v, w]| {
        let n = (1.0 + v * v + w * w).sqrt();
        [1.0 / n, v / n, w / n]
    });
    Path { points, tail }
}

impl Design {
    /// The design of a surface whose legs leave the trailing-edge points
    /// `te` (local frame, `N + 1`) under the design circulations `gamma`
    /// (`N`), split after strip `split` into its two halves, with span
    /// `span` and reference area `area`.
    pub fn new(te: &Points, gamma: &[f64], split: usize, span: f64, area: f64, settings: &RollupSettings) -> Design {
        let n = gamma.len();
        let leg = |k: usize| if k > 0 { gamma[k - 1] } else { 0.0 } - if k < n { gamma[k] } else { 0.0 };
        let centroid = |nodes: std::ops::Range<usize>| {
            let w: f64 = nodes.clone().map(leg).sum();
            let len = nodes.len() as f64;
            std::array::from_fn(|d| {
                let c = |k: usize| [te.x[k], te.y[k], te.z[k]][d];
                if w.abs() > 1e-12 * gamma[split].abs().max(f64::MIN_POSITIVE) {
                    nodes.clone().map(|k| leg(k) * c(k)).sum::<f64>() / w
                } else {
                    nodes.clone().map(c).sum::<f64>() / len
                }
            })
        };
        let centroids = [centroid(0..split + 1), centroid(split + 1..n + 1)];
        // C_L from the magnitude of the design circulation's force per
        // unit span (2 Σ |Γ| Δs / S), A = b²/S.
        let (mut force, mut lift) = (0.0, 0.0);
        for (i, g) in gamma.iter().enumerate() {
            let (dy, dz) = (te.y[i + 1] - te.y[i], te.z[i + 1] - te.z[i]);
            force += g.abs() * dy.hypot(dz);
            lift += g * dy;
        }
        Design {
            split,
            centroids,
            strength: gamma[split],
            cl: 2.0 * force / area,
            lift: 2.0 * lift / area,
            aspect: span * span / area,
            set_distance: settings.distance,
            core_radius: settings.core * span,
            span,
        }
    }

    /// The same loading scaled by `factor` (a trimmed aircraft's lift over
    /// the design's): the pair's strength and the coefficients scale, its
    /// centroids stay.
    pub fn scaled(&self, factor: f64) -> Design {
        Design {
            strength: self.strength * factor,
            cl: self.cl * factor.abs(),
            lift: self.lift * factor,
            ..self.clone()
        }
    }

    /// The roll-up distance (length): the scene's, or Spreiter and
    /// Sacks's `0.28 · A/C_L` spans, at most [`MAX_DISTANCE`].
    pub fn distance(&self) -> f64 {
        let spans = self.set_distance.unwrap_or_else(|| {
            let cl = self.cl.abs();
            if cl > 0.0 {
                (SPREITER_SACKS * self.aspect / cl).min(MAX_DISTANCE)
            } else {
                MAX_DISTANCE
            }
        });
        spans * self.span
    }

    /// The pair's strengths `[−Γ, +Γ]`.
    fn strengths(&self) -> [f64; 2] {
        [-self.strength, self.strength]
    }

    /// The merge points (each side's point of the path at the roll-up
    /// distance) of the surface with its root quarter chord at `root`,
    /// over a ground at `zg` or in free air.
    pub fn merge(&self, root: [f64; 3], ground: Option<f64>) -> [[f64; 3]; 2] {
        let start = self.centroids.map(|c| std::array::from_fn(|d| c[d] + root[d]));
        let steps = if ground.is_some() { TRANSITION_STEPS } else { 1 };
        let p = path(start, self.strengths(), ground, self.distance() / steps as f64, steps);
        p.points.map(|side| side[side.len() - 1])
    }

    /// The rolled-up pair continuing from `merge`, as vortex lines of unit
    /// `Γ_split` (the first side carries −1) with the core `core`. In free
    /// air each line is straight. Over a ground it is a polyline through
    /// points of the path whose spacing grows from 0.1 span by 15 % a
    /// point, out to 100 spans, then straight on. The spacings and the RK4
    /// steps between the points are fixed by the span alone, so the path is
    /// a smooth function of where the surface flies.
    pub fn far_pair(&self, merge: [[f64; 3]; 2], ground: Option<f64>, core: Core) -> FarPair {
        let s = self.strengths();
        let (points, tail) = match ground {
            None => {
                let p = path(merge, s, None, 0.0, 0);
                (p.points, p.tail)
            }
            Some(_) => {
                let mut points = merge.map(|m| vec![m]);
                let (mut at, mut gap, mut run) = (merge, FAR_FIRST * self.span, 0.0);
                let mut tail = [[1.0, 0.0, 0.0]; 2];
                while run < FAR_LENGTH * self.span {
                    let steps = (gap / (FAR_STEP * self.span)).ceil() as usize;
                    let p = path(at, s, ground, gap / steps as f64, steps);
                    at = p.points.map(|side| side[side.len() - 1]);
                    (0..2).for_each(|i| points[i].push(at[i]));
                    (run, gap, tail) = (run + gap, gap * FAR_GROWTH, p.tail);
                }
                (points, tail)
            }
        };
        FarPair::new(points, tail, self.split, core)
    }
}

/// RK4 steps of the path over the roll-up distance, over a ground.
const TRANSITION_STEPS: usize = 200;
/// The far polyline's first spacing, spans, its growth from one point to
/// the next, its length, spans, and its longest RK4 step, spans.
const FAR_FIRST: f64 = 0.1;
const FAR_GROWTH: f64 = 1.15;
const FAR_LENGTH: f64 = 100.0;
const FAR_STEP: f64 = 0.1;

/// Where a surface's legs converge: the first side's nodes, `0..=split`,
/// on `points[0]`, the others on `points[1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Merge {
    pub split: usize,
    pub points: [[f64; 3]; 2],
}

/// A vortex line: segments through its points (a sheet of bound segments
/// alone, every circulation 1, so that the batched kernels evaluate it),
/// then a semi-infinite line from the last point along the unit vector
/// `tail`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Line {
    segments: Sheet,
    tail: [f64; 3],
}

impl Line {
    fn new(points: &[[f64; 3]], tail: [f64; 3]) -> Self {
        // A path of one point (a straight line in free air) has no segment:
        // the sheet gets a zero-length one.
        let mut nodes = Points::with_capacity(points.len().max(2));
        points.iter().for_each(|p| nodes.push(*p));
        if points.len() == 1 {
            nodes.push(points[0]);
        }
        Line {
            segments: Sheet::new(nodes, Legs::Bare, 1.0),
            tail,
        }
    }

    fn mirrored(&self, zg: f64) -> Self {
        Line {
            segments: self.segments.mirrored(zg),
            tail: [self.tail[0], self.tail[1], -self.tail[2]],
        }
    }

    fn last(&self) -> [f64; 3] {
        let n = self.segments.nodes();
        n.get(n.len() - 1)
    }

    /// The line's point at `x` (beyond its first point; straight on past
    /// its last).
    fn at(&self, x: f64) -> [f64; 3] {
        let n = self.segments.nodes();
        let j = n.x.partition_point(|&px| px <= x);
        let blend = |a: [f64; 3], b: [f64; 3]| {
            let t = (x - a[0]) / (b[0] - a[0]);
            std::array::from_fn(|d| a[d] + t * (b[d] - a[d]))
        };
        match j {
            0 => n.get(0),
            j if j == n.len() => {
                let last = self.last();
                blend(last, std::array::from_fn(|d| last[d] + self.tail[d]))
            }
            j => blend(n.get(j - 1), n.get(j)),
        }
    }

    /// The velocity at `p` of unit circulation along the line (times the
    /// sign of an image).
    fn velocity(&self, p: [f64; 3], core: Core, ones: &[f64], s: &mut Scratch) -> [f64; 3] {
        let mut v = self.segments.velocity(p, ones, core, s);
        let w = dispatch_core!(core, tail_velocity, self, p);
        (0..3).for_each(|d| v[d] += self.segments.sign() * w[d]);
        v
    }

    /// The derivatives of [`Line::velocity`] along `y` and `z` of `p`.
    fn velocity_gradient(&self, p: [f64; 3], core: Core, ones: &[f64], s: &mut Scratch) -> [[f64; 2]; 3] {
        let mut g = self.segments.velocity_gradient(p, ones, core, s);
        let q: [Dual; 3] = std::array::from_fn(|d| Dual::coordinate(p[d], d));
        let w = dispatch_core!(core, tail_velocity, self, q);
        (0..3).for_each(|d| (0..2).for_each(|e| g[d][e] += self.segments.sign() * w[d].d[e]));
        g
    }
}

/// The velocity at `p` of a line's semi-infinite tail (unit circulation).
fn tail_velocity<T: Real, C: CoreFn>(c: C, line: &Line, p: [T; 3]) -> [T; 3] {
    let q = line.last();
    let r: [T; 3] = std::array::from_fn(|d| p[d] - T::cst(q[d]));
    let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let parts = semi_parts(c, r, n, line.tail);
    finish(parts, parts.den.recip())
}

/// A surface's rolled-up pair beyond its merge points (or the image of
/// one), for unit circulation on its strip `column`: the first line
/// carries `signs[0]`, the second `signs[1]`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FarPair {
    lines: [Line; 2],
    signs: [f64; 2],
    /// The strip whose circulation the pair carries.
    pub column: usize,
    core: Core,
    /// A circulation of 1 on every segment of each line.
    ones: [Vec<f64>; 2],
}

impl FarPair {
    fn new(points: [Vec<[f64; 3]>; 2], tail: [[f64; 3]; 2], column: usize, core: Core) -> Self {
        let lines = [Line::new(&points[0], tail[0]), Line::new(&points[1], tail[1])];
        let ones = [0, 1].map(|i| vec![1.0; lines[i].segments.len()]);
        FarPair {
            lines,
            signs: [-1.0, 1.0],
            column,
            core,
            ones,
        }
    }

    /// The image in the ground `z = zg`, of opposite circulation.
    pub fn mirrored(&self, zg: f64) -> FarPair {
        FarPair {
            lines: [self.lines[0].mirrored(zg), self.lines[1].mirrored(zg)],
            ..self.clone()
        }
    }

    /// Where the two lines are at `x`.
    pub fn at(&self, x: f64) -> [[f64; 3]; 2] {
        [self.lines[0].at(x), self.lines[1].at(x)]
    }

    /// Kernel evaluations per field point.
    pub fn cost(&self) -> usize {
        self.lines.iter().map(|l| l.segments.len() + 1).sum()
    }

    /// The velocity at `p` per unit circulation of strip `column`.
    pub fn velocity(&self, p: [f64; 3], s: &mut Scratch) -> [f64; 3] {
        let mut v = [0.0; 3];
        for ((line, sign), ones) in self.lines.iter().zip(self.signs).zip(&self.ones) {
            let w = line.velocity(p, self.core, ones, s);
            (0..3).for_each(|d| v[d] += sign * w[d]);
        }
        v
    }

    /// The derivatives of [`FarPair::velocity`] along `y` and `z` of `p`:
    /// `out[d][e] = ∂v_d/∂p_{1+e}`.
    pub fn velocity_gradient(&self, p: [f64; 3], s: &mut Scratch) -> [[f64; 2]; 3] {
        let mut g = [[0.0; 2]; 3];
        for ((line, sign), ones) in self.lines.iter().zip(self.signs).zip(&self.ones) {
            let w = line.velocity_gradient(p, self.core, ones, s);
            (0..3).for_each(|d| (0..2).for_each(|e| g[d][e] += sign * w[d][e]));
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// In free air the pair sinks at `Γ/(2π b′)` and keeps its spacing.
    #[test]
    fn a_pair_in_free_air_sinks_at_gamma_over_two_pi_b() {
        let (g, bp) = (0.7, 3.0);
        let p = path([[0.0, -1.5, 2.0], [0.0, 1.5, 2.0]], [-g, g], None, 0.5, 40);
        let w = g / (2.0 * PI * bp);
        for side in &p.points {
            let last = side[side.len() - 1];
            assert!((last[2] - (2.0 - 20.0 * w)).abs() < 1e-12, "{last:?}");
        }
        assert!((p.points[1][40][1] - p.points[0][40][1] - bp).abs() < 1e-12);
        assert!((p.tail[1][2] / p.tail[1][0] + w).abs() < 1e-12);
    }

    /// Over a ground, `1/y² + 1/h²` is constant along the path (Lamb
    /// §155): the pair levels off at `h∞ = (1/y₀² + 1/h₀²)^(−1/2)` while it
    /// spreads.
    #[test]
    fn over_a_ground_the_pair_follows_the_image_solution() {
        let (y0, h0, zg) = (1.0, 1.5, -0.5);
        let p = path(
            [[0.0, -y0, zg + h0], [0.0, y0, zg + h0]],
            [-1.0, 1.0],
            Some(zg),
            0.05,
            4000,
        );
        let invariant = |q: [f64; 3]| 1.0 / (q[1] * q[1]) + 1.0 / ((q[2] - zg) * (q[2] - zg));
        let c0 = invariant(p.points[1][0]);
        for q in &p.points[1] {
            assert!((invariant(*q) / c0 - 1.0).abs() < 1e-9, "{q:?}");
        }
        let last = p.points[1][4000];
        assert!(last[1] > 3.0 * y0, "it spreads: {last:?}");
        let h_inf = c0.powf(-0.5);
        assert!(
            (last[2] - zg - h_inf) / h_inf < 0.06,
            "it levels off near {h_inf}: {last:?}"
        );
        // Mirror-symmetric about the centre line.
        let first = p.points[0][4000];
        assert!((first[1] + last[1]).abs() < 1e-12 && (first[2] - last[2]).abs() < 1e-12);
    }

    /// The far lines over a ground pass through points of the image path:
    /// `1/y² + 1/h²` is the merge points' at every vertex.
    #[test]
    fn the_far_lines_run_through_points_of_the_image_path() {
        let d = Design {
            split: 3,
            centroids: [[1.0, -3.9, -0.1], [1.0, 3.9, -0.1]],
            strength: 0.3,
            cl: 0.5,
            lift: 0.5,
            aspect: 10.0,
            set_distance: Some(5.0),
            core_radius: 0.5,
            span: 10.0,
        };
        let zg = -3.0;
        let merge = d.merge([0.0; 3], Some(zg));
        let pair = d.far_pair(merge, Some(zg), Core::Singular);
        let invariant = |q: &[f64; 3]| 1.0 / (q[1] * q[1]) + 1.0 / ((q[2] - zg) * (q[2] - zg));
        let c0 = invariant(&d.centroids[1]);
        let n = pair.lines[1].segments.nodes();
        let line: Vec<[f64; 3]> = (0..n.len()).map(|k| n.get(k)).collect();
        assert!(
            line.len() > 20 && line[line.len() - 1][0] > 1000.0,
            "{} points",
            line.len()
        );
        for q in &line {
            assert!((invariant(q) / c0 - 1.0).abs() < 1e-9, "{q:?}");
        }
    }

    /// An elliptic loading's halves have their centroids at `±(π/4)·b/2`
    /// and carry `∓Γ₀`.
    #[test]
    fn an_elliptic_sheet_rolls_up_at_pi_over_four() {
        let (n, b) = (400, 10.0);
        let mut te = Points::default();
        for k in 0..=n {
            let y = -0.5 * b * (PI * k as f64 / n as f64).cos();
            te.push([1.0, y, 0.0]);
        }
        let gamma: Vec<f64> = (0..n)
            .map(|i| {
                let y = 0.5 * (te.y[i] + te.y[i + 1]);
                (1.0 - (2.0 * y / b).powi(2)).sqrt()
            })
            .collect();
        let d = Design::new(&te, &gamma, n / 2 - 1, b, PI * b * b / 40.0, &RollupSettings::default());
        let yc = PI / 4.0 * 0.5 * b;
        assert!((d.centroids[1][1] - yc).abs() < 2e-3 * b, "{:?}", d.centroids);
        assert!((d.centroids[0][1] + yc).abs() < 2e-3 * b);
        assert!((d.strength - 1.0).abs() < 1e-4);
    }

    /// The settings refuse what cannot be a distance or a core, by key.
    #[test]
    fn settings_name_the_key_at_fault() {
        let bad = [
            (
                RollupSettings {
                    distance: Some(0.0),
                    ..Default::default()
                },
                "rollup.distance",
            ),
            (
                RollupSettings {
                    core: f64::NAN,
                    ..Default::default()
                },
                "rollup.core",
            ),
        ];
        for (s, key) in bad {
            assert_eq!(s.validate().unwrap_err().key, key);
        }
        assert!(RollupSettings::default().validate().is_ok());
    }
}
