//! The arithmetic the vortex kernels run on: `f64` for velocities, and
//! forward-mode dual numbers for velocities with their gradient in the
//! field point. A small type of our own rather than a crate's (num-dual):
//! the kernels need two fixed directional derivatives (y and z, where the
//! advice moves aircraft) and five operations, and the hot loops read
//! best with that arithmetic in view.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the kernels run on: `f64` for velocities, [`Dual`] for
/// velocities together with their gradient in the field point.
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Mul<f64, Output = Self>
    + Neg<Output = Self>
{
    /// A constant.
    fn cst(x: f64) -> Self;
    /// The value (of a dual number, without its derivative).
    fn val(self) -> f64;
    fn sqrt(self) -> Self;
    fn recip(self) -> Self;
    fn exp_m1(self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn val(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn recip(self) -> Self {
        1.0 / self
    }
    #[inline(always)]
    fn exp_m1(self) -> Self {
        f64::exp_m1(self)
    }
}

/// A value with its derivatives along the `y` and `z` axes of the field
/// point (forward-mode differentiation; the advice moves aircraft only
/// there): the kernels evaluated on it give those columns of the velocity
/// gradient exactly, in the same cancellation-free forms as the velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dual {
    pub v: f64,
    pub d: [f64; 2],
}

impl Dual {
    /// The field point's coordinate `axis` (0, 1, 2 for `x`, `y`, `z`),
    /// offset to `v`.
    #[inline(always)]
    pub fn coordinate(v: f64, axis: usize) -> Self {
        Dual {
            v,
            d: [(axis == 1) as u8 as f64, (axis == 2) as u8 as f64],
        }
    }
    #[inline(always)]
    fn chain(self, v: f64, slope: f64) -> Self {
        Dual {
            v,
            d: self.d.map(|d| d * slope),
        }
    }
}

impl Add for Dual {
    type Output = Dual;
    #[inline(always)]
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: std::array::from_fn(|k| self.d[k] + o.d[k]),
        }
    }
}
impl Sub for Dual {
    type Output = Dual;
    #[inline(always)]
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: std::array::from_fn(|k| self.d[k] - o.d[k]),
        }
    }
}
impl Mul for Dual {
    type Output = Dual;
    /// The product rule.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: std::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]),
        }
    }
}
impl Div for Dual {
    type Output = Dual;
    /// The quotient rule.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn div(self, o: Dual) -> Dual {
        let (v, r) = (self.v / o.v, 1.0 / o.v);
        Dual {
            v,
            d: std::array::from_fn(|k| (self.d[k] - v * o.d[k]) * r),
        }
    }
}
impl Mul<f64> for Dual {
    type Output = Dual;
    #[inline(always)]
    fn mul(self, o: f64) -> Dual {
        self.chain(self.v * o, o)
    }
}
impl Neg for Dual {
    type Output = Dual;
    #[inline(always)]
    fn neg(self) -> Dual {
        self.chain(-self.v, -1.0)
    }
}
impl Real for Dual {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Dual { v, d: [0.0; 2] }
    }
    #[inline(always)]
    fn val(self) -> f64 {
        self.v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline(always)]
    fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r)
    }
    #[inline(always)]
    fn exp_m1(self) -> Self {
        let e = self.v.exp_m1();
        self.chain(e, e + 1.0)
    }
}
