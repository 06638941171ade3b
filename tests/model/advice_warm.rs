//! The warm start of the advice (`advise_from`): the next cycle's advice
//! from the previous one's state is the cold advice of the same scene, to
//! the optimiser's tolerance; it is deterministic; a state that does not
//! fit the scene is ignored; and the advice from a formation a cycle has
//! already placed (`advise_placed`) is the advice from its scene.

use crate::common::*;
use formation_drag::advice::{Advice, AdviceSettings, ValidSettings, advise, advise_from, advise_placed, ratios_from};
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::{Scene, Trim};

/// A leader and two trailers of `panels` cosine strips in ground effect.
fn v(panels: usize) -> Scene {
    let mut surfaces = vec![wing("lead", 10.0, 1.0, panels, Spacing::Cosine, 5.0)];
    for (id, p) in [("left", [11.0, -8.0, 0.0]), ("right", [11.0, 8.0, 0.0])] {
        let mut w = wing(id, 10.0, 1.0, panels, Spacing::Cosine, 5.0);
        w.position = p;
        surfaces.push(w);
    }
    scene(surfaces, Wake::Freestream, Trim::ConstantLift, Some(2.0))
}

/// The scene with the trailers flown to `advice`'s recommendation, moved
/// further by `jitter` in y (a formation that keeps station imperfectly).
fn flown(s: &Scene, advice: &Advice, jitter: f64) -> Scene {
    let mut next = s.clone();
    for (k, t) in advice.trailers.iter().enumerate() {
        next.surfaces[k + 1].position[1] = t.recommended[0] + jitter;
        next.surfaces[k + 1].position[2] = t.recommended[1];
    }
    next
}

fn assert_same_optimum(warm: &Advice, cold: &Advice, settings: &ValidSettings) {
    // Ten times the optimiser's step tolerance (leader spans of 10).
    let tol = 10.0 * settings.tolerance * 10.0;
    for (w, c) in warm.trailers.iter().zip(&cold.trailers) {
        for d in 0..2 {
            assert!(
                (w.recommended[d] - c.recommended[d]).abs() < tol,
                "{}: warm {:?} vs cold {:?}",
                w.id,
                w.recommended,
                c.recommended
            );
        }
        assert!((w.cd_ratio - c.cd_ratio).abs() < 1e-9, "{w:?} {c:?}");
        // A trailer's ratio moves linearly with the offset's tolerance…
        assert!(
            (w.cd_ratio_recommended - c.cd_ratio_recommended).abs() < 1e-5,
            "{w:?} {c:?}"
        );
        assert_eq!(w.status, c.status);
    }
    // …the formation's, which is minimised, only quadratically.
    let (tw, tc) = (warm.total_cd_ratio_recommended, cold.total_cd_ratio_recommended);
    assert!((tw - tc).abs() < 1e-8, "total {tw} vs {tc}");
}

/// From the previous cycle's state, at its recommendation or near it, the
/// advice is the cold advice, in no more of the optimiser's trimmed solves (what
/// it saves is the trim now, started from the previous one).
#[test]
fn warm_advice_is_the_cold_advice() {
    let s = v(30);
    let settings = ValidSettings::default();
    let (first, state) = advise_from(&s, &settings, None).unwrap();
    assert!(
        first.total_cd_ratio_recommended < first.total_cd_ratio - 0.01,
        "{first:?}"
    );
    for jitter in [0.0, 0.05] {
        let next = flown(&s, &first, jitter);
        let cold = advise(&next, &settings).unwrap();
        let (warm, _) = advise_from(&next, &settings, Some(&state)).unwrap();
        println!(
            "jitter {jitter}: {} trimmed solves cold, {} warm",
            cold.evaluations, warm.evaluations
        );
        assert_same_optimum(&warm, &cold, &settings);
        assert!(warm.evaluations <= cold.evaluations, "{warm:?} {cold:?}");
    }
}

/// The same scene, settings and warm state give the same advice and the
/// same next state, to the bit.
#[test]
fn warm_advice_is_deterministic() {
    let s = v(20);
    let settings = ValidSettings::default();
    let (first, state) = advise_from(&s, &settings, None).unwrap();
    let next = flown(&s, &first, 0.03);
    let a = advise_from(&next, &settings, Some(&state)).unwrap();
    let b = advise_from(&next, &settings, Some(&state)).unwrap();
    assert_eq!(a, b);
}

/// A state of another formation (other strips) is ignored: the advice is
/// the cold one, to the bit.
#[test]
fn a_warm_start_of_another_formation_is_ignored() {
    let settings = ValidSettings::default();
    let (_, other) = advise_from(&v(20), &settings, None).unwrap();
    let s = v(24);
    let cold = advise(&s, &settings).unwrap();
    let (warm, _) = advise_from(&s, &settings, Some(&other)).unwrap();
    assert_eq!(warm, cold);
}

/// The formation a cycle placed and trimmed for its ratios (`ratios_from`)
/// starts the same advice as its scene, to the bit, the next state
/// included: in the model it was placed in (the optimiser's budget of a
/// cycle, as beside the live node), and placed again in another (a larger
/// core), which the advice of the first model would not have given.
#[test]
fn the_placed_formation_starts_the_advice_of_its_scene() {
    let s = v(20);
    let settings = ValidSettings::default();
    let (first, state) = advise_from(&s, &settings, None).unwrap();
    let next = flown(&s, &first, 0.03);
    let (placed, _) = ratios_from(&next, &settings, Some(&state)).unwrap();
    let step = settings.step(2);
    let from_scene = advise_from(&next, &step, Some(&state)).unwrap();
    assert_eq!(advise_placed(&placed, &step, Some(&state)).unwrap(), from_scene);
    assert_eq!(*placed.solution(), from_scene.0.now);
    let wider = AdviceSettings {
        core_radius: 2.0 * settings.core_radius,
        ..AdviceSettings::default()
    }
    .validated()
    .unwrap();
    let elsewhere = advise_from(&next, &wider, Some(&state)).unwrap();
    assert_eq!(advise_placed(&placed, &wider, Some(&state)).unwrap(), elsewhere);
    assert_ne!(elsewhere.0.now, from_scene.0.now);
}
