//! What a scene may ask is bounded by what it means: its YAML's nesting,
//! its lengths, its wings' room, its sweeps' size. Each of these once
//! reached the parser, the solver or the allocator and failed there
//! (quadratic parsing, "singular system", an abort), without naming the key.

use formation_drag::geometry::SurfaceSpec;
use formation_drag::scene::{MAX_YAML_DEPTH, Scene, check_yaml_depth};
use formation_drag::sweep::{Axis, MAX_POINTS, Param, sweep};

const TWO: &str = "surfaces:\n  - {id: a, span: 10, root_chord: 1, panels: 12}\n  - {id: b, span: 10, root_chord: 1, panels: 12, position: [20, 8, 0]}\n";

/// 100 000 nested sequences (flow and block) are refused before the
/// parser sees them, naming the line; a real scene's nesting passes.
#[test]
fn deep_nesting_is_refused_before_parsing() {
    let flow = format!("surfaces: {}{}", "[".repeat(100_000), "]".repeat(100_000));
    let e = Scene::from_yaml(&flow).unwrap_err().to_string();
    assert!(e.contains("line 1") && e.contains("nested deeper than the 64"), "{e}");
    let block = format!("surfaces:\n{}x\n", "- ".repeat(100_000));
    let e = Scene::from_yaml(&block).unwrap_err().to_string();
    assert!(e.contains("line 2") && e.contains("nested deeper"), "{e}");
    let stairs: String = (0..200).map(|k| format!("{}a{k}:\n", " ".repeat(k))).collect();
    assert!(
        check_yaml_depth(&stairs)
            .unwrap_err()
            .contains(&format!("line {}", MAX_YAML_DEPTH + 2))
    );
    // Brackets inside quotes and comments are text.
    let quoted = format!(
        "a: '{}' # {}\nb: \"{}\"\n",
        "[".repeat(100),
        "{".repeat(100),
        "[".repeat(100)
    );
    assert_eq!(check_yaml_depth(&quoted), Ok(()));
    assert!(Scene::from_yaml(TWO).is_ok());
}

/// Lengths outside a physical range are refused naming the key: a span
/// or a section length of 1e308 once reached the solver as "singular
/// system".
#[test]
fn lengths_beyond_a_physical_range_name_the_key() {
    for (edit, key) in [
        (
            "span: 10, root_chord: 1, panels: 12}",
            "span: 1e308, root_chord: 1, panels: 12}",
        ),
        (
            "span: 10, root_chord: 1, panels: 12}",
            "span: 10, root_chord: 1e-9, panels: 12}",
        ),
        (
            "span: 10, root_chord: 1, panels: 12}",
            "span: 10, root_chord: 1, panels: 12, sections: [{length: 1e308, panels: 4}]}",
        ),
        ("position: [20, 8, 0]", "position: [1e20, 8, 0]"),
    ] {
        let yaml = TWO.replacen(edit, key, 1);
        let e = Scene::from_yaml(&yaml).unwrap_err().to_string();
        let name = key.split(':').next().unwrap_or_default();
        let expected = if key.contains("sections") {
            "sections[0].length"
        } else if key.contains("1e-9") {
            "root_chord"
        } else {
            name
        };
        assert!(
            e.contains(expected) && (e.contains("from") || e.contains("within")),
            "{key}: {e}"
        );
    }
    let e = Scene::from_yaml(&format!("ground_height: 1e308\n{TWO}"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("ground_height"), "{e}");
}

/// Two wings 1 cm apart and overlapping are refused naming both; stacked
/// a chord apart, or side by side, they are a biplane or a formation.
#[test]
fn overlapping_wings_are_refused() {
    let at = |p: &str| {
        format!(
            "surfaces:\n  - {{id: a, span: 10, root_chord: 1, panels: 12}}\n  - {{id: b, span: 10, root_chord: 1, panels: 12, position: [{p}]}}\n"
        )
    };
    let e = Scene::from_yaml(&at("0.2, 3, 0.01")).unwrap_err().to_string();
    assert!(
        e.contains("surfaces[1].position") && e.contains("`b` overlaps `a`"),
        "{e}"
    );
    for fine in ["0, 0, 1", "0, 10.5, 0", "1.5, 3, 0"] {
        assert!(Scene::from_yaml(&at(fine)).is_ok(), "{fine}");
    }
    // A fin on its tailplane is no overlap: it has no span in y.
    let tail = "surfaces:\n  - {id: t, span: 4, root_chord: 1, panels: 12}\n  - {id: fin, aircraft: t, span: 4, root_chord: 1, panels: 6, dihedral_deg: 90, symmetric: false}\n";
    assert!(Scene::from_yaml(tail).is_ok());
}

/// A sweep beyond the point limit is refused before anything is
/// allocated (it once aborted the process), with the steps it was asked.
#[test]
fn sweeps_are_limited_in_points() {
    let s = Scene::from_yaml(TWO).unwrap();
    let axes = [
        Axis::new(Param::Dx, 10.0, 30.0, 100_000, &[]),
        Axis::new(Param::Dy, 6.0, 10.0, 100_000, &[]),
    ];
    let e = sweep(&s, &axes, &|| {}).unwrap_err().to_string();
    assert!(
        e.contains("100000 × 100000") && e.contains(&MAX_POINTS.to_string()),
        "{e}"
    );
    let huge = [
        Axis::new(Param::Dx, 10.0, 30.0, usize::MAX, &[]),
        Axis::new(Param::Dy, 6.0, 10.0, 3, &[]),
    ];
    assert!(sweep(&s, &huge, &|| {}).is_err());
    // Within the points, but a table too wide for memory: 1400 aircraft.
    let wide = Scene::from_surfaces(
        (0..1400)
            .map(|k| {
                let mut w = SurfaceSpec::rectangular(&format!("w{k}"), 10.0, 1.0, 12);
                w.position = [0.0, 20.0 * k as f64, 0.0];
                w
            })
            .collect(),
    );
    let axes = [
        Axis::new(Param::Dz, 0.0, 1.0, 1000, &[]),
        Axis::new(Param::Dx, 10.0, 30.0, 100, &[]),
    ];
    let e = sweep(&wide, &axes, &|| {}).unwrap_err().to_string();
    assert!(e.contains("100000 points of 1403 columns") && e.contains("GiB"), "{e}");
}
