//! The Trefftz-plane drag against AVL 3.52's `CDff` on the same lattices,
//! and the near field's kink artefact found and flagged. Reference numbers
//! from `tests/avl/avl_trefftz.py` (optvl 2.5.0), in
//! `tests/avl/avl_trefftz.json`: flat plates with cosine spacing, V wings
//! (both halves at a dihedral), a swept wing, a wing with winglets, each at
//! geometric incidence and with the incidence as a normal rotation, and a
//! staggered formation of dihedral wings, all with legs along the chord.

use crate::common::*;
use formation_drag::geometry::{SectionSpec, Spacing, SurfaceSpec, Wake};
use formation_drag::scene::{NearField, Scene, Trim};
use formation_drag::solve::{Solution, solve};
use serde_json::Value;

/// The far field agrees with AVL's within this, relative (the issue asked
/// for 3e-3; the same lattice and the same formula give the same digits).
const TREFFTZ_TOLERANCE: f64 = 1e-6;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/avl/avl_trefftz.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn avl(case: &str) -> Value {
    reference()["cases"][case].clone()
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v}"))
}

/// How a wing's quarter-chord line bends.
#[derive(Clone, Copy)]
enum Shape {
    Flat,
    V(f64),
    Swept(f64),
    Winglets,
}

/// The AR 10 wing of the AVL script: `n` strips, its incidence geometric
/// (`alpha`) or as a normal rotation (`normals`, at α 0).
fn wing_of(id: &str, n: usize, shape: Shape, spacing: Spacing, alpha: f64, normals: bool) -> SurfaceSpec {
    let mut w = wing(id, 10.0, 1.0, n, spacing, if normals { 0.0 } else { alpha });
    if normals {
        w.zero_lift_alpha_deg = -alpha;
    }
    match shape {
        Shape::Flat => {}
        Shape::V(d) => w.dihedral_deg = d,
        Shape::Swept(s) => w.sweep_deg = s,
        Shape::Winglets => {
            // AVL's reference area: the main wing's.
            w.reference_area = Some(10.0);
            w.sections.push(SectionSpec {
                length: 1.0,
                taper: 1.0,
                sweep_deg: 0.0,
                dihedral_deg: 70.0,
                twist_deg: 0.0,
                panels: n / 5,
                spacing: Spacing::Uniform,
            })
        }
    }
    w
}

fn single(w: SurfaceSpec, near_field: NearField) -> Solution {
    let s = Scene {
        near_field,
        ..scene(vec![w], Wake::Chord, Trim::None, None)
    };
    solve(&s).unwrap()
}

/// The AVL cases of one wing, by name: (case, wing).
fn single_cases() -> Vec<(String, SurfaceSpec)> {
    let mut out = Vec::new();
    for n in [40, 120, 240] {
        out.push((
            format!("flat_cosine_{n}"),
            wing_of("W", n, Shape::Flat, Spacing::Cosine, 5.0, false),
        ));
        out.push((
            format!("flat_normals_{n}"),
            wing_of("W", n, Shape::Flat, Spacing::Cosine, 5.0, true),
        ));
        for d in [30.0, 60.0] {
            let v = |normals| wing_of("W", n, Shape::V(d), Spacing::Uniform, 5.0, normals);
            out.push((format!("v_{d:.0}_{n}"), v(false)));
            out.push((format!("v_{d:.0}_{n}_normals"), v(true)));
        }
    }
    for n in [40, 120] {
        out.push((
            format!("swept_30_{n}"),
            wing_of("W", n, Shape::Swept(30.0), Spacing::Uniform, 5.0, false),
        ));
        out.push((
            format!("winglet_{n}"),
            wing_of("W", n, Shape::Winglets, Spacing::Uniform, 5.0, false),
        ));
    }
    out
}

/// The lattices are AVL's: the near field equals its near field.
fn assert_same_lattice(case: &str, r: &Solution, a: &Value) {
    for s in &r.surfaces {
        println!("{case} {}: CL {} CDi {}", s.id, s.cl, s.cdi);
    }
    let cl: f64 = r.surfaces.iter().map(|s| s.cl).sum();
    let cdi: f64 = r.surfaces.iter().map(|s| s.cdi).sum();
    assert!(
        rel(cl, num(a, "CL")) < 1e-6,
        "{case}: CL {cl} against AVL's {}",
        num(a, "CL")
    );
    assert!(
        rel(cdi, num(a, "CDi")) < 1e-6,
        "{case}: CDi {cdi} against AVL's {}",
        num(a, "CDi")
    );
}

#[test]
fn one_wing_trefftz_equals_avl_cdff() {
    for (case, w) in single_cases() {
        let (r, a) = (single(w, NearField::AllVortices), avl(&case));
        assert_same_lattice(&case, &r, &a);
        let (ours, theirs) = (r.total_cdi_trefftz, num(&a, "CDff"));
        println!(
            "{case}: Trefftz {ours:.6e}, AVL CDff {theirs:.6e}, {:+.4} %",
            100.0 * (ours / theirs - 1.0)
        );
        assert!(
            rel(ours, theirs) < TREFFTZ_TOLERANCE,
            "{case}: {ours} against AVL's {theirs}"
        );
        // A surface alone: its strip sum is the total.
        assert!(rel(r.surfaces[0].cdi_trefftz, ours) < 1e-12, "{case}");
    }
}

/// Cosine spacing: the figure no longer creeps up with N (it was 5.6175e-3,
/// 5.7585e-3, 5.7953e-3 at N = 40, 120, 240 with the wash at the middle of
/// each trace segment).
#[test]
fn cosine_trefftz_does_not_drift_with_the_strips() {
    let figures: Vec<f64> = [40, 120, 240]
        .iter()
        .map(|&n| {
            single(
                wing_of("W", n, Shape::Flat, Spacing::Cosine, 5.0, false),
                NearField::AllVortices,
            )
            .total_cdi_trefftz
        })
        .collect();
    println!("flat cosine Trefftz at N = 40, 120, 240: {figures:?}");
    assert!(rel(figures[0], figures[2]) < 1e-3, "{figures:?}");
}

fn stagger(near_field: NearField) -> Solution {
    let mut surfaces = Vec::new();
    // AVL's body axes pitched by α about the leader's quarter chord, so
    // that the free stream runs along x: the trailers 10 chords behind
    // along the chord sit 10 sin α below the leader.
    let (sin, cos) = 5f64.to_radians().sin_cos();
    for (id, x, y) in [("Lead", 0.0, 0.0), ("Left", 10.0, -8.0), ("Right", 10.0, 8.0)] {
        let mut w = wing_of(id, 40, Shape::V(10.0), Spacing::Uniform, 5.0, false);
        w.position = [x * cos, y, -x * sin];
        surfaces.push(w);
    }
    solve(&Scene {
        near_field,
        ..scene(surfaces, Wake::Chord, Trim::None, None)
    })
    .unwrap()
}

/// Three dihedral wings, the trailers 10 chords behind: each trailer's
/// traces sit Δx·sin α above its nodes' height, where its legs cross the
/// plane (the nodes' own `(y, z)` put it in the leader's wake plane, and
/// the figure came out more than 20 % low).
#[test]
fn staggered_dihedral_formation_trefftz_equals_avl_cdff() {
    let (r, a) = (stagger(NearField::AllVortices), avl("stagger_dihedral"));
    assert_same_lattice("stagger", &r, &a);
    let (ours, theirs) = (r.total_cdi_trefftz, num(&a, "CDff"));
    println!("stagger: Trefftz {ours:.6e}, AVL CDff {theirs:.6e}");
    assert!(rel(ours, theirs) < TREFFTZ_TOLERANCE, "{ours} against {theirs}");
    for s in &r.surfaces {
        let theirs = num(&a["surfaces"][&s.id], "CDff");
        println!("  {}: strip sum {:.6e}, AVL {theirs:.6e}", s.id, s.cdi_trefftz);
        assert!(
            rel(s.cdi_trefftz, theirs) < TREFFTZ_TOLERANCE,
            "{}: {} against {theirs}",
            s.id,
            s.cdi_trefftz
        );
    }
    // Even 10° of dihedral puts each wing's own near field 2 % above its
    // own far field (at 40 strips): each is flagged, with its size.
    for s in &r.surfaces {
        let x = s.kink_excess.unwrap();
        assert!((0.01..0.03).contains(&x), "{}: {x}", s.id);
        assert!(r.warnings.iter().any(|w| w.contains(&format!("`{}` is kinked", s.id))));
    }
}

/// The kink artefact: on a V at geometric incidence the near field exceeds
/// the Trefftz figure as AVL's does, the solution says by how much, and
/// warns; with the incidence as a normal rotation, or on a flat wing,
/// there is nothing to flag.
#[test]
fn kink_artefact_is_measured_and_flagged() {
    for (case, w) in single_cases() {
        let (r, a) = (single(w, NearField::AllVortices), avl(&case));
        let s = &r.surfaces[0];
        let theirs = num(&a, "CDi") / num(&a, "CDff") - 1.0;
        let warned = r.warnings.iter().any(|w| w.contains("is kinked"));
        match s.kink_excess {
            None => {
                assert!(case.starts_with("flat"), "{case}: a kinked wing measured as straight");
                assert!(!warned, "{case}: {:?}", r.warnings);
            }
            Some(x) => {
                println!(
                    "{case}: kink excess {:+.2} %, AVL's near field over its CDff {:+.2} %",
                    100.0 * x,
                    100.0 * theirs
                );
                assert!((x - theirs).abs() < 5e-3, "{case}: {x} against AVL's {theirs}");
                assert_eq!(warned, x.abs() > 0.01, "{case}: {x}: {:?}", r.warnings);
            }
        }
    }
    let r = single(
        wing_of("W", 120, Shape::V(60.0), Spacing::Uniform, 5.0, false),
        NearField::AllVortices,
    );
    let w = r.warnings.iter().find(|w| w.contains("is kinked")).expect("a warning");
    assert!(w.contains("`W`") && w.contains("28.") && w.contains("above"), "{w}");
}

/// Classical lifting line's force, the chordwise wash of a surface's own
/// bound vortices left out (`near_field: lifting_line`): a straight wing
/// is unchanged to the bit; a V and a wing with winglets come to their
/// far field as a flat plate does (to the bit of AVL's `CDff` and `CLff`
/// with the incidence as a normal rotation; −0.38 % at geometric
/// incidence, the flat plate's own difference), at every N; a swept wing,
/// whose bound vortices wash each other normally, keeps AVL's near field.
#[test]
fn lifting_line_near_field_against_avl_trefftz() {
    for (case, w) in single_cases() {
        let a = avl(&case);
        let full = single(w.clone(), NearField::AllVortices);
        let classical = single(w, NearField::LiftingLine);
        let (f, c) = (&full.surfaces[0], &classical.surfaces[0]);
        let (cdff, clff) = (num(&a, "CDff"), num(&a, "CLff"));
        println!(
            "{case}: near field {:+.2} % (all vortices), {:+.2} % (lifting line) of AVL's CDff; C_L {:.5} → {:.5} (AVL's CLff {clff:.5})",
            100.0 * (f.cdi / cdff - 1.0),
            100.0 * (c.cdi / cdff - 1.0),
            f.cl,
            c.cl
        );
        // The circulations are the same: the boundary condition is.
        assert_eq!(f.gamma, c.gamma, "{case}");
        if case.starts_with("flat") || case.starts_with("swept") {
            assert_eq!((f.cdi, f.cl), (c.cdi, c.cl), "{case}");
        } else if case.ends_with("normals") {
            assert!(
                rel(c.cdi, cdff) < 1e-6 && rel(c.cl, clff) < 1e-6,
                "{case}: {} {}",
                c.cdi,
                c.cl
            );
        } else {
            assert!(
                (c.cdi / cdff - 1.0 + 0.0038).abs() < 5e-4,
                "{case}: {} against {cdff}",
                c.cdi
            );
        }
        // Nothing left to flag but the swept wing's own difference.
        let flagged = classical.warnings.iter().any(|w| w.contains("is kinked"));
        assert_eq!(flagged, case.starts_with("swept"), "{case}: {:?}", classical.warnings);
    }
}

/// With the legs bent at the trailing edge (the `freestream` wake) a V at
/// geometric incidence keeps a difference under the lifting line's near
/// field that no longer grows with N (−2.65 % at 30° of dihedral, α 5°),
/// where the paper's grows like log N: the warning then reports that
/// converged difference.
#[test]
fn bent_legs_leave_a_converged_difference_on_a_kinked_wing() {
    let excess = |n, near_field| {
        let mut w = wing("W", 10.0, 1.0, n, Spacing::Cosine, 5.0);
        w.dihedral_deg = 30.0;
        let s = Scene {
            near_field,
            ..scene(vec![w], Wake::Freestream, Trim::None, None)
        };
        solve(&s).unwrap().surfaces[0].kink_excess.unwrap()
    };
    let (ll, full) = (
        [40, 120].map(|n| excess(n, NearField::LiftingLine)),
        [40, 120].map(|n| excess(n, NearField::AllVortices)),
    );
    println!("freestream V 30°, N = 40, 120: lifting line {ll:?}, all vortices {full:?}");
    assert!((ll[0] - ll[1]).abs() < 1e-3 && ll[1] < -0.02 && ll[1] > -0.03, "{ll:?}");
    assert!(full[1] - full[0] > 0.015, "{full:?}");
}
