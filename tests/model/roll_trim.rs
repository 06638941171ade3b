//! The roll trim (`trim: lift_and_roll`): each trailer's ailerons turn
//! until its rolling moment is zero while its pitch holds its lift. Checked
//! against a brute solve of the same geometry, untrimmed, with the trimmed
//! incidence and the deflection as a fixed `aileron_deg` (which turns the
//! aileron strips' normals through the surface's body incidences, not
//! through the trim's rotation of its placed normals), and against what
//! the roll trim must cost: the trailer's induced drag goes up.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::{Solution, SolveError, TrimRotation, solve};

/// A leader and one trailer behind its starboard tip (10 % overlap), in the
/// leader's upwash gradient, which rolls it to port... or starboard.
fn pair(trim: Trim, trim_rotation: TrimRotation, dihedral: f64) -> Scene {
    let mut lead = wing("lead", 10.0, 1.0, 40, Spacing::Cosine, 5.0);
    let mut trailer = wing("trailer", 10.0, 1.0, 40, Spacing::Cosine, 5.0);
    trailer.position = [11.0, 9.0, -0.4];
    lead.dihedral_deg = dihedral;
    trailer.dihedral_deg = dihedral;
    Scene {
        trim_rotation,
        ..scene(vec![lead, trailer], Wake::Freestream, trim, None)
    }
}

/// The trailer's aircraft result.
fn trailer(s: &Solution) -> &formation_drag::solve::AircraftResult {
    &s.aircraft[1]
}

#[test]
fn the_roll_trim_holds_lift_and_zeroes_the_rolling_moment() {
    for rotation in [TrimRotation::Geometry, TrimRotation::Normals] {
        for dihedral in [0.0, 6.0] {
            let level = solve(&pair(Trim::LiftAndRoll, rotation, dihedral)).unwrap();
            let lift_only = solve(&pair(Trim::ConstantLift, rotation, dihedral)).unwrap();
            let (t, u) = (trailer(&level), trailer(&lift_only));
            println!(
                "{rotation:?}, dihedral {dihedral}°: aileron {:+.4}°, C_l {:+.2e} (untrimmed in roll {:+.4e}), C_D/C_D,s {:.4} against {:.4}",
                t.aileron_deg,
                t.cl_roll,
                u.cl_roll,
                t.cd_ratio.unwrap(),
                u.cd_ratio.unwrap()
            );
            assert!(
                (t.cl - level.aircraft[0].cl).abs() < 1e-10,
                "lift held: {} {}",
                t.cl,
                level.aircraft[0].cl
            );
            assert!(t.cl_roll.abs() < 1e-10, "level: {}", t.cl_roll);
            // The leader's upwash lifts the trailer's port (inboard) wing:
            // it rolls starboard wing down (C_l > 0), and the ailerons lift
            // the starboard wing (trailing edge down, η > 0).
            assert!(
                u.cl_roll > 1e-3 && t.aileron_deg > 0.5 && t.aileron_deg < 10.0,
                "{u:?} {t:?}"
            );
            // Holding it level costs induced drag.
            assert!(t.cd_ratio.unwrap() > u.cd_ratio.unwrap() + 1e-3);
            assert_eq!(lift_only.aircraft[1].aileron_deg, 0.0);
            // The brute solve: nothing trimmed, the trailer at its trimmed
            // incidence and the deflection fixed.
            let mut brute = pair(Trim::None, rotation, dihedral);
            let spec = &mut brute.surfaces[1];
            let pitch = level.surfaces[1].alpha_deg - spec.alpha_deg;
            match rotation {
                TrimRotation::Geometry => spec.alpha_deg += pitch,
                // A flat wing's normals pitched about ŷ, as camber turns
                // them; a dihedral wing's camber turns them about its
                // bound vortices instead, which is no pitch.
                TrimRotation::Normals if dihedral == 0.0 => spec.zero_lift_alpha_deg -= pitch,
                TrimRotation::Normals => continue,
            }
            spec.aileron_deg = t.aileron_deg;
            let b = solve(&brute).unwrap();
            let bt = trailer(&b);
            assert!(
                (bt.cl - t.cl).abs() < 1e-9 && bt.cl_roll.abs() < 1e-9,
                "{rotation:?} {dihedral}: {bt:?}"
            );
            assert!((bt.cdi - t.cdi).abs() < 1e-9 * t.cdi.abs(), "{} {}", bt.cdi, t.cdi);
        }
    }
}

/// A trailer whose ailerons cannot hold it: the roll trim names it.
#[test]
fn ailerons_that_cannot_hold_the_wings_level_are_named() {
    let mut s = pair(Trim::LiftAndRoll, TrimRotation::Normals, 0.0);
    s.surfaces[1].aileron_span = 0.01;
    match solve(&s) {
        Err(SolveError::AileronOutOfRange { aircraft, aileron_deg }) => {
            assert_eq!(aircraft, "trailer");
            assert!(aileron_deg.abs() > 30.0);
        }
        other => panic!("{other:?}"),
    }
    // And a scene that cannot be trimmed in roll at all is refused by key.
    s.surfaces[1].aileron_span = 0.0;
    let e = solve(&s).unwrap_err().to_string();
    assert!(
        e.contains("surfaces[1].aileron_span") && e.contains("lift_and_roll"),
        "{e}"
    );
}

/// A drag polar on each aircraft: the total-drag ratio is the induced
/// ratio diluted by the same parasite and viscous drag on both sides, by
/// hand from the solution's own induced figures, and absent without one.
#[test]
fn total_drag_from_the_polars() {
    let mut s = pair(Trim::LiftAndRoll, TrimRotation::Normals, 0.0);
    let bare = solve(&s).unwrap();
    assert!(bare.total_drag_ratio.is_none() && bare.aircraft[1].total_drag_ratio.is_none());
    for w in &mut s.surfaces {
        w.cd0 = Some(0.02);
        w.k_viscous = 0.01;
    }
    let r = solve(&s).unwrap();
    let t = trailer(&r);
    let viscous = 0.02 + 0.01 * t.cl * t.cl;
    let want = (viscous + t.cdi) / (viscous + t.cd_solo.unwrap());
    assert!((t.total_drag_ratio.unwrap() - want).abs() < 1e-12, "{t:?}");
    // The induced saving, diluted: 55 % of the induced drag is 9 % here.
    assert!(t.cd_ratio.unwrap() < 0.5 && t.total_drag_ratio.unwrap() > 0.85, "{t:?}");
    let (d, ds): (f64, f64) = r
        .aircraft
        .iter()
        .map(|a| (a.cd_total.unwrap(), a.cd_total_solo.unwrap()))
        .fold((0.0, 0.0), |(x, y), (a, b)| (x + a, y + b));
    assert!((r.total_drag_ratio.unwrap() - d / ds).abs() < 1e-12);
    // The polar is the aircraft's: a second surface may not set one.
    let mut two = s.clone();
    let mut tail = two.surfaces[1].clone();
    tail.id = "tail".into();
    tail.aircraft = Some("trailer".into());
    tail.position[0] += 4.0;
    two.surfaces.push(tail);
    let e = solve(&two).unwrap_err().to_string();
    assert!(e.contains("surfaces[2].cd0"), "{e}");
}
