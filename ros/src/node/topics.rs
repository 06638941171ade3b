//! The node's topics, resolved once for the live node and the replay: which
//! input each name carries, and where each output goes, with their ROS types.
//! [`check`] refuses a configuration in which two of them, or one of them
//! and a topic every node has (`/rosout`, `/parameter_events`, `/clock`,
//! tf2's `/tf` and `/tf_static`), resolve to one name: two types on one topic fail in DDS, and one type
//! twice (two aircraft's poses on one topic, an output on an input) would
//! mix what should stay apart.

use super::args::Naming;
use super::config::{NodeConfig, PoseSource};

/// A ROS message type, as `(package, Type)`.
pub type RosType = (&'static str, &'static str);

/// `geometry_msgs/PoseStamped`: a pose input, and each trailer's setpoint
/// output.
pub const POSE: RosType = ("geometry_msgs", "PoseStamped");
/// `nav_msgs/Odometry`: a pose input with its velocity (`pose_source: odom`).
pub const ODOMETRY: RosType = ("nav_msgs", "Odometry");
/// `sensor_msgs/Range`: an altitude input, the height above ground.
pub const RANGE: RosType = ("sensor_msgs", "Range");
/// `rosgraph_msgs/Clock`: `/clock`, the time the node follows with
/// `use_sim_time`.
pub const CLOCK: RosType = ("rosgraph_msgs", "Clock");
/// `formation_drag_msgs/FormationAdvice`: the advice of each cycle.
pub const ADVICE: RosType = ("formation_drag_msgs", "FormationAdvice");
/// `std_msgs/Float64`: each aircraft's drag ratio output.
pub const FLOAT64: RosType = ("std_msgs", "Float64");
/// `geometry_msgs/Vector3Stamped`: each aircraft's recommended offset output.
pub const VECTOR3_STAMPED: RosType = ("geometry_msgs", "Vector3Stamped");
/// `diagnostic_msgs/DiagnosticArray`: the diagnostics.
pub const DIAGNOSTICS: RosType = ("diagnostic_msgs", "DiagnosticArray");
/// `visualization_msgs/MarkerArray`: the markers (`publish_markers`).
pub const MARKERS: RosType = ("visualization_msgs", "MarkerArray");
/// `rcl_interfaces/Log`: `/rosout`, every node's log.
pub const LOG: RosType = ("rcl_interfaces", "Log");
/// `rcl_interfaces/ParameterEvent`: `/parameter_events`, every node's parameter
/// changes.
pub const PARAMETER_EVENT: RosType = ("rcl_interfaces", "ParameterEvent");
/// `tf2_msgs/TFMessage`: on [`TF_TOPIC`] and [`TF_STATIC_TOPIC`].
pub const TF: RosType = ("tf2_msgs", "TFMessage");

/// tf2's topic of the transforms that change.
pub const TF_TOPIC: &str = "/tf";
/// tf2's topic of the transforms that do not change (transient local).
pub const TF_STATIC_TOPIC: &str = "/tf_static";

/// Two of the node's topics resolve to one name.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("topic `{name}` would be both {first} and {second}: give each a topic of its own")]
pub struct Collision {
    /// The resolved name.
    pub name: String,
    /// What the name was first, with the parameter (and the remap) that put
    /// it there, and its ROS type.
    pub first: String,
    /// What else it would be, described as `first` is.
    pub second: String,
}

/// `package/msg/Type`, as bags name types.
pub fn type_name((package, ty): RosType) -> String {
    format!("{package}/msg/{ty}")
}

/// What an input topic carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A `geometry_msgs/msg/PoseStamped` pose.
    Pose,
    /// A `nav_msgs/msg/Odometry`: pose and velocity.
    Odometry,
    /// A `sensor_msgs/msg/Range`: the height above ground.
    Range,
}

impl Kind {
    /// The ROS type the topic carries.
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
    /// The fully qualified name, namespace and remaps applied.
    pub name: String,
    /// What it carries.
    pub kind: Kind,
    /// The aircraft it is for, an index into `aircraft_ids`.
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
    /// `formation_drag_msgs/msg/FormationAdvice`: everything below, and more.
    pub advice: String,
    /// Per aircraft, in `aircraft_ids` order: `<id>/drag_ratio`,
    /// `std_msgs/msg/Float64`, its induced-drag ratio to flying solo now.
    pub drag_ratio: Vec<String>,
    /// `<id>/recommended_offset`, `geometry_msgs/msg/Vector3Stamped` in the
    /// leader's flight-path frame `<leader>/flight_path` (origin the
    /// leader's root quarter chord; x aft along its horizontal heading,
    /// y starboard, z up; m): x is the aircraft's *current* distance aft
    /// (the advice never moves it), y and z the *recommended* lateral and
    /// vertical offsets. The leader's is (0, 0, 0); NaN where unknown.
    pub offset: Vec<String>,
    /// `<id>/formation_setpoint`, `geometry_msgs/msg/PoseStamped` in
    /// `world_frame` (ENU, m): the world position of the recommended offset
    /// above (current x, recommended y and z), level and heading with the
    /// leader, stamped with the poses it was computed from. Trailers only,
    /// only while their recommendation is settled (status `ok` or
    /// `at_bound`), and only with world poses.
    pub setpoint: Vec<String>,
    /// `diagnostic_msgs/msg/DiagnosticArray`, every
    /// `diagnostic_updater.period`.
    pub diagnostics: String,
    /// Absent unless `publish_markers`.
    pub markers: Option<String>,
}

impl OutputTopics {
    /// The output topics of `config`, each resolved by `naming` (per-aircraft
    /// ones under `<id>/`).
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
            setpoint: per(&config.topics.formation_setpoint),
            diagnostics: naming.resolve(&config.topics.diagnostics),
            markers: config.publish_markers.then(|| naming.resolve(&config.topics.markers)),
        }
    }
}

/// Refuses two of the node's topics on one resolved name: its inputs, its
/// outputs and the topics every node has (its log on `/rosout`, its
/// parameter events, the `/clock` it follows with `use_sim_time`). The error
/// names each side's parameter and, if a remap moved it, the remap.
pub fn check(config: &NodeConfig, naming: &Naming) -> Result<(), Collision> {
    let t = &config.topics;
    let mut all: Vec<(String, RosType, String)> = vec![
        ("/rosout".into(), LOG, "the node's log".into()),
        (
            "/parameter_events".into(),
            PARAMETER_EVENT,
            "the parameter events".into(),
        ),
        ("/clock".into(), CLOCK, "the clock (use_sim_time)".into()),
        (TF_TOPIC.into(), TF, "tf2's transforms".into()),
        (TF_STATIC_TOPIC.into(), TF, "tf2's static transforms".into()),
    ];
    let mut add = |name: String, ty: RosType, what: String| {
        let note = match naming.remap_of(&name) {
            Some((from, to)) => format!(", remapped by `-r {from}:={to}`"),
            None => String::new(),
        };
        all.push((naming.resolve(&name), ty, format!("{what}{note}")));
    };
    for input in inputs(config, naming) {
        let id = &config.aircraft_ids[input.aircraft];
        let key = match input.kind {
            Kind::Pose => ("pose", &t.pose),
            Kind::Odometry => ("odom", &t.odom),
            Kind::Range => ("altitude", &t.altitude),
        };
        add(
            format!("{id}/{}", key.1),
            input.kind.ros_type(),
            format!("{id}'s input (topics.{}", key.0),
        );
    }
    add(t.advice.clone(), ADVICE, "the advice (topics.advice".into());
    for id in &config.aircraft_ids {
        add(
            format!("{id}/{}", t.drag_ratio),
            FLOAT64,
            format!("{id}'s drag ratio (topics.drag_ratio"),
        );
        let what = format!("{id}'s recommended offset (topics.recommended_offset");
        add(format!("{id}/{}", t.recommended_offset), VECTOR3_STAMPED, what);
        let what = format!("{id}'s setpoint (topics.formation_setpoint");
        add(format!("{id}/{}", t.formation_setpoint), POSE, what);
    }
    add(
        t.diagnostics.clone(),
        DIAGNOSTICS,
        "the diagnostics (topics.diagnostics".into(),
    );
    if config.publish_markers {
        add(t.markers.clone(), MARKERS, "the markers (topics.markers".into());
    }
    let described = |(_, ty, what): &(String, RosType, String)| {
        // The standard topics have no parameter, hence no parenthesis open.
        let close = if what.contains('(') { ")" } else { "" };
        format!("{what}{close}, {}", type_name(*ty))
    };
    for (i, later) in all.iter().enumerate() {
        if let Some(first) = all[..i].iter().find(|e| e.0 == later.0) {
            return Err(Collision {
                name: later.0.clone(),
                first: described(first),
                second: described(later),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::args::RosArgs;

    fn naming(remaps: &[(&str, &str)]) -> Naming {
        let args = RosArgs {
            remaps: remaps.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect(),
            ..RosArgs::default()
        };
        Naming::new(&args, "formation_drag_node")
    }

    /// The collisions of the issue, each refused naming both sides: two
    /// outputs of two types on one topic, an output on the node's log, an
    /// output remapped onto an input, two aircraft remapped onto one pose
    /// topic. The shipped configuration has none.
    #[test]
    fn colliding_topics_are_refused_naming_both_sides() {
        let c = NodeConfig::default();
        assert_eq!(check(&c, &naming(&[])), Ok(()));
        let with = |f: &dyn Fn(&mut NodeConfig)| {
            let mut c = NodeConfig::default();
            f(&mut c);
            c
        };
        let e = check(&with(&|c| c.topics.markers = "drag_advice".into()), &naming(&[])).unwrap_err();
        assert_eq!(e.name, "/drag_advice");
        assert!(
            e.first.starts_with("the advice (topics.advice)") && e.second.contains("topics.markers"),
            "{e}"
        );
        assert!(e.second.contains("visualization_msgs/msg/MarkerArray"), "{e}");
        let e = check(&with(&|c| c.topics.diagnostics = "/rosout".into()), &naming(&[])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "topic `/rosout` would be both the node's log, rcl_interfaces/msg/Log and the diagnostics \
             (topics.diagnostics), diagnostic_msgs/msg/DiagnosticArray: give each a topic of its own"
        );
        let e = check(
            &with(&|c| c.topics.drag_ratio = "recommended_offset".into()),
            &naming(&[]),
        )
        .unwrap_err();
        assert_eq!(e.name, "/lead/recommended_offset");
        let e = check(&c, &naming(&[("drag_advice", "/left1/pose")])).unwrap_err();
        assert!(e.first.contains("left1's input (topics.pose)"), "{e}");
        assert!(e.second.contains("remapped by `-r drag_advice:=/left1/pose`"), "{e}");
        let e = check(&c, &naming(&[("lead/pose", "/mocap/a"), ("left1/pose", "/mocap/a")])).unwrap_err();
        assert!(
            e.first.contains("lead's input") && e.second.contains("left1's input"),
            "{e}"
        );
        assert!(e.second.contains("-r left1/pose:=/mocap/a"), "{e}");
        // Markers off: their topic is free.
        let c = with(&|c| {
            c.topics.markers = "drag_advice".into();
            c.publish_markers = false;
        });
        assert_eq!(check(&c, &naming(&[])), Ok(()));
    }
}
