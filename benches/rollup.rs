//! What the rolled-up wake costs against the freestream sheet: a trail of
//! three AR 10 wings (40 cosine strips, α = 5°) 5 and 10 spans apart,
//! beyond their roll-up distance (3 spans), moved between evaluations as
//! the advice moves them (self blocks reused, Gauss–Seidel warm-started),
//! in free air and one span above a ground.
//!
//! Run: `cargo bench --bench rollup`.

use criterion::{Criterion, criterion_group, criterion_main};
use formation_drag::geometry::{Spacing, SurfaceSpec, Wake};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::Formation;

fn wing(id: &str, x: f64, y: f64, z: f64) -> SurfaceSpec {
    let mut s = SurfaceSpec::rectangular(id, 10.0, 1.0, 40);
    s.spacing = Spacing::Cosine;
    s.alpha_deg = 5.0;
    s.position = [x, y, z];
    s
}

fn trail(wake: Wake, ground_height: Option<f64>) -> Scene {
    let mut s = Scene::from_surfaces(vec![
        wing("a", 0.0, 0.0, 0.0),
        wing("b", 50.0, 8.6, -0.3),
        wing("c", 100.0, 17.2, -0.6),
    ]);
    s.wake = wake;
    s.rollup.distance = Some(3.0);
    s.core_radius = 0.5;
    s.ground_height = ground_height;
    s.trim = Trim::None;
    s
}

fn benches(c: &mut Criterion) {
    for ground in [None, Some(10.0)] {
        for wake in [Wake::Freestream, Wake::Rollup] {
            let f = Formation::new(&trail(wake, ground).validated().unwrap());
            let previous = f.evaluate(&[0.0; 3]).unwrap().gamma;
            let mut k = 0u32;
            let at = if ground.is_some() { "ground" } else { "free air" };
            c.bench_function(&format!("3x40 trail {at} moved {wake:?}"), |b| {
                b.iter(|| {
                    k += 1;
                    let jitter = 0.01 * (k % 7) as f64;
                    let moved: Vec<[f64; 3]> = (f.specs.iter())
                        .map(|s| [s.position[0], s.position[1] - jitter, s.position[2] + jitter])
                        .collect();
                    f.with_positions(&moved)
                        .evaluate_from(&[0.0; 3], Some(&previous))
                        .unwrap()
                        .loads
                })
            });
        }
    }
}

criterion_group! {
    name = rollup;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = benches
}
criterion_main!(rollup);
