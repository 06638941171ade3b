//! Biot–Savart kernels of straight vortex segments, in full 3-D vector form.
//!
//! All kernels return the velocity induced by a **unit** circulation
//! (Γ = 1, in length²/time of the caller's units) and already include the
//! `1/(4π)` factor. The circulation vector points along the segment, from its
//! first point to its second (right-hand rule). Points on a singular line get
//! zero (see [`super::core::ON_LINE_TOLERANCE`]); no kernel returns NaN for
//! finite input.
//!
//! Each kernel picks, point by point, the one of two exact forms that has no
//! cancellation there. For a segment, with `n = |r|` and `c = r₁ × r₂`:
//! `v = c (1/n₁ + 1/n₂)(n₁n₂ − r₁·r₂)/|c|²` beside the segment
//! (`r₁·r₂ < 0`), and `v = c (1/n₁ + 1/n₂)/(n₁n₂ + r₁·r₂)` (AVL's form)
//! beyond its ends. For a semi-infinite line, `v = (d × r)(1 + d·r/n)/h²`
//! downstream of its start and `v = (d × r)/(n(n − d·r))` upstream. The
//! textbook `(cos θ₁ − cos θ₂)/h` alone loses all its digits near a
//! segment's extension, where every station of a swept wing lies for its
//! neighbours' bound vortices, and AVL's form alone loses them near the
//! segment. A core multiplies the result by `K(h²)`, see [`Core::ratio`].
//! Evaluated on dual numbers (`real::Dual`), the same kernels give the velocity's
//! derivatives in the field point.

use super::core::{Core, CoreFn, ON_LINE_TOLERANCE, dispatch_core};
use super::real::Real;
use nalgebra::Vector3;

/// `1/(4π)`.
pub(crate) const INV_4PI: f64 = 0.25 * std::f64::consts::FRAC_1_PI;

/// Velocity at `p` of the finite segment `a → b` (unit circulation).
pub fn segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>, core: Core) -> Vector3<f64> {
    let (r1, r2) = (p - a, p - b);
    let len = SegLen::new((b - a).norm_squared());
    let (r1, n1, r2, n2) = ([r1.x, r1.y, r1.z], r1.norm(), [r2.x, r2.y, r2.z], r2.norm());
    Vector3::from(dispatch_core!(core, segment_alone, r1, n1, r2, n2, len))
}

/// Velocity at `p` of the semi-infinite line that starts at `a` and runs to
/// infinity along the unit vector `d` (unit circulation, directed along `d`).
pub fn semi_infinite(p: &Vector3<f64>, a: &Vector3<f64>, d: &Vector3<f64>, core: Core) -> Vector3<f64> {
    let r = p - a;
    let (r, n, d) = ([r.x, r.y, r.z], r.norm(), [d.x, d.y, d.z]);
    Vector3::from(dispatch_core!(core, semi_alone, r, n, d))
}

fn segment_alone<C: CoreFn>(c: C, r1: [f64; 3], n1: f64, r2: [f64; 3], n2: f64, len: SegLen) -> [f64; 3] {
    let parts = seg_parts(c, r1, n1, r2, n2, len);
    finish(parts, 1.0 / parts.den)
}

fn semi_alone<C: CoreFn>(c: C, r: [f64; 3], n: f64, d: [f64; 3]) -> [f64; 3] {
    let parts = semi_parts(c, r, n, d);
    finish(parts, 1.0 / parts.den)
}

const TOL2: f64 = ON_LINE_TOLERANCE * ON_LINE_TOLERANCE;

/// A segment's squared length and its reciprocal (0 for a zero-length
/// segment), precomputed once per segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SegLen {
    pub l2: f64,
    pub inv_l2: f64,
}

impl SegLen {
    #[inline(always)]
    pub fn new(l2: f64) -> Self {
        SegLen {
            l2,
            inv_l2: if l2 > 0.0 { 1.0 / l2 } else { 0.0 },
        }
    }
}

/// A kernel's velocity before its one division: `c · num/den / 4π`, the
/// core's ratio `K(h²)` folded into `num` and `den`, or zero where `ok` is
/// false (then `den` is 1). Keeping the division apart lets a batched loop
/// share one division among several kernels (`1/(d₁d₂) · d₂ = 1/d₁`), and
/// the core's own with them, which is where most of its time went.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Parts<T> {
    pub c: [T; 3],
    pub num: T,
    pub den: T,
    pub ok: bool,
}

/// [`Parts`] with the core's ratio at squared distance `h2`.
#[inline(always)]
fn cored<T: Real, C: CoreFn>(core: C, c: [T; 3], num: T, den: T, ok: bool, h2: T) -> Parts<T> {
    let (num, den) = if C::CORED { core.fold(num, den, h2) } else { (num, den) };
    Parts {
        c,
        num,
        den: if ok { den } else { T::cst(1.0) },
        ok,
    }
}

/// A finite segment seen from `p` at `r1 = p − a`, `r2 = p − b` with
/// `n = |r|` (unit circulation a → b), with its precomputed length.
#[inline(always)]
pub(crate) fn seg_parts<T: Real, C: CoreFn>(core: C, r1: [T; 3], n1: T, r2: [T; 3], n2: T, len: SegLen) -> Parts<T> {
    let [x1, y1, z1] = r1;
    let [x2, y2, z2] = r2;
    let c = [y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2];
    let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let n12 = n1 * n2;
    let dot = x1 * x2 + y1 * y2 + z1 * z2;
    let beside = dot.val() < 0.0;
    let num = (n1 + n2) * if beside { n12 - dot } else { T::cst(1.0) };
    let den = n12 * if beside { c2 } else { n12 + dot };
    // Beside the segment, |c|² → 0 only on it; beyond, den > 0 but at an end.
    let ok = if beside {
        c2.val() > TOL2 * len.l2 * len.l2
    } else {
        den.val() > 0.0
    };
    cored(core, c, num, den, ok, c2 * len.inv_l2)
}

/// A semi-infinite line from `a` along the unit vector `d`, seen from `p`
/// at `r = p − a` with `n = |r|` (unit circulation along `d`).
#[inline(always)]
pub(crate) fn semi_parts<T: Real, C: CoreFn>(core: C, r: [T; 3], n: T, d: [f64; 3]) -> Parts<T> {
    let [x, y, z] = r;
    let c = [z * d[1] - y * d[2], x * d[2] - z * d[0], y * d[0] - x * d[1]];
    let h2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let along = x * d[0] + y * d[1] + z * d[2];
    let downstream = along.val() >= 0.0;
    let num = if downstream { n + along } else { T::cst(1.0) };
    let den = n * if downstream { h2 } else { n - along };
    // Downstream, h² → 0 only on the line; upstream, den ≥ |r|² > 0.
    let ok = if downstream {
        h2.val() > TOL2 * n.val() * n.val()
    } else {
        den.val() > 0.0
    };
    cored(core, c, num, den, ok, h2)
}

/// The velocity of [`Parts`] given `inv_den = 1/parts.den`.
#[inline(always)]
pub(crate) fn finish<T: Real>(p: Parts<T>, inv_den: T) -> [T; 3] {
    let f = if p.ok { p.num * INV_4PI * inv_den } else { T::cst(0.0) };
    [p.c[0] * f, p.c[1] * f, p.c[2] * f]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// An infinite straight vortex induces Γ/(2πh): two semi-infinite halves.
    #[test]
    fn two_halves_make_an_infinite_line() {
        let p = Vector3::new(0.3, 0.0, 0.7);
        let a = Vector3::new(0.3, 2.0, 0.0);
        let d = Vector3::new(0.0, 1.0, 0.0);
        let v = semi_infinite(&p, &a, &d, Core::Singular) + semi_infinite(&p, &a, &-d, Core::Singular) * -1.0;
        assert!((v.norm() - 1.0 / (2.0 * PI * 0.7)).abs() < 1e-14);
        // Right-hand rule: circulation along +y, point above (+z): velocity along +x.
        assert!(v.x > 0.0);
    }

    /// A long finite segment approaches the infinite line.
    #[test]
    fn long_segment_is_nearly_infinite() {
        let p = Vector3::new(0.0, 0.0, 1.0);
        let v = segment(
            &p,
            &Vector3::new(0.0, -1e6, 0.0),
            &Vector3::new(0.0, 1e6, 0.0),
            Core::Singular,
        );
        assert!((v.x - 1.0 / (2.0 * PI)).abs() < 1e-9);
    }

    /// Near a segment's extension the velocity is `∝ h`: the kernel keeps
    /// its digits down to `h = 1e-9` (the textbook form has none left).
    #[test]
    fn near_the_extension_the_velocity_is_linear_in_the_offset() {
        let (a, b) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 0.1, 0.0));
        let slope = |h: f64| segment(&Vector3::new(0.0, 3.0, h), &a, &b, Core::Singular).x / h;
        let reference = slope(1e-3);
        for h in [1e-5, 1e-7, 1e-9] {
            assert!(
                (slope(h) / reference - 1.0).abs() < 1e-6,
                "h = {h}: {} vs {reference}",
                slope(h)
            );
        }
        // And beside a semi-infinite line far downstream: Γ/(2πh).
        let d = Vector3::new(1.0, 0.0, 0.0);
        let v = semi_infinite(&Vector3::new(1e4, 0.0, 0.01), &a, &d, Core::Singular);
        assert!((v.norm() * 2.0 * PI * 0.01 - 1.0).abs() < 1e-8, "{v:?}");
    }

    #[test]
    fn points_on_the_line_and_at_endpoints_are_finite() {
        let a = Vector3::new(0.0, 0.0, 0.0);
        let b = Vector3::new(1.0, 0.0, 0.0);
        for core in [Core::Singular, Core::new(super::super::core::CoreKind::Vatistas, 0.1)] {
            for p in [a, b, (a + b) * 0.5, Vector3::new(2.0, 0.0, 0.0)] {
                let v = segment(&p, &a, &b, core);
                assert!(v.iter().all(|c| c.is_finite()) && v.norm() == 0.0, "{p:?} {v:?}");
                let v = semi_infinite(&p, &a, &b, core);
                assert!(v.iter().all(|c| c.is_finite()) && v.norm() == 0.0);
            }
        }
    }
}
