//! The ROS 2 messages the node reads and writes, as serde structs whose
//! fields follow the `.msg` definitions of ROS 2 Jazzy one for one, in
//! order, so that their CDR encoding is the wire format. `formation_drag_msgs`
//! mirrors `msg/msg/*.msg` of this repository.
//!
//! Units are those of the messages: metres, radians, seconds.

use ros2_client::Message;
use serde::{Deserialize, Serialize, Serializer, de::Deserializer};

/// `builtin_interfaces/msg/Time`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// The time `nanos` nanoseconds after the epoch (negative: before).
    pub fn from_nanos(nanos: i64) -> Self {
        Time {
            sec: nanos.div_euclid(1_000_000_000) as i32,
            nanosec: nanos.rem_euclid(1_000_000_000) as u32,
        }
    }
    pub fn to_nanos(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }
    /// Zero is what an unset stamp reads as.
    pub fn is_zero(self) -> bool {
        self == Time::default()
    }
}

/// `builtin_interfaces/msg/Duration`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Duration {
    pub sec: i32,
    pub nanosec: u32,
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

/// `std_msgs/msg/Float64`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Float64 {
    pub data: f64,
}

/// `std_msgs/msg/ColorRGBA`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ColorRgba {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

/// `geometry_msgs/msg/Point`, also `Vector3`'s layout.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Vector3`.
pub type Vector3 = Point;

/// `geometry_msgs/msg/Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl Quaternion {
    /// A rotation by `yaw` rad about z.
    pub fn from_yaw(yaw: f64) -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: (yaw / 2.0).sin(),
            w: (yaw / 2.0).cos(),
        }
    }
}

/// `geometry_msgs/msg/Pose`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub position: Point,
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    pub header: Header,
    pub pose: Pose,
}

impl PoseStamped {
    /// The pose at `position` with `orientation` in `frame_id`, at `stamp`.
    pub fn new(frame_id: &str, stamp: Time, [x, y, z]: [f64; 3], orientation: Quaternion) -> Self {
        PoseStamped {
            header: Header {
                stamp,
                frame_id: frame_id.into(),
            },
            pose: Pose {
                position: Point { x, y, z },
                orientation,
            },
        }
    }
}

/// `geometry_msgs/msg/Vector3Stamped`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3Stamped {
    pub header: Header,
    pub vector: Vector3,
}

/// `geometry_msgs/msg/Transform`: a child frame's origin and axes in its
/// parent's.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    pub translation: Vector3,
    pub rotation: Quaternion,
}

/// `geometry_msgs/msg/TransformStamped`: `header.frame_id` the parent.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    pub header: Header,
    pub child_frame_id: String,
    pub transform: Transform,
}

/// `tf2_msgs/msg/TFMessage`, on `/tf` and `/tf_static`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    pub transforms: Vec<TransformStamped>,
}

/// `geometry_msgs/msg/Twist`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    pub linear: Vector3,
    pub angular: Vector3,
}

/// A row-major 6 × 6 covariance, `float64[36]`: a fixed array, which CDR
/// writes without a length (serde's derives stop at 32 elements).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Covariance([0.0; 36])
    }
}

impl Serialize for Covariance {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut t = s.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("36 float64")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Covariance, A::Error> {
                let mut c = [0.0; 36];
                for (i, v) in c.iter_mut().enumerate() {
                    *v = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(c))
            }
        }
        d.deserialize_tuple(36, Visit)
    }
}

/// `geometry_msgs/msg/PoseWithCovariance`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    pub pose: Pose,
    pub covariance: Covariance,
}

/// `geometry_msgs/msg/TwistWithCovariance`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    pub twist: Twist,
    pub covariance: Covariance,
}

/// `nav_msgs/msg/Odometry`: the pose in `header.frame_id`, the twist in
/// `child_frame_id` (the body).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Odometry {
    pub header: Header,
    pub child_frame_id: String,
    pub pose: PoseWithCovariance,
    pub twist: TwistWithCovariance,
}

/// `sensor_msgs/msg/Range` (Jazzy: with `variance`). REP 117: `+inf` is
/// no return (beyond `max_range`), `-inf` too close.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Range {
    pub header: Header,
    pub radiation_type: u8,
    pub field_of_view: f32,
    pub min_range: f32,
    pub max_range: f32,
    pub range: f32,
    pub variance: f32,
}

/// `rosgraph_msgs/msg/Clock`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    pub clock: Time,
}

/// `diagnostic_msgs/msg/KeyValue`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KeyValue {
    pub key: String,
    pub value: String,
}

/// `diagnostic_msgs/msg/DiagnosticStatus`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    pub level: u8,
    pub name: String,
    pub message: String,
    pub hardware_id: String,
    pub values: Vec<KeyValue>,
}

impl DiagnosticStatus {
    pub const OK: u8 = 0;
    pub const WARN: u8 = 1;
    pub const ERROR: u8 = 2;
    pub const STALE: u8 = 3;
}

/// `diagnostic_msgs/msg/DiagnosticArray`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticArray {
    pub header: Header,
    pub status: Vec<DiagnosticStatus>,
}

/// `sensor_msgs/msg/CompressedImage` (in a marker: its texture).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    pub header: Header,
    pub format: String,
    pub data: Vec<u8>,
}

/// `visualization_msgs/msg/UVCoordinate`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UvCoordinate {
    pub u: f32,
    pub v: f32,
}

/// `visualization_msgs/msg/MeshFile`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshFile {
    pub filename: String,
    pub data: Vec<u8>,
}

/// `visualization_msgs/msg/Marker` (Jazzy).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    pub header: Header,
    pub ns: String,
    pub id: i32,
    pub r#type: i32,
    pub action: i32,
    pub pose: Pose,
    pub scale: Vector3,
    pub color: ColorRgba,
    pub lifetime: Duration,
    pub frame_locked: bool,
    pub points: Vec<Point>,
    pub colors: Vec<ColorRgba>,
    pub texture_resource: String,
    pub texture: CompressedImage,
    pub uv_coordinates: Vec<UvCoordinate>,
    pub text: String,
    pub mesh_resource: String,
    pub mesh_file: MeshFile,
    pub mesh_use_embedded_materials: bool,
}

impl Marker {
    pub const ARROW: i32 = 0;
    pub const CUBE: i32 = 1;
    pub const CYLINDER: i32 = 3;
    pub const LINE_LIST: i32 = 5;
    pub const TEXT_VIEW_FACING: i32 = 9;
    pub const ADD: i32 = 0;
    pub const DELETEALL: i32 = 3;
}

/// `visualization_msgs/msg/MarkerArray`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MarkerArray {
    pub markers: Vec<Marker>,
}

/// `formation_drag_msgs/msg/WingAdvice` (see `msg/msg/WingAdvice.msg`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WingAdvice {
    pub id: String,
    pub status: u8,
    pub message: String,
    pub drag_ratio: f64,
    pub cl: f64,
    pub alpha_deg: f64,
    pub roll_moment: f64,
    pub height: f64,
    pub input_age: f64,
    pub dx: f64,
    pub dy: f64,
    pub dz: f64,
    pub recommended_dy: f64,
    pub recommended_dz: f64,
    pub correction_dy: f64,
    pub correction_dz: f64,
    pub predicted_drag_ratio: f64,
    pub aileron_deg: f64,
    pub total_drag_ratio: f64,
    pub predicted_total_drag_ratio: f64,
    pub predicted_fuel_saving: f64,
    pub sweet_spot_angle: f64,
    pub sweet_spot_90_long: f64,
    pub sweet_spot_90_short: f64,
    pub sweet_spot_50_long: f64,
    pub sweet_spot_50_short: f64,
}

impl WingAdvice {
    pub const STATUS_OK: u8 = 0;
    pub const STATUS_AT_BOUND: u8 = 1;
    pub const STATUS_TRUST_REGION: u8 = 2;
    pub const STATUS_INFEASIBLE: u8 = 3;
    pub const STATUS_NOT_CONVERGED: u8 = 4;
    pub const STATUS_LEADER: u8 = 5;
    pub const STATUS_STALE: u8 = 6;
    pub const STATUS_INVALID_INPUT: u8 = 7;
    pub const STATUS_NO_DATA: u8 = 8;
    pub const STATUS_MODEL_FAILED: u8 = 9;
    pub const STATUS_SETTLING: u8 = 10;
    pub const STATUS_WAITING: u8 = 11;

    /// Each status's name: its constant's, without `STATUS_`, in lower
    /// case. The one spelling of a status outside the message (echo's
    /// table, the replay's CSV, the docs).
    pub const STATUS_NAMES: [&'static str; 12] = [
        "ok",
        "at_bound",
        "trust_region",
        "infeasible",
        "not_converged",
        "leader",
        "stale",
        "invalid_input",
        "no_data",
        "model_failed",
        "settling",
        "waiting",
    ];

    /// The name of status code `status` (`unknown` for a code the message
    /// does not define, as from a newer node).
    pub fn status_name(status: u8) -> &'static str {
        Self::STATUS_NAMES
            .get(usize::from(status))
            .copied()
            .unwrap_or("unknown")
    }
}

/// `formation_drag_msgs/msg/FormationAdvice` (see
/// `msg/msg/FormationAdvice.msg`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FormationAdvice {
    pub header: Header,
    pub leader_id: String,
    pub objective: u8,
    pub wings: Vec<WingAdvice>,
    pub formation_drag_ratio: f64,
    pub predicted_formation_drag_ratio: f64,
    pub formation_total_drag_ratio: f64,
    pub predicted_formation_total_drag_ratio: f64,
    pub evaluations: u32,
    pub cycle_time: f64,
    pub recommendation_stamp: Time,
    pub recommendation_age: f64,
    pub skipped_ticks: u32,
}

impl FormationAdvice {
    pub const OBJECTIVE_FORMATION: u8 = 0;
    pub const OBJECTIVE_OWN: u8 = 1;
}

macro_rules! messages {
    ($($t:ty),* $(,)?) => { $(impl Message for $t {})* };
}
messages!(
    Time,
    Float64,
    PoseStamped,
    Vector3Stamped,
    Odometry,
    Range,
    Clock,
    DiagnosticArray,
    MarkerArray,
    FormationAdvice,
    TfMessage,
);
