//! The scene parser and validator, and the solve of what they accept
//! (small scenes only, so that each execution stays fast).
#![no_main]

use formation_drag::scene::Scene;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(scene) = Scene::from_yaml(text)
        && scene.surfaces.iter().map(|s| s.strips()).sum::<usize>() <= 120
    {
        let _ = formation_drag::solve::solve(&scene);
    }
});
