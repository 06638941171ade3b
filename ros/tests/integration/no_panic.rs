//! Hostile input gives a result or an error, never a panic: bounded
//! property tests (proptest, a fixed number of cases, so that CI stays
//! short; the fuzz targets in `fuzz/` run the same entry points for
//! longer). Here the node's entry points: the parameter parser (files and
//! `-p`), CDR decoding of every input type, the bag's metadata, the
//! node's cycle on poses anywhere, and on poses through transforms of any
//! values (the scene's are in `tests/model/no_panic.rs`).

use crate::hostile::{cases, number};
use formation_drag_ros::bag::cdr::decode;
use formation_drag_ros::node::config::NodeConfig;
use formation_drag_ros::node::cycle::{Optimizer, run};
use formation_drag_ros::node::inputs::{InputMsg, Inputs};
use formation_drag_ros::node::msgs::{
    Clock, Header, Odometry, Point, PoseStamped, Quaternion, Range, TfMessage, Time, Transform, TransformStamped,
};
use formation_drag_ros::node::params::Parameters;
use formation_drag_ros::node::tf::TfBuffer;
use proptest::prelude::*;

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn any_parameters_file_or_override_loads_or_is_refused(text in "\\PC{0,300}", arg in "\\PC{0,80}") {
        let mut p = Parameters::default();
        let _ = p.load_file("f.yaml", &text, "/formation_drag_node").and_then(|_| p.config());
        let mut p = Parameters::default();
        let _ = p.apply_override(&arg).and_then(|_| p.config());
        let mut p = Parameters::default();
        let _ = p.apply_override(&format!("model.panels:={arg}"));
    }

    #[test]
    fn any_bytes_decode_or_are_refused(body in prop::collection::vec(any::<u8>(), 0..400), le in any::<bool>()) {
        let mut data = vec![0, u8::from(le), 0, 0];
        data.extend(body);
        let _ = decode::<PoseStamped>(&data);
        let _ = decode::<Odometry>(&data);
        let _ = decode::<Range>(&data);
        let _ = decode::<Clock>(&data);
        let _ = decode::<TfMessage>(&data);
    }

    #[test]
    fn any_bag_metadata_reads_or_is_refused(text in "\\PC{0,400}") {
        let dir = std::env::temp_dir().join(format!("fd_prop_bag_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("metadata.yaml"), &text).unwrap();
        let _ = formation_drag_ros::bag::BagReader::open(&dir).map(|b| b.count());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

proptest! {
    #![proptest_config(cases(24))]

    /// Poses anywhere (the extremes, the non-finite, stamps at random) and
    /// any height: every wing gets a status, and the cycle returns.
    #[test]
    fn the_cycle_takes_poses_anywhere(
        poses in prop::collection::vec((number(), number(), number(), -5i32..200), 3),
        height in number(),
    ) {
        let mut c = NodeConfig {
            aircraft_ids: ["lead", "left1", "right1"].map(String::from).to_vec(),
            ..NodeConfig::default()
        };
        c.model.panels = 8;
        let now = Time { sec: 100, nanosec: 0 };
        let mut inputs = Inputs::new(&c);
        for (k, (x, y, z, sec)) in poses.into_iter().enumerate() {
            let stamp = Time { sec, nanosec: 0 };
            let p = PoseStamped::new("world", stamp, [x, y, z], Quaternion::from_yaw(0.0));
            inputs.apply(k, (&InputMsg::Pose(p), None), now, (&c, &TfBuffer::default()));
        }
        let range = Range {
            header: Header { stamp: now, frame_id: "lead/altimeter".into() },
            max_range: 100.0,
            range: height as f32,
            ..Range::default()
        };
        inputs.apply(0, (&InputMsg::Range(range), None), now, (&c, &TfBuffer::default()));
        let settings = c.advice_settings().unwrap();
        let out = run(&c, &settings, &inputs, now, None, Optimizer::Inline { iterations: 3 });
        prop_assert_eq!(out.advice.wings.len(), 3);
    }

    /// Transforms of any values (the non-finite, the huge, a zero
    /// rotation), static and dynamic, then a pose through them: each is
    /// taken or refused, and the cycle returns.
    #[test]
    fn poses_through_any_transforms_are_taken_or_refused(
        t in prop::collection::vec(number(), 7),
        p in prop::collection::vec(number(), 3),
        is_static in any::<bool>(),
    ) {
        let c = NodeConfig {
            aircraft_ids: ["lead", "left1"].map(String::from).to_vec(),
            ..NodeConfig::default()
        };
        let now = Time { sec: 100, nanosec: 0 };
        let mut tf = TfBuffer::default();
        let edge = TransformStamped {
            header: Header { stamp: now, frame_id: "world".into() },
            child_frame_id: "lead/map".into(),
            transform: Transform {
                translation: Point { x: t[0], y: t[1], z: t[2] },
                rotation: Quaternion { x: t[3], y: t[4], z: t[5], w: t[6] },
            },
        };
        let _ = tf.add(&TfMessage { transforms: vec![edge] }, is_static);
        let pose = PoseStamped::new("lead/map", now, [p[0], p[1], p[2]], Quaternion::from_yaw(0.3));
        let mut inputs = Inputs::new(&c);
        inputs.apply(0, (&InputMsg::Pose(pose), None), now, (&c, &tf));
        let settings = c.advice_settings().unwrap();
        let out = run(&c, &settings, &inputs, now, None, Optimizer::Inline { iterations: 1 });
        prop_assert_eq!(out.advice.wings.len(), 2);
    }
}
