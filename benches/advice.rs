//! The advice's benchmark case: five AR 10 wings of 60 cosine strips in a
//! V with ground effect (h = 2 chords), trim plus the optimum of all four
//! trailers' (Δy, Δz), formation objective. Cold: from the V's start;
//! warm: from the converged answer (the next cycle of a formation that
//! flew the advice), without and with the previous cycle's warm start
//! (`advise_from`). And the two parts of an optimiser's iteration: one
//! evaluation (assembly, solve, loads) at the trimmed state, and one
//! gradient (the sensitivities to the four trailers' translations), both
//! of the cored model the optimiser flies.
//!
//! Run: `cargo bench --bench advice`.

use criterion::{Criterion, criterion_group, criterion_main};
use formation_drag::advice::{advise, advise_from};
use formation_drag::scene::Scene;
use formation_drag::solve::sensitivity::sensitivities;
use formation_drag::solve::{targets, trimmed};

fn scene() -> Scene {
    let mut yaml = String::from("wake: freestream\nground_height: 2\nsurfaces:\n");
    for (id, x, y) in [("a", 0, 0), ("b", 11, -8), ("c", 11, 8), ("d", 22, -16), ("e", 22, 16)] {
        yaml +=
            &format!("  - {{id: {id}, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [{x}, {y}, 0]}}\n");
    }
    Scene::from_yaml(&yaml).unwrap()
}

fn benches(c: &mut Criterion) {
    let cold = scene();
    // The model the optimiser flies: the vortex core of the advice settings.
    let cored = Scene {
        core_radius: cold.advice.core_radius * cold.surfaces[0].root_chord,
        ..cold.clone()
    };
    let (f, mut t) = trimmed(&cored).unwrap();
    let tg = targets(&cored, &f);
    c.bench_function("evaluation 5x60 ground", |b| b.iter(|| f.evaluate(&t.delta).unwrap()));
    // The advice's step: 1e-5 spans.
    c.bench_function("gradient 5x60 ground", |b| {
        b.iter(|| sensitivities(&f, &mut t, &tg, &[1, 2, 3, 4], 1e-4).unwrap())
    });
    let (first, state) = advise_from(&cold, &cold.advice, None).unwrap();
    let mut warm = cold.clone();
    for (k, t) in first.trailers.iter().enumerate() {
        warm.surfaces[k + 1].position[1] = t.recommended[0];
        warm.surfaces[k + 1].position[2] = t.recommended[1];
    }
    println!(
        "cold: {} trimmed solves; total {:.4} → {:.4}",
        first.evaluations, first.total_cd_ratio, first.total_cd_ratio_recommended
    );
    c.bench_function("advice 5x60 ground cold", |b| {
        b.iter(|| advise(&cold, &cold.advice).unwrap())
    });
    let again = advise_from(&warm, &warm.advice, Some(&state)).unwrap().0;
    println!(
        "warm: {} trimmed solves without the warm start, {} with it",
        advise(&warm, &warm.advice).unwrap().evaluations,
        again.evaluations
    );
    c.bench_function("advice 5x60 ground warm", |b| {
        b.iter(|| advise(&warm, &warm.advice).unwrap())
    });
    c.bench_function("advice 5x60 ground warm-started", |b| {
        b.iter(|| advise_from(&warm, &warm.advice, Some(&state)).unwrap())
    });
}

criterion_group! {
    name = advice;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(10));
    targets = benches
}
criterion_main!(advice);
