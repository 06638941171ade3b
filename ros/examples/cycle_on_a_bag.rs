//! Runs the node's own cycle on recorded inputs: the rosbag2 bag in
//! `tests/data/formation3_2s` (a 2 s V of three aircraft) through the pure
//! cycle on bag time, as `formation-drag replay` does, printing each
//! cycle's formation drag ratio and every trailer's status. No DDS: the
//! cycle is a function of the inputs and the previous cycle's state.
//!
//! ```sh
//! cargo run --release -p formation_drag_ros --example cycle_on_a_bag
//! ```

use std::path::Path;

use formation_drag_ros::bag::{BagError, BagReader};
use formation_drag_ros::node::cycle::NODE_NAME;
use formation_drag_ros::node::msgs::WingAdvice;
use formation_drag_ros::node::params::Parameters;
use formation_drag_ros::node::replay::replay;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let top = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    // The parameters the golden replay runs on, as the node reads them.
    let params = top.join("tests/data/replay_params.yaml");
    let p = Parameters::load(&[params.display().to_string()], &[], &format!("/{NODE_NAME}"))?;
    let config = p.config()?;
    let settings = config.advice_settings()?;
    let mut bag = BagReader::open(&top.join("tests/data/formation3_2s"))?;
    let summary = replay::<BagError>(
        &mut bag,
        &config,
        &settings,
        |t, out| {
            let statuses: Vec<String> = (out.advice.wings.iter())
                .map(|w| format!("{} {}", w.id, WingAdvice::status_name(w.status)))
                .collect();
            println!(
                "t = {:.2} s  C_D/C_D,s {:.4}  {}",
                t as f64 * 1e-9,
                out.advice.formation_drag_ratio,
                statuses.join(", ")
            );
            Ok(())
        },
        |_| {},
    )?;
    println!("{} cycles from {} messages", summary.cycles, summary.messages);
    Ok(())
}
