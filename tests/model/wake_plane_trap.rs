//! The wake-plane trap: two AR 10 wings at α = 5°, the trailer 31 chords
//! behind and 7.85 out, exactly in the plane of the leader's trailing legs
//! (chord wake: the ray at −5° from the leader's quarter chord, which is
//! AVL's flat-lattice pair of `tests/avl/avl_reference.py`, case d).
//!
//! With a singular vortex the leader's legs pass among the trailer's
//! control and force points, and the trailer's drag ratio does not converge
//! with the mesh: AVL 3.52 with both wings in one component (no core)
//! gives 0.583 at N = 60 and 0.764 at N = 120, and so do we. With a vortex
//! core it converges.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::Trim;
use formation_drag::solve::solve;
use formation_drag::vortex::CoreKind;

fn trailer_ratio(n: usize, spacing: Spacing, core: f64) -> f64 {
    trailer_ratio_with(n, spacing, core, CoreKind::Vatistas)
}

fn trailer_ratio_with(n: usize, spacing: Spacing, core: f64, kind: CoreKind) -> f64 {
    let a = 5f64.to_radians();
    let lead = wing("lead", 10.0, 1.0, n, spacing, 5.0);
    let mut t = wing("trail", 10.0, 1.0, n, spacing, 5.0);
    t.position = [31.0 * a.cos(), 7.85, -31.0 * a.sin()];
    let mut s = scene(vec![lead, t], Wake::Chord, Trim::ConstantLift, None);
    s.core_radius = core;
    s.core_model = kind;
    solve(&s).unwrap().surfaces[1].cd_ratio.unwrap()
}

#[test]
fn singular_vortex_reproduces_avl_and_does_not_converge() {
    let (r60, r120, r240) = (
        trailer_ratio(60, Spacing::Uniform, 0.0),
        trailer_ratio(120, Spacing::Uniform, 0.0),
        trailer_ratio(240, Spacing::Uniform, 0.0),
    );
    println!("singular: {r60:.4} {r120:.4} {r240:.4}");
    assert!((r60 - 0.58264).abs() < 2e-3, "N = 60: {r60} vs AVL 0.58264");
    assert!((r120 - 0.76385).abs() < 2e-3, "N = 120: {r120} vs AVL 0.76385");
    assert!((r240 - r120).abs() > 0.1, "N = 240 should not have converged: {r240}");
}

#[test]
fn vortex_core_makes_it_converge() {
    for spacing in [Spacing::Uniform, Spacing::Cosine] {
        let r: Vec<f64> = [60, 120, 240].iter().map(|&n| trailer_ratio(n, spacing, 0.1)).collect();
        println!("core 0.1, {spacing:?}: {r:?}");
        assert!((r[2] - r[1]).abs() < 0.005, "{spacing:?}: {r:?}");
        assert!((r[1] - r[0]).abs() < 0.02, "{spacing:?}: {r:?}");
        assert!((0.40..0.44).contains(&r[2]), "{spacing:?}: {r:?}");
    }
}

/// The Lamb–Oseen core converges as well, to nearly the Vatistas value
/// (the two profiles differ only inside the core).
#[test]
fn lamb_oseen_core_converges_too() {
    let r: Vec<f64> = [120, 240]
        .iter()
        .map(|&n| trailer_ratio_with(n, Spacing::Uniform, 0.1, CoreKind::LambOseen))
        .collect();
    println!("Lamb-Oseen: {r:?}");
    assert!((r[1] - r[0]).abs() < 0.005, "{r:?}");
    let vatistas = trailer_ratio(240, Spacing::Uniform, 0.1);
    assert!((r[1] - vatistas).abs() < 0.03, "{} vs Vatistas {vatistas}", r[1]);
}
