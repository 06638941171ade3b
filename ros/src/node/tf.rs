//! tf2 for the node: poses in any frame that `/tf` and `/tf_static` connect
//! to `world_frame` (two vehicles' `map` frames under one `earth`, as MAVROS
//! publishes them), and the leader's flight-path frame broadcast under it.
//!
//! The buffer is the `transforms` crate's [`Registry`]: tf2's frame tree,
//! static edges valid at all times, dynamic ones interpolated (translation
//! linearly, rotation by slerp) and never extrapolated, as tf2 does. This
//! module only turns messages into its transforms and back, and a pose into
//! the world. `transforms_io`, whose ros2-client backend would also carry
//! the messages, is not taken: its listener polls `take()` in a busy loop
//! on two threads of its own and panics when a topic cannot be created;
//! here `/tf` comes in on the node's own subscriptions and the bag replay's
//! reader alike.

use std::collections::BTreeMap;
use std::time::Duration;

use transforms::Registry;
use transforms::geometry::{Quaternion as TfQuat, Transform as TfTransform, Vector3 as TfVec};
use transforms::time::{Stamp, Timestamp};

use super::flight_path::FlightPath;
use super::msgs::{Header, Point, Pose, Quaternion, TfMessage, Time, Transform, TransformStamped};
use crate::bounded::echo;

/// How long a dynamic transform is kept after a newer one of its frame:
/// tf2's default buffer length.
pub const BUFFER_S: u64 = 10;

/// A transform refused, or a pose that cannot be brought into the world.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum TfError {
    /// A transform of a `TFMessage` the buffer refused (a NaN, a zero
    /// rotation, a frame its own parent, a loop, two parents, a static frame
    /// made dynamic).
    #[error("transform {parent} → {child}: {why}")]
    Refused {
        /// The parent frame (`header.frame_id`, without a leading `/`).
        parent: String,
        /// The child frame (`child_frame_id`, without a leading `/`).
        child: String,
        /// Why it was refused.
        why: String,
    },
    /// The buffer does not connect a pose's frame to the world frame at the
    /// pose's stamp.
    #[error("no transform from frame `{frame}` to `{world}` at {stamp:.3} s: {why}")]
    NoTransform {
        /// The pose's frame.
        frame: String,
        /// The world frame (`world_frame`, without `_ned`).
        world: String,
        /// The pose's stamp, s since the epoch.
        stamp: f64,
        /// Why the buffer has no transform (unknown frame, or a stamp outside
        /// what it holds).
        why: String,
    },
}

/// The frames `/tf` and `/tf_static` have told of.
#[derive(Debug)]
pub struct TfBuffer {
    registry: Registry<Timestamp>,
    /// The static transforms taken, by child frame: `/tf_static` sends
    /// them once (transient local), so a restart must keep them.
    statics: BTreeMap<String, TransformStamped>,
}

impl Default for TfBuffer {
    fn default() -> Self {
        TfBuffer {
            registry: Registry::with_max_age(Duration::from_secs(BUFFER_S)),
            statics: BTreeMap::new(),
        }
    }
}

/// A frame id as tf2 keys it: without a leading `/`.
fn bare(frame: &str) -> &str {
    frame.strip_prefix('/').unwrap_or(frame)
}

/// A ROS time as the buffer's (a stamp before the epoch as the epoch: such
/// a pose is refused for its stamp anyway).
fn timestamp(t: Time) -> Timestamp {
    Timestamp::from_nanos(u64::try_from(t.to_nanos()).unwrap_or(0))
}

fn tf_quat(q: &Quaternion) -> TfQuat {
    TfQuat {
        w: q.w,
        x: q.x,
        y: q.y,
        z: q.z,
    }
}

fn tf_vec(p: &Point) -> TfVec {
    TfVec { x: p.x, y: p.y, z: p.z }
}

impl TfBuffer {
    /// Takes a `TFMessage` (`is_static`: from `/tf_static`, valid at all
    /// times); returns why each transform it refused was refused (a NaN, a
    /// zero rotation, a frame its own parent, a loop, a frame given two
    /// parents, a static frame made dynamic). The others are kept.
    pub fn add(&mut self, msg: &TfMessage, is_static: bool) -> Vec<TfError> {
        let mut refused = Vec::new();
        for t in &msg.transforms {
            let (parent, child) = (bare(&t.header.frame_id), bare(&t.child_frame_id));
            let r = &t.transform;
            let stamp = if is_static {
                Stamp::Static
            } else {
                Stamp::At(timestamp(t.header.stamp))
            };
            // Rotations come normalised to float32 or worse; the buffer
            // wants them unit to 1e-6.
            let got = tf_quat(&r.rotation)
                .normalize()
                .map_err(|e| e.to_string())
                .and_then(|q| {
                    TfTransform::new(parent, child, tf_vec(&r.translation), q, stamp).map_err(|e| e.to_string())
                })
                .and_then(|tr| self.registry.add_transform(tr).map_err(|e| e.to_string()));
            match got {
                Ok(()) if is_static => {
                    self.statics.insert(child.into(), t.clone());
                }
                Ok(()) => {}
                Err(why) => refused.push(TfError::Refused {
                    parent: echo(parent),
                    child: echo(child),
                    why: echo(&why),
                }),
            }
        }
        refused
    }

    /// Forgets the dynamic transforms, keeping the static ones: after the
    /// node's clock jumped (a bag played again), whose older stamps the
    /// buffer would otherwise take for history past its length.
    pub fn restart(&mut self) {
        let statics = TfMessage {
            transforms: std::mem::take(&mut self.statics).into_values().collect(),
        };
        *self = TfBuffer::default();
        self.add(&statics, true);
    }

    /// `pose`, given in `frame` at `stamp`, in `world`: where the buffer
    /// puts `frame` in `world` at that instant.
    pub fn to_world(&self, world: &str, frame: &str, stamp: Time, pose: &Pose) -> Result<Pose, TfError> {
        let t = self
            .registry
            .get_transform(bare(world), bare(frame), timestamp(stamp))
            .map_err(|e| TfError::NoTransform {
                frame: echo(frame),
                world: echo(world),
                stamp: stamp.to_nanos() as f64 * 1e-9,
                why: echo(&e.to_string()),
            })?;
        let q = t.rotation();
        let p = q.rotate_vector(tf_vec(&pose.position)) + t.translation();
        let o = q * tf_quat(&pose.orientation);
        Ok(Pose {
            position: Point { x: p.x, y: p.y, z: p.z },
            orientation: Quaternion {
                x: o.x,
                y: o.y,
                z: o.z,
                w: o.w,
            },
        })
    }
}

/// The transform `/tf` carries for the leader's flight-path frame `child`
/// in `world`: its origin the leader's position, its axes x aft, y
/// starboard, z up, stamped with the poses it was placed from.
pub fn flight_path_transform(path: &FlightPath, world: &str, child: &str) -> TransformStamped {
    let [x, y, z] = path.origin;
    TransformStamped {
        header: Header {
            stamp: path.stamp,
            frame_id: world.into(),
        },
        child_frame_id: child.into(),
        transform: Transform {
            translation: Point { x, y, z },
            rotation: Quaternion::from_yaw(path.aft[1].atan2(path.aft[0])),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge(parent: &str, child: &str, sec: i32, [x, y, z]: [f64; 3], yaw: f64) -> TransformStamped {
        TransformStamped {
            header: Header {
                stamp: Time { sec, nanosec: 0 },
                frame_id: parent.into(),
            },
            child_frame_id: child.into(),
            transform: Transform {
                translation: Point { x, y, z },
                rotation: Quaternion::from_yaw(yaw),
            },
        }
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (0..3).all(|k| (a[k] - b[k]).abs() < 1e-9)
    }

    fn at(p: &Pose) -> [f64; 3] {
        [p.position.x, p.position.y, p.position.z]
    }

    /// Two vehicles' `map` frames under one `earth` (static, one turned
    /// 90°), one vehicle's `odom` under its map moving (dynamic,
    /// interpolated between two samples): a pose in each lands where plain
    /// trigonometry puts it; a frame nobody told of, a time past the last
    /// sample and a loop are refused naming the frames.
    #[test]
    fn poses_reach_the_world_through_the_frame_tree() {
        let mut tf = TfBuffer::default();
        let half = std::f64::consts::FRAC_PI_2;
        let statics = TfMessage {
            transforms: vec![
                edge("earth", "a/map", 0, [1000.0, 2000.0, 0.0], 0.0),
                edge("/earth", "b/map", 0, [900.0, 2050.0, 5.0], half),
            ],
        };
        assert_eq!(tf.add(&statics, true), []);
        let moving = TfMessage {
            transforms: vec![edge("b/map", "b/odom", 10, [0.0, 0.0, 0.0], 0.0)],
        };
        assert_eq!(tf.add(&moving, false), []);
        let moving = TfMessage {
            transforms: vec![edge("b/map", "b/odom", 12, [4.0, 0.0, 0.0], 0.0)],
        };
        assert_eq!(tf.add(&moving, false), []);
        let pose = |x, y, z| Pose {
            position: Point { x, y, z },
            orientation: Quaternion::from_yaw(0.25),
        };
        let t = Time { sec: 11, nanosec: 0 };
        let a = tf.to_world("earth", "a/map", t, &pose(10.0, 20.0, 30.0)).unwrap();
        assert!(close(at(&a), [1010.0, 2020.0, 30.0]), "{a:?}");
        // b/map is turned 90°: its x is earth's y, its y earth's -x.
        let b = tf.to_world("earth", "b/map", t, &pose(10.0, 20.0, 30.0)).unwrap();
        assert!(close(at(&b), [880.0, 2060.0, 35.0]), "{b:?}");
        let yaw = 2.0 * b.orientation.z.atan2(b.orientation.w);
        assert!((yaw - (half + 0.25)).abs() < 1e-12, "{yaw}");
        // Half-way between the odom samples: 2 m along b/map's x.
        let o = tf.to_world("/earth", "b/odom", t, &pose(10.0, 20.0, 30.0)).unwrap();
        assert!(close(at(&o), [880.0, 2062.0, 35.0]), "{o:?}");
        let e = tf.to_world("earth", "c/map", t, &pose(0.0, 0.0, 0.0)).unwrap_err();
        assert!(e.to_string().contains("frame `c/map` to `earth`"), "{e}");
        let later = Time { sec: 13, nanosec: 0 };
        assert!(tf.to_world("earth", "b/odom", later, &pose(0.0, 0.0, 0.0)).is_err());
        let looped = TfMessage {
            transforms: vec![edge("b/odom", "earth", 11, [0.0; 3], 0.0)],
        };
        let refused = tf.add(&looped, false);
        assert_eq!(refused.len(), 1);
        assert!(
            refused[0].to_string().starts_with("transform b/odom → earth"),
            "{}",
            refused[0]
        );
        // A restart forgets b/odom and keeps the maps.
        tf.restart();
        assert!(tf.to_world("earth", "b/odom", t, &pose(0.0, 0.0, 0.0)).is_err());
        let b = tf.to_world("earth", "b/map", later, &pose(10.0, 20.0, 30.0)).unwrap();
        assert!(close(at(&b), [880.0, 2060.0, 35.0]), "{b:?}");
    }

    /// The flight-path frame's transform: its rotation turns x to aft and y
    /// to starboard (a leader heading north: aft south, starboard east).
    #[test]
    fn the_flight_path_frame_is_broadcast_with_its_axes() {
        let path = FlightPath::north_at_test_point();
        let t = flight_path_transform(&path, "earth", "lead/flight_path");
        assert_eq!(
            (t.header.frame_id.as_str(), t.child_frame_id.as_str(), t.header.stamp),
            ("earth", "lead/flight_path", path.stamp)
        );
        let q = tf_quat(&t.transform.rotation);
        let x = q.rotate_vector(TfVec { x: 1.0, y: 0.0, z: 0.0 });
        let y = q.rotate_vector(TfVec { x: 0.0, y: 1.0, z: 0.0 });
        assert!(close([x.x, x.y, x.z], [0.0, -1.0, 0.0]) && close([y.x, y.y, y.z], [1.0, 0.0, 0.0]));
        assert_eq!(
            t.transform.translation,
            Point {
                x: 100.0,
                y: 200.0,
                z: 50.0
            }
        );
    }
}
