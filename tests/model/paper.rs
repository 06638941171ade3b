//! The paper's configurations recomputed: values with an independent
//! reference (the paper's own numbers, classical estimates).

use formation_drag::paper::{ModelVariant, fig7, fig16, scan_min};
use formation_drag::solve::{TrimRotation, solve};

/// Fig. 16's wing: the zero-lift angle we chose gives this lattice the
/// paper's out-of-ground C_L at both incidences.
#[test]
fn fig16_wing_has_the_papers_lift_out_of_ground_effect() {
    use formation_drag::geometry::SurfaceSpec;
    use formation_drag::scene::Scene;
    for (alpha, paper) in [(-1.0, -0.578), (-5.0, -0.914)] {
        let mut w = SurfaceSpec::rectangular("w", 10.0, 1.0, 120);
        w.alpha_deg = alpha;
        w.zero_lift_alpha_deg = formation_drag::paper::FIG16_ZERO_LIFT_DEG;
        let yaml = format!(
            "wake: chord\ntrim: none\nsurfaces: [{}]\n",
            serde_json::to_string(&w).unwrap()
        );
        let cl = solve(&Scene::from_yaml(&yaml).unwrap()).unwrap().surfaces[0].cl;
        assert!((cl - paper).abs() < 0.004, "α = {alpha}: CL {cl} vs paper {paper}");
    }
    // Downforce grows monotonically towards the ground.
    let r = fig16(&[0.3, 0.5, 1.0, 2.0, 5.0]).unwrap();
    assert!(r.windows(2).all(|p| p[0].1 > p[1].1 && p[0].2 > p[1].2), "{r:?}");
    assert!(r[4].1 > 1.0 && r[4].1 < 1.05);
}

/// Fig. 7: at small α the AR 2 delta's lift follows the potential term of
/// Polhamus' theory with the Helmbold–DATCOM slope to within 6 %.
#[test]
fn fig7_delta_follows_the_potential_term_at_small_alpha() {
    for (alpha, cl, potential) in fig7(&[2.0, 5.0, 10.0]).unwrap() {
        assert!((cl / potential - 1.0).abs() < 0.06, "α = {alpha}: {cl} vs {potential}");
    }
}

/// Table 1, α₁ = 5°, Δx = 30, with the paper's model: the optimum sits at
/// the leader's chord-wake legs, −(Δx + 1) tan α₁, and the minimum is the
/// 0.63 the same lattice gives in AVL's range, not the paper's 0.27.
#[test]
fn table1_optimum_sits_on_the_leaders_legs() {
    let (dz, ratio, _) = scan_min(ModelVariant::paper(60), 5.0, 30.0, -3.2, -2.2, 0.05).unwrap();
    let legs = -31.0 * 5f64.to_radians().tan();
    assert!((dz - legs).abs() < 0.03, "Δz_opt {dz} vs {legs}");
    assert!((0.6..0.66).contains(&ratio), "minimum {ratio}");
}

/// With Δy free as well, the trailer's optimum in the α₁ = 5°, Δx = 30 case
/// is a small tip overlap whose ratio is the paper's Table 1 minimum.
#[test]
fn table1_minimum_is_the_optimum_over_dy_too() {
    let r = &formation_drag::paper::table1_free(40, TrimRotation::Normals).unwrap()[0];
    assert!((r.ratio - 0.27).abs() < 0.015, "{r:?}");
    assert!(r.dy > 9.0 && r.dy < 9.7, "{r:?}");
}
