//! Offline replay: a recorded bag through the node's own cycle on bag
//! time, so that the same bag gives the same advice, bit for bit.
//!
//! The clock is each message's log time. All messages of one log time are
//! applied, then the clock moves to it and a cycle runs if one is due
//! ([`Ticker`]): what the live node sees when a player publishes a time
//! slot's messages and then its `/clock` tick. `cycle_time` stays 0.

use super::args::{Naming, RosArgs};
use super::config::NodeConfig;
use super::cycle::{self, CycleOutput, NODE_NAME, Ticker};
use super::inputs::{InputError, InputMsg, Inputs};
use super::msgs::{Odometry, PoseStamped, Range, Time};
use super::topics::{self, InputTopic, Kind, type_name};
use crate::advice::settings::AdviceSettings;
use crate::bag::{Bag, cdr};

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

/// The names a replay reads and writes: the node's, without ROS arguments.
pub fn naming() -> Naming {
    Naming::new(&RosArgs::default(), NODE_NAME)
}

/// Which input each bag topic is, and notes on the others.
fn route(bag: &Bag, config: &NodeConfig) -> (Vec<Option<InputTopic>>, Vec<(String, String)>) {
    let wanted = topics::inputs(config, &naming());
    let mut notes = Vec::new();
    let routes = bag
        .topics
        .iter()
        .map(|t| match wanted.iter().find(|w| w.name == t.name) {
            Some(w) if t.ty == type_name(w.kind.ros_type()) && t.serialization_format == "cdr" => Some(w.clone()),
            Some(w) => {
                notes.push((
                    t.name.clone(),
                    format!(
                        "type {} ({}), expected {} (cdr): not used",
                        t.ty,
                        t.serialization_format,
                        type_name(w.kind.ros_type())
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

/// A recorded input message, decoded as its topic's kind.
fn decode(kind: Kind, data: &[u8]) -> Result<InputMsg, cdr::CdrError> {
    Ok(match kind {
        Kind::Pose => InputMsg::Pose(cdr::decode::<PoseStamped>(data)?),
        Kind::Odometry => InputMsg::Odometry(cdr::decode::<Odometry>(data)?),
        Kind::Range => InputMsg::Range(cdr::decode::<Range>(data)?),
    })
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
    let mut state = None;
    let msgs = &bag.messages;
    let mut i = 0;
    while i < msgs.len() {
        let t = msgs[i].log_time;
        let now = Time::from_nanos(t as i64);
        while i < msgs.len() && msgs[i].log_time == t {
            let m = &msgs[i];
            i += 1;
            let Some(input) = &routes[m.topic] else { continue };
            summary.inputs += 1;
            match decode(input.kind, &m.data) {
                Ok(msg) => inputs.apply(input.aircraft, &msg, now, config),
                Err(e) => {
                    summary.undecodable += 1;
                    let why = InputError::Undecodable(e.to_string());
                    inputs.tracks[input.aircraft].refuse(input.kind != Kind::Range, now, why);
                }
            }
        }
        progress(i);
        if ticker.due(t as i64, period) {
            let inline = cycle::Optimiser::Inline {
                iterations: config.optimizer.iterations_per_cycle,
            };
            let mut out = cycle::run(config, settings, &inputs, now, state.as_ref(), inline);
            state = Some(std::mem::take(&mut out.state));
            sink(t, &out)?;
            summary.cycles += 1;
        }
    }
    Ok(summary)
}
