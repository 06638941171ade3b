//! The optimiser's derivatives (`solve::sensitivity`) against independent
//! ones: central differences of fully re-trimmed solves (to 1e-11 in C_L),
//! Richardson-extrapolated from steps of 2e-3 and 1e-3 chord so that their
//! own truncation error (≈ 1e-6 near a vortex core of a quarter chord) does
//! not hide a wrong term. Both trims: the geometric one (whose trim
//! rotations' terms are central differences) and the one that turns the
//! normals (whose terms are exact); the direct method's derivatives of
//! every drag, roll and trim rotation, and the adjoint gradient of one
//! weighted drag.

use crate::common::*;
use formation_drag::geometry::{Spacing, SurfaceSpec, Wake};
use formation_drag::internals::{objective_gradient, sensitivities, trim};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::{Formation, TrimRotation, targets};
use formation_drag::vortex::CoreKind;

/// Drag, roll and trim rotation of every aircraft with aircraft `m` moved
/// by `h` along `axis`.
fn state(f: &Formation, scene: &Scene, m: usize, axis: usize, h: f64) -> Vec<f64> {
    let mut p: Vec<[f64; 3]> = f.specs.iter().map(|s| s.position).collect();
    f.surfaces_of(m).for_each(|s| p[s][axis] += h);
    let g = f.with_positions(&p);
    let t = trim(&g, &targets(scene, &g)).unwrap();
    let mut out = g.aircraft_drag(&t.eval);
    out.extend(g.aircraft_roll(&t.eval));
    out.extend(t.delta);
    out
}

/// [`check_one`] with each trim rotation.
fn check(scene: &Scene, movers: &[usize], tolerance: f64) {
    for trim_rotation in [TrimRotation::Geometry, TrimRotation::Normals] {
        println!("{trim_rotation:?}");
        let s = Scene {
            trim_rotation,
            ..scene.clone()
        };
        check_one(&s, movers, tolerance);
    }
}

/// Checks every derivative of drag, roll and trim rotation with respect to
/// the translations of `movers`, relative to the largest of its kind.
fn check_one(scene: &Scene, movers: &[usize], tolerance: f64) {
    let f = Formation::new(&scene.clone().validated().unwrap());
    let tg = targets(scene, &f);
    let mut t = trim(&f, &tg).unwrap();
    let s = sensitivities(&f, &mut t, &tg, movers, 1e-4).unwrap();
    let na = f.aircraft_count();
    // The adjoint gradient of a weighted drag, checked below against the
    // same weights of the differenced drags.
    let weights: Vec<f64> = (0..na).map(|a| 1.0 / (1.0 + a as f64)).collect();
    let adjoint = objective_gradient(&f, &mut t, &tg, movers, &weights, 1e-4).unwrap();
    for (k, &m) in movers.iter().enumerate() {
        for axis in [1, 2] {
            let col = 2 * k + axis - 1;
            let central = |h: f64| -> Vec<f64> {
                let (p, q) = (state(&f, scene, m, axis, h), state(&f, scene, m, axis, -h));
                p.iter().zip(&q).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            };
            let (coarse, fine) = (central(2e-3), central(1e-3));
            let reference: Vec<f64> = coarse.iter().zip(&fine).map(|(c, f)| (4.0 * f - c) / 3.0).collect();
            let want: f64 = (0..na).map(|a| weights[a] * reference[a]).sum();
            let scale = (0..na).map(|a| (weights[a] * reference[a]).abs()).sum::<f64>();
            let got = adjoint.gradient[col];
            println!("mover {m} axis {axis} adjoint: {got:.10e} vs {want:.10e}");
            assert!(
                (got - want).abs() <= tolerance * scale,
                "{:?} mover {m} axis {axis} adjoint: {got:e} vs {want:e}",
                scene.trim_rotation
            );
            // The trim variables: each aircraft's rotation, then, with a
            // roll trim, its aileron, each kind on its own scale.
            let groups = [("drag", &s.drag, 0), ("roll", &s.roll, 0), ("delta", &s.delta, 0)]
                .into_iter()
                .chain((s.delta.nrows() > na).then_some(("aileron", &s.delta, na)));
            for (kind, rows, first) in groups {
                let base = match kind {
                    "drag" => 0,
                    "roll" => na,
                    _ => 2 * na + first,
                };
                let scale = (0..na).map(|a| reference[base + a].abs()).fold(0.0, f64::max);
                for a in 0..na {
                    let (got, want) = (rows[(first + a, col)], reference[base + a]);
                    println!("mover {m} axis {axis} {kind}[{a}]: {got:.10e} vs {want:.10e}");
                    assert!(
                        (got - want).abs() <= tolerance * scale,
                        "{:?} mover {m} axis {axis} {kind}[{a}]: {got:e} vs {want:e} (scale {scale:e})",
                        scene.trim_rotation
                    );
                }
            }
        }
    }
}

/// Three wings in ground effect, the freestream wake and the optimiser's
/// core: the right trailer sits a third of a chord below the leader's tip
/// vortex, where the drag changes fastest.
#[test]
fn gradient_matches_retrimmed_differences_in_ground_effect() {
    let mut surfaces = vec![wing("lead", 10.0, 1.0, 30, Spacing::Cosine, 5.0)];
    for (id, p) in [("left", [11.0, -9.0, 0.2]), ("right", [11.0, 8.5, -0.4])] {
        let mut w = wing(id, 10.0, 1.0, 30, Spacing::Cosine, 5.0);
        w.position = p;
        surfaces.push(w);
    }
    let mut s = scene(surfaces, Wake::Freestream, Trim::ConstantLift, Some(2.0));
    s.core_radius = 0.25;
    check(&s, &[1, 2], 1e-6);
}

/// The chord wake, a Lamb–Oseen core, no ground, and a trailer of two
/// surfaces (a swept, tapered wing and a tailplane) trimmed to a fixed C_L
/// while an untrimmed wing flies beside it.
#[test]
fn gradient_matches_retrimmed_differences_for_a_wing_and_tail() {
    let lead = wing("lead", 10.0, 1.0, 24, Spacing::Cosine, 4.0);
    let mut main = SurfaceSpec {
        aircraft: Some("two".into()),
        taper: 0.6,
        sweep_deg: 10.0,
        cl_target: Some(0.35),
        position: [9.0, 8.0, -0.5],
        ..wing("two_wing", 9.0, 1.2, 24, Spacing::Cosine, 3.0)
    };
    main.dihedral_deg = 4.0;
    let tail = SurfaceSpec {
        aircraft: Some("two".into()),
        position: [12.0, 8.0, -0.2],
        ..wing("two_tail", 3.0, 0.6, 12, Spacing::Cosine, 1.0)
    };
    let mut s = scene(vec![lead, main, tail], Wake::Chord, Trim::ConstantLift, None);
    s.core_radius = 0.2;
    s.core_model = CoreKind::LambOseen;
    check(&s, &[0, 1], 1e-6);
}

/// The rolled-up wake: the trailers fly where the leader's pair forms (a
/// roll-up distance of 1.2 spans puts the merge points between the leader
/// and the right trailer), in free air and over a ground, which bends the
/// pairs' paths with every aircraft's height.
#[test]
fn gradient_matches_retrimmed_differences_in_a_rolled_up_wake() {
    let mut surfaces = vec![wing("lead", 10.0, 1.0, 24, Spacing::Cosine, 5.0)];
    for (id, p) in [("left", [8.0, -8.5, -0.1]), ("right", [20.0, 8.0, -0.3])] {
        let mut w = wing(id, 10.0, 1.0, 24, Spacing::Cosine, 5.0);
        w.position = p;
        surfaces.push(w);
    }
    for ground in [None, Some(3.0)] {
        println!("ground {ground:?}");
        let mut s = scene(surfaces.clone(), Wake::Rollup, Trim::ConstantLift, ground);
        s.rollup.distance = Some(1.2);
        s.core_radius = 0.25;
        check(&s, &[1, 2], 1e-6);
    }
}

/// Dihedral wings under the lifting line's near field (`near_field:
/// lifting_line`, the node's default): the chordwise wash of each wing's
/// own bound vortices left out of its forces, and the derivatives still
/// those of the re-trimmed solves.
#[test]
fn gradient_matches_retrimmed_differences_under_the_lifting_line() {
    let mut s = dihedral_v(20.0, Trim::ConstantLift);
    s.near_field = formation_drag::scene::NearField::LiftingLine;
    check(&s, &[1, 2], 1e-6);
}

/// Three wings of `dihedral` degrees in ground effect at 3 chords, the
/// freestream wake and the optimiser's core, trimmed as `trim` says.
fn dihedral_v(dihedral: f64, trim: Trim) -> Scene {
    let mut surfaces = Vec::new();
    for (id, p) in [
        ("lead", [0.0; 3]),
        ("left", [11.0, -9.0, 0.2]),
        ("right", [11.0, 8.5, -0.4]),
    ] {
        let mut w = wing(id, 10.0, 1.0, 30, Spacing::Cosine, 5.0);
        w.position = p;
        w.dihedral_deg = dihedral;
        surfaces.push(w);
    }
    let mut s = scene(surfaces, Wake::Freestream, trim, Some(3.0));
    s.core_radius = 0.25;
    s
}

/// The roll trim (`trim: lift_and_roll`): each trailer's ailerons hold its
/// wings level, and the derivatives of every drag, roll (now nil), trim
/// rotation and aileron deflection are those of the re-trimmed solves, in
/// ground effect with the optimiser's core and dihedral wings.
#[test]
fn gradient_matches_retrimmed_differences_with_the_roll_trim() {
    check(&dihedral_v(3.0, Trim::LiftAndRoll), &[1, 2], 1e-6);
}
