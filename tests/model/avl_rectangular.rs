//! The rectangular AR 10 flat plate against AVL 3.52 on the same lattice
//! (one chordwise panel, legs along the chord). Reference numbers from
//! `tests/avl/avl_reference.py` (optvl 2.5.0), see `tests/avl/avl_reference.json`.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::Trim;
use formation_drag::solve::solve;

fn solo(panels: usize, spacing: Spacing, alpha: f64) -> formation_drag::solve::SurfaceResult {
    let s = scene(
        vec![wing("w", 10.0, 1.0, panels, spacing, alpha)],
        Wake::Chord,
        Trim::None,
        None,
    );
    solve(&s).unwrap().surfaces.remove(0)
}

#[test]
fn uniform_120_at_5_degrees_matches_avl() {
    let r = solo(120, Spacing::Uniform, 5.0);
    // AVL: CL = 0.4213959591, CDi = 0.0058176814 (near field).
    println!("CL {} CDi {}", r.cl, r.cdi);
    assert!(rel(r.cl, 0.421_395_959_1) < 1e-6, "CL {}", r.cl);
    assert!(rel(r.cdi, 0.005_817_681_4) < 1e-6, "CDi {}", r.cdi);
}

#[test]
fn lift_slope_matches_avl_for_both_spacings() {
    // AVL: CLα(α → 0) = 4.840816 /rad uniform, 4.816501 /rad cosine.
    for (spacing, avl) in [(Spacing::Uniform, 4.840_816), (Spacing::Cosine, 4.816_501)] {
        let a = 0.01f64;
        let cla = solo(120, spacing, a).cl / a.to_radians();
        println!("{spacing:?}: CLa {cla}");
        assert!(rel(cla, avl) < 1e-6, "{spacing:?}: {cla}");
    }
}
