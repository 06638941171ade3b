//! Biot–Savart kernels of straight vortex segments, in full 3-D vector form.
//!
//! All kernels return the velocity induced by a **unit** circulation
//! (Γ = 1, in length²/time of the caller's units) and already include the
//! `1/(4π)` factor. The circulation vector points along the segment, from its
//! first point to its second (right-hand rule). Points on a singular line get
//! zero (see [`super::core::ON_LINE_TOLERANCE`]); no kernel returns NaN for
//! finite input.

use super::core::{Core, ON_LINE_TOLERANCE};
use nalgebra::Vector3;

/// `1/(4π)`.
pub const INV_4PI: f64 = 0.25 * std::f64::consts::FRAC_1_PI;

/// `1/|r|`, or 0 at `r = 0` (where every kernel's numerator vanishes too).
#[inline(always)]
pub fn inv_norm(r2: f64) -> f64 {
    if r2 > 0.0 { 1.0 / r2.sqrt() } else { 0.0 }
}

/// Velocity at `p` of the finite segment `a → b` (unit circulation).
pub fn segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>, core: Core) -> Vector3<f64> {
    let (r1, r2) = (p - a, p - b);
    let (i1, i2) = (inv_norm(r1.norm_squared()), inv_norm(r2.norm_squared()));
    let len = SegLen::new((b - a).norm_squared());
    Vector3::from(crate::dispatch_core!(
        core, seg, r1.x, r1.y, r1.z, i1, r2.x, r2.y, r2.z, i2, len
    ))
}

/// Velocity at `p` of the semi-infinite line that starts at `a` and runs to
/// infinity along the unit vector `d` (unit circulation, directed along `d`).
pub fn semi_infinite(p: &Vector3<f64>, a: &Vector3<f64>, d: &Vector3<f64>, core: Core) -> Vector3<f64> {
    let r = p - a;
    let ir = inv_norm(r.norm_squared());
    Vector3::from(crate::dispatch_core!(core, semi, r.x, r.y, r.z, ir, [d.x, d.y, d.z]))
}

const TOL2: f64 = ON_LINE_TOLERANCE * ON_LINE_TOLERANCE;

/// The core models as types, so that the hot loops are compiled once per
/// model with no branch on the model inside.
pub(crate) trait CoreFn: Copy {
    fn inv_h2(self, h2: f64, cut2: f64) -> f64;
    /// `inv_h2(h²)/l²` for a finite segment with `|r1 × r2|² = c2`, where
    /// `h² = c2/l²`.
    #[inline(always)]
    fn segment_scale(self, c2: f64, len: SegLen) -> f64 {
        len.inv_l2 * self.inv_h2(c2 * len.inv_l2, TOL2 * len.l2)
    }
}
#[derive(Clone, Copy)]
pub(crate) struct SingularCore;
#[derive(Clone, Copy)]
pub(crate) struct VatistasCore(pub f64);
#[derive(Clone, Copy)]
pub(crate) struct LambOseenCore(pub f64);
impl CoreFn for SingularCore {
    #[inline(always)]
    fn inv_h2(self, h2: f64, cut2: f64) -> f64 {
        Core::Singular.inv_h2(h2, cut2)
    }
    /// `1/c2`, with no division by `l²`.
    #[inline(always)]
    fn segment_scale(self, c2: f64, len: SegLen) -> f64 {
        if c2 > TOL2 * len.l2 * len.l2 { 1.0 / c2 } else { 0.0 }
    }
}
impl CoreFn for VatistasCore {
    #[inline(always)]
    fn inv_h2(self, h2: f64, cut2: f64) -> f64 {
        Core::Vatistas { rc4: self.0 }.inv_h2(h2, cut2)
    }
}
impl CoreFn for LambOseenCore {
    #[inline(always)]
    fn inv_h2(self, h2: f64, cut2: f64) -> f64 {
        Core::LambOseen { a_over_rc2: self.0 }.inv_h2(h2, cut2)
    }
}

#[macro_export]
#[doc(hidden)]
macro_rules! dispatch_core {
    ($core:expr, $f:ident, $($arg:expr),*) => {
        match $core {
            $crate::vortex::core::Core::Singular => $f($crate::vortex::kernel::SingularCore, $($arg),*),
            $crate::vortex::core::Core::Vatistas { rc4 } => $f($crate::vortex::kernel::VatistasCore(rc4), $($arg),*),
            $crate::vortex::core::Core::LambOseen { a_over_rc2 } => $f($crate::vortex::kernel::LambOseenCore(a_over_rc2), $($arg),*),
        }
    };
}

/// Velocity of a finite segment between two points seen from `p` at
/// `r1 = p − a` and `r2 = p − b` (unit circulation a → b).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn seg<C: CoreFn>(
    c: C,
    x1: f64,
    y1: f64,
    z1: f64,
    i1: f64,
    x2: f64,
    y2: f64,
    z2: f64,
    i2: f64,
    len: SegLen,
) -> [f64; 3] {
    let (x0, y0, z0) = (x1 - x2, y1 - y2, z1 - z2);
    let cx = y1 * z2 - z1 * y2;
    let cy = z1 * x2 - x1 * z2;
    let cz = x1 * y2 - y1 * x2;
    let c2 = cx * cx + cy * cy + cz * cz;
    let g = (x0 * x1 + y0 * y1 + z0 * z1) * i1 - (x0 * x2 + y0 * y2 + z0 * z2) * i2;
    let f = INV_4PI * g * c.segment_scale(c2, len);
    [cx * f, cy * f, cz * f]
}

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

/// Velocity of a semi-infinite line from a point seen at `r = p − a`, along
/// the unit vector `d` (unit circulation along `d`).
#[inline(always)]
pub(crate) fn semi<C: CoreFn>(c: C, x: f64, y: f64, z: f64, ir: f64, d: [f64; 3]) -> [f64; 3] {
    let cx = d[1] * z - d[2] * y;
    let cy = d[2] * x - d[0] * z;
    let cz = d[0] * y - d[1] * x;
    let h2 = cx * cx + cy * cy + cz * cz;
    let r2 = x * x + y * y + z * z;
    let f = INV_4PI * (1.0 + (d[0] * x + d[1] * y + d[2] * z) * ir) * c.inv_h2(h2, TOL2 * r2);
    [cx * f, cy * f, cz * f]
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
