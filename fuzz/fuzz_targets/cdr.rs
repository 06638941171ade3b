//! CDR decoding of every input type the node subscribes to.
#![no_main]

use formation_drag_ros::bag::cdr::decode;
use formation_drag_ros::node::msgs::{Clock, Odometry, PoseStamped, Range};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = decode::<PoseStamped>(data);
    let _ = decode::<Odometry>(data);
    let _ = decode::<Range>(data);
    let _ = decode::<Clock>(data);
});
