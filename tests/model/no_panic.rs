//! Hostile input gives a result or an error, never a panic: bounded
//! property tests (proptest, a fixed number of cases, so that CI stays
//! short; the fuzz targets in `fuzz/` run the same entry points for
//! longer). Here the model's entry points: the scene parser and the solve
//! of what it accepts (the node's are in `ros/tests/integration/no_panic.rs`).

use crate::common::hostile::{cases, number_in};
use formation_drag::scene::Scene;
use formation_drag::solve::solve;
use proptest::prelude::*;

/// A scene of one to three surfaces, with now and then a special number
/// in its keys.
fn scene_text() -> impl Strategy<Value = String> {
    let surface = (
        number_in(0.5..30.0),
        number_in(0.1..3.0),
        1usize..24,
        number_in(-10.0..10.0),
        number_in(-30.0..30.0),
        number_in(-30.0..30.0),
        number_in(-30.0..30.0),
        number_in(-3.0..3.0),
    );
    (
        prop::collection::vec(surface, 1..4),
        prop::option::of(number_in(0.0..20.0)),
        prop_oneof![
            Just("chord".to_string()),
            Just("freestream".to_string()),
            (prop::option::of(number_in(0.0..120.0)), number_in(0.0..0.6)).prop_map(|(d, c)| {
                let d = d.map(|d| format!("distance: {d:?}, ")).unwrap_or_default();
                format!("rollup\nrollup: {{{d}core: {c:?}}}")
                    .replace("NaN", ".nan")
                    .replace("inf", ".inf")
            }),
        ],
    )
        .prop_map(|(surfaces, ground, wake)| {
            let mut y = format!("wake: {wake}\n");
            if let Some(h) = ground {
                y += &format!("ground_height: {h:?}\n");
            }
            y += "surfaces:\n";
            for (k, (span, chord, panels, alpha, dihedral, x, yy, z)) in surfaces.into_iter().enumerate() {
                y += &format!(
                    "  - {{id: s{k}, span: {span:?}, root_chord: {chord:?}, panels: {panels}, alpha_deg: {alpha:?}, \
                     dihedral_deg: {dihedral:?}, position: [{x:?}, {yy:?}, {z:?}]}}\n"
                );
            }
            y.replace("NaN", ".nan").replace("inf", ".inf")
        })
}

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn any_scene_text_parses_or_is_refused(text in "\\PC{0,300}") {
        let _ = Scene::from_yaml(&text);
    }

    #[test]
    fn any_scene_the_parser_accepts_solves_or_is_refused(text in scene_text()) {
        if let Ok(scene) = Scene::from_yaml(&text) {
            // Overlapping surfaces are a singular system, a refusal too.
            if let Ok(s) = solve(&scene) {
                for a in &s.aircraft {
                    prop_assert!(a.cl.is_finite(), "{text}\n{a:?}");
                }
            }
        }
    }
}
