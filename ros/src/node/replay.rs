//! Offline replay: a recorded bag through the node's own cycle on bag
//! time, so that the same bag gives the same advice, bit for bit.
//!
//! The clock is each message's log time. All messages of one log time are
//! applied, then the clock moves to it and a cycle runs if one is due
//! ([`Ticker`]): what the live node sees when a player publishes a time
//! slot's messages and then its `/clock` tick. `cycle_time` stays 0.
//! `/tf` and `/tf_static` in the bag place poses in other frames, as they
//! do live; a bag without them replays as before, bit for bit, and the
//! output has no `/tf` (the replay writes the advice, not the frames).

use super::args::{Naming, RosArgs};
use super::config::NodeConfig;
use super::cycle::{self, CycleOutput, NODE_NAME, Ticker};
use super::inputs::{InputError, InputMsg, Inputs};
use super::msgs::{Odometry, PoseStamped, Range, TfMessage, Time};
use super::tf::TfBuffer;
use super::topics::{self, InputTopic, Kind, TF, TF_STATIC_TOPIC, TF_TOPIC, type_name};
use crate::bag::{BagError, BagReader, Topic, cdr};
use formation_drag::advice::ValidSettings;

/// What the replay made of a bag's topics and messages.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// Cycles run, at most one per period of `rate_hz` of the bag's log time.
    pub cycles: usize,
    /// Messages read from the bag.
    pub messages: usize,
    /// Messages applied to the inputs (refused ones included).
    pub inputs: usize,
    /// Messages that did not decode as their topic's type.
    pub undecodable: usize,
    /// Transforms of `/tf` and `/tf_static` the frames refused (a NaN, a
    /// loop, a frame given two parents).
    pub transforms_refused: usize,
    /// Messages applied late, at the clock of the message before them,
    /// because they were further out of log-time order than the reader's
    /// window ([`BagReader`]).
    pub late: usize,
    /// Topics not used, each with why.
    pub ignored: Vec<(String, String)>,
    /// The aircraft of `aircraft_ids` of which the bag holds no pose: their
    /// rows said `no_data` in every cycle.
    pub no_pose: Vec<String>,
}

/// The names a replay reads and writes: the node's, without ROS arguments.
pub fn naming() -> Naming {
    Naming::new(&RosArgs::default(), NODE_NAME)
}

/// Where a bag topic's messages go.
#[derive(Clone, Debug)]
enum Route {
    Input(InputTopic),
    /// `/tf` (or with `true`, `/tf_static`): into the frames.
    Tf(bool),
}

/// Which input each bag topic is, and notes on the others: routes the
/// topics of `topics` past those already in `routes`.
fn route(topics: &[Topic], wanted: &[InputTopic], routes: &mut Vec<Option<Route>>, notes: &mut Vec<(String, String)>) {
    for t in &topics[routes.len().min(topics.len())..] {
        let tf = [(TF_TOPIC, false), (TF_STATIC_TOPIC, true)]
            .into_iter()
            .find(|(name, _)| t.name == *name)
            .map(|(_, is_static)| (Route::Tf(is_static), TF));
        let found = tf.or_else(|| {
            let w = wanted.iter().find(|w| w.name == t.name)?;
            Some((Route::Input(w.clone()), w.kind.ros_type()))
        });
        let route = match found {
            Some((r, ty)) if t.ty == type_name(ty) && t.serialization_format == "cdr" => Some(r),
            Some((_, ty)) => {
                notes.push((
                    t.name.clone(),
                    format!(
                        "type {} ({}), expected {} (cdr): not used",
                        t.ty,
                        t.serialization_format,
                        type_name(ty)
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
        };
        routes.push(route);
    }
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
/// time in ns, and `progress(messages done)` as it goes. A bag that turns
/// out unreadable part-way stops the replay with its error.
pub fn replay<E: From<BagError>>(
    bag: &mut BagReader,
    config: &NodeConfig,
    settings: &ValidSettings,
    mut sink: impl FnMut(u64, &CycleOutput) -> Result<(), E>,
    mut progress: impl FnMut(usize),
) -> Result<Summary, E> {
    let wanted = topics::inputs(config, &naming());
    let mut routes = Vec::new();
    let mut summary = Summary::default();
    route(bag.topics(), &wanted, &mut routes, &mut summary.ignored);
    let mut inputs = Inputs::new(config);
    let mut tf = TfBuffer::default();
    let mut ticker = Ticker::default();
    let period = cycle::period_ns(config.rate_hz);
    let mut state = None;
    // The clock: the log time of the messages last applied. A late
    // message is applied at it, never before it.
    let mut clock = 0;
    let mut posed = vec![false; config.aircraft_ids.len()];
    let mut next = bag.next().transpose()?;
    while let Some(first) = next.take() {
        let t = first.log_time.max(clock);
        let now = Time::from_nanos(t as i64);
        let mut m = Some(first);
        while let Some(msg) = m.take() {
            summary.messages += 1;
            if msg.topic >= routes.len() {
                route(bag.topics(), &wanted, &mut routes, &mut summary.ignored);
            }
            match &routes[msg.topic] {
                Some(Route::Input(input)) => {
                    summary.inputs += 1;
                    posed[input.aircraft] |= input.kind != Kind::Range;
                    match decode(input.kind, &msg.data) {
                        Ok(decoded) => inputs.apply(input.aircraft, (&decoded, None), now, (config, &tf)),
                        Err(e) => {
                            summary.undecodable += 1;
                            let why = InputError::Undecodable(e.to_string());
                            inputs.tracks[input.aircraft].refuse(input.kind != Kind::Range, now, why);
                        }
                    }
                }
                Some(Route::Tf(is_static)) => {
                    summary.inputs += 1;
                    match cdr::decode::<TfMessage>(&msg.data) {
                        Ok(m) => summary.transforms_refused += tf.add(&m, *is_static).len(),
                        Err(_) => summary.undecodable += 1,
                    }
                }
                None => {}
            }
            match bag.next().transpose()? {
                Some(n) if n.log_time.max(clock) == t => m = Some(n),
                later => next = later,
            }
        }
        clock = t;
        progress(summary.messages);
        if ticker.due(t as i64, period) {
            let inline = cycle::Optimizer::Inline {
                iterations: config.optimizer.iterations_per_cycle,
            };
            let mut out = cycle::run(config, settings, &inputs, now, state.as_ref(), inline);
            state = Some(std::mem::take(&mut out.state));
            sink(t, &out)?;
            summary.cycles += 1;
        }
    }
    route(bag.topics(), &wanted, &mut routes, &mut summary.ignored);
    summary.late = bag.late();
    summary.no_pose = posed
        .iter()
        .zip(&config.aircraft_ids)
        .filter(|(posed, _)| !**posed)
        .map(|(_, id)| id.clone())
        .collect();
    Ok(summary)
}
