//! The node's parameter parser: a parameters file, then the same bytes as
//! `-p` overrides, one per line.
#![no_main]

use formation_drag_ros::node::params::Parameters;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let mut p = Parameters::default();
    let _ = p
        .load_file("fuzz.yaml", text, "/formation_drag_node")
        .and_then(|_| p.config());
    let mut p = Parameters::default();
    for line in text.lines() {
        let _ = p.apply_override(line);
    }
    let _ = p.config();
});
