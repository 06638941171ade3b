//! Offline replay: a recorded bag through the node's own cycle on bag
//! time, so that the same bag gives the same advice, bit for bit.
//!
//! The clock is each message's log time. All messages of one log time are
//! applied, then the clock moves to it and a cycle runs if one is due
//! ([`Ticker`]): what the live node sees when a player publishes a time
//! slot's messages and then its `/clock` tick. `cycle_time` stays 0.

use super::args::{Naming, RosArgs};
use super::config::{NodeConfig, PoseSource};
use super::cycle::{self, CycleOutput, NODE_NAME, Ticker};
use super::inputs::{InputError, Inputs};
use super::msgs::{Odometry, PoseStamped, Range, Time};
use crate::advice::settings::AdviceSettings;
use crate::bag::{Bag, cdr};

/// What an input topic carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Input {
    Pose(usize),
    Odometry(usize),
    Range(usize),
}

/// What the replay made of a bag's topics and messages.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    pub cycles: usize,
    /// Messages applied to the inputs (refused ones included).
    pub inputs: usize,
    /// Messages that did not decode as their topic's type.
    pub undecodable: usize,
    /// Topics not used, each with why.
    pub ignored: Vec<(String, String)>,
}

/// The output topics, resolved as the node resolves them.
pub struct OutputTopics {
    pub advice: String,
    pub drag_ratio: Vec<String>,
    pub offset: Vec<String>,
    pub diagnostics: String,
    pub markers: Option<String>,
}

impl OutputTopics {
    pub fn new(config: &NodeConfig) -> Self {
        let n = Naming::new(&RosArgs::default(), NODE_NAME);
        let per = |name: &str| {
            config
                .aircraft_ids
                .iter()
                .map(|id| n.resolve(&format!("{id}/{name}")))
                .collect()
        };
        OutputTopics {
            advice: n.resolve(&config.topics.advice),
            drag_ratio: per(&config.topics.drag_ratio),
            offset: per(&config.topics.recommended_offset),
            diagnostics: n.resolve(&config.topics.diagnostics),
            markers: config.publish_markers.then(|| n.resolve(&config.topics.markers)),
        }
    }
}

/// Which input each bag topic is, and notes on the others.
fn route(bag: &Bag, config: &NodeConfig) -> (Vec<Option<Input>>, Vec<(String, String)>) {
    let n = Naming::new(&RosArgs::default(), NODE_NAME);
    let mut wanted = Vec::new();
    for (i, id) in config.aircraft_ids.iter().enumerate() {
        match config.pose_source {
            PoseSource::Pose => wanted.push((
                n.resolve(&format!("{id}/{}", config.topics.pose)),
                "geometry_msgs/msg/PoseStamped",
                Input::Pose(i),
            )),
            PoseSource::Odom => wanted.push((
                n.resolve(&format!("{id}/{}", config.topics.odom)),
                "nav_msgs/msg/Odometry",
                Input::Odometry(i),
            )),
        }
        wanted.push((
            n.resolve(&format!("{id}/{}", config.topics.altitude)),
            "sensor_msgs/msg/Range",
            Input::Range(i),
        ));
    }
    let mut notes = Vec::new();
    let routes = bag
        .topics
        .iter()
        .map(|t| match wanted.iter().find(|(name, _, _)| *name == t.name) {
            Some((_, ty, input)) if t.ty == *ty && t.serialization_format == "cdr" => Some(*input),
            Some((_, ty, _)) => {
                notes.push((
                    t.name.clone(),
                    format!(
                        "type {} ({}), expected {ty} (cdr): not used",
                        t.ty, t.serialization_format
                    ),
                ));
                None
            }
            None => {
                let why = if t.name == "/clock" {
                    "the replay's clock is the bag's log time"
                } else {
                    "not an input of this configuration"
                };
                notes.push((t.name.clone(), why.into()));
                None
            }
        })
        .collect();
    (routes, notes)
}

/// Replays `bag`: calls `sink(t, output)` for every cycle, `t` its clock
/// time in ns, and `progress(messages done)` as it goes.
pub fn replay<E>(
    bag: &Bag,
    config: &NodeConfig,
    settings: &AdviceSettings,
    mut sink: impl FnMut(u64, &CycleOutput) -> Result<(), E>,
    mut progress: impl FnMut(usize),
) -> Result<Summary, E> {
    let (routes, ignored) = route(bag, config);
    let mut summary = Summary {
        ignored,
        ..Summary::default()
    };
    let mut inputs = Inputs::new(config);
    let mut ticker = Ticker::default();
    let period = (1e9 / config.rate_hz) as i64;
    let mut warm = None;
    let msgs = &bag.messages;
    let mut i = 0;
    while i < msgs.len() {
        let t = msgs[i].log_time;
        let now = Time::from_nanos(t as i64);
        while i < msgs.len() && msgs[i].log_time == t {
            let m = &msgs[i];
            i += 1;
            let Some(input) = routes[m.topic] else { continue };
            summary.inputs += 1;
            let undecodable = |s: &mut Summary, e: cdr::CdrError| {
                s.undecodable += 1;
                InputError::Undecodable(e.to_string())
            };
            match input {
                Input::Pose(a) => match cdr::decode::<PoseStamped>(&m.data) {
                    Ok(p) => inputs.tracks[a].on_pose(&p, now, config),
                    Err(e) => inputs.tracks[a].refuse(true, now, undecodable(&mut summary, e)),
                },
                Input::Odometry(a) => match cdr::decode::<Odometry>(&m.data) {
                    Ok(o) => inputs.tracks[a].on_odometry(&o, now, config),
                    Err(e) => inputs.tracks[a].refuse(true, now, undecodable(&mut summary, e)),
                },
                Input::Range(a) => match cdr::decode::<Range>(&m.data) {
                    Ok(r) => inputs.tracks[a].on_range(&r, now, config),
                    Err(e) => inputs.tracks[a].refuse(false, now, undecodable(&mut summary, e)),
                },
            }
        }
        progress(i);
        if ticker.due(t as i64, period) {
            let mut out = cycle::run(config, settings, &inputs, now, warm.as_ref());
            warm = out.warm.take();
            sink(t, &out)?;
            summary.cycles += 1;
        }
    }
    Ok(summary)
}
