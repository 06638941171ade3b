//! The paper's Fig. 11 baseline (also a point of Fig. 4): three AR 10
//! rectangular wings in a V, Δx = 30 (trailing edge to leading edge, so the
//! quarter chords are 31 apart), Δy = 5, Δz = 0, α₁ = 5°, constant lift, no
//! ground. The paper gives a formation total C_D/C_D,s of 0.87 for h → ∞.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::Trim;
use formation_drag::solve::{Solution, solve};

fn fig11(wake: Wake) -> Solution {
    let mut surfaces = vec![wing("lead", 10.0, 1.0, 120, Spacing::Uniform, 5.0)];
    for (id, y) in [("left", -5.0), ("right", 5.0)] {
        let mut w = wing(id, 10.0, 1.0, 120, Spacing::Uniform, 5.0);
        w.position = [31.0, y, 0.0];
        surfaces.push(w);
    }
    solve(&scene(surfaces, wake, Trim::ConstantLift, None)).unwrap()
}

/// With the paper's wake along the chord we get 0.877 against its 0.87.
#[test]
fn formation_total_matches_the_paper_with_the_chord_wake() {
    let r = fig11(Wake::Chord);
    let total = r.total_cd_ratio.unwrap();
    println!(
        "chord wake: total {total:.4}, trailers {:.4}",
        r.surfaces[1].cd_ratio.unwrap()
    );
    assert!((total - 0.87).abs() < 0.01, "total {total}");
    // Constant lift: every trailer flies at the leader's C_L, to 1e-10.
    for s in &r.surfaces[1..] {
        assert!((s.cl - r.surfaces[0].cl).abs() < 1e-10, "{}: CL {}", s.id, s.cl);
        assert!(s.alpha_deg < 5.0, "{} needs less incidence in the upwash", s.id);
    }
    // The leader gains a little from the trailers' upwash ahead of them.
    let lead = r.surfaces[0].cd_ratio.unwrap();
    assert!(lead < 1.0 && lead > 0.97, "leader {lead}");
}

/// With the physical wake along the stream the leader's tip vortices pass
/// 2.7 chords closer to the trailers (they do not descend at α₁), and the
/// benefit is larger: 0.78.
#[test]
fn freestream_wake_gives_a_larger_benefit() {
    let total = fig11(Wake::Freestream).total_cd_ratio.unwrap();
    assert!((total - 0.7806).abs() < 1e-3, "total {total}");
}
