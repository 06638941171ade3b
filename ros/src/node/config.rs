//! The node's configuration, typed: what the flat ROS parameters
//! ([`super::params`]) mean once assembled. Unknown keys are rejected, every
//! key has a default, and [`NodeConfig::validate`] checks values, naming the
//! parameter at fault.
//!
//! Lengths are metres, angles degrees, times seconds.

use std::collections::BTreeMap;

use documented::DocumentedFields;
use serde::{Deserialize, Serialize};

use formation_drag::InvalidValue;
use formation_drag::advice::{AdviceSettings, Objective, ValidSettings};
use formation_drag::geometry::{Planform, Spacing, SurfaceSpec, Wake};
use formation_drag::scene::{MIN_FORMATION_PANELS, NearField, Scene, Trim};
use formation_drag::solve::TrimRotation;
use formation_drag::vortex::RollupSettings;

/// A configuration value that cannot be used: the model's
/// [`InvalidValue`], its key a parameter's name.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("parameter {0}")]
pub struct ConfigError(#[from] pub InvalidValue);

impl ConfigError {
    /// Parameter `key`'s value is wrong because `why`.
    pub fn new(key: impl Into<String>, why: impl Into<String>) -> Self {
        ConfigError(InvalidValue::new(key, why))
    }
}

fn bad<T>(key: impl Into<String>, why: impl Into<String>) -> Result<T, ConfigError> {
    Err(ConfigError::new(key, why))
}

/// Which message carries each aircraft's pose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseSource {
    /// `geometry_msgs/msg/PoseStamped` on `<id>/<topics.pose>`.
    #[default]
    Pose,
    /// `nav_msgs/msg/Odometry` on `<id>/<topics.odom>`; its twist gives the
    /// leader's heading when it flies faster than `min_heading_speed`.
    Odom,
}

/// Where the height above ground comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AltitudeSource {
    /// The leader's `sensor_msgs/msg/Range` on `<id>/<topics.altitude>` (a
    /// radar altimeter), read as REP 117 says: `+inf` is no return (out of
    /// ground effect), `-inf` closer than the sensor measures (its
    /// `min_range`, flagged), a finite reading outside [`min_range`,
    /// `max_range`] invalid (discarded, flagged).
    #[default]
    Range,
    /// The leader's pose `z` above `ground_elevation` (world poses only).
    PoseZ,
    /// No ground: the formation flies out of ground effect.
    None,
}

/// How poses are expressed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseReference {
    /// Every pose in one world frame, `world_frame` (ENU), or
    /// `world_frame` + `_ned` (NED).
    #[default]
    World,
    /// Each trailer's pose in the leader's body frame, `leader_frame`
    /// (x forward, y left, z up) or `leader_frame` + `_ned` (x forward,
    /// y right, z down); the leader's own pose is not needed.
    Leader,
}

/// Reliability of the input subscriptions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputReliability {
    /// Sensor-data QoS: best effort, keep last.
    #[default]
    BestEffort,
    /// Reliable, keep last: lost samples are sent again; matches reliable
    /// publishers only.
    Reliable,
}

/// Topic names, relative to the node's namespace unless they start with
/// `/`. Per-aircraft topics are `<id>/<name>`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, DocumentedFields)]
#[serde(deny_unknown_fields, default)]
pub struct TopicParams {
    /// Each aircraft's pose input (geometry_msgs/msg/PoseStamped), under `<id>/`.
    pub pose: String,
    /// Each aircraft's odometry input (nav_msgs/msg/Odometry, `pose_source: odom`), under `<id>/`.
    pub odom: String,
    /// The leader's height above ground input (sensor_msgs/msg/Range), under `<id>/`.
    pub altitude: String,
    /// The formation's advice output (formation_drag_msgs/msg/FormationAdvice).
    pub advice: String,
    /// Each aircraft's drag ratio output (std_msgs/msg/Float64), under `<id>/`.
    pub drag_ratio: String,
    /// Each trailer's recommended offset output (geometry_msgs/msg/Vector3Stamped), under `<id>/`.
    pub recommended_offset: String,
    /// `<id>/<name>`: where a trailer is advised to fly, geometry_msgs/msg/PoseStamped in world_frame (ENU).
    pub formation_setpoint: String,
    /// The RViz markers output (visualization_msgs/msg/MarkerArray).
    pub markers: String,
    /// The diagnostics output (diagnostic_msgs/msg/DiagnosticArray).
    pub diagnostics: String,
}

impl Default for TopicParams {
    fn default() -> Self {
        TopicParams {
            pose: "pose".into(),
            odom: "odom".into(),
            altitude: "altitude".into(),
            advice: "drag_advice".into(),
            drag_ratio: "drag_ratio".into(),
            recommended_offset: "recommended_offset".into(),
            formation_setpoint: "formation_setpoint".into(),
            markers: "drag_markers".into(),
            diagnostics: "/diagnostics".into(),
        }
    }
}

/// One aircraft's wing: a single straight-tapered (or elliptic) lifting
/// surface whose root quarter chord is the point the pose gives.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, DocumentedFields)]
#[serde(deny_unknown_fields, default)]
pub struct WingParams {
    /// Tip-to-tip span, m.
    pub span: f64,
    /// Root chord, m.
    pub root_chord: f64,
    /// Tip chord over root chord.
    pub taper: f64,
    /// Quarter-chord sweep, degrees, positive aft.
    pub sweep_deg: f64,
    /// Dihedral, degrees, positive tip up.
    pub dihedral_deg: f64,
    /// Tip twist relative to the root, degrees, positive nose up.
    pub twist_deg: f64,
    /// Zero-lift angle of the sections (camber), degrees.
    pub zero_lift_alpha_deg: f64,
    /// The chord's spanwise law: `trapezoidal` (root to tip chord, linear)
    /// or `elliptic` (the root chord's ellipse; taper unused).
    pub planform: Planform,
    /// Angle of attack the leader flies at, degrees; a trailer's is trimmed
    /// to hold its lift coefficient, and this is the trim's start.
    pub alpha_deg: f64,
    /// Lift coefficient a trailer is trimmed to; 0: the leader's.
    pub cl_target: f64,
    /// Span of each aileron, a fraction of the semispan from the tip: what
    /// `model.trim: lift_and_roll` holds the wings level with.
    pub aileron_span: f64,
    /// Parasite drag coefficient of the aircraft's drag polar `C_D = C_D0 +
    /// k·C_L² + C_Di`, on the wing's area; 0: no polar (the total-drag and
    /// fuel fields are then NaN).
    pub cd0: f64,
    /// The polar's lift-dependent viscous factor `k` (with `cd0`).
    pub k_viscous: f64,
}

impl Default for WingParams {
    fn default() -> Self {
        WingParams {
            span: 10.0,
            root_chord: 1.0,
            taper: 1.0,
            sweep_deg: 0.0,
            dihedral_deg: 0.0,
            twist_deg: 0.0,
            zero_lift_alpha_deg: 0.0,
            planform: Planform::Trapezoidal,
            alpha_deg: 5.0,
            cl_target: 0.0,
            aileron_span: 0.25,
            cd0: 0.0,
            k_viscous: 0.0,
        }
    }
}

/// The lattice every wing is modelled with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, DocumentedFields)]
#[serde(deny_unknown_fields, default)]
pub struct ModelParams {
    /// Spanwise strips per wing.
    pub panels: usize,
    /// How the strips are spread along the span: `cosine` (dense at the
    /// tips), `cosine_midspan` (the same nodes, control points midway in y)
    /// or `uniform`.
    pub spacing: Spacing,
    /// The trailing vortices' path: `freestream` (along the chord to the
    /// trailing edge, then the free stream), `chord` (along the chord) or
    /// `rollup` (rolled up into two tip vortices: `rollup_distance`,
    /// `rollup_core`).
    pub wake: Wake,
    /// With `wake: rollup`, the roll-up distance behind each wing's
    /// trailing edge, spans; 0: Spreiter and Sacks's `0.28·A/C_L`.
    #[serde(with = "zero_is_none")]
    pub rollup_distance: Option<f64>,
    /// With `wake: rollup`, the rolled-up vortices' core radius, spans.
    pub rollup_core: f64,
    /// Which vortices' wash the near-field forces take: the node's default
    /// is the classical lifting line's, free of the kink artefact on a
    /// dihedral wing or winglets (a flat wing's figures are the same to
    /// the bit either way; docs/model.md, "Drag figures").
    pub near_field: NearField,
    /// How the trailers are trimmed: `constant_lift` (the paper's: pitched
    /// to hold their lift) or `lift_and_roll` (also held level by their
    /// ailerons, which costs induced drag; `advice.max_roll` then has
    /// nothing to bound and is refused).
    pub trim: Trim,
}

impl Default for ModelParams {
    fn default() -> Self {
        let r = RollupSettings::default();
        ModelParams {
            panels: 40,
            spacing: Spacing::Cosine,
            wake: Wake::Freestream,
            rollup_distance: r.distance,
            rollup_core: r.core,
            near_field: NearField::LiftingLine,
            trim: Trim::ConstantLift,
        }
    }
}

impl ModelParams {
    /// The scene's roll-up settings, checked.
    pub fn rollup(&self) -> Result<RollupSettings, ConfigError> {
        let r = RollupSettings {
            distance: self.rollup_distance,
            core: self.rollup_core,
        };
        r.validate_as(["model.rollup_distance", "model.rollup_core"])?;
        Ok(r)
    }
}

/// The optimiser's settings as ROS parameters: the library's
/// [`AdviceSettings`] itself, spelled for ROS by serde's remote derive, so
/// that the node holds one shape of them (the compiler checks that the
/// fields here are `AdviceSettings`' own). ROS parameters have no null: 0
/// switches the optional limits off. Lengths in leader spans, the core in
/// leader root chords. The doc comments here are what `ros2 param
/// describe` shows.
#[derive(Serialize, Deserialize, DocumentedFields)]
#[serde(remote = "AdviceSettings", deny_unknown_fields, default = "AdviceSettings::default")]
pub struct AdviceParams {
    /// What the advice minimises: `formation` (the total induced drag) or
    /// `own` (each trailer its own drag, the others held).
    pub objective: Objective,
    /// The lateral offsets a trailer may be advised to, [min, max], leader
    /// spans from the leader, positive starboard.
    #[serde(with = "min_max")]
    pub dy_range: [f64; 2],
    /// The vertical offsets a trailer may be advised to, [min, max], leader
    /// spans from the leader, positive up.
    #[serde(with = "min_max")]
    pub dz_range: [f64; 2],
    /// Keep every trailer's lateral offset and advise its height alone.
    pub hold_dy: bool,
    /// The farthest one advice moves a trailer, laterally and vertically
    /// each, leader spans (> 0).
    pub trust_radius: f64,
    /// The closest two aircraft's root quarter chords may be advised to,
    /// leader spans (their wings are kept clear of each other besides).
    pub min_separation: f64,
    /// Largest |rolling-moment coefficient| a trailer may be advised into;
    /// 0: no limit.
    #[serde(with = "zero_is_none")]
    pub max_roll: Option<f64>,
    /// Position error σ of the robust objective, spans; 0: nominal.
    #[serde(with = "zero_is_none")]
    pub robust_sigma: Option<f64>,
    /// The vortex core radius of the optimiser's model, leader root chords:
    /// it keeps a trailer's drag mesh-independent where the leader's wake
    /// crosses its wing.
    pub core_radius: f64,
    /// What the optimiser's trim turns: `normals` (the boundary condition,
    /// lattices held) or `geometry` (the lattices pitched).
    pub trim_rotation: TrimRotation,
    /// SQP iterations per optimisation (with `objective: own`, also the
    /// most rounds of the trailers' turns).
    pub max_iterations: usize,
    /// Converged when no offset changes by more than this, leader spans (> 0).
    pub tolerance: f64,
}

/// A `[min, max]` pair as a ROS parameter, a double array of any length:
/// one of another length is refused saying what the pair is.
mod min_max {
    use serde::de::Error;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[f64; 2], s: S) -> Result<S::Ok, S::Error> {
        v.as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        <[f64; 2]>::try_from(v.as_slice()).map_err(|_| D::Error::custom(format!("must be [min, max], got {v:?}")))
    }
}

/// An optional number as a ROS parameter, which has no null: 0 is none
/// (which the library's spelling cannot confuse: it refuses `Some(0)`).
mod zero_is_none {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(v.unwrap_or(0.0))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        let v = f64::deserialize(d)?;
        Ok((v != 0.0).then_some(v))
    }
}

/// Everything the node is told.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, DocumentedFields)]
#[serde(deny_unknown_fields, default)]
pub struct NodeConfig {
    /// Advice cycles per second.
    pub rate_hz: f64,
    /// Follow `/clock` (`rosgraph_msgs/msg/Clock`) instead of the wall
    /// clock, as with a bag played back or a simulator.
    pub use_sim_time: bool,
    /// An input older than this is stale: its aircraft is left out.
    pub stale_timeout_s: f64,
    /// (fixed) Aircraft ids, each with its topics under `<id>/`.
    pub aircraft_ids: Vec<String>,
    /// The id of the aircraft the others fly relative to.
    pub leader: String,
    /// (fixed) The message each aircraft's pose comes in: `pose`
    /// (geometry_msgs/msg/PoseStamped on `<id>/<topics.pose>`) or `odom`
    /// (nav_msgs/msg/Odometry on `<id>/<topics.odom>`).
    pub pose_source: PoseSource,
    /// (fixed) Where the leader's height above ground comes from: `range` (its
    /// sensor_msgs/msg/Range on `<id>/<topics.altitude>`), `pose_z` (its
    /// pose's z above `ground_elevation`) or `none` (out of ground effect).
    pub altitude_source: AltitudeSource,
    /// Height of the ground in the world frame (`altitude_source: pose_z`), m.
    pub ground_elevation: f64,
    /// How poses are expressed: `world` (every pose in `world_frame`) or
    /// `leader` (each trailer's in the leader's body frame, `leader_frame`).
    pub pose_reference: PoseReference,
    /// The frame world poses must be in (`_ned` appended: NED).
    pub world_frame: String,
    /// The frame relative poses must be in (`_ned` appended: FRD).
    pub leader_frame: String,
    /// Below this horizontal speed, m/s, the leader's heading is its yaw,
    /// not its velocity's direction.
    pub min_heading_speed: f64,
    /// The largest bank (roll) of a pose, degrees: beyond it the wing
    /// cannot carry the lift the model gives it level (at 60° its lift must
    /// be twice its weight; rolled 180° it pushes down), and the aircraft is
    /// left out, saying why. With relative poses, the bank relative to the
    /// leader's. 180: no limit.
    pub max_bank_deg: f64,
    /// The fastest a pose may move from the one before it, m/s (plus a
    /// metre of position noise): faster, it is refused as a second source
    /// for one aircraft. Above any speed the incompressible model is for.
    pub max_track_speed: f64,
    /// Move every aircraft's position to the newest pose stamp of the cycle
    /// along its velocity (odometry's twist with world poses; else the
    /// difference of its last two poses), so that poses published at
    /// different instants give the offsets of one instant: at 50 m/s, poses
    /// 50 ms apart otherwise put Δx 2.5 m off.
    pub time_align: bool,
    /// (fixed) Reliability of the input subscriptions: `best_effort` (sensor-data
    /// QoS) or `reliable`.
    pub input_reliability: InputReliability,
    /// (fixed) Depth of the keep-last history of the input subscriptions.
    pub input_depth: usize,
    /// (fixed) Publish a `visualization_msgs/msg/MarkerArray` for RViz.
    pub publish_markers: bool,
    /// (fixed) Topic names.
    pub topics: TopicParams,
    /// The lattice every wing is modelled with.
    pub model: ModelParams,
    /// (fixed) Every aircraft's wing, unless `aircraft.<id>` overrides it.
    pub wing: WingParams,
    /// Per-aircraft wings, keyed by id; keys not given come from `wing`.
    pub aircraft: BTreeMap<String, WingParams>,
    /// What the optimiser may advise.
    #[serde(with = "AdviceParams")]
    pub advice: AdviceSettings,
    /// How the optimiser runs beside the cycles.
    pub optimizer: OptimizerParams,
    /// `/diagnostics`, under diagnostic_updater's parameter names.
    pub diagnostic_updater: DiagnosticParams,
    /// (fixed) Start as a managed (lifecycle) node: unconfigured, publishing only once activated through ~/change_state.
    pub managed: bool,
}

/// How `/diagnostics` go out, as diagnostic_updater's parameters say it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, DocumentedFields)]
#[serde(deny_unknown_fields, default)]
pub struct DiagnosticParams {
    /// Seconds between two /diagnostics messages, on the node's clock (sim time with use_sim_time, bag time in the replay).
    pub period: f64,
    /// Prefix the status names with the node's fully qualified name (/namespace/name) instead of its name.
    pub use_fqn: bool,
}

impl Default for DiagnosticParams {
    fn default() -> Self {
        DiagnosticParams {
            period: 1.0,
            use_fqn: false,
        }
    }
}

/// How the optimiser runs beside the cycles, which publish every
/// aircraft's drag ratio at `rate_hz` whatever it does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, DocumentedFields)]
#[serde(deny_unknown_fields, default)]
pub struct OptimizerParams {
    /// (fixed) On the wall clock, run the optimiser in a background task that
    /// takes the newest cycle's formation each time it has a result, so
    /// that no cycle waits for it. With `use_sim_time`, and in the bag
    /// replay, it always runs inline: each cycle runs its next
    /// `iterations_per_cycle` iterations, so that the output depends on the
    /// inputs only.
    pub background: bool,
    /// SQP iterations per step of the optimiser (per cycle inline, per
    /// result in the background); each step goes on from the last.
    pub iterations_per_cycle: usize,
}

impl Default for OptimizerParams {
    fn default() -> Self {
        OptimizerParams {
            background: true,
            iterations_per_cycle: 2,
        }
    }
}

impl Default for NodeConfig {
    fn default() -> Self {
        NodeConfig {
            rate_hz: 20.0,
            use_sim_time: false,
            stale_timeout_s: 0.5,
            aircraft_ids: ["lead", "left1", "right1", "left2", "right2"]
                .map(String::from)
                .to_vec(),
            leader: "lead".into(),
            pose_source: PoseSource::Pose,
            altitude_source: AltitudeSource::Range,
            ground_elevation: 0.0,
            pose_reference: PoseReference::World,
            world_frame: "world".into(),
            leader_frame: "lead/base_link".into(),
            min_heading_speed: 1.0,
            max_bank_deg: 60.0,
            max_track_speed: 500.0,
            time_align: true,
            input_reliability: InputReliability::BestEffort,
            input_depth: 5,
            publish_markers: true,
            topics: TopicParams::default(),
            model: ModelParams::default(),
            wing: WingParams::default(),
            aircraft: BTreeMap::new(),
            advice: AdviceSettings::default(),
            optimizer: OptimizerParams::default(),
            diagnostic_updater: DiagnosticParams::default(),
            managed: false,
        }
    }
}

/// ROS 2 name tokens: a letter or underscore, then letters, digits, `_`.
fn is_name_token(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_ascii_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
        && !s.contains("__")
}

/// The cycle rates the node accepts, Hz: beyond them a period is not a
/// time a timer can keep (below, a cycle every few minutes at most; above,
/// a period shorter than a millisecond).
pub const RATE_HZ_RANGE: [f64; 2] = [0.01, 1000.0];

/// The input timeouts the node accepts, seconds.
pub const STALE_TIMEOUT_S_RANGE: [f64; 2] = [1e-3, 3600.0];

/// The bank limits the node accepts, degrees (180: none).
pub const MAX_BANK_DEG_RANGE: [f64; 2] = [1.0, 180.0];

/// The track-speed limits the node accepts, m/s.
pub const MAX_TRACK_SPEED_RANGE: [f64; 2] = [1.0, 1e5];

/// The SQP iterations per step the node accepts.
pub const ITERATIONS_PER_CYCLE_RANGE: [i64; 2] = [1, 1000];

/// The bounds of a parameter that has both, as its descriptor gives them to
/// `ros2 param describe`: the same constants [`NodeConfig::validate`]
/// checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Inclusive bounds of a double parameter, `[from, to]`.
    Float([f64; 2]),
    /// Inclusive bounds of an integer parameter, `[from, to]`.
    Integer([i64; 2]),
}

/// The range of the parameter `name`, where it is bounded at both ends.
pub fn range(name: &str) -> Option<Range> {
    Some(match name {
        "rate_hz" => Range::Float(RATE_HZ_RANGE),
        "stale_timeout_s" => Range::Float(STALE_TIMEOUT_S_RANGE),
        "max_bank_deg" => Range::Float(MAX_BANK_DEG_RANGE),
        "max_track_speed" => Range::Float(MAX_TRACK_SPEED_RANGE),
        "optimizer.iterations_per_cycle" => Range::Integer(ITERATIONS_PER_CYCLE_RANGE),
        "diagnostic_updater.period" => Range::Float(DIAGNOSTIC_PERIOD_RANGE),
        _ => return None,
    })
}

/// The description of the parameter `name` (dotted, as
/// [`super::params`] declares it): the doc comment of its field here, on
/// one line, so that the two cannot drift apart. `None` for a name no field
/// has.
pub fn description(name: &str) -> Option<String> {
    let doc = match name.split_once('.') {
        Some(("wing", _)) => {
            format!(
                "Every aircraft's wing, unless aircraft.<id> overrides it: {}",
                field_docs(name)?
            )
        }
        Some(("aircraft", rest)) => format!(
            "The wing of aircraft {}: {}",
            rest.split_once('.')?.0,
            field_docs(name)?
        ),
        _ => field_docs(name)?.to_owned(),
    };
    Some(doc.split_whitespace().collect::<Vec<_>>().join(" "))
}

/// The doc comment of the configuration field that parameter `name` sets
/// (`None`: no such field). `aircraft.<id>.<key>` is `WingParams`' `key`.
fn field_docs(name: &str) -> Option<&'static str> {
    match name.split_once('.') {
        None => NodeConfig::get_field_docs(name),
        Some(("topics", key)) => TopicParams::get_field_docs(key),
        Some(("model", key)) => ModelParams::get_field_docs(key),
        Some(("advice", key)) => AdviceParams::get_field_docs(key),
        Some(("optimizer", key)) => OptimizerParams::get_field_docs(key),
        Some(("diagnostic_updater", key)) => DiagnosticParams::get_field_docs(key),
        Some(("wing", key)) => WingParams::get_field_docs(key),
        Some(("aircraft", rest)) => WingParams::get_field_docs(rest.split_once('.').map_or("", |(_, key)| key)),
        Some(_) => return None,
    }
    .ok()
}

/// How a field's doc comment marks a parameter fixed once the node runs
/// (one that creates or names DDS entities, or only seeds others at
/// start-up): its first word. The marker is the type's, so a field and its
/// mutability are declared in one place, and `ros2 param describe` shows it.
pub const FIXED: &str = "(fixed)";

/// Whether parameter `name` is fixed once the node runs: its field's doc
/// comment, or that of a group it belongs to (`topics`, `wing`), begins
/// with [`FIXED`].
pub fn is_fixed(name: &str) -> bool {
    let ends = name.match_indices('.').map(|(i, _)| i).chain([name.len()]);
    ends.filter_map(|end| field_docs(&name[..end]))
        .any(|doc| doc.starts_with(FIXED))
}

/// The diagnostics periods the node accepts, seconds.
pub const DIAGNOSTIC_PERIOD_RANGE: [f64; 2] = [1e-3, 3600.0];

/// `Ok` when `v` lies in `range`, else an error naming `key`.
pub fn within(key: &str, v: f64, [lo, hi]: [f64; 2]) -> Result<(), ConfigError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        bad(key, format!("must be between {lo} and {hi}, got {v}"))
    }
}

impl NodeConfig {
    /// Checks every value; the error names the parameter.
    pub fn validate(&self) -> Result<(), ConfigError> {
        within("rate_hz", self.rate_hz, RATE_HZ_RANGE)?;
        match self.model.trim {
            Trim::None => {
                return bad(
                    "model.trim",
                    "none: a drag ratio compares drags at one lift; constant_lift or lift_and_roll",
                );
            }
            Trim::LiftAndRoll if self.advice.max_roll.is_some() => {
                return bad(
                    "advice.max_roll",
                    "bounds an untrimmed rolling moment, which model.trim: lift_and_roll holds at zero: set it to 0",
                );
            }
            _ => {}
        }
        within("stale_timeout_s", self.stale_timeout_s, STALE_TIMEOUT_S_RANGE)?;
        let [lo, hi] = ITERATIONS_PER_CYCLE_RANGE;
        let n = self.optimizer.iterations_per_cycle;
        if !i64::try_from(n).is_ok_and(|n| (lo..=hi).contains(&n)) {
            return bad(
                "optimizer.iterations_per_cycle",
                format!("must be between {lo} and {hi}, got {n}"),
            );
        }
        if !(self.min_heading_speed.is_finite() && self.min_heading_speed >= 0.0) {
            return bad(
                "min_heading_speed",
                format!("must be finite and ≥ 0, got {}", self.min_heading_speed),
            );
        }
        within("max_bank_deg", self.max_bank_deg, MAX_BANK_DEG_RANGE)?;
        within("max_track_speed", self.max_track_speed, MAX_TRACK_SPEED_RANGE)?;
        within(
            "diagnostic_updater.period",
            self.diagnostic_updater.period,
            DIAGNOSTIC_PERIOD_RANGE,
        )?;
        if !self.ground_elevation.is_finite() {
            return bad("ground_elevation", "must be finite");
        }
        if self.aircraft_ids.is_empty() {
            return bad("aircraft_ids", "must list at least the leader");
        }
        for (i, id) in self.aircraft_ids.iter().enumerate() {
            if !is_name_token(id) {
                return bad(
                    "aircraft_ids",
                    format!("`{id}` is not a ROS name token (letters, digits, _)"),
                );
            }
            if self.aircraft_ids[..i].contains(id) {
                return bad("aircraft_ids", format!("`{id}` is listed twice"));
            }
        }
        if !self.aircraft_ids.contains(&self.leader) {
            return bad("leader", format!("`{}` is not in aircraft_ids", self.leader));
        }
        if let Some(id) = self.aircraft.keys().find(|id| !self.aircraft_ids.contains(id)) {
            return bad(format!("aircraft.{id}"), "names an aircraft not in aircraft_ids");
        }
        if self.pose_reference == PoseReference::Leader && self.altitude_source == AltitudeSource::PoseZ {
            return bad("altitude_source", "pose_z needs world poses (pose_reference: world)");
        }
        for (k, f) in [("world_frame", &self.world_frame), ("leader_frame", &self.leader_frame)] {
            if f.is_empty() {
                return bad(k, "must not be empty");
            }
        }
        if self.input_depth == 0 {
            return bad("input_depth", "must be at least 1");
        }
        let t = &self.topics;
        for (k, v) in [
            ("pose", &t.pose),
            ("odom", &t.odom),
            ("altitude", &t.altitude),
            ("advice", &t.advice),
            ("drag_ratio", &t.drag_ratio),
            ("recommended_offset", &t.recommended_offset),
            ("formation_setpoint", &t.formation_setpoint),
            ("markers", &t.markers),
            ("diagnostics", &t.diagnostics),
        ] {
            let body = v.strip_prefix('/').unwrap_or(v);
            if body.is_empty() || !body.split('/').all(is_name_token) {
                return bad(format!("topics.{k}"), format!("`{v}` is not a valid topic name"));
            }
        }
        // Topics that collide once resolved are refused where the names
        // are known: `topics::check`.
        if self.model.panels < MIN_FORMATION_PANELS {
            return bad(
                "model.panels",
                format!(
                    "must be at least {MIN_FORMATION_PANELS}, got {}: with fewer strips a trailer's ratio at tip overlap can lose its sign (8 strips: -0.50 where 40 give 0.50)",
                    self.model.panels
                ),
            );
        }
        self.model.rollup()?;
        for id in &self.aircraft_ids {
            let spec = self.surface(id, [0.0; 3]);
            spec.validate()
                .map_err(|e| ConfigError::new(format!("aircraft.{id}"), e.to_string()))?;
            let w = self.wing_of(id);
            if !(w.cl_target.is_finite()) {
                return bad(format!("aircraft.{id}.cl_target"), "must be finite");
            }
            if w.cd0 == 0.0 && w.k_viscous != 0.0 {
                return bad(
                    format!("aircraft.{id}.k_viscous"),
                    "is a term of the drag polar: it needs a cd0 above 0",
                );
            }
        }
        self.advice_settings()?;
        Ok(())
    }

    /// The optimiser's settings, validated (their keys are the parameters'
    /// names: `advice.*`).
    pub fn advice_settings(&self) -> Result<ValidSettings, ConfigError> {
        Ok(self.advice.clone().validated()?)
    }

    /// The wing of aircraft `id`.
    pub fn wing_of(&self, id: &str) -> &WingParams {
        self.aircraft.get(id).unwrap_or(&self.wing)
    }

    /// The lifting surface of aircraft `id` with its root quarter chord at
    /// `position` (formation frame: x aft, y starboard, z up, m).
    pub fn surface(&self, id: &str, position: [f64; 3]) -> SurfaceSpec {
        let w = self.wing_of(id);
        SurfaceSpec {
            taper: w.taper,
            sweep_deg: w.sweep_deg,
            dihedral_deg: w.dihedral_deg,
            twist_deg: w.twist_deg,
            alpha_deg: w.alpha_deg,
            zero_lift_alpha_deg: w.zero_lift_alpha_deg,
            spacing: self.model.spacing,
            planform: w.planform,
            position,
            cl_target: (w.cl_target != 0.0).then_some(w.cl_target),
            aileron_span: w.aileron_span,
            cd0: (w.cd0 != 0.0).then_some(w.cd0),
            k_viscous: w.k_viscous,
            ..SurfaceSpec::rectangular(id, w.span, w.root_chord, self.model.panels)
        }
    }

    /// The model's scene of the aircraft `at` (id and root quarter chord,
    /// formation frame, m), the leader's wing `ground_height` m above the
    /// ground (none: no ground): the paper's singular model, which the
    /// advice flies with its own core (`advice.core_radius`) and trim
    /// rotation.
    pub fn scene(&self, at: &[(&str, [f64; 3])], ground_height: Option<f64>) -> Scene {
        Scene {
            wake: self.model.wake,
            // Checked with the configuration.
            rollup: self.model.rollup().unwrap_or_default(),
            core_radius: 0.0,
            core_model: Default::default(),
            ground_height,
            trim: self.model.trim,
            trim_rotation: Default::default(),
            near_field: self.model.near_field,
            leader: Some(self.leader.clone()),
            surfaces: at.iter().map(|(id, p)| self.surface(id, *p)).collect(),
        }
    }
}
