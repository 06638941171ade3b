//! The recommended offsets: a real optimum of the model, within every
//! constraint, symmetric where the formation is, mesh-converged, and
//! deterministic.

use crate::common::*;
use formation_drag::advice::{AdviceSettings, AdviceStatus, Objective, ValidSettings, advise};
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::{TrimRotation, solve};

/// A leader and trailers at quarter-chord offsets `(dx, dy, dz)`.
fn formation(panels: usize, trailers: &[[f64; 3]], wake: Wake) -> Scene {
    let mut surfaces = vec![wing("lead", 10.0, 1.0, panels, Spacing::Cosine, 5.0)];
    for (k, p) in trailers.iter().enumerate() {
        let mut w = wing(&format!("t{k}"), 10.0, 1.0, panels, Spacing::Cosine, 5.0);
        w.position = *p;
        surfaces.push(w);
    }
    scene(surfaces, wake, Trim::ConstantLift, None)
}

/// The SQP optimum of one trailer's Δz (Δy held) is the minimum of a brute
/// scan of the same model through `solve`, refined by a parabola. With the
/// default core (a quarter chord) the trailer's ratio has one basin, at the
/// leader's wake plane.
#[test]
fn optimum_matches_a_brute_force_scan() {
    let settings = AdviceSettings {
        hold_dy: true,
        objective: Objective::Own,
        trust_radius: 0.2,
        ..Default::default()
    }
    .validated()
    .unwrap();
    let s = formation(40, &[[11.0, 8.0, 0.3]], Wake::Freestream);
    let a = advise(&s, &settings).unwrap();
    let t = &a.trailers[0];
    assert_eq!(t.status, AdviceStatus::Converged, "{t:?}");
    let ratio_at = |dz: f64| {
        let mut c = s.clone();
        c.core_radius = settings.core_radius;
        c.surfaces[1].position[2] = dz;
        solve(&c).unwrap().aircraft[1].cd_ratio.unwrap()
    };
    let (mut best, mut best_r) = (0.0, f64::INFINITY);
    for k in 0..=40 {
        let dz = -0.5 + 0.025 * k as f64;
        let r = ratio_at(dz);
        if r < best_r {
            (best, best_r) = (dz, r);
        }
    }
    let (h, r0, rm, rp) = (0.025, best_r, ratio_at(best - 0.025), ratio_at(best + 0.025));
    let vertex = best + 0.5 * h * (rm - rp) / (rm - 2.0 * r0 + rp);
    println!(
        "SQP Δz {:.5} ratio {:.6}; scan {vertex:.5} {:.6}",
        t.recommended[1],
        t.cd_ratio_recommended,
        ratio_at(vertex)
    );
    assert!(
        (t.recommended[1] - vertex).abs() < 5e-3,
        "SQP {} vs scan {vertex}",
        t.recommended[1]
    );
    assert!(t.cd_ratio_recommended <= ratio_at(vertex) + 1e-6);
    assert!(t.cd_ratio_recommended < t.cd_ratio - 0.01, "no gain: {t:?}");
}

/// A symmetric V gets mirror-symmetric advice.
#[test]
fn symmetric_v_gets_mirror_advice() {
    let s = formation(30, &[[11.0, -8.0, -0.3], [11.0, 8.0, -0.3]], Wake::Freestream);
    let a = advise(&s, &ValidSettings::default()).unwrap();
    let (l, r) = (&a.trailers[0], &a.trailers[1]);
    // To the optimiser's tolerance (1e-5 spans = 1e-4 here, on the step).
    assert!(
        (l.recommended[0] + r.recommended[0]).abs() < 1e-3,
        "{:?} {:?}",
        l.recommended,
        r.recommended
    );
    assert!((l.recommended[1] - r.recommended[1]).abs() < 1e-3);
    assert!((l.cd_ratio_recommended - r.cd_ratio_recommended).abs() < 1e-5);
    assert!(a.total_cd_ratio_recommended < a.total_cd_ratio);
}

/// The recommendation stays inside the trust region; an optimum beyond it
/// is reported as such.
#[test]
fn trust_region_bounds_the_move() {
    let settings = AdviceSettings {
        trust_radius: 0.002,
        ..Default::default()
    }
    .validated()
    .unwrap();
    let s = formation(30, &[[11.0, 9.5, 0.0]], Wake::Freestream);
    let a = advise(&s, &settings).unwrap();
    let t = &a.trailers[0];
    let limit = 0.002 * 10.0 + 1e-9;
    assert!(
        t.correction[0].abs() <= limit && t.correction[1].abs() <= limit,
        "{t:?}"
    );
    assert_eq!(t.status, AdviceStatus::TrustRegion, "{t:?}");
}

/// Separation and roll limits hold at the recommendation.
#[test]
fn separation_and_roll_limits_hold() {
    // Side by side, the trailer would like to close in on the leader's tip.
    let settings = AdviceSettings {
        min_separation: 1.02,
        max_roll: Some(0.004),
        trust_radius: 0.3,
        ..Default::default()
    }
    .validated()
    .unwrap();
    let s = formation(30, &[[1.5, 10.5, 0.0]], Wake::Freestream);
    let a = advise(&s, &settings).unwrap();
    let t = &a.trailers[0];
    let d = (t.offset[0].powi(2) + t.recommended[0].powi(2) + t.recommended[1].powi(2)).sqrt();
    println!("{t:?} separation {d}");
    assert!(d >= 10.2 - 1e-4, "separation {d}");
    assert!(
        t.cl_roll_recommended.abs() <= 0.004 + 1e-5,
        "roll {}",
        t.cl_roll_recommended
    );
}

/// With the vortex core the recommended Δz is converged in the mesh: it
/// moves by less than 1 % of span between N = 60 and N = 120, in the
/// leader's wake plane where the singular model is mesh-dependent.
#[test]
fn recommendation_is_mesh_converged_in_the_wake_plane() {
    let settings = AdviceSettings {
        hold_dy: true,
        objective: Objective::Own,
        trust_radius: 0.3,
        ..Default::default()
    }
    .validated()
    .unwrap();
    let dz = |n: usize| {
        let s = formation(n, &[[31.0, 7.85, 0.0]], Wake::Freestream);
        advise(&s, &settings).unwrap().trailers[0].recommended[1]
    };
    let (a, b) = (dz(60), dz(120));
    println!("Δz_opt: N=60 {a:.4}, N=120 {b:.4}");
    assert!((a - b).abs() < 0.1, "Δz moved by {} (span 10)", (a - b).abs());
}

#[test]
fn same_input_same_output_bit_for_bit() {
    let s = formation(30, &[[11.0, 8.0, -0.3], [22.0, 16.0, -0.5]], Wake::Chord);
    let (a, b) = (
        advise(&s, &ValidSettings::default()).unwrap(),
        advise(&s, &ValidSettings::default()).unwrap(),
    );
    assert_eq!(a, b);
}

/// The robust optimum (expected drag over Gaussian position errors) and the
/// nominal one each win on their own objective, evaluated independently
/// through `solve` with the same cubature. From the paper's Δy = 5 case
/// (α₁ = 5°, Δx = 30, in the wake plane) both move out to a tip overlap;
/// the robust one stays further from the knife edge (printed for the
/// closing note).
#[test]
fn robust_and_nominal_optima_each_win_their_objective() {
    let sigma = 0.05;
    let base = AdviceSettings {
        objective: Objective::Own,
        trust_radius: 0.8,
        dz_range: [-0.6, 0.3],
        ..Default::default()
    }
    .validated()
    .unwrap();
    let robust = AdviceSettings {
        robust_sigma: Some(sigma),
        ..(*base).clone()
    }
    .validated()
    .unwrap();
    let s = formation(40, &[[31.0, -5.0, -2.7], [31.0, 5.0, -2.7]], Wake::Chord);
    let at = |settings: &ValidSettings| {
        let t = &advise(&s, settings).unwrap().trailers[1];
        assert_eq!(t.status, AdviceStatus::Converged, "{t:?}");
        t.recommended
    };
    let (nominal, robust_at) = (at(&base), at(&robust));
    // The right trailer's ratio with the pair at (∓dy, dz), plus errors.
    let ratio = |p: [f64; 2], err: [f64; 4]| {
        let mut c = s.clone();
        c.core_radius = base.core_radius;
        c.surfaces[1].position = [31.0, -p[0] + err[0], p[1] + err[1]];
        c.surfaces[2].position = [31.0, p[0] + err[2], p[1] + err[3]];
        solve(&c).unwrap().aircraft[2].cd_ratio.unwrap()
    };
    let expected = |p: [f64; 2]| {
        let r = sigma * 10.0 * 2.0; // σ √n with n = 4 coordinates, span 10
        let mut sum = 0.0;
        for i in 0..4 {
            for sign in [-1.0, 1.0] {
                let mut e = [0.0; 4];
                e[i] = sign * r;
                sum += ratio(p, e);
            }
        }
        sum / 8.0
    };
    let (en, er) = (expected(nominal), expected(robust_at));
    let (nn, nr) = (ratio(nominal, [0.0; 4]), ratio(robust_at, [0.0; 4]));
    println!(
        "nominal {nominal:?}: ratio {nn:.4}, expected {en:.4}; robust {robust_at:?}: ratio {nr:.4}, expected {er:.4}"
    );
    assert!(er < en, "robust optimum does not lower the expected drag: {er} vs {en}");
    assert!(nn < nr, "nominal optimum is not nominally better: {nn} vs {nr}");
    assert!(
        (robust_at[0] - nominal[0]).abs() > 0.05,
        "the optima do not differ: {nominal:?} {robust_at:?}"
    );
}

/// A scene of one aircraft has nothing to advise, and says so without
/// failing; so does a formation whose every offset is held.
#[test]
fn nothing_to_advise_is_an_empty_answer() {
    let s = formation(20, &[], Wake::Freestream);
    let a = advise(&s, &ValidSettings::default()).unwrap();
    assert!(a.trailers.is_empty());
    assert!((a.total_cd_ratio - 1.0).abs() < 1e-9 && (a.total_cd_ratio_recommended - 1.0).abs() < 1e-9);
    let held = AdviceSettings {
        hold_dy: true,
        dz_range: [0.0, 1e-12],
        ..Default::default()
    }
    .validated()
    .unwrap();
    let s = formation(20, &[[11.0, 8.0, 0.0]], Wake::Freestream);
    let t = &advise(&s, &held).unwrap().trailers[0];
    assert_eq!(t.correction, [0.0, 0.0]);
}

/// The optimum is the one the previous optimiser (one-sided differences of
/// re-trimmed solves) found: the paper's Table 1 cases with Δy free (40
/// cosine strips, singular chord wake model of the paper, each trailer its
/// own drag), and the five-wing V of Figs 9–10 on the formation objective
/// (but for its first rank, which that optimiser put through each other).
/// References recorded from commit 8a6b7be, with the geometric trim. With
/// the geometric trim the optimum is the same to that optimiser's scatter;
/// with the trim that turns the normals (a slightly different model, see
/// `tests/model/trim_rotation.rs`) the Table 1 offsets stay within 1e-4 span
/// (1e-3 chord here) and the ratios within 1e-3, and the five-wing V's
/// offsets move by less than the mesh error.
#[test]
fn optimum_is_the_previous_optimisers() {
    let previous = [
        (9.338356, -2.712279, 0.27510108),
        (9.377359, -0.351506, 0.37769713),
        (9.338480, -0.541163, 0.27561952),
        (9.378004, -0.070162, 0.37852155),
    ];
    // That optimiser put the first rank at Δy = ∓4.267, the two wings'
    // inner tips 0.73 chord through each other; the wings' clearance
    // (src/advice/clearance.rs) holds them tip to tip, at exactly ∓5 (half
    // their span of 10), and the second rank then finds its Δz 0.056 chord
    // higher (−1.978 before). The second rank's Δy is the trust region's
    // edge, 10 + 2.5.
    let five_previous = [
        [-5.0, -0.962471],
        [5.0, -0.962471],
        [-12.5, -1.922521],
        [12.5, -1.922521],
    ];
    for (rotation, at, ratio_tol) in [
        (TrimRotation::Geometry, 1e-3, 1e-6),
        (TrimRotation::Normals, 1e-3, 1e-3),
    ] {
        for (o, (dy, dz, ratio)) in formation_drag::paper::table1_free(40, rotation)
            .unwrap()
            .iter()
            .zip(previous)
        {
            println!(
                "{rotation:?} α {} Δx {}: ({:.6}, {:.6}) {:.8}, moved ({:.1e}, {:.1e}) {:.1e}",
                o.alpha_deg,
                o.dx,
                o.dy,
                o.dz,
                o.ratio,
                o.dy - dy,
                o.dz - dz,
                o.ratio - ratio
            );
            assert!((o.dy - dy).abs() < at && (o.dz - dz).abs() < at, "{rotation:?} {o:?}");
            assert!((o.ratio - ratio).abs() < ratio_tol, "{rotation:?} {o:?}");
        }
    }
    // The five-wing V: the geometric trim gives the previous optimum. With
    // the freestream wake, the normals' optimum differs from the geometric
    // trim's by less than the mesh error of the latter (its change from
    // N = 60 to N = 120). With the paper's chord wake it does not: the legs
    // of the first-rank trailers then leave along their untrimmed chord
    // (AVL's convention for an incidence change), and the second rank,
    // which flies in them 11 chords downstream, follows them by
    // Δx·δ ≈ 11 × 0.28° = 0.054 chord (measured 0.053, mesh error 0.043).
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/config/scenes/five_wing_v.yaml");
    let five = Scene::from_yaml(&std::fs::read_to_string(path).unwrap()).unwrap();
    let at = |scene: &Scene, rotation| {
        let settings = AdviceSettings {
            trim_rotation: rotation,
            ..Default::default()
        }
        .validated()
        .unwrap();
        advise(scene, &settings).unwrap()
    };
    let geometric = at(&five, TrimRotation::Geometry);
    for (t, p) in geometric.trailers.iter().zip(five_previous) {
        assert!((0..2).all(|d| (t.recommended[d] - p[d]).abs() < 1e-4), "{t:?}");
    }
    let total = geometric.total_cd_ratio_recommended;
    assert!((total - 0.57612969).abs() < 1e-7, "{geometric:?}");
    let freestream = Scene {
        wake: Wake::Freestream,
        ..five.clone()
    };
    let geometric = at(&freestream, TrimRotation::Geometry);
    let normals = at(&freestream, TrimRotation::Normals);
    let mut fine = freestream.clone();
    fine.surfaces.iter_mut().for_each(|s| s.panels = 120);
    let refined = at(&fine, TrimRotation::Geometry);
    let gap = |a: &formation_drag::advice::Advice| {
        (a.trailers.iter().zip(&geometric.trailers))
            .flat_map(|(p, q)| (0..2).map(move |d| (p.recommended[d] - q.recommended[d]).abs()))
            .fold(0.0, f64::max)
    };
    let (trim_gap, mesh) = (gap(&normals), gap(&refined));
    println!(
        "five-wing V, freestream wake: offsets {trim_gap:.2e} from the geometric trim's, mesh error {mesh:.2e}; total {:.8} vs {:.8}",
        normals.total_cd_ratio_recommended, geometric.total_cd_ratio_recommended
    );
    assert!(trim_gap < mesh, "trim gap {trim_gap:.3e} against mesh error {mesh:.3e}");
}

/// A trailer more than one trust radius outside `dy_range` (Δy = −30 with
/// the range ±2 spans of 10 and a trust radius of 2.5) is advised back
/// towards its range by one trust radius, flagged `trust_region`, and the
/// trailer inside its range is advised as if it flew alone with the
/// leader's wake. (This once panicked in `f64::clamp` with min > max and
/// took every trailer's advice down.)
#[test]
fn a_trailer_outside_its_range_is_advised_back_and_the_others_still_advised() {
    let s = formation(20, &[[31.0, -30.0, 0.0], [11.0, 9.0, 0.0]], Wake::Freestream);
    let a = advise(&s, &ValidSettings::default()).unwrap();
    let far = &a.trailers[0];
    assert_eq!(far.status, AdviceStatus::TrustRegion, "{far:?}");
    assert!((far.recommended[0] - (-27.5)).abs() < 1e-12, "{far:?}");
    assert!((far.correction[0] - 2.5).abs() < 1e-12, "{far:?}");
    let near = &a.trailers[1];
    assert_eq!(near.status, AdviceStatus::Converged, "{near:?}");
    assert!(near.cd_ratio_recommended < near.cd_ratio, "{near:?}");
    // And above its range in Δz, by more than a trust radius: moved down.
    let high = formation(20, &[[11.0, 9.0, 12.0]], Wake::Freestream);
    let t = &advise(&high, &ValidSettings::default()).unwrap().trailers[0];
    assert_eq!(t.status, AdviceStatus::TrustRegion, "{t:?}");
    assert!((t.recommended[1] - 9.5).abs() < 1e-12, "{t:?}");
}
