//! Ground effect by the image method, AR 10 rectangular wing, 120 panels.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::Trim;
use formation_drag::solve::{flow, solve, trimmed};

fn ratio(wake: Wake, h: f64) -> f64 {
    let w = wing("w", 10.0, 1.0, 120, Spacing::Uniform, 5.0);
    solve(&scene(vec![w], wake, Trim::None, Some(h))).unwrap().surfaces[0]
        .cd_ratio
        .unwrap()
}

/// C_Di(h)/C_Di(∞) at equal C_L falls monotonically as h → 0 and tends to
/// 1 as h → ∞; at h/c = 1 it is 0.54–0.57 depending on the wake, above the
/// classical estimates for this wing (Wieselsberger's
/// (1 − 1.32 h/b)/(1.05 + 7.4 h/b) gives 1 − 0.485 = 0.515).
#[test]
fn drag_ratio_falls_monotonically_towards_the_ground() {
    let heights = [0.25, 0.5, 1.0, 2.0, 5.0, 20.0, 200.0];
    for wake in [Wake::Chord, Wake::Freestream] {
        let r: Vec<f64> = heights.iter().map(|&h| ratio(wake, h)).collect();
        println!("{wake:?}: {r:?}");
        assert!(r.windows(2).all(|p| p[0] < p[1]), "{wake:?}: not monotonic {r:?}");
        assert!((r[6] - 1.0).abs() < 2e-4, "{wake:?}: far from the ground {}", r[6]);
        let at_one = r[2];
        assert!((0.54..0.57).contains(&at_one), "{wake:?}: h/c = 1 gives {at_one}");
        let h_over_b = 0.1;
        let wieselsberger = 1.0 - (1.0 - 1.32 * h_over_b) / (1.05 + 7.4 * h_over_b);
        assert!(at_one > wieselsberger, "{wake:?}: {at_one} vs {wieselsberger}");
    }
}

/// A lattice parallel to the ground (incidence by camber at α = 0, so that
/// legs, stream and ground are all parallel) is exactly AVL's flat lattice
/// with a ground plane: AVL 3.52, ANGLE 5°, α = 0, Zsym = −1 (see
/// `tests/avl/avl_reference.json`, case f).
#[test]
fn flat_lattice_in_ground_effect_matches_avl() {
    let mut w = wing("w", 10.0, 1.0, 120, Spacing::Uniform, 0.0);
    w.zero_lift_alpha_deg = -5.0;
    for (ground, cl, cdi) in [
        (None, 0.423_516_548_6, 0.005_884_604_13),
        (Some(1.0), 0.464_775_852_6, 0.004_003_854_02),
    ] {
        let r = solve(&scene(vec![w.clone()], Wake::Chord, Trim::None, ground)).unwrap();
        let s = &r.surfaces[0];
        assert!(rel(s.cl, cl) < 1e-6, "{ground:?}: CL {} vs AVL {cl}", s.cl);
        assert!(rel(s.cdi, cdi) < 1e-6, "{ground:?}: CDi {} vs AVL {cdi}", s.cdi);
    }
}

/// The ground is a stream surface: no velocity through it anywhere, with
/// either wake, while the wing does induce a velocity along it.
#[test]
fn ground_plane_is_a_stream_surface() {
    for wake in [Wake::Chord, Wake::Freestream] {
        let w = wing("w", 10.0, 1.0, 40, Spacing::Cosine, 5.0);
        let (_, t) = trimmed(&scene(vec![w], wake, Trim::None, Some(0.8))).unwrap();
        let pts: Vec<[f64; 3]> = (0..50)
            .map(|k| [-3.0 + 0.37 * k as f64, -7.0 + 0.29 * k as f64, -0.8])
            .collect();
        for s in flow(&t.eval, &pts) {
            assert!(
                s.velocity[2].abs() < 1e-13,
                "{wake:?}: w = {} at {:?}",
                s.velocity[2],
                s.point
            );
        }
        let under = flow(&t.eval, &[[0.3, 0.0, -0.8]])[0];
        assert!(
            (under.velocity[0] - 1.0).abs() > 1e-3,
            "no induced velocity under the wing"
        );
    }
}
