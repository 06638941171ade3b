//! Hostile input gives a result or an error, never a panic: bounded
//! property tests (proptest, a fixed number of cases, so that CI stays
//! short; the fuzz targets in `fuzz/` run the same entry points for
//! longer). Every entry point a user's bytes reach is covered: the scene
//! parser and the solve of what it accepts, the parameter parser (files
//! and `-p`), CDR decoding of every input type, the bag's metadata, and
//! the node's cycle on poses anywhere.

use formation_drag::bag::cdr::decode;
use formation_drag::node::config::NodeConfig;
use formation_drag::node::cycle::{Optimiser, run};
use formation_drag::node::inputs::{InputMsg, Inputs};
use formation_drag::node::msgs::{Header, Odometry, PoseStamped, Quaternion, Range, Time};
use formation_drag::node::params::Parameters;
use formation_drag::scene::Scene;
use formation_drag::solve::solve;
use proptest::prelude::*;

fn cases(n: u32) -> ProptestConfig {
    ProptestConfig {
        cases: n,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Numbers a hostile scene or pose would carry: zero, the extremes and the
/// non-finite.
fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(1e-300),
        Just(-1e300),
        Just(f64::MAX),
        Just(f64::NAN),
        Just(f64::INFINITY),
    ]
}

/// An ordinary number of `range` nine times in ten, else a special one.
fn number_in(range: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![9 => range, 1 => special()]
}

fn number() -> impl Strategy<Value = f64> {
    number_in(-50.0..50.0)
}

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
        prop_oneof![Just("chord"), Just("freestream")],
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

    #[test]
    fn any_parameters_file_or_override_loads_or_is_refused(text in "\\PC{0,300}", arg in "\\PC{0,80}") {
        let mut p = Parameters::default();
        let _ = p.load_file("f.yaml", &text, "/formation_drag_node").and_then(|_| p.config());
        let mut p = Parameters::default();
        let _ = p.apply_override(&arg).and_then(|_| p.config());
        let mut p = Parameters::default();
        let _ = p.apply_override(&format!("model.panels:={arg}"));
    }

    #[test]
    fn any_bytes_decode_or_are_refused(body in prop::collection::vec(any::<u8>(), 0..400), le in any::<bool>()) {
        let mut data = vec![0, u8::from(le), 0, 0];
        data.extend(body);
        let _ = decode::<PoseStamped>(&data);
        let _ = decode::<Odometry>(&data);
        let _ = decode::<Range>(&data);
        let _ = decode::<formation_drag::node::msgs::Clock>(&data);
    }

    #[test]
    fn any_bag_metadata_reads_or_is_refused(text in "\\PC{0,400}") {
        let dir = std::env::temp_dir().join(format!("fd_prop_bag_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("metadata.yaml"), &text).unwrap();
        let _ = formation_drag::bag::BagReader::open(&dir).map(|b| b.count());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

proptest! {
    #![proptest_config(cases(24))]

    /// Poses anywhere (the extremes, the non-finite, stamps at random) and
    /// any height: every wing gets a status, and the cycle returns.
    #[test]
    fn the_cycle_takes_poses_anywhere(
        poses in prop::collection::vec((number(), number(), number(), -5i32..200), 3),
        height in number(),
    ) {
        let mut c = NodeConfig {
            aircraft_ids: ["lead", "left1", "right1"].map(String::from).to_vec(),
            ..NodeConfig::default()
        };
        c.model.panels = 8;
        let now = Time { sec: 100, nanosec: 0 };
        let mut inputs = Inputs::new(&c);
        for (k, (x, y, z, sec)) in poses.into_iter().enumerate() {
            let stamp = Time { sec, nanosec: 0 };
            let p = PoseStamped::new("world", stamp, [x, y, z], Quaternion::from_yaw(0.0));
            inputs.apply(k, &InputMsg::Pose(p), now, &c);
        }
        let range = Range {
            header: Header { stamp: now, frame_id: "lead/altimeter".into() },
            max_range: 100.0,
            range: height as f32,
            ..Range::default()
        };
        inputs.apply(0, &InputMsg::Range(range), now, &c);
        let settings = c.advice.settings().unwrap();
        let out = run(&c, &settings, &inputs, now, None, Optimiser::Inline { iterations: 3 });
        prop_assert_eq!(out.advice.wings.len(), 3);
    }
}
