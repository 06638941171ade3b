//! The rolled-up wake (`wake: rollup`) against what it must conserve and
//! the classical solutions it must follow: Stokes's theorem around the
//! rolled-up vortex (it carries the half sheet's trailing circulation),
//! Betz's centroid (π/4 of the semispan for elliptic loading), the descent
//! `Γ₀/(2π b′)` in free air, the pair-and-images path over a ground (Lamb
//! §155: `1/y² + 1/h²` constant), and continuity in a trailer's `Δx`
//! across the roll-up distance.

use crate::common::*;
use formation_drag::geometry::{Planform, Spacing, SurfaceSpec, Wake};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::{Formation, flow};
use formation_drag::vortex::RollupSettings;
use std::f64::consts::PI;

const B: f64 = 10.0;
const AR: f64 = 10.0;

/// An elliptic wing of span 10, AR 10, at 5°, with its root quarter chord
/// at `position`.
fn elliptic(id: &str, position: [f64; 3]) -> SurfaceSpec {
    let mut s = wing(id, B, 4.0 * B / (AR * PI), 60, Spacing::Cosine, 5.0);
    s.planform = Planform::Elliptic;
    s.position = position;
    s
}

fn rolled(surfaces: Vec<SurfaceSpec>, ground: Option<f64>, core: f64) -> Scene {
    Scene {
        rollup: RollupSettings { distance: None, core },
        ..scene(surfaces, Wake::Rollup, Trim::None, ground)
    }
}

/// The solved circulations and the formation of a scene (no trim).
fn evaluated(s: &Scene) -> (Formation, formation_drag::solve::Evaluation) {
    let f = Formation::new(&s.clone().validated().unwrap());
    let e = f.evaluate(&vec![0.0; f.aircraft_count()]).unwrap();
    (f, e)
}

/// The largest |Γ| of the solution: what each rolled-up vortex carries.
fn gamma_max(g: &[f64]) -> f64 {
    g.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The circulation `∮ v · dl` around a circle of radius `r` about `c` in
/// the plane `x = c.x` (counter-clockwise seen from downstream, about `+x`).
fn circulation(e: &formation_drag::solve::Evaluation, c: [f64; 3], r: f64) -> f64 {
    let n = 400;
    let points: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            [c[0], c[1] + r * t.cos(), c[2] + r * t.sin()]
        })
        .collect();
    let v = flow(e, &points);
    (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            let tangent = [-t.sin(), t.cos()];
            r * 2.0 * PI / n as f64 * (v[k].velocity[1] * tangent[0] + v[k].velocity[2] * tangent[1])
        })
        .sum()
}

/// Far behind the wing, a loop around each rolled-up vortex encloses the
/// trailing circulation of its half of the sheet, `∓Γ₀` (the half span's
/// legs carry `Γ_{−1} − Γ₀ = −Γ₀`), and the vortices sit at the centroids
/// of the halves' vorticity: `±(π/4)·b/2` for elliptic loading.
#[test]
fn the_rolled_up_pair_carries_the_sheet_s_circulation_and_centroid() {
    let s = rolled(vec![elliptic("w", [0.0; 3])], None, 0.0);
    let (f, e) = evaluated(&s);
    let g0 = gamma_max(&e.gamma);
    let x = 30.0 * B;
    let v = f.rolled_vortices(0, x).unwrap().unwrap();
    for (side, sign) in [(0, -1.0), (1, 1.0)] {
        let got = circulation(&e, v[side], 0.2 * B);
        println!("side {side}: ∮ = {got:.10}, Γ₀ = {g0:.10}");
        assert!(
            (got - sign * g0).abs() < 1e-6 * g0,
            "side {side}: {got} vs {}",
            sign * g0
        );
    }
    let yc = PI / 4.0 * 0.5 * B;
    println!("centroids {:.5} {:.5}, π/4·b/2 = {yc:.5}", v[0][1], v[1][1]);
    assert!(rel(v[1][1], yc) < 0.01 && rel(-v[0][1], yc) < 0.01, "{v:?}");
    // Betz: the centroid does not move while the sheet rolls up.
    for xs in [0.5 * B, 2.0 * B, 5.0 * B] {
        let w = f.rolled_vortices(0, xs).unwrap().unwrap();
        assert!((w[1][1] - v[1][1]).abs() < 1e-9 * B, "x = {xs}: {w:?}");
    }
}

/// In free air the pair sinks at `w = Γ₀/(2π b′)`, which for elliptic
/// loading is the lifting-line `2 C_L S/(π b) / (2π · π b/4)`.
#[test]
fn in_free_air_the_pair_sinks_at_gamma_over_two_pi_b_prime() {
    let s = rolled(vec![elliptic("w", [0.0; 3])], None, 0.05);
    let (f, e) = evaluated(&s);
    let (a, b) = (
        f.rolled_vortices(0, 20.0 * B).unwrap().unwrap(),
        f.rolled_vortices(0, 40.0 * B).unwrap().unwrap(),
    );
    let slope = -(b[1][2] - a[1][2]) / (20.0 * B);
    let spacing = a[1][1] - a[0][1];
    let g0 = gamma_max(&e.gamma);
    let w = g0 / (2.0 * PI * spacing);
    let cl = 2.0 * e.loads[0].force[2] / f.area(0);
    let lifting_line = 2.0 * cl * f.area(0) / (PI * B) / (2.0 * PI * PI * B / 4.0);
    println!("descent {slope:.6e}, Γ₀/(2πb′) = {w:.6e}, lifting line {lifting_line:.6e}");
    // The path is driven by the design loading (the wing alone with the
    // freestream wake); its own rolled-up legs change Γ₀ by a little.
    assert!(rel(slope, w) < 2e-3, "{slope} vs {w}");
    assert!(rel(slope, lifting_line) < 0.02, "{slope} vs {lifting_line}");
    assert!((b[1][1] - a[1][1]).abs() < 1e-12 * B, "no drift in free air");
}

/// Over a ground the pair follows the classical path of a pair and its
/// images: `1/y² + 1/h²` is constant (to the chords between the points of
/// the path; at the points, to 1e-9: the unit tests), the pair spreads and
/// levels off above `h∞ = (1/y₀² + 1/h₀²)^(−1/2)`.
#[test]
fn over_a_ground_the_pair_follows_the_image_solution() {
    let h = 0.3 * B;
    let s = rolled(vec![elliptic("w", [0.0; 3])], Some(h), 0.05);
    let f = Formation::new(&s.clone().validated().unwrap());
    let zg = -h;
    let invariant = |p: [f64; 3]| 1.0 / (p[1] * p[1]) + 1.0 / ((p[2] - zg) * (p[2] - zg));
    let start = f.rolled_vortices(0, 8.0 * B).unwrap().unwrap()[1];
    let c0 = invariant(start);
    let mut last = start;
    for k in 0..=40 {
        let p = f.rolled_vortices(0, (8.0 + k as f64) * B).unwrap().unwrap()[1];
        // Between the points of the path the lines are its chords.
        assert!((invariant(p) / c0 - 1.0).abs() < 5e-4, "x = {}: {p:?}", p[0]);
        assert!(
            p[1] >= last[1] - 1e-12 && p[2] <= last[2] + 1e-12,
            "spreads and sinks: {p:?}"
        );
        assert!(p[2] - zg > c0.powf(-0.5), "stays above h∞: {p:?}");
        last = p;
    }
    println!("from {start:?} to {last:?}");
    assert!(last[1] > 1.3 * start[1], "the pair spreads: {start:?} → {last:?}");
}

/// Nothing jumps as a trailer crosses the roll-up distance: the change of
/// its drag, and of its optimum height, across the merge points shrinks in
/// proportion to the step (a jump would not shrink).
#[test]
fn nothing_jumps_as_a_trailer_crosses_the_roll_up_distance() {
    let lead = elliptic("lead", [0.0; 3]);
    let mut s = rolled(vec![lead.clone()], None, 0.05);
    s.rollup.distance = Some(3.0);
    s.core_radius = 0.05 * B;
    let f = Formation::new(&s.clone().validated().unwrap());
    // The leader's merge points: 3 spans behind its trailing edge, 0.75
    // root chord behind its root quarter chord.
    let x_merge = 0.75 * lead.root_chord + 3.0 * B;
    let trailer = |x: f64, y: f64, z: f64| {
        let mut t = elliptic("t", [x, y, z]);
        t.aircraft = Some("t".into());
        t
    };
    let drag = |x: f64| {
        let v = f.rolled_vortices(0, x).unwrap().unwrap()[1];
        let sc = Scene {
            surfaces: vec![lead.clone(), trailer(x, v[1] + PI / 4.0 * 0.5 * B, v[2])],
            ..s.clone()
        };
        evaluated(&sc).1.loads[1].force[0]
    };
    let across = |g: &dyn Fn(f64) -> f64, h: f64| (g(x_merge + h) - g(x_merge - h)).abs();
    let (wide, narrow) = (across(&drag, 1e-2 * B), across(&drag, 1e-4 * B));
    println!("drag across the merge points: {wide:e} over ±0.01 span, {narrow:e} over ±1e-4");
    assert!(narrow < 0.05 * wide, "a jump: {narrow:e} against {wide:e}");
    use formation_drag::advice::advise;
    use formation_drag::advice::{AdviceSettings, Objective};
    let settings = AdviceSettings {
        objective: Objective::Own,
        core_radius: 0.05 * B / lead.root_chord,
        tolerance: 1e-9,
        ..Default::default()
    }
    .validated()
    .unwrap();
    let optimum = |x: f64| {
        let sc = Scene {
            trim: Trim::ConstantLift,
            surfaces: vec![lead.clone(), trailer(x, 0.8 * B, -0.05 * B)],
            ..s.clone()
        };
        advise(&sc, &settings).unwrap().trailers[0].recommended[1]
    };
    let (wide, narrow) = (across(&optimum, 0.2 * B), across(&optimum, 2e-3 * B));
    println!("optimum Δz across the merge points: {wide:e} over ±0.2 span, {narrow:e} over ±0.002");
    assert!(narrow < 0.05 * wide, "a jump: {narrow:e} against {wide:e}");
}

/// The F-16-like pair against AFIT's flight test: the rolled-up optimum's
/// tip overlap lies inside the measured band (7.9–19.9 %), near the
/// vortex-lattice study's 13.5 %, and at 2 and 3 spans its depth inside the
/// measured 3.2–7.3 % of the span; the freestream sheet's optimum never
/// descends, so it stays above the band.
#[test]
fn the_f16_pair_s_rolled_up_optimum_lies_in_the_flight_test_region() {
    use formation_drag::paper::wakes::*;
    let rows = f16_optima().unwrap();
    let inside = |x: f64, [lo, hi]: [f64; 2]| (lo..=hi).contains(&x);
    for r in &rows {
        println!("{:?} Δx {}: overlap {:.4}, below {:.4}", r.wake, r.dx, r.overlap, -r.dz);
        match r.wake {
            Wake::Rollup => {
                assert!(inside(r.overlap, FLIGHT_TEST_OVERLAP), "{r:?}");
                assert!((r.overlap - HASC95_OVERLAP).abs() < 0.02, "{r:?}");
                if r.dx <= 3.0 {
                    assert!(inside(-r.dz, FLIGHT_TEST_BELOW), "{r:?}");
                }
            }
            Wake::Freestream => assert!(-r.dz < FLIGHT_TEST_BELOW[0], "{r:?}"),
            Wake::Chord => {}
        }
    }
}

/// As the trailer drops back from 3 to 40 spans its optimum rides the
/// leader's vortex at a constant height above it, and the vortex sinks on
/// elliptic lifting-line theory's line, `Γ₀/(2π b′)` with
/// `Γ₀ = 2 C_L S/(π b)`, `b′ = π b/4`.
#[test]
fn the_optimum_follows_the_descent_theory_predicts() {
    use formation_drag::paper::wakes::descent;
    let rows = descent(&[3.0, 5.0, 10.0, 20.0, 40.0]).unwrap();
    let above = rows[0].dz - rows[0].vortex_dz;
    for r in &rows {
        println!("{r:?}");
        assert!(
            (r.vortex_dz - r.theory_dz).abs() < 0.005 + 0.01 * r.theory_dz.abs(),
            "{r:?}"
        );
        assert!((r.dz - r.vortex_dz - above).abs() < 2e-3, "{r:?}");
    }
    assert!(rows[4].dz < -0.6, "it descends: {:?}", rows[4]);
}
