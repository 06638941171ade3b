//! The sweet spot (`advice::sweet_spot`): the distance, along each
//! principal axis of a trailer's drag curvature, at which it keeps a given
//! share of its saving. Checked against full solves of the scene moved
//! there (their own trims and solo flights), against the quadratic model
//! where that must hold (close to the optimum), and for nesting.

use crate::common::*;
use formation_drag::advice::{AdviceSettings, Check, Objective, advise, sweet_spots};
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::solve;

fn v() -> Scene {
    let mut surfaces = vec![wing("lead", 10.0, 1.0, 24, Spacing::Cosine, 5.0)];
    for (id, p) in [("left", [11.0, -9.0, -0.3]), ("right", [11.0, 9.0, -0.3])] {
        let mut w = wing(id, 10.0, 1.0, 24, Spacing::Cosine, 5.0);
        w.position = p;
        surfaces.push(w);
    }
    scene(surfaces, Wake::Freestream, Trim::ConstantLift, None)
}

#[test]
fn the_scanned_region_is_where_full_solves_find_the_level() {
    // Each trailer minimises its own drag: the recommendation is then the
    // minimum of the ratio the sweet spot is of.
    let settings = AdviceSettings {
        objective: Objective::Own,
        ..Default::default()
    }
    .validated()
    .unwrap();
    let s = v();
    let advice = advise(&s, &settings).unwrap();
    let spots = sweet_spots(&s, &settings, &advice, None, &[0.99, 0.9, 0.5], Check::Scan).unwrap();
    assert_eq!(spots.len(), 2);
    // The ellipses alone are the same ellipses, with no scan.
    let quick = sweet_spots(&s, &settings, &advice, None, &[0.99, 0.9, 0.5], Check::Ellipse).unwrap();
    for (q, full) in quick.iter().zip(&spots) {
        for (lq, lf) in q.levels.iter().zip(&full.levels) {
            assert_eq!((lq.axes, lq.ellipse, lq.scanned), (lf.axes, lf.ellipse, None));
        }
    }
    // A trailer's spot asked for alone is the same, to the bit: the node
    // computes only those of the trailers whose spots it cannot carry.
    let right = sweet_spots(&s, &settings, &advice, Some(&["right"]), &[0.99, 0.9, 0.5], Check::Scan).unwrap();
    assert_eq!(right.len(), 1);
    assert_eq!(right[0], spots[1]);
    // The advice's model of the scene, every trailer at its recommendation.
    let mut model = Scene {
        core_radius: settings.core_radius,
        trim_rotation: settings.trim_rotation,
        ..s.clone()
    };
    for t in &advice.trailers {
        let w = model.surfaces.iter_mut().find(|w| w.id == t.id).unwrap();
        w.position[1] = t.recommended[0];
        w.position[2] = t.recommended[1];
    }
    for spot in &spots {
        let k = model.surfaces.iter().position(|w| w.id == spot.id).unwrap();
        let at = |d: [f64; 2]| {
            let mut m = model.clone();
            m.surfaces[k].position[1] += d[0];
            m.surfaces[k].position[2] += d[1];
            solve(&m).unwrap().aircraft[k].cd_ratio.unwrap()
        };
        let r0 = at([0.0, 0.0]);
        println!(
            "{} status {:?} ellipse {:?}",
            spot.id,
            advice.trailers.iter().find(|t| t.id == spot.id).map(|t| t.status),
            spot.levels.iter().map(|l| l.ellipse).collect::<Vec<_>>()
        );
        assert!((r0 - spot.cd_ratio).abs() < 1e-8, "{r0} {}", spot.cd_ratio);
        let mut previous = [0.0; 4];
        for l in &spot.levels {
            let scanned = l.scanned.unwrap();
            let level = r0 + (1.0 - l.keep) * (1.0 - r0);
            for (j, &dist) in scanned.iter().enumerate() {
                let axis = l.axes[j / 2].map(|c| if j % 2 == 0 { c } else { -c });
                let got = at([dist * axis[0], dist * axis[1]]);
                println!(
                    "{} keep {} dir {j}: {dist:.4} → ratio {got:.6} (level {level:.6})",
                    spot.id, l.keep
                );
                assert!((got - level).abs() < 1e-6, "{} {j}: {got} against {level}", spot.id);
                // A smaller share of the saving reaches further.
                assert!(dist > previous[j], "{} {j}: {dist} within {}", spot.id, previous[j]);
            }
            previous = scanned;
            // Near the optimum the quadratic model holds along the stiff,
            // vertical axis: at 99 % the ellipse and the scan agree to a
            // few per cent. Spanwise the landscape is lopsided even there
            // (steep towards more overlap, flat away from it), which only
            // the scan shows.
            if l.keep == 0.99 {
                // The two half-axes along the long axis, each against it.
                for (j, half) in scanned[..2].iter().enumerate() {
                    let e = l.ellipse[0];
                    assert!((half / e - 1.0).abs() < 0.1, "{} {j}: {half} against {e}", spot.id);
                }
            }
        }
        // Vertically the spot is narrower than spanwise: the stiffer axis
        // is the vertical one, the depth of the tip vortex's upwash.
        assert!(spot.levels[0].axes[0][1].abs() > 0.9, "{:?}", spot.levels[0].axes);
    }
}
