//! A surface's self-influence block is computed in its own frame, so a
//! formation that reuses cached blocks after its wings move gives the same
//! circulations and loads, to the bit, as one built afresh there.

use formation_drag::scene::Scene;
use formation_drag::solve::Formation;

#[test]
fn moved_formation_with_cached_blocks_equals_a_fresh_one() {
    let yaml = "wake: freestream\nground_height: 2\nsurfaces:\n  - {id: a, span: 10, root_chord: 1, panels: 30, alpha_deg: 5}\n  - {id: b, span: 10, root_chord: 1, panels: 30, alpha_deg: 5, position: [11, 8, 0.2]}\n";
    let scene = Scene::from_yaml(yaml).unwrap();
    let f = Formation::new(&scene.clone().validated().unwrap());
    f.evaluate(&[0.0, 0.0]).unwrap(); // fills the cache at the first positions
    let moved = [[0.0, 0.0, 0.0], [11.3, 7.7, -0.1]];
    let cached = f.with_positions(&moved).evaluate(&[0.0, 0.01]).unwrap();
    let mut there = scene.clone();
    there.surfaces[1].position = moved[1];
    let fresh = Formation::new(&there.validated().unwrap())
        .evaluate(&[0.0, 0.01])
        .unwrap();
    assert_eq!(cached.gamma, fresh.gamma);
    for (c, f) in cached.loads.iter().zip(&fresh.loads) {
        assert_eq!(c.force, f.force);
    }
    // …and it really did move: the loads differ from the first positions.
    assert_ne!(cached.gamma, f.evaluate(&[0.0, 0.01]).unwrap().gamma);
}
