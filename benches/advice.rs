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
//! - one gradient of the four trailers' offsets: the adjoint the advice
//!   uses, and the direct method with either trim;
//! - the advice cold (from the V), at the optimum with no warm state, and
//!   warm-started from the previous cycle after the formation drifted by
//!   one cycle of `formation-drag sim` (20 Hz: 0.02 chord along track and
//!   span, 0.01 vertically, above its 0.05 m noise scaled to chords);
//!   and the previous method (geometric trim) cold, in the same run;
//! - a replay cycle: the ratios where the aircraft are and the inline
//!   optimiser's budget (`iterations_per_cycle` 2 SQP iterations, the
//!   node's default), warm-started from the cycles before it, both while
//!   the optimiser is still on its way from the V (three such cycles
//!   behind it, the formation drifting as above) and once it has settled;
//!   and the live node's step of the same budget beside the cycles, which
//!   starts from the formation the cycle placed for its ratios.
//!
//! Each case is timed in turn with one evaluation, pair by pair, and the
//! median of the pairs' ratios is the figure: it holds when the machine's
//! speed drifts during the run.
//!
//! Run: `cargo bench --bench advice` (`-- --runs N` for more samples).

use std::time::{Duration, Instant};

use formation_drag::advice::{AdviceSettings, ValidSettings, advise, advise_from, advise_placed, ratios_from};
use formation_drag::internals::{objective_gradient, sensitivities};
use formation_drag::scene::Scene;
use formation_drag::solve::{TrimRotation, targets, trimmed};

fn scene() -> Scene {
    Scene::from_yaml(include_str!("advice_case.yaml")).unwrap()
}

/// The wall time of one call of `f`.
fn time<T>(f: &mut impl FnMut() -> T) -> f64 {
    let t = Instant::now();
    std::hint::black_box(f());
    t.elapsed().as_secs_f64()
}

/// One case timed in turn with the unit, `runs` pairs after one not
/// counted: the median time of the case and the median of the pairs'
/// ratios case/unit, which holds when the machine's speed drifts.
fn timed<T, U>(runs: usize, unit: &mut impl FnMut() -> U, mut case: impl FnMut() -> T) -> (Duration, f64) {
    time(unit);
    time(&mut case);
    let mut pairs: Vec<(f64, f64)> = (0..runs).map(|_| (time(unit), time(&mut case))).collect();
    median_of(&mut pairs)
}

/// The median case time of `(unit, case)` pairs, and their median ratio.
fn median_of(pairs: &mut [(f64, f64)]) -> (Duration, f64) {
    let runs = pairs.len();
    let mut times: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    times.sort_by(f64::total_cmp);
    pairs.sort_by(|a, b| (a.1 / a.0).total_cmp(&(b.1 / b.0)));
    let (u, c) = pairs[runs / 2];
    (Duration::from_secs_f64(times[runs / 2]), c / u)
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
    // On rayon's pool, as the node's workers and the command run the model:
    // called from outside it, every parallel loop would sleep on a latch.
    rayon::scope(|_| bench());
}

fn bench() {
    // `cargo bench` passes `--bench`; `cargo test --all-targets` runs this
    // too, once each, as a check that it works.
    let benching = std::env::args().any(|a| a == "--bench");
    let runs = std::env::args()
        .skip_while(|a| a != "--runs")
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or(if benching { 15 } else { 1 });
    let cold = scene();
    let settings = ValidSettings::default();
    let lead_chord = cold.surfaces[0].root_chord;
    let cored = |rotation| Scene {
        core_radius: settings.core_radius * lead_chord,
        trim_rotation: rotation,
        ..cold.clone()
    };
    let mut rows: Vec<(&str, Duration, f64)> = Vec::new();

    // The unit: one evaluation of the geometric trim's lattices.
    let geometric = cored(TrimRotation::Geometry);
    let (f, mut t) = trimmed(&geometric).unwrap();
    let tg = targets(&geometric, &f);
    let delta = t.delta.clone();
    let mut unit = || f.evaluate(&delta).unwrap();
    let mut alone: Vec<(f64, f64)> = (0..=runs).map(|_| (1.0, time(&mut unit))).collect();
    rows.push((
        "one evaluation (assembly, solve, loads)",
        median_of(&mut alone[1..]).0,
        1.0,
    ));

    // The trim that turns the normals: a new placement builds its frame.
    let normals = cored(TrimRotation::Normals);
    let (fnorm, mut tn) = trimmed(&normals).unwrap();
    let positions: Vec<[f64; 3]> = fnorm.specs.iter().map(|s| s.position).collect();
    let mut nudge = 0.0;
    let (d, r) = timed(runs, &mut unit, || {
        // A placement 1e-12 chord away: a new frame every time.
        nudge += 1e-12;
        let moved: Vec<[f64; 3]> = positions.iter().map(|p| [p[0], p[1] + nudge, p[2]]).collect();
        fnorm.with_positions(&moved).evaluate(&tn.delta).unwrap()
    });
    rows.push(("evaluation at a new placement, normals trim (frame + solve)", d, r));
    let (d, r) = timed(runs, &mut unit, || {
        fnorm.evaluate_from(&tn.delta, Some(&tn.eval.gamma)).unwrap()
    });
    rows.push(("re-evaluation at new trim angles on the frame", d, r));
    println!(
        "trims from zero: geometric {} evaluations, normals {} (one builds the frame)",
        t.iterations, tn.iterations
    );

    // Gradients of the four trailers' offsets, of the formation's drag
    // (equal weights); the advice's step, 1e-5 spans.
    let movers = [1, 2, 3, 4];
    let weights = [1.0; 5];
    let (d, r) = timed(runs, &mut unit, || {
        objective_gradient(&fnorm, &mut tn, &tg, &movers, &weights, 1e-4).unwrap()
    });
    rows.push(("one gradient, normals trim, adjoint (what the advice uses)", d, r));
    let (d, r) = timed(runs, &mut unit, || {
        sensitivities(&fnorm, &mut tn, &tg, &movers, 1e-4).unwrap()
    });
    rows.push(("one gradient, normals trim, direct (every drag and roll)", d, r));
    let (d, r) = timed(runs, &mut unit, || {
        sensitivities(&f, &mut t, &tg, &movers, 1e-4).unwrap()
    });
    rows.push(("one gradient, geometric trim, direct (rotations differenced)", d, r));

    // The advice.
    let (first, state) = advise_from(&cold, &settings, None).unwrap();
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
    let (d, r) = timed(runs.min(7), &mut unit, || {
        advise(&cold, &ValidSettings::default()).unwrap()
    });
    rows.push(("advice, cold (from the V)", d, r));
    let mut at_optimum = cold.clone();
    for (k, tr) in first.trailers.iter().enumerate() {
        at_optimum.surfaces[k + 1].position[1] = tr.recommended[0];
        at_optimum.surfaces[k + 1].position[2] = tr.recommended[1];
    }
    let (d, r) = timed(runs, &mut unit, || {
        advise(&at_optimum, &ValidSettings::default()).unwrap()
    });
    rows.push(("advice at the optimum, no warm state", d, r));
    let next = drifted(&at_optimum, [0.02, 0.02, 0.01]);
    let (again, _) = advise_from(&next, &settings, Some(&state)).unwrap();
    println!(
        "warm after a drift: {} trimmed solves, statuses {:?}",
        again.evaluations,
        again.trailers.iter().map(|t| t.status).collect::<Vec<_>>()
    );
    let (d, r) = timed(runs, &mut unit, || advise_from(&next, &settings, Some(&state)).unwrap());
    rows.push(("advice warm-started after one cycle's drift", d, r));
    let (d, r) = timed(runs, &mut unit, || {
        advise_from(&at_optimum, &settings, Some(&state)).unwrap()
    });
    rows.push(("advice warm-started, the formation where it was advised", d, r));
    // Replay cycles: the node's inline budget of 2 SQP iterations a cycle.
    let inline = settings.step(2);
    let (mut on_way, mut here) = (advise_from(&cold, &inline, None).unwrap().1, cold.clone());
    for _ in 0..3 {
        here = drifted(&here, [0.02, 0.02, 0.01]);
        on_way = advise_from(&here, &inline, Some(&on_way)).unwrap().1;
    }
    let here = drifted(&here, [0.02, 0.02, 0.01]);
    let (d, r) = timed(runs, &mut unit, || advise_from(&here, &inline, Some(&on_way)).unwrap());
    rows.push(("a replay cycle (2 SQP iterations), the optimiser on its way", d, r));
    let (d, r) = timed(runs, &mut unit, || advise_from(&next, &inline, Some(&state)).unwrap());
    rows.push((
        "a replay cycle (2 SQP iterations), settled, after one cycle's drift",
        d,
        r,
    ));
    // The live node's optimiser beside the cycles: the same step, from the
    // formation the cycle placed and trimmed for its ratios.
    let (placed, _) = ratios_from(&next, &settings, Some(&state)).unwrap();
    let (d, r) = timed(runs, &mut unit, || {
        advise_placed(&placed, &inline, Some(&state)).unwrap()
    });
    rows.push((
        "the optimiser's step beside the cycles (2 SQP iterations), settled, from the cycle's placement",
        d,
        r,
    ));
    // The previous method in the same run: the geometric trim, its
    // rotations differenced, the direct method.
    let previous = AdviceSettings {
        trim_rotation: TrimRotation::Geometry,
        ..AdviceSettings::default()
    }
    .validated()
    .unwrap();
    let (d, r) = timed(runs.min(5), &mut unit, || advise(&cold, &previous).unwrap());
    rows.push(("advice, cold, geometric trim (the previous method)", d, r));

    println!("\n| case | median | evaluations (median of paired ratios) |\n| --- | --- | --- |");
    for (name, d, r) in &rows {
        println!("| {name} | {:.2} ms | {r:.2} |", d.as_secs_f64() * 1e3);
    }
}
