//! The advice's benchmark case: five AR 10 wings of 60 cosine strips in a
//! V with ground effect (h = 2 chords), trim plus the optimum of all four
//! trailers' (Δy, Δz), formation objective, the optimiser's cored model.
//!
//! Every figure is printed as a median time and as a multiple of one
//! evaluation of the same case (assembly, solve and loads of the lattices
//! as the geometric trim places them), the ratio that carries from one
//! machine to another:
//!
//! - one evaluation (the unit), and the same at a new placement with the
//!   trim turning the normals (the frame of velocity matrices built, then
//!   solved), and re-solved at new trim angles on that frame;
//! - one gradient of the four trailers' offsets, both trims;
//! - the advice cold (from the V), at the optimum with no warm state, and
//!   warm-started from the previous cycle after the formation drifted by
//!   one cycle of `formation-drag sim` (20 Hz: 0.02 chord along track and
//!   span, 0.01 vertically, above its 0.05 m noise scaled to chords).
//!
//! Run: `cargo bench --bench advice` (`-- --runs N` for more samples).

use std::time::{Duration, Instant};

use formation_drag::advice::{advise, advise_from};
use formation_drag::scene::{Scene, TrimRotation};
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

/// The median wall time of `runs` calls of `f`, after one call not counted.
fn median<T>(runs: usize, mut f: impl FnMut() -> T) -> Duration {
    std::hint::black_box(f());
    let mut times: Vec<Duration> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed()
        })
        .collect();
    times.sort();
    times[runs / 2]
}

/// The scene with every trailer moved by `(dx, dy, dz)`, alternating the
/// sign of `dy` and `dz` from one trailer to the next.
fn drifted(s: &Scene, d: [f64; 3]) -> Scene {
    let mut next = s.clone();
    for (k, w) in next.surfaces.iter_mut().enumerate().skip(1) {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        w.position[0] += d[0];
        w.position[1] += sign * d[1];
        w.position[2] += sign * d[2];
    }
    next
}

fn main() {
    let runs = std::env::args()
        .skip_while(|a| a != "--runs")
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or(15);
    let cold = scene();
    let lead_chord = cold.surfaces[0].root_chord;
    let cored = |rotation| Scene {
        core_radius: cold.advice.core_radius * lead_chord,
        trim_rotation: rotation,
        ..cold.clone()
    };
    let mut rows: Vec<(String, Duration)> = Vec::new();

    // The unit: one evaluation of the geometric trim's lattices.
    let geometric = cored(TrimRotation::Geometry);
    let (f, mut t) = trimmed(&geometric).unwrap();
    let tg = targets(&geometric, &f);
    let unit = median(runs, || f.evaluate(&t.delta).unwrap());
    rows.push(("one evaluation (assembly, solve, loads)".into(), unit));

    // The trim that turns the normals: a new placement builds its frame.
    let normals = cored(TrimRotation::Normals);
    let (fnorm, mut tn) = trimmed(&normals).unwrap();
    let positions: Vec<[f64; 3]> = fnorm.specs.iter().map(|s| s.position).collect();
    let mut nudge = 0.0;
    let placed = median(runs, || {
        // A placement 1e-12 chord away: a new frame every time.
        nudge += 1e-12;
        let moved: Vec<[f64; 3]> = positions.iter().map(|p| [p[0], p[1] + nudge, p[2]]).collect();
        fnorm.with_positions(&moved).evaluate(&tn.delta).unwrap()
    });
    rows.push((
        "evaluation at a new placement, normals trim (frame + solve)".into(),
        placed,
    ));
    let resolve = median(runs, || fnorm.evaluate_from(&tn.delta, Some(&tn.eval.gamma)).unwrap());
    rows.push(("re-evaluation at new trim angles on the frame".into(), resolve));
    println!(
        "trims: geometric {} evaluations, normals {} (of which one builds the frame)",
        t.iterations, tn.iterations
    );

    // Gradients of the four trailers' offsets; the advice's step 1e-5 spans.
    let gradient = median(runs, || {
        sensitivities(&fnorm, &mut tn, &tg, &[1, 2, 3, 4], 1e-4).unwrap()
    });
    rows.push(("one gradient, normals trim (exact trim derivatives)".into(), gradient));
    let gradient_geometric = median(runs, || sensitivities(&f, &mut t, &tg, &[1, 2, 3, 4], 1e-4).unwrap());
    rows.push((
        "one gradient, geometric trim (trim rotations differenced)".into(),
        gradient_geometric,
    ));

    // The advice.
    let (first, state) = advise_from(&cold, &cold.advice, None).unwrap();
    println!(
        "cold: {} trimmed solves; total {:.6} → {:.6}",
        first.evaluations, first.total_cd_ratio, first.total_cd_ratio_recommended
    );
    for tr in &first.trailers {
        println!(
            "  {}: recommended ({:.6}, {:.6}) ratio {:.6} {:?}",
            tr.id, tr.recommended[0], tr.recommended[1], tr.cd_ratio_recommended, tr.status
        );
    }
    let advice_cold = median(runs.min(5), || advise(&cold, &cold.advice).unwrap());
    rows.push(("advice, cold (from the V)".into(), advice_cold));
    let mut at_optimum = cold.clone();
    for (k, tr) in first.trailers.iter().enumerate() {
        at_optimum.surfaces[k + 1].position[1] = tr.recommended[0];
        at_optimum.surfaces[k + 1].position[2] = tr.recommended[1];
    }
    let optimum = median(runs, || advise(&at_optimum, &at_optimum.advice).unwrap());
    rows.push(("advice at the optimum, no warm state".into(), optimum));
    let next = drifted(&at_optimum, [0.02, 0.02, 0.01]);
    let (again, _) = advise_from(&next, &next.advice, Some(&state)).unwrap();
    println!(
        "warm after a drift: {} trimmed solves, statuses {:?}",
        again.evaluations,
        again.trailers.iter().map(|t| t.status).collect::<Vec<_>>()
    );
    let warm = median(runs, || advise_from(&next, &next.advice, Some(&state)).unwrap());
    rows.push(("advice warm-started after one cycle's drift".into(), warm));
    let same = median(runs, || {
        advise_from(&at_optimum, &at_optimum.advice, Some(&state)).unwrap()
    });
    rows.push(("advice warm-started, the formation where it was advised".into(), same));

    println!("\n| case | median | evaluations |\n| --- | --- | --- |");
    for (name, d) in &rows {
        println!(
            "| {name} | {:.2} ms | {:.2} |",
            d.as_secs_f64() * 1e3,
            d.as_secs_f64() / unit.as_secs_f64()
        );
    }
}
