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
    /// Seconds component, valid over all `i32` values.
    pub sec: i32,
    /// Nanoseconds component, in `[0, 1e9)`, added to `sec`.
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
    /// Nanoseconds since the epoch (negative: before), the inverse of
    /// [`Time::from_nanos`].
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
    /// Seconds component, valid over all `i32` values.
    pub sec: i32,
    /// Nanoseconds component, in `[0, 1e9)`, added to `sec`.
    pub nanosec: u32,
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Timestamp of the data, in seconds and nanoseconds.
    pub stamp: Time,
    /// Transform frame with which the data is associated.
    pub frame_id: String,
}

/// `std_msgs/msg/Float64`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Float64 {
    /// The number (the node publishes a wing's drag ratio in it).
    pub data: f64,
}

/// `std_msgs/msg/ColorRGBA`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ColorRgba {
    /// Red, in `[0, 1]`.
    pub r: f32,
    /// Green, in `[0, 1]`.
    pub g: f32,
    /// Blue, in `[0, 1]`.
    pub b: f32,
    /// Alpha (opacity), in `[0, 1]`: 0 transparent, 1 opaque.
    pub a: f32,
}

/// `geometry_msgs/msg/Point`, also `Vector3`'s layout.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x coordinate, m for a position (as a `Vector3`: its x component).
    pub x: f64,
    /// y coordinate, m for a position (as a `Vector3`: its y component).
    pub y: f64,
    /// z coordinate, m for a position (as a `Vector3`: its z component).
    pub z: f64,
}

/// `geometry_msgs/msg/Vector3`.
pub type Vector3 = Point;

/// `geometry_msgs/msg/Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x component of the vector part.
    pub x: f64,
    /// y component of the vector part.
    pub y: f64,
    /// z component of the vector part.
    pub z: f64,
    /// Scalar part; 1 (with x, y, z 0) is no rotation.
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
    /// Position in free space, m.
    pub position: Point,
    /// Orientation in free space.
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Reference coordinate frame and timestamp of the pose.
    pub header: Header,
    /// The pose in `header.frame_id`.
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
    /// Reference coordinate frame and timestamp of the vector.
    pub header: Header,
    /// The vector in `header.frame_id`, anchored at the origin: only a
    /// transform's rotation applies to it.
    pub vector: Vector3,
}

/// `geometry_msgs/msg/Transform`: a child frame's origin and axes in its
/// parent's.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation of the child frame's origin from the parent's, m, in the
    /// parent frame.
    pub translation: Vector3,
    /// Rotation of the child frame's axes from the parent's.
    pub rotation: Quaternion,
}

/// `geometry_msgs/msg/TransformStamped`: `header.frame_id` the parent.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Timestamp of the transform; `frame_id` is the parent (reference) frame.
    pub header: Header,
    /// The frame id of the child frame to which this transform points.
    pub child_frame_id: String,
    /// Translation and rotation of `child_frame_id` from `header.frame_id`.
    pub transform: Transform,
}

/// `tf2_msgs/msg/TFMessage`, on `/tf` and `/tf_static`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    /// The transforms, each between one parent and one child frame.
    pub transforms: Vec<TransformStamped>,
}

/// `geometry_msgs/msg/Twist`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity, m/s.
    pub linear: Vector3,
    /// Angular velocity, rad/s.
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
    /// Position (m) and orientation.
    pub pose: Pose,
    /// Covariance of the pose: (x, y, z, rotation about X, about Y, about Z),
    /// fixed axes.
    pub covariance: Covariance,
}

/// `geometry_msgs/msg/TwistWithCovariance`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// Linear (m/s) and angular (rad/s) velocity.
    pub twist: Twist,
    /// Covariance of the twist: (x, y, z, rotation about X, about Y, about Z),
    /// fixed axes.
    pub covariance: Covariance,
}

/// `nav_msgs/msg/Odometry`: the pose in `header.frame_id`, the twist in
/// `child_frame_id` (the body).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Odometry {
    /// Timestamp, and the frame of the pose's parent.
    pub header: Header,
    /// Frame id the pose points to (the body); the twist is in this frame.
    pub child_frame_id: String,
    /// Estimated pose, typically relative to a fixed world frame.
    pub pose: PoseWithCovariance,
    /// Estimated linear and angular velocity, relative to `child_frame_id`.
    pub twist: TwistWithCovariance,
}

/// `sensor_msgs/msg/Range` (Jazzy: with `variance`). REP 117: `+inf` is
/// no return (beyond `max_range`), `-inf` too close.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Time the ranger returned the distance reading, and the sensor's frame.
    pub header: Header,
    /// Type of radiation the sensor uses: 0 ultrasound, 1 infrared.
    pub radiation_type: u8,
    /// Size of the arc the reading is valid for, rad, centred on the sensor's x
    /// axis.
    pub field_of_view: f32,
    /// Smallest distance the sensor reports, m.
    pub min_range: f32,
    /// Largest distance the sensor reports, m (equal to `min_range` for a
    /// fixed-distance ranger).
    pub max_range: f32,
    /// The distance read, m; values below `min_range` or above `max_range`
    /// should be discarded.
    pub range: f32,
    /// Variance of the reading, m²; 0 is variance unknown.
    pub variance: f32,
}

/// `rosgraph_msgs/msg/Clock`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// The current time.
    pub clock: Time,
}

/// `diagnostic_msgs/msg/KeyValue`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KeyValue {
    /// What to label the value when viewing.
    pub key: String,
    /// A value to track over time.
    pub value: String,
}

/// `diagnostic_msgs/msg/DiagnosticStatus`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    /// Level of operation: [`OK`](Self::OK), [`WARN`](Self::WARN),
    /// [`ERROR`](Self::ERROR) or [`STALE`](Self::STALE).
    pub level: u8,
    /// A description of the test or component reporting.
    pub name: String,
    /// A description of the status.
    pub message: String,
    /// A hardware unique string.
    pub hardware_id: String,
    /// Values associated with the status.
    pub values: Vec<KeyValue>,
}

impl DiagnosticStatus {
    /// Level: the component works.
    pub const OK: u8 = 0;
    /// Level: the component works, with a warning.
    pub const WARN: u8 = 1;
    /// Level: the component has an error.
    pub const ERROR: u8 = 2;
    /// Level: the component's status is stale (not reported recently).
    pub const STALE: u8 = 3;
}

/// `diagnostic_msgs/msg/DiagnosticArray`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticArray {
    /// Timestamp of the report.
    pub header: Header,
    /// The components being reported on.
    pub status: Vec<DiagnosticStatus>,
}

/// `sensor_msgs/msg/CompressedImage` (in a marker: its texture).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    /// Acquisition time of the image, and the camera's optical frame.
    pub header: Header,
    /// Format of the data, e.g. `jpeg`, `png` (its exact grammar depends on the
    /// image transport).
    pub format: String,
    /// Compressed image buffer.
    pub data: Vec<u8>,
}

/// `visualization_msgs/msg/UVCoordinate`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UvCoordinate {
    /// Horizontal location, as a fraction of the texture's width, in `[0, 1]`.
    pub u: f32,
    /// Vertical location, as a fraction of the texture's height, in `[0, 1]`.
    pub v: f32,
}

/// `visualization_msgs/msg/MeshFile`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshFile {
    /// File name, for debugging and for the extension that picks the parser.
    pub filename: String,
    /// The raw content of the mesh file.
    pub data: Vec<u8>,
}

/// `visualization_msgs/msg/Marker` (Jazzy).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Timestamp and frame of the marker.
    pub header: Header,
    /// Namespace of the object; with `id`, the object's unique name.
    pub ns: String,
    /// Object id, with `ns` the handle to modify or delete the object later.
    pub id: i32,
    /// Type of object: [`ARROW`](Self::ARROW), [`CUBE`](Self::CUBE) and so on.
    pub r#type: i32,
    /// Action to take: [`ADD`](Self::ADD) (add or modify), 2 (delete the object
    /// with this `ns` and `id`) or [`DELETEALL`](Self::DELETEALL).
    pub action: i32,
    /// Pose of the object in `header.frame_id`.
    pub pose: Pose,
    /// Scale of the object; 1, 1, 1 is the default (usually 1 m square).
    pub scale: Vector3,
    /// Color of the object, each component in `[0, 1]`.
    pub color: ColorRgba,
    /// How long the object lasts before it is deleted automatically; 0 is
    /// forever.
    pub lifetime: Duration,
    /// Whether the marker is retransformed into its frame every timestep.
    pub frame_locked: bool,
    /// Points in the marker's frame, m, for the types that use them (points,
    /// line strips and lists).
    pub points: Vec<Point>,
    /// One color per point (or none), for the types that use points.
    pub colors: Vec<ColorRgba>,
    /// Texture URI: a file for the resource retriever, or
    /// `embedded://texture_name` for `texture`.
    pub texture_resource: String,
    /// An image to load as the marker's texture, used iff `texture_resource` is
    /// embedded.
    pub texture: CompressedImage,
    /// Location of each vertex within the texture, in `[0, 1]`.
    pub uv_coordinates: Vec<UvCoordinate>,
    /// Text, only used for text markers.
    pub text: String,
    /// Mesh URI for mesh-resource markers: a file for the resource retriever,
    /// or `embedded://mesh_name` for `mesh_file`.
    pub mesh_resource: String,
    /// A mesh file sent in the message, used when `mesh_resource` is embedded.
    pub mesh_file: MeshFile,
    /// Whether a mesh-resource marker uses the materials embedded in its mesh.
    pub mesh_use_embedded_materials: bool,
}

impl Marker {
    /// Type: an arrow.
    pub const ARROW: i32 = 0;
    /// Type: a box, `scale` its sides.
    pub const CUBE: i32 = 1;
    /// Type: a cylinder along z, `scale.x` and `scale.y` its diameters,
    /// `scale.z` its height.
    pub const CYLINDER: i32 = 3;
    /// Type: a line segment between each pair of `points`.
    pub const LINE_LIST: i32 = 5;
    /// Type: text that always faces the viewer, `scale.z` the height of an
    /// uppercase "A".
    pub const TEXT_VIEW_FACING: i32 = 9;
    /// Action: add or modify the object.
    pub const ADD: i32 = 0;
    /// Action: delete every object (of `ns`, if given).
    pub const DELETEALL: i32 = 3;
}

/// `visualization_msgs/msg/MarkerArray`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MarkerArray {
    /// The markers, each added, modified or deleted by its `action`.
    pub markers: Vec<Marker>,
}

/// `formation_drag_msgs/msg/WingAdvice` (see `msg/msg/WingAdvice.msg`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WingAdvice {
    /// Aircraft id, as in the parameters.
    pub id: String,
    /// Status of the advice: one of the `STATUS_*` constants.
    pub status: u8,
    /// Why, when `status` is not OK or LEADER; else empty.
    pub message: String,
    /// C_D/C_D,s where the aircraft is now (trimmed): its induced drag in the
    /// formation over its induced drag alone, out of ground effect, at the same
    /// lift coefficient.
    pub drag_ratio: f64,
    /// Lift coefficient (trimmed).
    pub cl: f64,
    /// Trimmed angle of attack of the main surface, degrees.
    pub alpha_deg: f64,
    /// Rolling-moment coefficient C_l (positive right wing down).
    pub roll_moment: f64,
    /// Height above ground used, m (NaN: out of ground effect).
    pub height: f64,
    /// Age of the pose used, s.
    pub input_age: f64,
    /// Current offset from the leader's root quarter chord to this aircraft's,
    /// aft along the leader's flight path (downstream), m.
    pub dx: f64,
    /// Current offset to the leader's right (starboard), m.
    pub dy: f64,
    /// Current offset up, m.
    pub dz: f64,
    /// Recommended offset to the leader's right (starboard), m (`dx` is held).
    pub recommended_dy: f64,
    /// Recommended offset up, m (`dx` is held).
    pub recommended_dz: f64,
    /// Correction to fly, starboard positive: `recommended_dy` minus `dy`, m.
    pub correction_dy: f64,
    /// Correction to fly, up positive: `recommended_dz` minus `dz`, m.
    pub correction_dz: f64,
    /// C_D/C_D,s predicted at the recommended offset.
    pub predicted_drag_ratio: f64,
    /// Roll-trim aileron where the aircraft is now, degrees, starboard trailing
    /// edge down (0 unless `model.trim` is `lift_and_roll`).
    pub aileron_deg: f64,
    /// Total drag (C_D0 + k C_L² + C_Di) over the same alone, now: the
    /// fuel-flow ratio (NaN: no drag polar).
    pub total_drag_ratio: f64,
    /// Total-drag ratio predicted at the recommended offset.
    pub predicted_total_drag_ratio: f64,
    /// 1 − `predicted_total_drag_ratio`: the fuel-flow saving at the
    /// recommended offset, a fraction.
    pub predicted_fuel_saving: f64,
    /// Direction of the sweet spot's long axis, from +y towards +z, rad.
    pub sweet_spot_angle: f64,
    /// Long semi-axis of the region around the recommendation that keeps 90 %
    /// of the saving, m (local quadratic model; NaN until the recommendation
    /// has settled).
    pub sweet_spot_90_long: f64,
    /// Short semi-axis of the region that keeps 90 % of the saving, m.
    pub sweet_spot_90_short: f64,
    /// Long semi-axis of the region that keeps 50 % of the saving, m.
    pub sweet_spot_50_long: f64,
    /// Short semi-axis of the region that keeps 50 % of the saving, m.
    pub sweet_spot_50_short: f64,
}

impl WingAdvice {
    /// Advice converged inside the allowed region.
    pub const STATUS_OK: u8 = 0;
    /// The optimum lies on a dy/dz bound.
    pub const STATUS_AT_BOUND: u8 = 1;
    /// The optimum is further than one step: fly the correction, then
    /// re-advise.
    pub const STATUS_TRUST_REGION: u8 = 2;
    /// No offset meets the separation and roll limits.
    pub const STATUS_INFEASIBLE: u8 = 3;
    /// The optimiser failed to converge (stalled, or a numerical failure); the
    /// recommendation is its best point.
    pub const STATUS_NOT_CONVERGED: u8 = 4;
    /// The leader: no recommendation, its drag ratio only.
    pub const STATUS_LEADER: u8 = 5;
    /// No pose within `stale_timeout_s`: left out of the model.
    pub const STATUS_STALE: u8 = 6;
    /// The latest input was rejected (see `message`): left out of the model.
    pub const STATUS_INVALID_INPUT: u8 = 7;
    /// No pose received yet.
    pub const STATUS_NO_DATA: u8 = 8;
    /// The model could not be solved for this geometry (see `message`).
    pub const STATUS_MODEL_FAILED: u8 = 9;
    /// The optimiser is still moving the recommendation, as it does while the
    /// formation moves: fly it (`message`: its last step).
    pub const STATUS_SETTLING: u8 = 10;
    /// Nothing to advise yet: waiting for the leader's pose, or for the
    /// optimiser's first recommendation (see `message`).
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
    /// `stamp`: of the newest input used in the cycle; `frame_id`: the leader's
    /// flight-path frame the offsets are in.
    pub header: Header,
    /// Id of the formation's leader.
    pub leader_id: String,
    /// What the optimiser minimises:
    /// [`OBJECTIVE_FORMATION`](Self::OBJECTIVE_FORMATION) or
    /// [`OBJECTIVE_OWN`](Self::OBJECTIVE_OWN).
    pub objective: u8,
    /// Every configured aircraft, leader first.
    pub wings: Vec<WingAdvice>,
    /// Sum of the aircraft's induced drags in formation over the same sum
    /// flying alone, now.
    pub formation_drag_ratio: f64,
    /// The same sum ratio of induced drags at the recommended offsets.
    pub predicted_formation_drag_ratio: f64,
    /// Sum of the total drags (drag polars) in formation over the same sum
    /// flying alone, now: the fuel-flow ratio (NaN: no polar).
    pub formation_total_drag_ratio: f64,
    /// The same sum ratio of total drags at the recommended offsets.
    pub predicted_formation_total_drag_ratio: f64,
    /// Trimmed solves the optimiser used for the recommendation.
    pub evaluations: u32,
    /// Wall time of this cycle (its model, and the optimiser's step when
    /// inline), s.
    pub cycle_time: f64,
    /// `header.stamp` of the poses the recommendation was computed for (zero:
    /// none yet).
    pub recommendation_stamp: Time,
    /// `header.stamp` minus `recommendation_stamp`, s (NaN: no recommendation
    /// yet).
    pub recommendation_age: f64,
    /// Ticks of `rate_hz` skipped before this cycle because a cycle overran.
    pub skipped_ticks: u32,
}

impl FormationAdvice {
    /// Objective: minimise the formation's total drag.
    pub const OBJECTIVE_FORMATION: u8 = 0;
    /// Objective: each trailer minimises its own drag.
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
