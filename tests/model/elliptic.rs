//! The elliptic wing: elliptic loading and e → 1.
//!
//! AR 10, straight quarter-chord line, cosine spacing, α → 0. An independent
//! implementation of this lattice with the control points at the middle of
//! each strip in `y` gives e = 1.0099 (N = 120) and 1.0046 (N = 240) and
//! C_Lα ≈ 5.06 /rad at N = 120 ([`Spacing::CosineMidspan`] reproduces them).
//! With AVL's placement, at the middle of each strip in angle
//! ([`Spacing::Cosine`]), the same lattice converges at once to its limit:
//! e = 0.99922 and C_Lα = 5.047 /rad for every N from 60 up, a few per cent
//! below Prandtl's 2π/(1 + 2/AR) = 5.236, as a three-quarter-chord method is.

use crate::common::*;
use formation_drag::geometry::{Planform, Spacing, SurfaceSpec, Wake};
use formation_drag::scene::Trim;
use formation_drag::solve::{SurfaceResult, solve};
use std::f64::consts::PI;

const AR: f64 = 10.0;

fn elliptic(panels: usize, spacing: Spacing) -> SurfaceResult {
    let b = 10.0;
    let mut s = SurfaceSpec::rectangular("e", b, 4.0 * b / (AR * PI), panels);
    s.planform = Planform::Elliptic;
    s.spacing = spacing;
    s.alpha_deg = 0.01;
    solve(&scene(vec![s], Wake::Chord, Trim::None, None))
        .unwrap()
        .surfaces
        .remove(0)
}

fn e(r: &SurfaceResult) -> f64 {
    r.cl * r.cl / (PI * AR * r.cdi)
}

fn cla(r: &SurfaceResult) -> f64 {
    r.cl / 0.01f64.to_radians()
}

#[test]
fn midspan_control_points_reproduce_the_independent_implementation() {
    let (r120, r240) = (
        elliptic(120, Spacing::CosineMidspan),
        elliptic(240, Spacing::CosineMidspan),
    );
    assert!((e(&r120) - 1.0099).abs() < 1e-4, "e(120) = {}", e(&r120));
    assert!((e(&r240) - 1.0046).abs() < 1e-4, "e(240) = {}", e(&r240));
    assert!((cla(&r120) - 5.06).abs() < 0.005, "CLα = {}", cla(&r120));
}

#[test]
fn avl_control_points_converge_at_once_towards_e_of_one() {
    let mut previous: Option<f64> = None;
    for n in [60, 120, 240] {
        let r = elliptic(n, Spacing::Cosine);
        let (e, cla) = (e(&r), cla(&r));
        assert!((e - 0.99922).abs() < 2e-5, "N = {n}: e = {e}");
        assert!((cla - 5.0469).abs() < 1e-3, "N = {n}: CLα = {cla}");
        if let Some(p) = previous {
            assert!((e - p).abs() < 1e-5, "N = {n}: e moved from {p} to {e}");
        }
        previous = Some(e);
    }
    // The midspan placement converges to the same limit, as 1/N.
    let (m240, m480) = (
        e(&elliptic(240, Spacing::CosineMidspan)),
        e(&elliptic(480, Spacing::CosineMidspan)),
    );
    let extrapolated = 2.0 * m480 - m240;
    assert!((extrapolated - 0.99922).abs() < 1e-3, "Richardson limit {extrapolated}");
    // Prandtl's lifting line is an upper bound a 3/4-chord lattice stays below.
    let prandtl = 2.0 * PI / (1.0 + 2.0 / AR);
    let c = cla(&elliptic(120, Spacing::Cosine));
    assert!(c < prandtl && c > 0.95 * prandtl, "CLα {c} vs Prandtl {prandtl}");
}

/// The span loading `c·c_l/(C_L c̄)` is elliptic, `(4/π)√(1 − η²)`, to
/// within 1 % inboard of 70 % semispan and 3.5 % inboard of 90 %; towards the
/// tips a lattice of finite chord with three-quarter-chord control points
/// (Weissinger's method) carries less than Prandtl's line, which is why e
/// stays at 0.9992 instead of 1.
#[test]
fn span_loading_is_elliptic() {
    let r = elliptic(120, Spacing::Cosine);
    let (mut inner, mut mid): (f64, f64) = (0.0, 0.0);
    for (y, l) in r.station_y.iter().zip(&r.loading) {
        let eta: f64 = y / 5.0;
        let ratio = l / (4.0 / PI * (1.0 - eta * eta).sqrt());
        if eta.abs() < 0.7 {
            inner = inner.max((ratio - 1.0).abs());
        } else if eta.abs() < 0.9 {
            mid = mid.max((ratio - 1.0).abs());
        } else {
            assert!(ratio < 1.0, "η = {eta}: tip loading {ratio} of elliptic");
        }
    }
    println!("inboard {inner:.2e}, to 90 % {mid:.2e}");
    assert!(inner < 0.01 && inner > 1e-4, "inboard deviation {inner}");
    assert!(mid < 0.035, "deviation to 90 % semispan {mid}");
}
