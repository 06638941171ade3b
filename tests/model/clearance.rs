//! The advice keeps wings clear of each other (`src/advice/clearance.rs`):
//! a scene at the recommendation validates, and two trailers side by side
//! in one row are held tip to tip. (That wings at different heights may
//! pass over one another is `clearance`'s unit test.)

use crate::common::*;
use formation_drag::advice::{Advice, ValidSettings, advise};
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::{Scene, Trim};

/// A leader and trailers of span 10 and chord 1 at `trailers` (root
/// quarter chords, the leader's at the origin), the paper's chord wake.
fn v(trailers: &[[f64; 3]]) -> Scene {
    let mut surfaces = vec![wing("lead", 10.0, 1.0, 20, Spacing::Cosine, 5.0)];
    for (k, p) in trailers.iter().enumerate() {
        let mut w = wing(&format!("t{k}"), 10.0, 1.0, 20, Spacing::Cosine, 5.0);
        w.position = *p;
        surfaces.push(w);
    }
    scene(surfaces, Wake::Chord, Trim::ConstantLift, None)
}

/// `scene` with every trailer where `advice` recommends it.
fn at_recommendation(scene: &Scene, advice: &Advice) -> Scene {
    let mut s = scene.clone();
    for t in &advice.trailers {
        let w = s.surfaces.iter_mut().find(|w| w.id == t.id).unwrap();
        w.position[1] = t.recommended[0];
        w.position[2] = t.recommended[1];
    }
    s
}

/// The paper's Fig. 11 V (Δx = 31, Δy = ±5): each trailer gains by moving
/// inboard, towards the leader's tip, but the two inner tips already touch
/// at the centre line. The root-chord separation alone let them through
/// each other (Δy = ∓4.754 at Δz = +2.5, before the clearance); now they
/// are held at exactly ±5, half their span, climbing together, and the
/// scene at the recommendation validates.
#[test]
fn side_by_side_trailers_are_held_tip_to_tip() {
    let s = v(&[[31.0, -5.0, 0.0], [31.0, 5.0, 0.0]]);
    let a = advise(&s, &ValidSettings::default()).unwrap();
    for (t, side) in a.trailers.iter().zip([-1.0, 1.0]) {
        assert!((t.recommended[0] - 5.0 * side).abs() < 1e-6, "{t:?}");
        assert!(t.recommended[1] > 1.0, "{t:?}");
        assert!(t.cd_ratio_recommended < t.cd_ratio, "{t:?}");
    }
    at_recommendation(&s, &a).validate().unwrap();
}
