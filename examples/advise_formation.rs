//! Advises the trailers of a formation where to fly, and then a cycle
//! later, warm, from where the first advice left off: what the node does
//! each cycle, without ROS.
//!
//! ```sh
//! cargo run --release --example advise_formation -- config/scenes/fa18_pair.yaml
//! ```

use formation_drag::{SceneFile, advise, advise_from};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/config/scenes/fa18_pair.yaml").into());
    let file = SceneFile::from_yaml(&std::fs::read_to_string(&path)?)?;
    // Cold: the optimiser runs to convergence (the file's `advice` section
    // says its bounds and objective).
    let advice = advise(&file.scene, &file.advice)?;
    for t in &advice.trailers {
        println!(
            "{}: fly dy {:+.3}, dz {:+.3} (scene units) for C_D/C_D,s {:.4} → {:.4} ({:?})",
            t.id, t.correction[0], t.correction[1], t.cd_ratio, t.cd_ratio_recommended, t.status
        );
    }
    // Warm: the next cycle starts from this one's state, and a formation
    // that has not moved costs next to nothing.
    let (_, warm) = advise_from(&file.scene, &file.advice, None)?;
    let (again, _) = advise_from(&file.scene, &file.advice, Some(&warm))?;
    println!(
        "cold: {} trimmed solves; warm, unmoved: {}",
        advice.evaluations, again.evaluations
    );
    Ok(())
}
