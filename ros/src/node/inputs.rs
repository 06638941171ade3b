//! The inputs of a cycle: each aircraft's latest pose and height, checked
//! on arrival and converted to ENU, with what was rejected and why.
//!
//! World poses are ENU (REP 103: x east, y north, z up; body x forward,
//! y left, z up) unless the frame id ends in `_ned` (x north, y east,
//! z down; body x forward, y right, z down). Relative poses are in the
//! leader's body frame and are stored as FLU.
//!
//! Each input is also checked against what the model can mean and against
//! the one before it: a position beyond what f64 resolves to the offsets'
//! precision ([`MAX_POSITION_M`]), a bank the modelled wing cannot carry
//! its lift in (`max_bank_deg`), and a jump from the last pose faster than
//! any aircraft flies (`max_track_speed`) or a second DDS publisher while
//! the first still publishes: two sources for one aircraft, whose poses,
//! alternating, would otherwise make the offsets jump between and beyond
//! both. Every string an input brings is repeated bounded and escaped
//! (`crate::bounded::echo`).

use nalgebra::{Quaternion as NQuat, UnitQuaternion, Vector3};

use super::config::{NodeConfig, PoseReference};
use super::msgs::{Odometry, Pose, PoseStamped, Range, Time};
use super::tf::{TfBuffer, TfError};
use crate::bounded::echo;

/// The largest |coordinate| of a position, m. f64 resolves 1e9 m to
/// 1.2e-7 m, far below any offset the advice gives; at 1e20 m it resolves
/// only 16 km, and the offsets would be whatever rounding made them. The
/// Earth's centre-fixed coordinates (6.4e6 m) pass.
pub const MAX_POSITION_M: f64 = 1e9;

/// What a pose may jump beyond `max_track_speed` × the time between two
/// poses, m: the noise of a position fix (GNSS, motion capture), so that a
/// fast rate of noisy poses is not taken for two sources.
pub const POSITION_NOISE_M: f64 = 1.0;

/// A DDS writer's GUID: who published a sample; `None` when unknown (a
/// bag's messages carry none).
pub type Writer = Option<[u8; 16]>;

/// Why an input was refused.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum InputError {
    /// A value of the message (named: `position`, `orientation`,
    /// `twist.linear`, `range`) is NaN or infinite.
    #[error("{0} is not finite")]
    NonFinite(&'static str),
    /// The orientation quaternion has zero length: no rotation.
    #[error("the orientation quaternion has zero length")]
    ZeroQuaternion,
    /// The pose's frame is neither the expected frame nor its `_ned` twin.
    #[error("frame `{got}` is not the expected `{expected}` or `{expected}_ned`")]
    UnknownFrame {
        /// The message's frame id, bounded and escaped.
        got: String,
        /// The frame expected (`world_frame` or `leader_frame`), without `_ned`.
        expected: String,
    },
    /// A finite range below the sensor's `min_range`, or not positive:
    /// invalid (REP 117).
    #[error("range {range} m is below min_range {min} m or not positive (REP 117: invalid, discarded)")]
    BelowMinRange {
        /// The range read, m.
        range: f32,
        /// The sensor's `min_range`, m.
        min: f32,
    },
    /// A finite range above the sensor's `max_range` (when positive): invalid
    /// (REP 117).
    #[error("range {range} m is above max_range {max} m (REP 117: invalid, discarded)")]
    AboveMaxRange {
        /// The range read, m.
        range: f32,
        /// The sensor's `max_range`, m.
        max: f32,
    },
    /// A −inf range (closer than the sensor measures) from a sensor whose
    /// `min_range` (m, the field) is not positive and finite, so no height
    /// to clamp it to.
    #[error("range reads -inf (closer than the sensor measures) but min_range is {0} m: no height to clamp it to")]
    NoMinRange(f32),
    /// A stamp older than the last accepted one of the same input.
    #[error("stamp {got:.3} s is older than the last accepted {last:.3} s")]
    OutOfOrder {
        /// The refused stamp, s since the epoch.
        got: f64,
        /// The last accepted stamp, s since the epoch.
        last: f64,
    },
    /// A stamp further ahead of the node's clock than `stale_timeout_s`, by
    /// the field's seconds.
    #[error("stamped {0:.3} s ahead of the node's clock (a wall stamp under sim time, or the reverse?)")]
    FutureStamp(f64),
    /// A stamp before the epoch, s (negative).
    #[error("stamp {0:.3} s is before the epoch")]
    NegativeStamp(f64),
    /// The message's bytes do not decode as its type; the decoder's error,
    /// bounded and escaped.
    #[error("the message does not decode: {0}")]
    Undecodable(String),
    /// The leader's pose `z` is not above `ground_elevation` (altitude from
    /// the pose); the field is how far below, m.
    #[error("the pose is {0:.3} m below the ground")]
    BelowGround(f64),
    /// A coordinate's magnitude, m, beyond [`MAX_POSITION_M`].
    #[error(
        "the position is {0:.3e} m from the frame's origin, beyond the {MAX_POSITION_M:e} m at which f64 still resolves the offsets"
    )]
    BeyondResolution(f64),
    /// A bank beyond `max_bank_deg`, in which the wing cannot carry the
    /// modelled lift.
    #[error("banked {bank_deg:.1}°, beyond max_bank_deg {limit}°: the wing cannot carry the modelled lift")]
    Bank {
        /// The pose's bank, degrees, positive right wing down (relative to
        /// the leader's for relative poses).
        bank_deg: f64,
        /// `max_bank_deg`, degrees.
        limit: f64,
    },
    /// A jump from the last pose faster than `max_track_speed` (plus
    /// [`POSITION_NOISE_M`]): two sources for one aircraft, or an outlier.
    #[error(
        "{jump:.3} m from the last pose in {dt:.3} s, faster than max_track_speed {limit} m/s: two sources for one aircraft?"
    )]
    Jump {
        /// Distance from the last pose, m.
        jump: f64,
        /// Time since the last pose, s (0 when the new one is not later).
        dt: f64,
        /// `max_track_speed`, m/s.
        limit: f64,
    },
    /// A second DDS publisher sends this aircraft's poses while the first
    /// still does.
    #[error("a second publisher sends this aircraft's poses while the first still does: two sources for one aircraft")]
    TwoWriters,
    /// A world pose in a frame that `tf` could not bring into `world_frame`.
    #[error("{0}")]
    NoTransform(TfError),
}

/// A pose accepted: position and body axes in ENU (world poses) or in the
/// leader's FLU body frame (relative poses), metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseState {
    /// Stamp of the pose (the node's clock at arrival when the header's was
    /// zero).
    pub stamp: Time,
    /// Position, m: ENU in `world_frame` (world poses), or FLU in the leader's
    /// body frame (relative poses).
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
    /// Stamp of the reading (the node's clock at arrival when the header's was
    /// zero).
    pub stamp: Time,
    /// Height above ground, m; `None`: no return (+inf), out of ground effect.
    pub height: Option<f64>,
    /// The reading was −inf, closer than the sensor measures (REP 117):
    /// `height` is the sensor's `min_range`, an upper bound of the true
    /// height, said as a warning in `/diagnostics`.
    pub clamped: bool,
}

/// An input refused, when.
#[derive(Clone, Debug, PartialEq)]
pub struct Rejection {
    /// Stamp of the refused input; the node's clock at arrival when it had
    /// none, or was refused undecoded or untransformed.
    pub stamp: Time,
    /// Why it was refused.
    pub why: InputError,
}

/// What is known of one aircraft.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Track {
    /// The newest pose accepted.
    pub pose: Option<PoseState>,
    /// The newest height accepted (`altitude_source: range`).
    pub height: Option<HeightState>,
    /// The newest pose input, when it was refused: the aircraft is left out
    /// until a good one arrives.
    pub pose_rejected: Option<Rejection>,
    /// The newest height input, when it was refused: the leader's leaves
    /// ground effect out until a good one arrives.
    pub height_rejected: Option<Rejection>,
    /// Inputs refused so far.
    pub rejections: u64,
    /// The stamp and position of the last pose that passed the checks of a
    /// message alone and its order, accepted or not: the next must not jump
    /// from it faster than `max_track_speed`.
    last_pose_in: Option<(Time, [f64; 3])>,
    /// The last publisher of a pose, and the node's clock then.
    last_writer: Option<([u8; 16], Time)>,
    /// Whether the log said already that a −inf range was clamped: it says
    /// so once, `/diagnostics` every time it reports the height.
    clamp_logged: bool,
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
            got: echo(frame_id),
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
    let far = p.x.abs().max(p.y.abs()).max(p.z.abs());
    if far > MAX_POSITION_M {
        return Err(InputError::BeyondResolution(far));
    }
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
    let bank_deg = bank(&rot).to_degrees();
    if bank_deg.abs() > config.max_bank_deg {
        return Err(InputError::Bank {
            bank_deg,
            limit: config.max_bank_deg,
        });
    }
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

/// The bank (roll about the body's x axis) of the body axes `rot` gives,
/// radians, positive right wing down, from −π to π; whatever the pitch, and
/// the same in ENU with FLU axes as in NED with FRD (the body's y axis,
/// left or right, rises or sinks with the bank as its z axis, up or down,
/// tilts). Relative poses give the bank relative to the leader's.
fn bank(rot: &UnitQuaternion<f64>) -> f64 {
    let (y, z) = (rot * Vector3::y(), rot * Vector3::z());
    y.z.atan2(z.z)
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
    /// Refuses a pose from a second publisher while the first still
    /// publishes (its last pose at most `stale_timeout_s` ago: a publisher
    /// that restarts later is a new source, not a second one).
    fn one_writer(&mut self, writer: Writer, received: Time, config: &NodeConfig) -> Result<(), InputError> {
        let Some(w) = writer else { return Ok(()) };
        match self.last_writer.replace((w, received)) {
            Some((other, at)) if other != w && age(received, at) <= config.stale_timeout_s => {
                Err(InputError::TwoWriters)
            }
            _ => Ok(()),
        }
    }

    /// Refuses a pose that jumps from the last one faster than
    /// `max_track_speed` (plus [`POSITION_NOISE_M`]). A lone outlier is
    /// refused, and the pose after it too; two sources, alternating, are
    /// refused for as long as both publish.
    fn no_jump(&mut self, s: &PoseState, config: &NodeConfig) -> Result<(), InputError> {
        let Some((t, p)) = self.last_pose_in.replace((s.stamp, s.position)) else {
            return Ok(());
        };
        let dt = age(s.stamp, t).max(0.0);
        let jump = (0..3).map(|d| (s.position[d] - p[d]).powi(2)).sum::<f64>().sqrt();
        if jump > config.max_track_speed * dt + POSITION_NOISE_M {
            return Err(InputError::Jump {
                jump,
                dt,
                limit: config.max_track_speed,
            });
        }
        Ok(())
    }

    fn accept_pose(
        &mut self,
        got: Result<PoseState, InputError>,
        (stamp, writer): (Time, Writer),
        received: Time,
        config: &NodeConfig,
    ) {
        let last = self.pose.map(|p| p.stamp);
        let got = got
            .and_then(|s| self.one_writer(writer, received, config).map(|_| s))
            .and_then(|s| in_order(s.stamp, last, received, config.stale_timeout_s).map(|_| s))
            .and_then(|s| self.no_jump(&s, config).map(|_| s));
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

    /// A `geometry_msgs/msg/PoseStamped` arrived from an unknown writer;
    /// `received` is the node's clock at arrival, standing in for an unset
    /// stamp.
    pub fn on_pose(&mut self, msg: &PoseStamped, received: Time, config: &NodeConfig) {
        self.on_pose_from(msg, None, received, config);
    }

    /// A `nav_msgs/msg/Odometry` arrived from an unknown writer.
    pub fn on_odometry(&mut self, msg: &Odometry, received: Time, config: &NodeConfig) {
        self.on_odometry_from(msg, None, received, config);
    }

    /// [`Track::on_pose`] from `writer`.
    pub fn on_pose_from(&mut self, msg: &PoseStamped, writer: Writer, received: Time, config: &NodeConfig) {
        let stamp = stamp_or(msg.header.stamp, received);
        let s = pose_state(stamp, &msg.header.frame_id, &msg.pose, None, config);
        self.accept_pose(s, (stamp, writer), received, config);
    }

    /// [`Track::on_odometry`] from `writer`.
    pub fn on_odometry_from(&mut self, msg: &Odometry, writer: Writer, received: Time, config: &NodeConfig) {
        let stamp = stamp_or(msg.header.stamp, received);
        let v = msg.twist.twist.linear;
        let s = pose_state(
            stamp,
            &msg.header.frame_id,
            &msg.pose.pose,
            Some([v.x, v.y, v.z]),
            config,
        );
        self.accept_pose(s, (stamp, writer), received, config);
    }

    /// A `sensor_msgs/msg/Range` arrived. REP 117: −inf is closer than the
    /// sensor measures, taken as `min_range` (clamped, and flagged); +inf
    /// is no return (out of ground effect); a finite reading outside
    /// [`min_range`, `max_range`] (`max_range` 0: unbounded), or not
    /// positive, is discarded and flagged.
    pub fn on_range(&mut self, msg: &Range, received: Time, config: &NodeConfig) {
        let stamp = stamp_or(msg.header.stamp, received);
        let got = height_of(msg).map(|(height, clamped)| HeightState { stamp, height, clamped });
        if let Ok(h) = &got
            && h.clamped
            && !std::mem::replace(&mut self.clamp_logged, true)
        {
            tracing::warn!(
                "an altitude reads -inf (closer than its sensor measures): the height is clamped to its min_range {} m",
                msg.min_range
            );
        }
        let last = self.height.map(|h| h.stamp);
        let got = got.and_then(|h| in_order(h.stamp, last, received, config.stale_timeout_s).map(|_| h));
        self.rejections += u64::from(settle(got, (&mut self.height, &mut self.height_rejected), stamp, false));
    }

    /// An input that could not even be decoded: refused like a bad one
    /// (`pose`: a pose or odometry; else a range).
    pub fn refuse(&mut self, pose: bool, received: Time, why: InputError) {
        let why = match why {
            InputError::Undecodable(s) => InputError::Undecodable(echo(&s)),
            why => why,
        };
        let r = Some(Rejection { stamp: received, why });
        if pose {
            self.pose_rejected = r;
        } else {
            self.height_rejected = r;
        }
        self.rejections += 1;
    }
}

/// The height a Range gives (REP 117), m, `None` beyond the sensor's
/// reach, and whether it was clamped to `min_range` from −inf.
fn height_of(msg: &Range) -> Result<(Option<f64>, bool), InputError> {
    let (r, min, max) = (msg.range, msg.min_range, msg.max_range);
    if r.is_nan() {
        Err(InputError::NonFinite("range"))
    } else if r == f32::NEG_INFINITY {
        if min > 0.0 && min.is_finite() {
            Ok((Some(f64::from(min)), true))
        } else {
            Err(InputError::NoMinRange(min))
        }
    } else if r == f32::INFINITY {
        Ok((None, false))
    } else if r <= 0.0 || r < min {
        Err(InputError::BelowMinRange { range: r, min })
    } else if max > 0.0 && r > max {
        Err(InputError::AboveMaxRange { range: r, max })
    } else {
        Ok((Some(f64::from(r)), false))
    }
}

/// An input message, decoded. Moved once per arrival, so the odometry
/// variant's size (two covariances) costs nothing worth a box.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum InputMsg {
    /// A `geometry_msgs/msg/PoseStamped`: a world or relative pose, as
    /// `pose_reference` says.
    Pose(PoseStamped),
    /// A `nav_msgs/msg/Odometry`: such a pose, and a velocity in the body
    /// frame.
    Odometry(Odometry),
    /// A `sensor_msgs/msg/Range`: a height above ground (REP 117).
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
    /// One track per aircraft, indexed as `aircraft_ids`.
    pub tracks: Vec<Track>,
}

impl Inputs {
    /// No input yet for any of `config`'s aircraft.
    pub fn new(config: &NodeConfig) -> Self {
        Inputs {
            tracks: vec![Track::default(); config.aircraft_ids.len()],
        }
    }

    /// Hands `msg`, published by `writer`, to the track of `aircraft`;
    /// `received` is the node's clock at arrival. A world pose in a frame
    /// other than `world_frame` is brought into it through `tf` first, or
    /// refused naming the frame.
    pub fn apply(
        &mut self,
        aircraft: usize,
        (msg, writer): (&InputMsg, Writer),
        received: Time,
        (config, tf): (&NodeConfig, &TfBuffer),
    ) {
        let t = &mut self.tracks[aircraft];
        let moved = match in_world(msg, tf, received, config) {
            Ok(moved) => moved,
            Err(why) => return t.refuse(true, received, why),
        };
        match moved.as_ref().unwrap_or(msg) {
            InputMsg::Pose(m) => t.on_pose_from(m, writer, received, config),
            InputMsg::Odometry(m) => t.on_odometry_from(m, writer, received, config),
            InputMsg::Range(m) => t.on_range(m, received, config),
        }
    }
}

/// `msg` with its pose in `world_frame` (ENU) when it is a world pose in
/// another frame, through `tf` at its stamp; `None`: as it is (in
/// `world_frame` or its `_ned` twin, relative, or a range).
fn in_world(
    msg: &InputMsg,
    tf: &TfBuffer,
    received: Time,
    config: &NodeConfig,
) -> Result<Option<InputMsg>, InputError> {
    let (header, pose) = match msg {
        InputMsg::Pose(m) => (&m.header, &m.pose),
        InputMsg::Odometry(m) => (&m.header, &m.pose.pose),
        InputMsg::Range(_) => return Ok(None),
    };
    if config.pose_reference != PoseReference::World || frame_is_ned(&header.frame_id, &config.world_frame).is_ok() {
        return Ok(None);
    }
    let world = config.world_frame.strip_suffix("_ned").unwrap_or(&config.world_frame);
    let stamp = stamp_or(header.stamp, received);
    let moved = tf
        .to_world(world, &header.frame_id, stamp, pose)
        .map_err(InputError::NoTransform)?;
    let mut msg = msg.clone();
    let (header, pose) = match &mut msg {
        InputMsg::Pose(m) => (&mut m.header, &mut m.pose),
        InputMsg::Odometry(m) => (&mut m.header, &mut m.pose.pose),
        InputMsg::Range(_) => return Ok(None),
    };
    header.frame_id = world.into();
    *pose = moved;
    Ok(Some(msg))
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

    /// REP 117's other readings: −inf is at or below the sensor's minimum
    /// (clamped to it, and said; refused when the sensor gives none), a
    /// finite reading above `max_range` is discarded and flagged, the last
    /// good height kept; `max_range` 0 bounds nothing.
    #[test]
    fn ranges_beyond_the_sensor_follow_rep_117() {
        let (c, now) = (NodeConfig::default(), Time { sec: 9, nanosec: 0 });
        let r = |range: f32, min: f32, max: f32, sec: i32| Range {
            header: Header {
                stamp: Time { sec, nanosec: 0 },
                frame_id: "alt".into(),
            },
            min_range: min,
            max_range: max,
            range,
            ..Range::default()
        };
        let mut t = Track::default();
        t.on_range(&r(f32::NEG_INFINITY, 0.25, 100.0, 1), now, &c);
        assert_eq!(
            (t.height, t.height_rejected.clone()),
            (
                Some(HeightState {
                    stamp: Time { sec: 1, nanosec: 0 },
                    height: Some(0.25),
                    clamped: true
                }),
                None
            )
        );
        t.on_range(&r(40.0, 0.25, 100.0, 2), now, &c);
        assert_eq!(
            (t.height.unwrap().height, t.height.unwrap().clamped),
            (Some(40.0), false)
        );
        t.on_range(&r(100.5, 0.25, 100.0, 3), now, &c);
        assert_eq!(
            t.height_rejected.as_ref().unwrap().why,
            InputError::AboveMaxRange {
                range: 100.5,
                max: 100.0
            }
        );
        assert_eq!(t.height.unwrap().height, Some(40.0));
        assert!(
            t.height_rejected
                .as_ref()
                .unwrap()
                .why
                .to_string()
                .contains("discarded")
        );
        t.on_range(&r(f32::NEG_INFINITY, 0.0, 100.0, 4), now, &c);
        assert_eq!(t.height_rejected.as_ref().unwrap().why, InputError::NoMinRange(0.0));
        t.on_range(&r(500.0, 0.25, 0.0, 5), now, &c);
        assert_eq!(
            (t.height.unwrap().height, t.height_rejected.clone()),
            (Some(500.0), None)
        );
        assert_eq!(t.rejections, 2);
    }

    fn at(sec: i32, nanosec: u32) -> Time {
        Time { sec, nanosec }
    }

    /// Two publishers for one id, their poses 2.6 m apart and stamped
    /// 0.2 ms apart (13 km/s between them): refused by their writers live,
    /// by the jump in a bag (no writers); one aircraft at 100 m/s and a
    /// publisher that restarts after the timeout pass.
    #[test]
    fn two_sources_for_one_aircraft_are_refused() {
        let c = NodeConfig::default();
        let p = |x: f64, t: Time| PoseStamped::new("world", t, [x, 0.0, 100.0], Quaternion::from_yaw(0.0));
        let (a, b) = (Some([1; 16]), Some([2; 16]));
        let (t0, t1) = (at(1, 0), at(1, 200_000));
        let mut live = Track::default();
        live.on_pose_from(&p(0.0, t0), a, t0, &c);
        live.on_pose_from(&p(2.6, t1), b, t1, &c);
        assert_eq!(live.pose_rejected.as_ref().unwrap().why, InputError::TwoWriters);
        assert_eq!(live.pose.unwrap().position[0], 0.0);
        let mut bag = Track::default();
        bag.on_pose(&p(0.0, t0), t0, &c);
        bag.on_pose(&p(2.6, t1), t1, &c);
        let why = &bag.pose_rejected.as_ref().unwrap().why;
        assert!(
            matches!(why, InputError::Jump { jump, .. } if (jump - 2.6).abs() < 1e-12),
            "{why}"
        );
        assert!(why.to_string().contains("max_track_speed 500"), "{why}");
        // One aircraft at 100 m/s, 20 poses a second: every pose taken.
        let mut one = Track::default();
        for k in 0..20u32 {
            let t = at(1, k * 50_000_000);
            one.on_pose_from(&p(5.0 * f64::from(k), t), a, t, &c);
            assert!(one.pose_rejected.is_none(), "{k}: {:?}", one.pose_rejected);
        }
        // Its publisher restarts (a new writer) after stale_timeout_s.
        let later = at(3, 0);
        one.on_pose_from(&p(95.0 + 100.0 * 2.05, later), b, later, &c);
        assert!(one.pose_rejected.is_none(), "{:?}", one.pose_rejected);
    }

    /// A wing rolled 180° or banked 90° cannot carry the modelled lift:
    /// refused with the bank and the limit; 30° of bank at 30° of pitch,
    /// in ENU and in NED, passes.
    #[test]
    fn attitudes_beyond_the_bank_limit_are_refused() {
        let c = NodeConfig::default();
        let (h, q) = (0.5f64, std::f64::consts::FRAC_PI_4);
        let refused = |frame: &str, quat: [f64; 4]| {
            let mut t = Track::default();
            t.on_pose(&pose(frame, [0.0; 3], quat), ONE, &c);
            t.pose_rejected.map(|r| r.why)
        };
        // Rolled 180° about x.
        let why = refused("world", [1.0, 0.0, 0.0, 0.0]).unwrap();
        assert!(
            matches!(why, InputError::Bank { bank_deg, limit: 60.0 } if (bank_deg.abs() - 180.0).abs() < 1e-9),
            "{why}"
        );
        assert!(why.to_string().contains("max_bank_deg 60"), "{why}");
        // Banked 90° right wing down, NED/FRD.
        let why = refused("world_ned", [q.sin(), 0.0, 0.0, q.cos()]).unwrap();
        assert!(
            matches!(why, InputError::Bank { bank_deg, .. } if (bank_deg - 90.0).abs() < 1e-9),
            "{why}"
        );
        // 30° bank then 30° pitch (body-fixed, roll first): fine in both.
        let r =
            UnitQuaternion::from_euler_angles(h * std::f64::consts::FRAC_PI_3, -h * std::f64::consts::FRAC_PI_3, 0.0);
        let quat = [r.i, r.j, r.k, r.w];
        assert_eq!(refused("world", quat), None);
        assert_eq!(refused("world_ned", quat), None);
        assert!((bank(&r).to_degrees() - 30.0).abs() < 1e-9);
    }

    /// Positions where f64 no longer resolves the offsets (1e20 m: 16 km
    /// steps) are refused; Earth-centred coordinates pass.
    #[test]
    fn positions_beyond_f64_resolution_are_refused() {
        let c = NodeConfig::default();
        let mut t = Track::default();
        t.on_pose(&pose("world", [1e20, 0.0, 10.0], [0.0, 0.0, 0.0, 1.0]), ONE, &c);
        assert_eq!(
            t.pose_rejected.as_ref().unwrap().why,
            InputError::BeyondResolution(1e20)
        );
        t.on_pose(&pose("world", [6.4e6, -3.0e6, 10.0], [0.0, 0.0, 0.0, 1.0]), ONE, &c);
        assert!(t.pose_rejected.is_none() && t.pose.is_some());
    }

    /// A 60 kB frame id with terminal escapes comes back in the refusal
    /// (which the advice, /diagnostics and the log repeat) cut to the echo
    /// limit and escaped; so does an undecodable message's complaint.
    #[test]
    fn input_strings_are_echoed_bounded_and_escaped() {
        let c = NodeConfig::default();
        let mut t = Track::default();
        let frame = format!("\u{1b}]0;owned\u{7}{}", "x".repeat(60_000));
        t.on_pose(&pose(&frame, [0.0; 3], [0.0, 0.0, 0.0, 1.0]), ONE, &c);
        let said = t.pose_rejected.as_ref().unwrap().why.to_string();
        assert!(said.len() < crate::bounded::ECHO_LIMIT + 80, "{} bytes", said.len());
        assert!(
            !said.contains('\u{1b}') && said.contains("\\u{1b}]0;owned\\u{7}x"),
            "{said}"
        );
        t.refuse(true, ONE, InputError::Undecodable("\u{1b}[2J".repeat(10_000)));
        let said = t.pose_rejected.as_ref().unwrap().why.to_string();
        assert!(
            said.len() < crate::bounded::ECHO_LIMIT + 40 && !said.contains('\u{1b}'),
            "{said}"
        );
    }
}
