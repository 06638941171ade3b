//! Solves a scene file and prints every surface's drag ratio: the model
//! alone, as `formation-drag solve` runs it.
//!
//! ```sh
//! cargo run --release --example solve_scene -- config/scenes/fig11_three_wings.yaml
//! ```

use formation_drag::{SceneFile, solve};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/config/scenes/fig11_three_wings.yaml").into());
    // A scene file: the surfaces, the modelling choices, and (unused here)
    // what the optimiser may do.
    let file = SceneFile::from_yaml(&std::fs::read_to_string(&path)?)?;
    // Trimmed to constant lift (the scene's `trim`), then the forces.
    let solution = solve(&file.scene)?;
    for s in &solution.surfaces {
        // C_D/C_D,s: induced drag in the formation over the same alone.
        println!("{:<8} C_L {:.5}  C_D/C_D,s {:?}", s.id, s.cl, s.cd_ratio);
    }
    println!("formation C_D/C_D,s {:?}", solution.total_cd_ratio);
    Ok(())
}
