//! Bad and singular input gives a clear error or a documented finite value,
//! never a panic or NaN.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::{SolveError, solve};

/// Coincident surfaces, once a "singular system" from the solver, are
/// refused before it, naming the surfaces.
#[test]
fn coincident_surfaces_are_refused_as_overlapping() {
    let a = wing("a", 10.0, 1.0, 20, Spacing::Cosine, 5.0);
    let mut b = a.clone();
    b.id = "b".into();
    let e = solve(&scene(vec![a, b], Wake::Freestream, Trim::None, None)).unwrap_err();
    assert!(!matches!(e, SolveError::Linear(_)), "{e}");
    assert!(e.to_string().contains("`b` overlaps `a`"), "{e}");
}

/// A control point exactly on a singular trailing leg of another wing gets
/// that leg's principal value (zero); the answer is finite.
#[test]
fn control_point_on_a_singular_leg_is_finite() {
    let lead = wing("lead", 10.0, 1.0, 20, Spacing::Uniform, 0.0);
    let mut trail = lead.clone();
    trail.id = "trail".into();
    // Leader nodes at y = −5 + k/2; the trailer's control points at its
    // strip middles, 0.25 off its nodes: put one on the leader's tip leg.
    trail.position = [5.0, 9.75 - 5.0 + 0.25 - 0.25 + 0.25, 0.0];
    let mut s = scene(vec![lead, trail], Wake::Chord, Trim::None, None);
    s.surfaces[0].zero_lift_alpha_deg = -4.0;
    s.surfaces[1].zero_lift_alpha_deg = -4.0;
    let r = solve(&s).unwrap();
    for x in &r.surfaces {
        assert!(x.cl.is_finite() && x.cdi.is_finite() && x.cl_roll.is_finite(), "{x:?}");
        assert!(x.gamma.iter().all(|g| g.is_finite()));
    }
}

#[test]
fn surface_below_the_ground_is_an_error() {
    let w = wing("w", 10.0, 1.0, 20, Spacing::Cosine, 5.0);
    let mut low = w.clone();
    low.id = "low".into();
    low.position = [20.0, 0.0, -1.5];
    let e = solve(&scene(vec![w, low], Wake::Freestream, Trim::None, Some(1.0))).unwrap_err();
    assert!(
        matches!(&e, SolveError::BelowGround { surface, .. } if surface == "low"),
        "{e}"
    );
}

#[test]
fn unreachable_lift_is_a_trim_error() {
    let lead = wing("lead", 10.0, 1.0, 20, Spacing::Cosine, 5.0);
    let mut t = lead.clone();
    t.id = "t".into();
    t.position = [20.0, 12.0, 0.0];
    t.cl_target = Some(8.0);
    let e = solve(&scene(vec![lead, t], Wake::Freestream, Trim::ConstantLift, None)).unwrap_err();
    assert!(matches!(e, SolveError::TrimOutOfRange { .. }), "{e}");
}

/// A wing at zero lift has no drag ratio (0/0), reported as absent.
#[test]
fn zero_lift_has_no_ratio() {
    let r = solve(&scene(
        vec![wing("w", 10.0, 1.0, 20, Spacing::Cosine, 0.0)],
        Wake::Chord,
        Trim::None,
        None,
    ))
    .unwrap();
    assert_eq!(r.surfaces[0].cd_ratio, None);
    assert_eq!(r.total_cd_ratio, None);
    assert!(r.surfaces[0].cdi.abs() < 1e-15);
}

#[test]
fn yaml_errors_name_the_key() {
    let cases = [
        (
            "surfaces: [{id: w, span: 10, root_chord: 1, panels: 10, position: [0, 0, .nan]}]",
            "position",
        ),
        ("wake: sideways\nsurfaces: []", "wake"),
        (
            "surfaces: [{id: w, span: 10, root_chord: 1, panels: 10, taper: -1}]",
            "taper",
        ),
        (
            "surfaces: [{id: w, span: 10, root_chord: 1, panels: 10, spacing: random}]",
            "spacing",
        ),
    ];
    for (yaml, key) in cases {
        let e = Scene::from_yaml(yaml).unwrap_err().to_string();
        assert!(e.contains(key), "`{key}` not in `{e}`");
    }
}

/// A symmetric wing whose halves fold onto each other (89.9° dihedral
/// gave C_L = 2.4 on a flat AR 10 plate) is refused, naming the key and
/// the way out; 85° solves, and so does a fin at 90° (`symmetric: false`).
#[test]
fn halves_folded_onto_each_other_are_refused() {
    let wing =
        |extra: &str| format!("surfaces: [{{id: w, span: 10, root_chord: 1, panels: 40, alpha_deg: 5, {extra}}}]");
    let e = Scene::from_yaml(&wing("dihedral_deg: 89.9")).unwrap_err().to_string();
    assert!(e.contains("dihedral_deg") && e.contains("symmetric: false"), "{e}");
    for ok in ["dihedral_deg: 85", "dihedral_deg: 90, symmetric: false"] {
        let scene = Scene::from_yaml(&wing(ok)).unwrap();
        assert!(formation_drag::solve::solve(&scene).is_ok(), "{ok}");
    }
}

/// A wing at a height of 1e-12 chords is refused, not solved into a lift
/// coefficient of −1.8e10 (as it once was); at a hundredth of a chord it
/// still solves.
#[test]
fn a_wing_at_the_ground_is_refused() {
    let w = wing("w", 10.0, 1.0, 20, Spacing::Cosine, 0.0);
    let e = solve(&scene(vec![w.clone()], Wake::Freestream, Trim::None, Some(1e-12))).unwrap_err();
    assert!(matches!(e, SolveError::AtTheGround { .. }), "{e}");
    assert!(e.to_string().contains("`w`"), "{e}");
    let near = solve(&scene(vec![w], Wake::Freestream, Trim::None, Some(0.01))).unwrap();
    assert!(
        near.surfaces[0].cl.is_finite() && near.surfaces[0].cl.abs() < 10.0,
        "{near:?}"
    );
}

/// A wing that carries no lift has no drag ratio, and the solution says
/// why (it once gave a null ratio with no warning).
#[test]
fn no_lift_no_ratio_and_a_warning() {
    let w = wing("w", 10.0, 1.0, 20, Spacing::Cosine, 0.0);
    let r = solve(&scene(vec![w], Wake::Freestream, Trim::ConstantLift, None)).unwrap();
    assert!(r.aircraft[0].cd_ratio.is_none());
    assert!(
        r.warnings.iter().any(|n| n.contains("carries no lift")),
        "{:?}",
        r.warnings
    );
}

/// A mistyped top-level key is refused with every key it could have meant,
/// the `advice` section included (serde's own list lacked it).
#[test]
fn a_mistyped_top_level_key_lists_advice_among_the_valid_ones() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/config/scenes/fig11_three_wings.yaml"
    ))
    .unwrap();
    let e = formation_drag::SceneFile::from_yaml(&format!("{text}\nadvise:\n  max_dy: 1.0\n")).unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("unknown field `advise`") && m.contains("`surfaces`") && m.contains("`advice`"),
        "{m}"
    );
    // A nested key's list is its own struct's, unchanged.
    let e = formation_drag::SceneFile::from_yaml(&format!("{text}\nadvice:\n  max_dyy: 1.0\n")).unwrap_err();
    assert!(!e.to_string().contains("or `advice`"), "{e}");
}
