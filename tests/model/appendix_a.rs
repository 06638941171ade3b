//! The crate's 3-D vector Biot–Savart kernels against the closed-form
//! horseshoe-vortex velocities of Appendix A of the paper.
//!
//! # The paper's formulas, and the corrections applied
//!
//! Appendix A gives `u, v, w = Γ/(4π) · (F_u, F_v, F_w)(ξ, η, ζ, s, φ)` for a
//! horseshoe of semiwidth `s` centred at `V`, with bound vortex between
//! `A = V − s e` and `B = V + s e`, `e = (0, cos φ, sin φ)`, trailing legs from
//! `A` and `B` to `x = +∞` (`x` downstream), and
//! `ξ = x_v − x_p, η = y_v − y_p, ζ = z_v − z_p`, i.e. `(ξ, η, ζ) = V − P`.
//! Write `c = cos φ`, `σ = sin φ`,
//! `r± = sqrt(ξ² + (η ± s c)² + (ζ ± s σ)²)` (distances from `P` to `B`, `A`),
//! `h± ² = (η ± s c)² + (ζ ± s σ)²` (squared distances from `P` to the legs'
//! lines) and `h_b² = ξ² + (ζ c − η σ)²` (squared distance to the bound line).
//! The transcription in the text file has these errors, corrected here:
//!
//! 0. The argument lists read `(ξ, μ, ζ, s, φ)`; `μ` is `η`.
//! 1. Bound-vortex braces: `{[c(η + s c) + σ(ζ + s σ)]/r+ − [c(η − s c) +
//!    σ(ζ − s σ)]/r−}`. As printed the denominators are the *squared*
//!    distances `r±²`; the brace must be a dimensionless difference of
//!    cosines (`e·(B − P)/|B − P| − e·(A − P)/|A − P|`), so they are `r±`.
//! 2. Trailing-leg prefactors: as printed they divide by
//!    `ξ² + (η ∓ s c)² + (ζ ∓ s σ)²`; a leg along `x` is at perpendicular
//!    distance `h∓`, so the denominator is `h∓²` (no `ξ²`). In the leg braces
//!    `{1 − ξ/…}` the printed denominator is again a squared distance; the
//!    cosine needs `r∓ = sqrt(ξ² + h∓²)`.
//! 3. In `F_w` the printed leg numerators are `(ζ ∓ s σ)`; the `z` velocity
//!    of a line along `x` is proportional to its `y` offset, so they are
//!    `(η ∓ s c)` (as printed, a point in the plane of a flat horseshoe
//!    would get no downwash at all from its legs).
//! 4. Orientation of Γ: the bound-vortex prefactor
//!    `(ζ c − η σ, ξ σ, −ξ c) / h_b² = e × (V − P) / h_b² = −e × (P − V) / h_b²`
//!    is *minus* the Biot–Savart direction of a line running along `+e`
//!    (the brace being `cos θ_A − cos θ_B` for that direction). So a positive
//!    Γ in Appendix A is a bound vortex running from `B = V + s e` to
//!    `A = V − s e` (along `−e`, towards `−y` for φ = 0); the printed leg
//!    signs (`+` for the leg at `A`, `−` at `B` in `F_v`) agree: the circuit is
//!    `+∞ → B → A → +∞`. With `x` downstream and `z` up this is the sense that
//!    gives *upwash* at the horseshoe's centre and far behind it (checked
//!    below); the crate's lifting horseshoe `A → B` is `−Γ` of the paper's.
//!
//! Corrected closed forms (implemented in [`f_u`], [`f_v`], [`f_w`]), with
//! `{B} = [c(η + s c) + σ(ζ + s σ)]/r+ − [c(η − s c) + σ(ζ − s σ)]/r−`:
//!
//! ```text
//! F_u = (ζ c − η σ)/h_b² {B}
//! F_v =  ξ σ/h_b² {B} + (ζ − s σ)/h−² (1 − ξ/r−) − (ζ + s σ)/h+² (1 − ξ/r+)
//! F_w = −ξ c/h_b² {B} − (η − s c)/h−² (1 − ξ/r−) + (η + s c)/h+² (1 − ξ/r+)
//! ```

use formation_drag::vortex::{Core, segment, semi_infinite};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Inputs in the paper's variables: `(ξ, η, ζ) = V − P`.
#[derive(Clone, Copy, Debug)]
struct Args {
    xi: f64,
    eta: f64,
    zeta: f64,
    s: f64,
    phi: f64,
}

/// The bound-vortex brace `{B}` (correction 1: distances, not squares).
fn brace(a: Args) -> f64 {
    let (c, sg) = (a.phi.cos(), a.phi.sin());
    let (yp, zp) = (a.eta + a.s * c, a.zeta + a.s * sg);
    let (ym, zm) = (a.eta - a.s * c, a.zeta - a.s * sg);
    let rp = (a.xi * a.xi + yp * yp + zp * zp).sqrt();
    let rm = (a.xi * a.xi + ym * ym + zm * zm).sqrt();
    (c * yp + sg * zp) / rp - (c * ym + sg * zm) / rm
}

/// `ξ² + (ζ cos φ − η sin φ)²`, the squared distance to the bound line.
fn hb2(a: Args) -> f64 {
    let q = a.zeta * a.phi.cos() - a.eta * a.phi.sin();
    a.xi * a.xi + q * q
}

/// Leg factor `1/h² · (1 − ξ/r)` for the leg at offset `(dy, dz)` =
/// `(η ∓ s cos φ, ζ ∓ s sin φ)` (correction 2).
fn leg(xi: f64, dy: f64, dz: f64) -> f64 {
    let h2 = dy * dy + dz * dz;
    let r = (xi * xi + h2).sqrt();
    (1.0 - xi / r) / h2
}

/// Bound-vortex part of `F_u`.
fn f_u(a: Args) -> f64 {
    (a.zeta * a.phi.cos() - a.eta * a.phi.sin()) / hb2(a) * brace(a)
}

/// Bound-vortex part of `F_v` / `F_w`, and the legs' parts.
fn f_v_bound(a: Args) -> f64 {
    a.xi * a.phi.sin() / hb2(a) * brace(a)
}
fn f_w_bound(a: Args) -> f64 {
    -a.xi * a.phi.cos() / hb2(a) * brace(a)
}
fn f_v_legs(a: Args) -> f64 {
    let (c, sg) = (a.phi.cos(), a.phi.sin());
    let (yp, zp) = (a.eta + a.s * c, a.zeta + a.s * sg);
    let (ym, zm) = (a.eta - a.s * c, a.zeta - a.s * sg);
    zm * leg(a.xi, ym, zm) - zp * leg(a.xi, yp, zp)
}
/// Correction 3: numerators `(η ∓ s cos φ)`.
fn f_w_legs(a: Args) -> f64 {
    let (c, sg) = (a.phi.cos(), a.phi.sin());
    let (yp, zp) = (a.eta + a.s * c, a.zeta + a.s * sg);
    let (ym, zm) = (a.eta - a.s * c, a.zeta - a.s * sg);
    -ym * leg(a.xi, ym, zm) + yp * leg(a.xi, yp, zp)
}
fn f_v(a: Args) -> f64 {
    f_v_bound(a) + f_v_legs(a)
}
fn f_w(a: Args) -> f64 {
    f_w_bound(a) + f_w_legs(a)
}

/// The closed-form velocity `Γ/(4π)·F` for Γ = 1 in the paper's sense.
fn closed_form(a: Args) -> Vector3<f64> {
    Vector3::new(f_u(a), f_v(a), f_w(a)) / (4.0 * PI)
}

/// Appendix A exactly as transcribed (only `μ` read as `η`), to show that the
/// corrections matter.
fn as_printed(a: Args) -> Vector3<f64> {
    let (c, sg) = (a.phi.cos(), a.phi.sin());
    let (yp, zp) = (a.eta + a.s * c, a.zeta + a.s * sg);
    let (ym, zm) = (a.eta - a.s * c, a.zeta - a.s * sg);
    let dp = a.xi * a.xi + yp * yp + zp * zp;
    let dm = a.xi * a.xi + ym * ym + zm * zm;
    let br = (c * yp + sg * zp) / dp - (c * ym + sg * zm) / dm;
    let (lp, lm) = ((1.0 - a.xi / dp) / dp, (1.0 - a.xi / dm) / dm);
    let h = hb2(a);
    Vector3::new(
        (a.zeta * c - a.eta * sg) / h * br,
        a.xi * sg / h * br + zm * lm - zp * lp,
        -a.xi * c / h * br - zm * lm + zp * lp,
    ) / (4.0 * PI)
}

/// A horseshoe in the crate's terms: centre, semiwidth, angle.
struct Shoe {
    v: Vector3<f64>,
    s: f64,
    phi: f64,
}

impl Shoe {
    fn ends(&self) -> (Vector3<f64>, Vector3<f64>) {
        let e = Vector3::new(0.0, self.phi.cos(), self.phi.sin());
        (self.v - e * self.s, self.v + e * self.s)
    }
    /// Crate kernels, in the paper's orientation `+∞ → B → A → +∞`.
    fn crate_paper(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let (a, b) = self.ends();
        let x = Vector3::x();
        segment(p, &b, &a, Core::Singular) + semi_infinite(p, &a, &x, Core::Singular)
            - semi_infinite(p, &b, &x, Core::Singular)
    }
    /// Crate kernels, legs only (paper orientation).
    fn crate_paper_legs(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let (a, b) = self.ends();
        let x = Vector3::x();
        semi_infinite(p, &a, &x, Core::Singular) - semi_infinite(p, &b, &x, Core::Singular)
    }
    /// Crate kernels, in the lifting orientation `+∞ → A → B → +∞`.
    fn crate_lifting(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let (a, b) = self.ends();
        let x = Vector3::x();
        segment(p, &a, &b, Core::Singular) + semi_infinite(p, &b, &x, Core::Singular)
            - semi_infinite(p, &a, &x, Core::Singular)
    }
    fn args(&self, p: &Vector3<f64>) -> Args {
        let d = self.v - p;
        Args {
            xi: d.x,
            eta: d.y,
            zeta: d.z,
            s: self.s,
            phi: self.phi,
        }
    }
    /// Distance from `p` to the nearest vortex line of the horseshoe.
    fn distance(&self, p: &Vector3<f64>) -> f64 {
        let (a, b) = self.ends();
        let ab = b - a;
        let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
        let bound = (p - (a + ab * t)).norm();
        let leg = |q: Vector3<f64>| {
            let r = p - q;
            if r.x <= 0.0 { r.norm() } else { r.y.hypot(r.z) }
        };
        bound.min(leg(a)).min(leg(b))
    }
}

/// xorshift64*, uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// `|Δ| / max(|v|, floor)`.
fn rel_err(got: &Vector3<f64>, want: &Vector3<f64>, floor: f64) -> f64 {
    (got - want).norm() / want.norm().max(floor)
}

#[test]
fn corrected_appendix_a_matches_crate_kernels_at_random_points() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut n, mut worst, mut worst_printed_ok) = (0usize, 0.0f64, 0usize);
    while n < 1000 {
        let shoe = Shoe {
            v: Vector3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-2.0, 2.0)),
            s: rng.range(0.05, 2.0),
            phi: rng.range(-60.0, 60.0).to_radians(),
        };
        // A box of three spans either side of the centre, each way.
        let l = 6.0 * shoe.s;
        let p = shoe.v + Vector3::new(rng.range(-l, l), rng.range(-l, l), rng.range(-l, l));
        if shoe.distance(&p) < 1e-3 {
            continue;
        }
        n += 1;
        let want = closed_form(shoe.args(&p));
        let got = shoe.crate_paper(&p);
        // The floor: 1e-9 of the velocity scale 1/(4π s) of the horseshoe.
        let e = rel_err(&got, &want, 1e-9 / (4.0 * PI * shoe.s));
        assert!(
            e < 1e-12,
            "s {} φ {} P−V {:?}: crate {got:?} closed form {want:?} (rel {e:e})",
            shoe.s,
            shoe.phi.to_degrees(),
            p - shoe.v
        );
        worst = worst.max(e);
        // The lifting orientation is the exact opposite.
        let lift = shoe.crate_lifting(&p);
        assert!(rel_err(&-lift, &want, 1e-9 / (4.0 * PI * shoe.s)) < 1e-12);
        if rel_err(&as_printed(shoe.args(&p)), &want, 0.0) < 1e-2 {
            worst_printed_ok += 1;
        }
    }
    println!("max relative error over {n} points: {worst:e}; as printed within 1%: {worst_printed_ok}");
    // The uncorrected transcription is far off almost everywhere.
    assert!(worst_printed_ok < 10, "as printed agreed at {worst_printed_ok} points");
}

#[test]
fn hand_checkable_values() {
    let inv4pi = 1.0 / (4.0 * PI);
    let s = 0.7;

    // 1. Centre of a flat horseshoe, legs only: each semi-infinite leg seen
    //    from the foot of its perpendicular at distance s induces Γ/(4π s);
    //    both push the same way, so |w| = Γ/(2π s) (not Γ/(4π s), which is one
    //    leg). Paper's sense: upwash +Γ/(2π s), i.e. F_w = 2/s.
    let flat = Shoe {
        v: Vector3::new(0.3, -0.2, 0.1),
        s,
        phi: 0.0,
    };
    let a = flat.args(&flat.v);
    assert!((f_w_legs(a) - 2.0 / s).abs() < 1e-14, "{}", f_w_legs(a));
    // (The bound-vortex terms are 0/0 on the bound line itself.)
    assert!(f_v_legs(a).abs() < 1e-14, "{}", f_v_legs(a));
    let w = flat.crate_paper_legs(&flat.v);
    assert!((w.z - 1.0 / (2.0 * PI * s)).abs() < 1e-14, "{w:?}");
    assert!(w.x.abs() < 1e-15 && w.y.abs() < 1e-15, "{w:?}");
    // The bound vortex adds nothing on its own line; the crate's lifting
    // horseshoe (A → B, positive lift with x downstream, z up) has downwash.
    let wl = flat.crate_lifting(&flat.v);
    assert!((wl.z + 1.0 / (2.0 * PI * s)).abs() < 1e-14, "{wl:?}");
    // One leg alone: Γ/(4π s).
    let (fa, _) = flat.ends();
    let one = semi_infinite(&flat.v, &fa, &Vector3::x(), Core::Singular);
    assert!((one.z - inv4pi / s).abs() < 1e-15, "{one:?}");

    // 2. With dihedral, the legs' velocity at the centre is normal to the
    //    horseshoe's plane: Γ/(2π s) · (x̂ × e) = Γ/(2π s)(0, −sin φ, cos φ).
    //    (The printed F_w would give 2 sin φ / s here instead of 2 cos φ / s.)
    let phi = 30f64.to_radians();
    let tilted = Shoe {
        v: Vector3::new(-1.0, 0.5, 0.25),
        s,
        phi,
    };
    let a = tilted.args(&tilted.v);
    assert!((f_v_legs(a) + 1.0 / s).abs() < 1e-14, "{}", f_v_legs(a)); // −2 sin 30°/s
    assert!((f_w_legs(a) - 3f64.sqrt() / s).abs() < 1e-14, "{}", f_w_legs(a)); // 2 cos 30°/s
    let v = tilted.crate_paper_legs(&tilted.v);
    let want = Vector3::new(0.0, -0.5, 0.5 * 3f64.sqrt()) / (2.0 * PI * s);
    assert!((v - want).norm() < 1e-14, "{v:?} vs {want:?}");

    // 3. On the centreline a distance X behind a flat horseshoe (ξ = −X,
    //    η = ζ = 0, r = sqrt(X² + s²)):
    //      legs  F_w = (2/s)(1 + X/r),  bound  F_w = (1/X)(2s/r),
    //    so F_w = (2/s)(1 + X/r) + 2s/(X r) = 4/s + s/X² + O(X⁻⁴), and
    //    w → 4/(4π s) = Γ/(π s): the 2-D pair of infinite lines at ±s, each
    //    Γ/(2π s). Paper's sense: upwash; lifting sense: downwash −Γ/(π s).
    for x in [0.5, 2.0, 10.0, 1e3] {
        let p = flat.v + Vector3::new(x, 0.0, 0.0);
        let a = flat.args(&p);
        let r = x.hypot(s);
        let exact = 2.0 / s * (1.0 + x / r) + 2.0 * s / (x * r);
        assert!((f_w(a) - exact).abs() < 1e-13 * exact, "X {x}: {}", f_w(a));
        assert!(f_u(a).abs() < 1e-15 && f_v(a).abs() < 1e-15);
        let v = flat.crate_paper(&p);
        assert!((v.z - exact * inv4pi).abs() < 1e-13 * exact, "X {x}: {v:?}");
        let l = flat.crate_lifting(&p);
        assert!((l.z + exact * inv4pi).abs() < 1e-13 * exact, "X {x}: {l:?}");
    }
    let p = flat.v + Vector3::new(1e3, 0.0, 0.0);
    let w_far = flat.crate_lifting(&p).z;
    let pair = -1.0 / (PI * s);
    assert!(((w_far - pair) / pair).abs() < 1e-6, "{w_far} vs 2-D pair {pair}");
    // …and it approaches from beyond the 2-D value by s/X² (in F_w).
    assert!(((w_far - pair) / inv4pi + s / 1e6).abs() < 1e-12);
}
