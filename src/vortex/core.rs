//! Vortex-core regularisation of the Biot–Savart kernel.
//!
//! Every kernel in [`super::kernel`] computes the singular (potential)
//! velocity of a straight vortex, which grows as `1/h` at a perpendicular
//! distance `h` from the line. A [`Core`] multiplies it by a factor
//! `K(h²) ∈ [0, 1]` ([`Core::ratio`]) that vanishes on the line, turning the
//! line vortex into one with a viscous-like core of radius `r_c` (same length
//! unit as the scene). The far field (`h ≫ r_c`) is unchanged.

use super::real::Real;
use serde::{Deserialize, Serialize};

/// Relative distance below which a point counts as lying *on* a singular
/// vortex line: it then receives zero velocity from that segment (the
/// principal value, by symmetry), the convention of AVL.
pub const ON_LINE_TOLERANCE: f64 = 1e-10;

/// Which velocity profile the vortex core follows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CoreKind {
    /// Vatistas n = 2: `v_θ = Γ/(2π) · h / sqrt(h⁴ + r_c⁴)`; the peak
    /// tangential velocity is at `h = r_c`. Rational, so it vectorises.
    #[default]
    Vatistas,
    /// Lamb–Oseen: `v_θ = Γ/(2πh) · (1 − exp(−1.25643 h²/r_c²))`; the peak
    /// tangential velocity is at `h = r_c`.
    LambOseen,
}

/// The constant of the Lamb–Oseen profile that puts its peak at `h = r_c`.
pub(crate) const LAMB_OSEEN_ALPHA: f64 = 1.256_43;

/// A core model with its radius, ready for the kernels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Core {
    /// The paper's singular line vortex (core radius 0).
    Singular,
    /// Vatistas n = 2 ([`CoreKind::Vatistas`]).
    Vatistas {
        /// `r_c⁴`, length⁴ in the scene's unit.
        rc4: f64,
    },
    /// Lamb–Oseen ([`CoreKind::LambOseen`]).
    LambOseen {
        /// `α / r_c²` with α = 1.25643, per length² in the scene's unit.
        a_over_rc2: f64,
    },
}

/// The core models as types, so that the hot loops are compiled once per
/// model with no branch on the model inside.
pub(crate) trait CoreFn: Copy {
    /// [`Core::ratio`].
    fn ratio<T: Real>(self, h2: T) -> T;
    /// A kernel's numerator and denominator times the ratio at `h2`, the
    /// ratio's own division folded into the kernel's (see the kernels'
    /// `Parts`).
    #[inline(always)]
    fn fold<T: Real>(self, num: T, den: T, h2: T) -> (T, T) {
        (num * self.ratio(h2), den)
    }
    /// Whether the ratio needs `h²` at all (not for the singular vortex).
    const CORED: bool;
}
#[derive(Clone, Copy)]
pub(crate) struct SingularCore;
#[derive(Clone, Copy)]
pub(crate) struct VatistasCore(pub f64);
#[derive(Clone, Copy)]
pub(crate) struct LambOseenCore(pub f64);
impl CoreFn for SingularCore {
    const CORED: bool = false;
    #[inline(always)]
    fn ratio<T: Real>(self, _: T) -> T {
        T::cst(1.0)
    }
}
impl CoreFn for VatistasCore {
    const CORED: bool = true;
    /// `h² / sqrt(h⁴ + r_c⁴)`.
    #[inline(always)]
    fn ratio<T: Real>(self, h2: T) -> T {
        let d = (h2 * h2 + T::cst(self.0)).sqrt();
        if d.val() > 0.0 { h2 / d } else { T::cst(0.0) }
    }
    /// `r_c⁴ > 0`, so the square root is never zero.
    #[inline(always)]
    fn fold<T: Real>(self, num: T, den: T, h2: T) -> (T, T) {
        (num * h2, den * (h2 * h2 + T::cst(self.0)).sqrt())
    }
}
impl CoreFn for LambOseenCore {
    const CORED: bool = true;
    /// `1 − exp(−α h²/r_c²)`.
    #[inline(always)]
    fn ratio<T: Real>(self, h2: T) -> T {
        -(h2 * -self.0).exp_m1()
    }
}

/// Calls `$f` with the core `$core` as its [`CoreFn`] type, so that the
/// hot loop `$f` is compiled once per core model.
macro_rules! dispatch_core {
    ($core:expr, $f:ident, $($arg:expr),*) => {
        match $core {
            $crate::vortex::core::Core::Singular => $f($crate::vortex::core::SingularCore, $($arg),*),
            $crate::vortex::core::Core::Vatistas { rc4 } => $f($crate::vortex::core::VatistasCore(rc4), $($arg),*),
            $crate::vortex::core::Core::LambOseen { a_over_rc2 } => $f($crate::vortex::core::LambOseenCore(a_over_rc2), $($arg),*),
        }
    };
}
pub(crate) use dispatch_core;

impl Core {
    /// Builds the core for a radius `radius ≥ 0` (0 gives [`Core::Singular`]).
    pub fn new(kind: CoreKind, radius: f64) -> Self {
        if radius <= 0.0 {
            return Core::Singular;
        }
        match kind {
            CoreKind::Vatistas => Core::Vatistas { rc4: radius.powi(4) },
            CoreKind::LambOseen => Core::LambOseen {
                a_over_rc2: LAMB_OSEEN_ALPHA / (radius * radius),
            },
        }
    }

    /// The factor `K(h²) ∈ [0, 1]` by which the core scales the potential
    /// vortex's velocity at squared perpendicular distance `h2` from the
    /// line (1 for the singular vortex).
    #[inline(always)]
    pub fn ratio(self, h2: f64) -> f64 {
        dispatch_core!(self, ratio_of, h2)
    }
}

fn ratio_of<C: CoreFn>(core: C, h2: f64) -> f64 {
    core.ratio(h2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Far from the core every model tends to the potential vortex.
    #[test]
    fn far_field_is_potential() {
        for kind in [CoreKind::Vatistas, CoreKind::LambOseen] {
            let c = Core::new(kind, 0.01);
            assert!((c.ratio(1.0) - 1.0).abs() < 1e-7, "{kind:?}");
        }
    }

    /// The tangential velocity `K(h²)/h` peaks at `h = r_c`.
    #[test]
    fn peak_at_core_radius() {
        for kind in [CoreKind::Vatistas, CoreKind::LambOseen] {
            let rc = 0.2;
            let c = Core::new(kind, rc);
            let v = |h: f64| c.ratio(h * h) / h;
            let peak = (1..4000)
                .map(|i| i as f64 * 1e-4)
                .max_by(|a, b| v(*a).total_cmp(&v(*b)))
                .unwrap();
            assert!((peak - rc).abs() < 2e-3, "{kind:?}: peak at {peak}");
        }
    }

    #[test]
    fn zero_radius_is_singular_and_the_core_vanishes_on_the_line() {
        assert_eq!(Core::new(CoreKind::Vatistas, 0.0), Core::Singular);
        for kind in [CoreKind::Vatistas, CoreKind::LambOseen] {
            assert_eq!(Core::new(kind, 0.1).ratio(0.0), 0.0);
        }
    }
}
