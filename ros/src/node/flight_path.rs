//! The leader's flight-path frame in the world, as one cycle placed it:
//! what turns an offset (x aft, y starboard, z up, from the leader's root
//! quarter chord, m) into a world position, for the setpoints
//! (`<id>/formation_setpoint`).
//!
//! The frame's origin is the leader's position at the cycle's pose
//! instant (every pose moved to it, `time_align`), its x axis aft along
//! the leader's horizontal heading, z up, y starboard; world positions are
//! ENU (REP 103), in `world_frame` without a `_ned` suffix.

use super::config::NodeConfig;
use super::msgs::{PoseStamped, Quaternion, Time};

/// The frame id of the offsets: the leader's flight-path frame.
pub fn flight_path_frame(config: &NodeConfig) -> String {
    format!("{}/flight_path", config.leader)
}

/// The flight-path frame of one cycle, in world ENU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightPath {
    /// The leader's position, m.
    pub origin: [f64; 3],
    /// Unit horizontal vector (east, north) of the frame's x: aft along the
    /// leader's horizontal heading.
    pub aft: [f64; 2],
    /// Unit horizontal vector (east, north) of the frame's y: to the
    /// leader's right (starboard).
    pub starboard: [f64; 2],
    /// The instant of the poses it was placed from.
    pub stamp: Time,
}

impl FlightPath {
    /// The world position of `offset` (aft, starboard, up), m.
    pub fn to_world(self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        let (a, s, o) = (self.aft, self.starboard, self.origin);
        [o[0] + x * a[0] + y * s[0], o[1] + x * a[1] + y * s[1], o[2] + z]
    }

    /// The heading the frame flies, rad from east toward north (ENU yaw).
    pub fn yaw(&self) -> f64 {
        (-self.aft[1]).atan2(-self.aft[0])
    }
}

/// The world frame the node's world outputs are in: `world_frame`, ENU.
pub fn world_frame(config: &NodeConfig) -> &str {
    config.world_frame.strip_suffix("_ned").unwrap_or(&config.world_frame)
}

/// The setpoint of a trailer advised to fly at `offset` (aft, starboard,
/// up, m: [`super::wing::Wing::settled_target`]): that offset in the
/// world, level, heading along the flight path, stamped at the poses'
/// instant.
pub fn setpoint(path: &FlightPath, offset: [f64; 3], config: &NodeConfig) -> PoseStamped {
    PoseStamped::new(
        world_frame(config),
        path.stamp,
        path.to_world(offset),
        Quaternion::from_yaw(path.yaw()),
    )
}

#[cfg(test)]
impl FlightPath {
    /// The tests' frame: a leader at (100, 200, 50) heading north (aft
    /// south, starboard east), at 3 s.
    pub(crate) fn north_at_test_point() -> Self {
        FlightPath {
            origin: [100.0, 200.0, 50.0],
            aft: [0.0, -1.0],
            starboard: [1.0, 0.0],
            stamp: Time { sec: 3, nanosec: 0 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A leader at (100, 200, 50) heading north (aft is south, starboard
    /// east): 11 m aft, 8 m starboard, 1 m up is (108, 189, 51), heading
    /// 90°.
    #[test]
    fn offsets_land_where_the_flight_path_frame_puts_them() {
        let path = FlightPath::north_at_test_point();
        assert_eq!(path.to_world([11.0, 8.0, 1.0]), [108.0, 189.0, 51.0]);
        assert!((path.yaw() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        let c = NodeConfig {
            world_frame: "earth_ned".into(),
            ..NodeConfig::default()
        };
        let s = setpoint(&path, [11.0, 8.0, 1.0], &c);
        assert_eq!(s.header.frame_id, "earth");
        assert_eq!(s.header.stamp, path.stamp);
        assert_eq!(
            [s.pose.position.x, s.pose.position.y, s.pose.position.z],
            [108.0, 189.0, 51.0]
        );
        let h = std::f64::consts::FRAC_PI_4;
        assert!((s.pose.orientation.z - h.sin()).abs() < 1e-15 && (s.pose.orientation.w - h.cos()).abs() < 1e-15);
    }
}
