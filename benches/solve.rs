//! Cold and warm solves of the benchmark cases:
//! - one AR 10 wing, 120 cosine strips, α = 5°: assemble, factor, forces;
//! - five such wings in a V with ground images (h = 2 chords);
//! - the same five wings after they move by up to 0.06 chord, self blocks
//!   reused and Gauss–Seidel warm-started from the previous circulations.
//!
//! Run: `cargo bench --bench solve`.

use criterion::{Criterion, criterion_group, criterion_main};
use formation_drag::geometry::{Spacing, SurfaceSpec, Wake};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::Formation;

fn wing(id: &str, x: f64, y: f64) -> SurfaceSpec {
    let mut s = SurfaceSpec::rectangular(id, 10.0, 1.0, 120);
    s.spacing = Spacing::Cosine;
    s.alpha_deg = 5.0;
    s.position = [x, y, 0.0];
    s
}

fn scene(surfaces: Vec<SurfaceSpec>, wake: Wake, ground_height: Option<f64>) -> Scene {
    Scene {
        rollup: Default::default(),
        wake,
        core_radius: 0.0,
        core_model: Default::default(),
        ground_height,
        trim: Trim::None,
        trim_rotation: Default::default(),
        near_field: Default::default(),
        leader: None,
        surfaces,
    }
}

/// The V of the benchmark: rows 11 chords apart, trailers 8 spans... 8 chords out.
fn five(wake: Wake) -> Scene {
    let v = [(0.0, 0.0), (11.0, -8.0), (11.0, 8.0), (22.0, -16.0), (22.0, 16.0)];
    let names = ["a", "b", "c", "d", "e"];
    scene(
        names.iter().zip(v).map(|(n, (x, y))| wing(n, x, y)).collect(),
        wake,
        Some(2.0),
    )
}

/// AVL's timing case (`tests/avl/avl_reference.py`, `v_surfs(100)`): five
/// wings of 100 uniform strips, quarter chords 10 and 20 behind at ±8 and
/// ±16, no ground, α = 5°, chord wake.
fn avl_v() -> Scene {
    let v = [(0.0, 0.0), (10.0, -8.0), (10.0, 8.0), (20.0, -16.0), (20.0, 16.0)];
    let surfaces = ["a", "b", "c", "d", "e"]
        .iter()
        .zip(v)
        .map(|(n, (x, y))| {
            let mut w = wing(n, x, y);
            w.panels = 100;
            w.spacing = Spacing::Uniform;
            w
        })
        .collect();
    scene(surfaces, Wake::Chord, None)
}

fn benches(c: &mut Criterion) {
    let avl = avl_v().validated().unwrap();
    c.bench_function("5x100 AVL case cold", |b| {
        b.iter(|| Formation::new(&avl).evaluate(&[0.0; 5]).unwrap().loads)
    });
    for wake in [Wake::Chord, Wake::Freestream] {
        let one = scene(vec![wing("w", 0.0, 0.0)], wake, None).validated().unwrap();
        c.bench_function(&format!("1x120 cold {wake:?}"), |b| {
            b.iter(|| Formation::new(&one).evaluate(&[0.0]).unwrap().loads)
        });
        let v = five(wake).validated().unwrap();
        c.bench_function(&format!("5x120 ground cold {wake:?}"), |b| {
            b.iter(|| Formation::new(&v).evaluate(&[0.0; 5]).unwrap().loads)
        });
        let f = Formation::new(&v);
        let previous = f.evaluate(&[0.0; 5]).unwrap().gamma;
        let mut k = 0u32;
        c.bench_function(&format!("5x120 ground moved {wake:?}"), |b| {
            b.iter(|| {
                k += 1;
                let jitter = 0.01 * (k % 7) as f64;
                let moved: Vec<[f64; 3]> = f
                    .specs
                    .iter()
                    .map(|s| [s.position[0] + jitter, s.position[1] - jitter, s.position[2]])
                    .collect();
                f.with_positions(&moved)
                    .evaluate_from(&[0.0; 5], Some(&previous))
                    .unwrap()
                    .loads
            })
        });
    }
}

criterion_group! {
    name = solve;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = benches
}
criterion_main!(solve);
