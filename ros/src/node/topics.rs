//! The node's topics, resolved once for the live node and the replay: which
//! input each name carries, and where each output goes, with their ROS types.

use super::args::Naming;
use super::config::{NodeConfig, PoseSource};

/// A ROS message type, as `(package, Type)`.
pub type RosType = (&'static str, &'static str);

pub const POSE: RosType = ("geometry_msgs", "PoseStamped");
pub const ODOMETRY: RosType = ("nav_msgs", "Odometry");
pub const RANGE: RosType = ("sensor_msgs", "Range");
pub const CLOCK: RosType = ("rosgraph_msgs", "Clock");
pub const ADVICE: RosType = ("formation_drag_msgs", "FormationAdvice");
pub const FLOAT64: RosType = ("std_msgs", "Float64");
pub const VECTOR3_STAMPED: RosType = ("geometry_msgs", "Vector3Stamped");
pub const DIAGNOSTICS: RosType = ("diagnostic_msgs", "DiagnosticArray");
pub const MARKERS: RosType = ("visualization_msgs", "MarkerArray");

/// `package/msg/Type`, as bags name types.
pub fn type_name((package, ty): RosType) -> String {
    format!("{package}/msg/{ty}")
}

/// What an input topic carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Pose,
    Odometry,
    Range,
}

impl Kind {
    pub fn ros_type(self) -> RosType {
        match self {
            Kind::Pose => POSE,
            Kind::Odometry => ODOMETRY,
            Kind::Range => RANGE,
        }
    }
}

/// One input topic: its resolved name, what it carries, for which aircraft
/// (an index into `aircraft_ids`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputTopic {
    pub name: String,
    pub kind: Kind,
    pub aircraft: usize,
}

/// Every input topic: per aircraft its pose (or odometry) and altitude.
pub fn inputs(config: &NodeConfig, naming: &Naming) -> Vec<InputTopic> {
    let mut out = Vec::new();
    for (aircraft, id) in config.aircraft_ids.iter().enumerate() {
        let (pose, kind) = match config.pose_source {
            PoseSource::Pose => (&config.topics.pose, Kind::Pose),
            PoseSource::Odom => (&config.topics.odom, Kind::Odometry),
        };
        for (name, kind) in [(pose, kind), (&config.topics.altitude, Kind::Range)] {
            out.push(InputTopic {
                name: naming.resolve(&format!("{id}/{name}")),
                kind,
                aircraft,
            });
        }
    }
    out
}

/// The output topics, resolved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputTopics {
    pub advice: String,
    /// Per aircraft, in `aircraft_ids` order.
    pub drag_ratio: Vec<String>,
    pub offset: Vec<String>,
    pub diagnostics: String,
    /// Absent unless `publish_markers`.
    pub markers: Option<String>,
}

impl OutputTopics {
    pub fn new(config: &NodeConfig, naming: &Naming) -> Self {
        let per = |name: &str| {
            config
                .aircraft_ids
                .iter()
                .map(|id| naming.resolve(&format!("{id}/{name}")))
                .collect()
        };
        OutputTopics {
            advice: naming.resolve(&config.topics.advice),
            drag_ratio: per(&config.topics.drag_ratio),
            offset: per(&config.topics.recommended_offset),
            diagnostics: naming.resolve(&config.topics.diagnostics),
            markers: config.publish_markers.then(|| naming.resolve(&config.topics.markers)),
        }
    }
}
