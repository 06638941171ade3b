//! Symmetry of a V formation, and Munk's stagger theorem.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::Trim;
use formation_drag::solve::{Formation, solve};

/// A symmetric V (leader on the centreline, trailers at ±Δy) gives
/// mirror-equal trailers: same α, C_L, C_D, and opposite side force and roll.
#[test]
fn symmetric_v_gives_mirror_equal_trailers() {
    for wake in [Wake::Chord, Wake::Freestream] {
        for ground in [None, Some(3.0)] {
            let mut surfaces = Vec::new();
            for (id, y) in [("lead", 0.0), ("left", -7.0), ("right", 7.0)] {
                let mut w = wing(id, 10.0, 1.0, 40, Spacing::Cosine, 4.0);
                if id != "lead" {
                    w.position = [12.0, y, -0.6];
                }
                surfaces.push(w);
            }
            let r = solve(&scene(surfaces, wake, Trim::ConstantLift, ground)).unwrap();
            let (l, rt) = (&r.surfaces[1], &r.surfaces[2]);
            let scale = l.cdi.abs();
            assert!((l.alpha_deg - rt.alpha_deg).abs() < 1e-12, "{wake:?} α");
            assert!((l.cl - rt.cl).abs() < 1e-12);
            assert!(
                (l.cdi - rt.cdi).abs() < 1e-12 * scale.max(1e-3),
                "{wake:?}: {} vs {}",
                l.cdi,
                rt.cdi
            );
            assert!((l.cy + rt.cy).abs() < 1e-12);
            assert!((l.cl_roll + rt.cl_roll).abs() < 1e-12);
            // Not trivially zero: the trailers do roll and do gain.
            assert!(l.cl_roll.abs() > 1e-4 && l.cd_ratio.unwrap() < 0.95, "{wake:?} {:?}", l);
            // The leader, on the plane of symmetry, has no roll or side force.
            assert!(r.surfaces[0].cl_roll.abs() < 1e-13 && r.surfaces[0].cy.abs() < 1e-13);
        }
    }
}

/// Munk's stagger theorem: with the circulations held fixed, the total
/// induced drag of the formation does not depend on the streamwise spacing
/// (legs along the free stream, wings flat at zero incidence, lift from
/// camber so that the lattices are parallel to the stream). The discrete
/// lattice keeps it to a few parts in 10⁶ while the split between the wings
/// changes by a factor of two.
#[test]
fn munk_stagger_theorem_holds_with_circulations_fixed() {
    let build = |dx: f64| {
        let mut lead = wing("lead", 10.0, 1.0, 60, Spacing::Cosine, 0.0);
        lead.zero_lift_alpha_deg = -5.0;
        let mut trail = lead.clone();
        trail.id = "trail".into();
        trail.position = [dx, 6.0, 0.8];
        Formation::new(
            &scene(vec![lead, trail], Wake::Freestream, Trim::None, None)
                .validated()
                .unwrap(),
        )
    };
    let f0 = build(3.0);
    let e0 = f0.evaluate(&[0.0, 0.0]).unwrap();
    let total = |loads: &[formation_drag::solve::SurfaceLoads]| loads.iter().map(|l| l.force[0]).sum::<f64>();
    let d0 = total(&e0.loads);
    let split0 = e0.loads[1].force[0] / e0.loads[0].force[0];
    for dx in [1.5, 10.0, 40.0, 200.0] {
        let loads = build(dx).loads_with(&[0.0, 0.0], &e0.gamma).unwrap();
        let d = total(&loads);
        println!(
            "dx = {dx}: total {d:.9e} vs {d0:.9e}, split {:.4}",
            loads[1].force[0] / loads[0].force[0]
        );
        assert!(rel(d, d0) < 2e-5, "Δx = {dx}: total drag {d} vs {d0}");
        // ... while the split between the wings does change with stagger.
        let split = loads[1].force[0] / loads[0].force[0];
        assert!((split - split0).abs() > 1e-3, "Δx = {dx}: split {split} vs {split0}");
    }
}
