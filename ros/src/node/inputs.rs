//! The inputs of a cycle: each aircraft's latest pose and height, checked
//! on arrival and converted to ENU, with what was rejected and why.
//!
//! World poses are ENU (REP 103: x east, y north, z up; body x forward,
//! y left, z up) unless the frame id ends in `_ned` (x north, y east,
//! z down; body x forward, y right, z down). Relative poses are in the
//! leader's body frame and are stored as FLU.

use nalgebra::{Quaternion as NQuat, UnitQuaternion, Vector3};

use super::config::{NodeConfig, PoseReference};
use super::msgs::{Odometry, Pose, PoseStamped, Range, Time};

/// Why an input was refused.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum InputError {
    #[error("{0} is not finite")]
    NonFinite(&'static str),
    #[error("the orientation quaternion has zero length")]
    ZeroQuaternion,
    #[error("frame `{got}` is not the expected `{expected}` or `{expected}_ned`")]
    UnknownFrame { got: String, expected: String },
    #[error("range {range} m is below min_range {min} m or not positive (REP 117: invalid)")]
    BelowMinRange { range: f32, min: f32 },
    #[error("range reads -inf: closer than the sensor's minimum")]
    TooClose,
    #[error("stamp {got:.3} s is older than the last accepted {last:.3} s")]
    OutOfOrder { got: f64, last: f64 },
    #[error("stamped {0:.3} s ahead of the node's clock (a wall stamp under sim time, or the reverse?)")]
    FutureStamp(f64),
    #[error("stamp {0:.3} s is before the epoch")]
    NegativeStamp(f64),
    #[error("the message does not decode: {0}")]
    Undecodable(String),
    #[error("the pose is {0:.3} m below the ground")]
    BelowGround(f64),
}

/// A pose accepted: position and body axes in ENU (world poses) or in the
/// leader's FLU body frame (relative poses), metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseState {
    pub stamp: Time,
    pub position: [f64; 3],
    /// Body x axis (forward).
    pub forward: [f64; 3],
    /// Velocity, m/s, when the message carried one (odometry).
    pub velocity: Option<[f64; 3]>,
    /// Velocity, m/s, from this pose and the one accepted before it, when
    /// that one is at most `stale_timeout_s` older (in the frame of the
    /// poses: relative to the leader for relative poses).
    pub track_velocity: Option<[f64; 3]>,
}

/// A height accepted, metres above ground; `None`: out of the sensor's
/// range, so out of ground effect.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightState {
    pub stamp: Time,
    pub height: Option<f64>,
}

/// An input refused, when.
#[derive(Clone, Debug, PartialEq)]
pub struct Rejection {
    pub stamp: Time,
    pub why: InputError,
}

/// What is known of one aircraft.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Track {
    pub pose: Option<PoseState>,
    pub height: Option<HeightState>,
    /// The newest pose input, when it was refused: the aircraft is left out
    /// until a good one arrives.
    pub pose_rejected: Option<Rejection>,
    pub height_rejected: Option<Rejection>,
    /// Inputs refused so far.
    pub rejections: u64,
}

fn secs(t: Time) -> f64 {
    t.to_nanos() as f64 * 1e-9
}

fn finite(name: &'static str, v: &[f64]) -> Result<(), InputError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(InputError::NonFinite(name))
    }
}

/// The frame convention of `frame_id` against the one expected: `Ok(true)`
/// for NED/FRD.
fn frame_is_ned(frame_id: &str, expected: &str) -> Result<bool, InputError> {
    let bare = expected.strip_suffix("_ned").unwrap_or(expected);
    let id = frame_id.strip_prefix('/').unwrap_or(frame_id);
    if id == bare {
        Ok(false)
    } else if id == format!("{bare}_ned") {
        Ok(true)
    } else {
        Err(InputError::UnknownFrame {
            got: frame_id.into(),
            expected: bare.into(),
        })
    }
}

/// NED (or FRD) components to ENU (or FLU): swap x, y and negate z for
/// world NED; for body FRD → FLU negate y and z.
fn to_enu(v: Vector3<f64>, ned: bool, body: bool) -> [f64; 3] {
    match (ned, body) {
        (false, _) => [v.x, v.y, v.z],
        (true, false) => [v.y, v.x, -v.z],
        (true, true) => [v.x, -v.y, -v.z],
    }
}

/// Checks a pose and converts it; `velocity` is in the body frame
/// (odometry's twist, REP 105).
fn pose_state(
    stamp: Time,
    frame_id: &str,
    pose: &Pose,
    velocity_body: Option<[f64; 3]>,
    config: &NodeConfig,
) -> Result<PoseState, InputError> {
    let p = &pose.position;
    finite("position", &[p.x, p.y, p.z])?;
    let q = &pose.orientation;
    finite("orientation", &[q.x, q.y, q.z, q.w])?;
    let norm = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
    if norm < 1e-9 {
        return Err(InputError::ZeroQuaternion);
    }
    if let Some(v) = velocity_body {
        finite("twist.linear", &v)?;
    }
    let (expected, relative) = match config.pose_reference {
        PoseReference::World => (&config.world_frame, false),
        PoseReference::Leader => (&config.leader_frame, true),
    };
    let ned = frame_is_ned(frame_id, expected)?;
    let rot = UnitQuaternion::from_quaternion(NQuat::new(q.w, q.x, q.y, q.z));
    let forward = rot * Vector3::x();
    let velocity = velocity_body.map(|v| to_enu(rot * Vector3::from(v), ned, relative));
    Ok(PoseState {
        stamp,
        position: to_enu(Vector3::new(p.x, p.y, p.z), ned, relative),
        forward: to_enu(forward, ned, relative),
        velocity,
        track_velocity: None,
    })
}

/// How far `stamp` is ahead of the clock `now`, s, when that is more than
/// `tolerance` (the node's `stale_timeout_s`): a stamp from the future. It
/// is refused at input and, should the clock have gone back since (a bag
/// played again), left out of a cycle.
pub fn ahead(stamp: Time, now: Time, tolerance: f64) -> Option<f64> {
    let ahead = age(stamp, now);
    (ahead > tolerance).then_some(ahead)
}

/// Refuses a stamp from the future (beyond `tolerance` s of `received`),
/// which would otherwise shut out every later, correctly stamped sample as
/// out of order, and one older than the `last` accepted.
fn in_order(stamp: Time, last: Option<Time>, received: Time, tolerance: f64) -> Result<(), InputError> {
    if stamp.to_nanos() < 0 {
        return Err(InputError::NegativeStamp(secs(stamp)));
    }
    if let Some(by) = ahead(stamp, received, tolerance) {
        return Err(InputError::FutureStamp(by));
    }
    match last {
        Some(last) if stamp < last => Err(InputError::OutOfOrder {
            got: secs(stamp),
            last: secs(last),
        }),
        _ => Ok(()),
    }
}

/// Stores an accepted sample in `slot`, clearing the standing refusal, or
/// records why one was refused; `true` if refused. An out-of-order sample
/// leaves the newer one in place, and with `keep` also a standing refusal
/// (a pose: the cycle ignores out-of-order refusals, so a refused newest
/// pose must not be masked by one).
fn settle<S>(
    got: Result<S, InputError>,
    (slot, refused): (&mut Option<S>, &mut Option<Rejection>),
    stamp: Time,
    keep: bool,
) -> bool {
    match got {
        Ok(s) => {
            *slot = Some(s);
            *refused = None;
            false
        }
        Err(why @ InputError::OutOfOrder { .. }) if keep => {
            refused.get_or_insert(Rejection { stamp, why });
            true
        }
        Err(why) => {
            *refused = Some(Rejection { stamp, why });
            true
        }
    }
}

impl Track {
    fn accept_pose(&mut self, got: Result<PoseState, InputError>, stamp: Time, received: Time, config: &NodeConfig) {
        let last = self.pose.map(|p| p.stamp);
        let got = got.and_then(|s| in_order(s.stamp, last, received, config.stale_timeout_s).map(|_| s));
        let got = got.map(|mut s| {
            s.track_velocity = self.pose.and_then(|prev| {
                let dt = age(s.stamp, prev.stamp);
                if dt <= 0.0 {
                    // The same instant again: the estimate stands.
                    prev.track_velocity
                } else if dt <= config.stale_timeout_s {
                    Some(std::array::from_fn(|d| (s.position[d] - prev.position[d]) / dt))
                } else {
                    None
                }
            });
            s
        });
        self.rejections += u64::from(settle(got, (&mut self.pose, &mut self.pose_rejected), stamp, true));
    }

    /// A `geometry_msgs/msg/PoseStamped` arrived; `received` is the node's
    /// clock at arrival, standing in for an unset stamp.
    pub fn on_pose(&mut self, msg: &PoseStamped, received: Time, config: &NodeConfig) {
        let stamp = stamp_or(msg.header.stamp, received);
        let s = pose_state(stamp, &msg.header.frame_id, &msg.pose, None, config);
        self.accept_pose(s, stamp, received, config);
    }

    /// A `nav_msgs/msg/Odometry` arrived.
    pub fn on_odometry(&mut self, msg: &Odometry, received: Time, config: &NodeConfig) {
        let stamp = stamp_or(msg.header.stamp, received);
        let v = msg.twist.twist.linear;
        let s = pose_state(
            stamp,
            &msg.header.frame_id,
            &msg.pose.pose,
            Some([v.x, v.y, v.z]),
            config,
        );
        self.accept_pose(s, stamp, received, config);
    }

    /// A `sensor_msgs/msg/Range` arrived.
    pub fn on_range(&mut self, msg: &Range, received: Time, config: &NodeConfig) {
        let stamp = stamp_or(msg.header.stamp, received);
        let r = msg.range;
        let got = if r.is_nan() {
            Err(InputError::NonFinite("range"))
        } else if r == f32::NEG_INFINITY {
            Err(InputError::TooClose)
        } else if r <= 0.0 || r < msg.min_range {
            Err(InputError::BelowMinRange {
                range: r,
                min: msg.min_range,
            })
        } else {
            let beyond = r == f32::INFINITY || (msg.max_range > 0.0 && r > msg.max_range);
            Ok(HeightState {
                stamp,
                height: (!beyond).then_some(f64::from(r)),
            })
        };
        let last = self.height.map(|h| h.stamp);
        let got = got.and_then(|h| in_order(h.stamp, last, received, config.stale_timeout_s).map(|_| h));
        self.rejections += u64::from(settle(got, (&mut self.height, &mut self.height_rejected), stamp, false));
    }

    /// An input that could not even be decoded: refused like a bad one
    /// (`pose`: a pose or odometry; else a range).
    pub fn refuse(&mut self, pose: bool, received: Time, why: InputError) {
        let r = Some(Rejection { stamp: received, why });
        if pose {
            self.pose_rejected = r;
        } else {
            self.height_rejected = r;
        }
        self.rejections += 1;
    }
}

/// An input message, decoded. Moved once per arrival, so the odometry
/// variant's size (two covariances) costs nothing worth a box.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum InputMsg {
    Pose(PoseStamped),
    Odometry(Odometry),
    Range(Range),
}

fn stamp_or(stamp: Time, received: Time) -> Time {
    if stamp.is_zero() { received } else { stamp }
}

/// Age of a stamp at `now`, seconds.
pub fn age(now: Time, stamp: Time) -> f64 {
    (now.to_nanos() - stamp.to_nanos()) as f64 * 1e-9
}

/// Every configured aircraft's track, in `aircraft_ids` order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inputs {
    pub tracks: Vec<Track>,
}

impl Inputs {
    pub fn new(config: &NodeConfig) -> Self {
        Inputs {
            tracks: vec![Track::default(); config.aircraft_ids.len()],
        }
    }

    /// Hands `msg` to the track of `aircraft`; `received` is the node's
    /// clock at arrival.
    pub fn apply(&mut self, aircraft: usize, msg: &InputMsg, received: Time, config: &NodeConfig) {
        let t = &mut self.tracks[aircraft];
        match msg {
            InputMsg::Pose(m) => t.on_pose(m, received, config),
            InputMsg::Odometry(m) => t.on_odometry(m, received, config),
            InputMsg::Range(m) => t.on_range(m, received, config),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::msgs::{Header, Quaternion};

    /// The stamp of the test poses, and when they arrive.
    const ONE: Time = Time { sec: 1, nanosec: 0 };

    fn pose(frame: &str, p: [f64; 3], [x, y, z, w]: [f64; 4]) -> PoseStamped {
        PoseStamped::new(frame, ONE, p, Quaternion { x, y, z, w })
    }

    #[test]
    fn ned_pose_becomes_enu() {
        let c = NodeConfig::default();
        let mut t = Track::default();
        // NED: 10 m north, 3 m east, 20 m up; yaw 90° (heading east).
        let h = std::f64::consts::FRAC_PI_4;
        t.on_pose(
            &pose("world_ned", [10.0, 3.0, -20.0], [0.0, 0.0, h.sin(), h.cos()]),
            ONE,
            &c,
        );
        let s = t.pose.unwrap();
        assert_eq!(s.position, [3.0, 10.0, 20.0]);
        // Heading east in ENU is +x.
        assert!((s.forward[0] - 1.0).abs() < 1e-12 && s.forward[1].abs() < 1e-12);
    }

    #[test]
    fn bad_poses_are_refused_and_named() {
        let c = NodeConfig::default();
        let mut t = Track::default();
        t.on_pose(&pose("world", [f64::NAN, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]), ONE, &c);
        assert_eq!(t.pose_rejected.as_ref().unwrap().why, InputError::NonFinite("position"));
        t.on_pose(&pose("world", [0.0; 3], [0.0; 4]), ONE, &c);
        assert_eq!(t.pose_rejected.as_ref().unwrap().why, InputError::ZeroQuaternion);
        t.on_pose(&pose("map", [0.0; 3], [0.0, 0.0, 0.0, 1.0]), ONE, &c);
        assert!(matches!(
            t.pose_rejected.as_ref().unwrap().why,
            InputError::UnknownFrame { .. }
        ));
        assert!(t.pose.is_none());
        assert_eq!(t.rejections, 3);
        t.on_pose(&pose("world", [1.0, 2.0, 3.0], [0.0, 0.0, 0.0, 1.0]), ONE, &c);
        assert!(t.pose_rejected.is_none() && t.pose.is_some());
    }

    #[test]
    fn ranges_follow_rep_117() {
        let mut t = Track::default();
        let (c, now) = (NodeConfig::default(), Time { sec: 3, nanosec: 0 });
        let r = |range: f32, sec: i32| Range {
            header: Header {
                stamp: Time { sec, nanosec: 0 },
                frame_id: "alt".into(),
            },
            max_range: 100.0,
            range,
            ..Range::default()
        };
        t.on_range(&r(12.5, 1), now, &c);
        assert_eq!(t.height.unwrap().height, Some(12.5));
        t.on_range(&r(f32::INFINITY, 2), now, &c);
        assert_eq!(t.height.unwrap().height, None);
        t.on_range(&r(-1.0, 3), now, &c);
        assert_eq!(
            t.height_rejected.as_ref().unwrap().why,
            InputError::BelowMinRange { range: -1.0, min: 0.0 }
        );
        // Zero, and below the sensor's own minimum, are invalid too.
        for (range, min, stamp) in [(0.0, 0.0, 4), (0.2, 0.5, 5)] {
            let mut m = r(range, stamp);
            m.min_range = min;
            t.on_range(&m, now, &c);
            assert_eq!(
                t.height_rejected.as_ref().unwrap().why,
                InputError::BelowMinRange { range, min }
            );
        }
        t.on_range(&r(5.0, 1), now, &c);
        assert!(matches!(
            t.height_rejected.as_ref().unwrap().why,
            InputError::OutOfOrder { .. }
        ));
        assert_eq!(t.height.unwrap().stamp.sec, 2);
        // A stamp from the future is refused and shuts nothing out.
        t.on_range(&r(5.0, 1000), now, &c);
        assert!(matches!(
            t.height_rejected.as_ref().unwrap().why,
            InputError::FutureStamp(_)
        ));
        t.on_range(&r(6.0, 3), now, &c);
        assert_eq!(t.height.unwrap().height, Some(6.0));
    }
}
