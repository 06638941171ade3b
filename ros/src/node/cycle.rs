//! One cycle of the node, as a pure function of the configuration, the
//! inputs received so far and the time: the live node and the bag replay
//! both call [`run`], so that they give the same numbers.
//!
//! Each cycle computes every aircraft's trimmed drag ratio where it is now
//! (one trimmed evaluation of the optimiser's model, warm-started), and
//! reports the optimiser's latest recommendation beside it. The optimiser
//! runs either inside the cycle, a fixed number of iterations per cycle
//! from its own state ([`Optimizer::Inline`]: simulated time and bag
//! replay, so that the output is a function of the inputs), or beside it
//! ([`Optimizer::Beside`]: the live node's background task, whose latest
//! result the cycle is handed), so that the ratios never wait for it.
//!
//! Offsets are from the leader's root quarter chord, in metres, in the
//! leader's flight-path frame: x aft, y starboard, z up (the model's
//! formation frame). The heading is the leader's velocity's when it flies
//! faster than `min_heading_speed` (odometry), else its body x axis's.
//!
//! The stages reason in the model's terms, not the wire's: `observe`
//! places the aircraft, `model` solves their scene, `fill` gives each
//! wing its figures and recommendation, each wing a `WingState` (leader,
//! trailer, or left out and why), and together a `CycleReport`; the
//! messages are built from that report in one place (`publish`), which
//! alone knows the status codes and where the wire wants NaN.

use std::sync::Arc;

use super::config::{AltitudeSource, NodeConfig, PoseReference};
use super::flight_path::FlightPath;
pub use super::flight_path::flight_path_frame;
use super::inputs::{InputError, Inputs, PoseState, Track, age, ahead};
use super::msgs::{
    DiagnosticArray, Float64, FormationAdvice, MarkerArray, PoseStamped, Time, TransformStamped, Vector3Stamped,
};
use super::publish;
use super::report::{CycleReport, Predicted, Totals};
use super::wing::{Advised, Invalid, Missing, ModelFailure, NoData, Present, SpotShape, Wing, WingState};
use formation_drag::advice::{Advice, AdviceError, Placed, ValidSettings, WarmStart, advise_from, ratios_from};
use formation_drag::scene::Scene;
use formation_drag::solve::Solution;

use super::sweet_spot::{Spot, moved, spots};

/// Where a cycle's recommendation comes from.
#[derive(Clone, Copy, Debug)]
pub enum Optimizer<'a> {
    /// The cycle runs the optimiser's next `iterations` SQP iterations
    /// itself, after the ratios, going on from the previous cycle's state.
    Inline {
        /// SQP iterations per cycle (`optimizer.iterations_per_cycle`).
        iterations: usize,
    },
    /// The optimiser runs elsewhere; this is its latest result.
    Beside(Option<&'a Recommendation>),
}

/// The optimiser's result for the poses of one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Recommendation {
    /// The header stamp of the cycle whose poses it was computed for.
    pub stamp: Time,
    /// The optimiser's advice: each trailer's recommended offset and status,
    /// and the formation's predicted ratios.
    pub advice: Advice,
    /// The settled trailers' sweet spots ([`super::sweet_spot::spots`]).
    pub sweet: Vec<Spot>,
    /// Per trailer of `advice`, how far its recommendation moved from the
    /// last one, m (NaN: no last one for it).
    pub moved: Vec<f64>,
}

impl Recommendation {
    /// The result `advice` of the optimiser for the poses stamped `stamp`
    /// (the formation `scene` under `settings`), with its sweet spots,
    /// carried from `last` where they still hold.
    pub fn new(stamp: Time, advice: Advice, scene: &Scene, settings: &ValidSettings, last: Option<&Self>) -> Self {
        let sweet = spots(scene, settings, &advice, last.map_or(&[], |l| l.sweet.as_slice()));
        let moved = advice
            .trailers
            .iter()
            .map(|t| {
                let before = last.and_then(|l| l.advice.trailers.iter().find(|b| b.id == t.id));
                before.map_or(f64::NAN, |b| moved(b.recommended, t.recommended))
            })
            .collect();
        Recommendation {
            stamp,
            advice,
            sweet,
            moved,
        }
    }
}

impl Advised {
    /// The recommendation `r` has for trailer `id`, matched by aircraft id
    /// (none when it has none for it).
    fn of(r: &Recommendation, id: &str) -> Option<Self> {
        let (k, t) = r.advice.trailers.iter().enumerate().find(|(_, t)| t.id == id)?;
        Some(Advised {
            recommended: t.recommended,
            drag_ratio: t.cd_ratio_recommended,
            total_drag_ratio: t.total_drag_ratio_recommended,
            status: t.status,
            moved: r.moved.get(k).copied().filter(|m| m.is_finite()),
            sweet: r.sweet.iter().find(|s| s.spot.id == id).and_then(SpotShape::of),
        })
    }
}

/// What one cycle leaves for the next.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CycleState {
    /// The last trim, and inline the optimiser's state.
    warm: Option<WarmStart>,
    /// Inline: the latest recommendation.
    latest: Option<Recommendation>,
}

/// The formation one cycle modelled, for an optimiser that runs beside the
/// cycles: its scene, the stamp of its poses, and the cycle's model of it.
#[derive(Clone, Debug)]
pub struct Job {
    /// The formation the cycle modelled, leader first, each aircraft at its
    /// offset in the leader's flight-path frame.
    pub scene: Scene,
    /// The newest stamp among the inputs it used: the cycle's `header.stamp`.
    pub stamp: Time,
    /// The scene placed, trimmed and solved in the optimiser's model, as
    /// the cycle published its ratios from: the optimiser starts there
    /// instead of placing the formation again (`None` inline, where the
    /// cycle's own advice starts there).
    pub placed: Option<Arc<Placed>>,
}

/// Two jobs are the same when they ask for the same formation at the same
/// stamp: the placed state is the scene's, computed from it.
impl PartialEq for Job {
    fn eq(&self, other: &Self) -> bool {
        self.scene == other.scene && self.stamp == other.stamp
    }
}

/// The messages one cycle publishes.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleOutput {
    /// On `topics.advice`: the whole cycle, every aircraft, leader first.
    pub advice: FormationAdvice,
    /// Per aircraft, in `aircraft_ids` order: `<id>/drag_ratio`.
    pub drag_ratios: Vec<Float64>,
    /// Per aircraft: `<id>/recommended_offset` (the leader's is zero).
    pub offsets: Vec<Vector3Stamped>,
    /// Per aircraft: `<id>/formation_setpoint`, where a trailer is advised
    /// to fly in the world (none for the leader, with relative poses, and
    /// while its recommendation is not settled).
    pub setpoints: Vec<Option<PoseStamped>>,
    /// `/tf`: the leader's flight-path frame in the world this cycle
    /// (none with relative poses, or when the leader could not be placed).
    /// The live node broadcasts it; the replay writes no `/tf`.
    pub flight_path: Option<TransformStamped>,
    /// On `topics.diagnostics`: the cycle's status, then each aircraft's.
    pub diagnostics: DiagnosticArray,
    /// On `topics.markers` (when `publish_markers`): RViz markers in the
    /// leader's flight-path frame, each wing now and where it is advised to
    /// fly.
    pub markers: MarkerArray,
    /// What the next cycle starts from.
    pub state: CycleState,
    /// The formation this cycle modelled (none when no model could be
    /// built), for an optimiser beside the cycles.
    pub job: Option<Job>,
}

impl CycleOutput {
    /// Records the wall time the cycle took, s, and the ticks skipped
    /// before it because a cycle overran: the outputs that are not a
    /// function of the inputs, which offline replay leaves 0.
    pub fn set_timing(&mut self, seconds: f64, skipped_ticks: u32) {
        self.advice.cycle_time = seconds;
        self.advice.skipped_ticks = skipped_ticks;
        self.set_cycle_value("cycle_time_s", format!("{seconds:.6}"));
        self.set_cycle_value("skipped_ticks", skipped_ticks.to_string());
    }

    /// Sets one value of the cycle's diagnostic status.
    fn set_cycle_value(&mut self, key: &str, value: String) {
        let status = self.diagnostics.status.first_mut();
        if let Some(kv) = status.and_then(|s| s.values.iter_mut().find(|kv| kv.key == key)) {
            kv.value = value;
        }
    }
}

/// When cycles run on a clock that jumps (simulated time, bag time): at a
/// clock time `t` once `t` has reached the previous cycle's period boundary
/// plus one period, or when the clock goes back (a bag played again).
/// The live node under `use_sim_time` and the offline replay share it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ticker {
    last: Option<i64>,
}

impl Ticker {
    /// Whether a cycle is due at `t` ns with cycles every `period` ns; if
    /// so, it is counted as run.
    pub fn due(&mut self, t: i64, period: i64) -> bool {
        let due = self.last.is_none_or(|l| t >= l + period || t < l);
        if due {
            self.last = Some(t - t.rem_euclid(period));
        }
        due
    }
}

/// The node's name unless `__node` renames it.
pub const NODE_NAME: &str = "formation_drag_node";

/// Why an aircraft is out of this cycle's model.
fn exclusion(track: &Track, now: Time, config: &NodeConfig) -> Option<Missing> {
    if let Some(r) = &track.pose_rejected
        && !matches!(r.why, InputError::OutOfOrder { .. })
    {
        return Some(Missing::InvalidInput(Invalid::PoseRefused(r.why.clone())));
    }
    let Some(p) = &track.pose else {
        return Some(Missing::NoData(NoData::NoPose));
    };
    let a = age(now, p.stamp);
    if a > config.stale_timeout_s {
        return Some(Missing::Stale {
            age: a,
            timeout: config.stale_timeout_s,
        });
    }
    if let Some(by) = ahead(p.stamp, now, config.stale_timeout_s) {
        return Some(Missing::InvalidInput(Invalid::FutureStamp(by)));
    }
    None
}

/// Unit vectors (aft, starboard) of the leader's flight-path frame, in
/// the frame its pose is in, or why there is none.
fn flight_path_axes(leader: &PoseState, config: &NodeConfig) -> Result<([f64; 2], [f64; 2]), Invalid> {
    let horizontal = |v: [f64; 3]| {
        let n = v[0].hypot(v[1]);
        (n, [v[0] / n, v[1] / n])
    };
    let along = match leader.velocity.map(horizontal) {
        Some((speed, d)) if speed >= config.min_heading_speed && speed > 0.0 => d,
        _ => {
            let (n, d) = horizontal(leader.forward);
            if n < 1e-6 {
                return Err(Invalid::NoHeading);
            }
            d
        }
    };
    Ok(([-along[0], -along[1]], [along[1], -along[0]]))
}

/// `p` moved to the instant `at` along its velocity when
/// [`NodeConfig::time_align`] is on: odometry's with world poses, else the
/// one from its last two poses (none yet: not moved).
fn aligned(p: &PoseState, at: Time, config: &NodeConfig) -> PoseState {
    let v = match config.pose_reference {
        PoseReference::World => p.velocity.or(p.track_velocity),
        // Odometry's twist is the aircraft's own, not relative to the leader.
        PoseReference::Leader => p.track_velocity,
    };
    match v.filter(|_| config.time_align) {
        Some(v) => {
            let dt = age(at, p.stamp);
            PoseState {
                position: std::array::from_fn(|d| p.position[d] + v[d] * dt),
                ..*p
            }
        }
        None => *p,
    }
}

/// The offset of `p` from the leader in its flight-path frame.
fn offset(p: &PoseState, leader: &PoseState, axes: ([f64; 2], [f64; 2]), config: &NodeConfig) -> [f64; 3] {
    match config.pose_reference {
        // Leader FLU → aft, starboard, up.
        PoseReference::Leader => [-p.position[0], -p.position[1], p.position[2]],
        PoseReference::World => {
            let r: [f64; 3] = std::array::from_fn(|d| p.position[d] - leader.position[d]);
            let (aft, stbd) = axes;
            [r[0] * aft[0] + r[1] * aft[1], r[0] * stbd[0] + r[1] * stbd[1], r[2]]
        }
    }
}

/// Why the leader's height above ground is unknown, its range being used:
/// ground effect is then left out (its `Display` is the note its wing
/// says it with).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
enum NoHeight {
    /// Its newest range was refused.
    #[error("altitude refused ({0}): ground effect left out")]
    Refused(InputError),
    /// No range received yet.
    #[error("no altitude received: ground effect left out")]
    NotReceived,
    /// Its newest range is older than `stale_timeout_s`; the field is its
    /// age, s.
    #[error("altitude {0:.3} s old: ground effect left out")]
    Stale(f64),
}

/// The leader's height above ground, m, with why it is unknown when it is
/// to be used; an error when the pose it is taken from is below ground.
fn leader_height(track: &Track, now: Time, config: &NodeConfig) -> Result<(Option<f64>, Option<NoHeight>), Invalid> {
    match config.altitude_source {
        AltitudeSource::None => Ok((None, None)),
        AltitudeSource::PoseZ => {
            let z = track.pose.map_or(f64::NAN, |p| p.position[2]);
            let h = z - config.ground_elevation;
            if h > 0.0 {
                Ok((Some(h), None))
            } else {
                Err(Invalid::PoseRefused(InputError::BelowGround(-h)))
            }
        }
        AltitudeSource::Range => {
            let unknown = |why: NoHeight| Ok((None, Some(why)));
            if let Some(r) = &track.height_rejected {
                return unknown(NoHeight::Refused(r.why.clone()));
            }
            match &track.height {
                None => unknown(NoHeight::NotReceived),
                Some(h) if age(now, h.stamp) > config.stale_timeout_s => unknown(NoHeight::Stale(age(now, h.stamp))),
                Some(h) => Ok((h.height, None)),
            }
        }
    }
}

/// How far from the leader a trailer may be, leader spans: beyond, its
/// pose is no formation's (a wrong frame, a unit error, a corrupt value).
const MAX_OFFSET_SPANS: f64 = 1000.0;

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|c| c * c).sum::<f64>().sqrt()
}

/// The member (index into `members`, 0 the leader) a model's failure is
/// due to, when it names one.
fn culprit(e: &formation_drag::advice::AdviceError, members: &[Member], ids: &[String]) -> Option<usize> {
    use formation_drag::advice::AdviceError;
    use formation_drag::solve::SolveError;
    let name = match e {
        AdviceError::Solve(SolveError::BelowGround { surface, .. } | SolveError::AtTheGround { surface, .. }) => {
            surface
        }
        AdviceError::Solve(
            SolveError::TrimOutOfRange { aircraft, .. } | SolveError::AileronOutOfRange { aircraft, .. },
        ) => aircraft,
        // The later of two overlapping wings (the leader comes first).
        AdviceError::Solve(SolveError::Scene(formation_drag::scene::SceneError::Overlap { surface, .. })) => surface,
        _ => return None,
    };
    members.iter().position(|m| ids[m.index] == *name)
}

/// The aircraft in this cycle's model: index into `aircraft_ids`, and its
/// offset from the leader.
struct Member {
    index: usize,
    offset: [f64; 3],
}

/// The scene of the members, leader first ([`NodeConfig::scene`]).
fn scene_of(config: &NodeConfig, members: &[Member], height: Option<f64>) -> Scene {
    let at: Vec<(&str, [f64; 3])> = (members.iter())
        .map(|m| (config.aircraft_ids[m.index].as_str(), m.offset))
        .collect();
    config.scene(&at, height)
}

/// What the inputs say this cycle (the `observe` stage): the aircraft
/// that can be modelled, leader first, their offsets in the flight-path
/// frame, the leader's height, what the leader's model leaves out, and the
/// newest stamp among what was used.
struct Observed {
    members: Vec<Member>,
    height: Option<f64>,
    /// Why ground effect is left out of the leader's formation, each said
    /// once (the leader's message).
    notes: Vec<String>,
    newest: Time,
    /// With world poses, where the flight-path frame is.
    path: Option<FlightPath>,
}

/// What the model made of the members (the `model` stage): the ratios now
/// in the optimiser's model, and what the members, the height and the
/// leader's notes became when an aircraft had to be left out.
struct Modelled {
    observed: Observed,
    present: Option<Solution>,
    job: Option<Job>,
}

/// The period of cycles at `rate_hz`, ns (the rate is validated to
/// 0.01–1000 Hz).
pub fn period_ns(rate_hz: f64) -> i64 {
    (1e9 / rate_hz) as i64
}

/// What every stage of one cycle reads: the configuration, the optimiser's
/// settings, where the recommendation comes from, and the leader's index
/// into `aircraft_ids`.
struct Setup<'a> {
    /// The node's configuration.
    config: &'a NodeConfig,
    /// The optimiser's settings.
    settings: &'a ValidSettings,
    /// Where the recommendation comes from.
    optimiser: Optimizer<'a>,
    /// The leader's index into `aircraft_ids`.
    lead: usize,
}

impl CycleReport {
    /// The report of the cycle whose stages made `wings`, `modelled` and
    /// `totals`, its recommendation stamped `recommendation`.
    fn new(
        setup: &Setup,
        wings: Vec<Wing>,
        modelled: Option<Modelled>,
        totals: Option<Totals>,
        recommendation: Option<Time>,
    ) -> Self {
        let (stamp, path, warnings) = match modelled {
            Some(m) => {
                let warnings = m.present.map_or_else(Vec::new, |s| s.warnings);
                (m.observed.newest, m.observed.path, warnings)
            }
            None => (Time::default(), None, Vec::new()),
        };
        CycleReport {
            wings,
            stamp,
            path,
            totals,
            warnings,
            recommendation,
            objective: setup.settings.objective,
        }
    }
}

/// Runs one cycle at `now` (the node's clock: wall or simulated) from the
/// previous cycle's state, the recommendation from `optimiser`: `observe`
/// (inputs → members, with refusals), `model` (scene → ratios and advice),
/// `fill` (the wings' figures and recommendations), then the messages
/// (`publish`).
pub fn run(
    config: &NodeConfig,
    settings: &ValidSettings,
    inputs: &Inputs,
    now: Time,
    previous: Option<&CycleState>,
    optimiser: Optimizer,
) -> CycleOutput {
    let ids = &config.aircraft_ids;
    let setup = Setup {
        config,
        settings,
        optimiser,
        lead: ids.iter().position(|id| *id == config.leader).unwrap_or(0),
    };
    let mut wings = vec![Wing::missing(Missing::NoData(NoData::NotYet)); ids.len()];
    let mut state = CycleState {
        warm: None,
        latest: previous.and_then(|p| p.latest.clone()),
    };
    let warm = previous.and_then(|p| p.warm.as_ref());
    let mut modelled = observe(&setup, inputs, now, &mut wings).map(|o| model(&setup, o, warm, &mut wings, &mut state));
    let recommendation = match optimiser {
        Optimizer::Inline { .. } => state.latest.as_ref(),
        Optimizer::Beside(r) => r,
    };
    let totals = modelled
        .as_ref()
        .and_then(|m| fill(&setup, &mut wings, m, recommendation));
    let job = modelled.as_mut().and_then(|m| m.job.take());
    let report = CycleReport::new(&setup, wings, modelled, totals, recommendation.map(|r| r.stamp));
    let m = publish::messages(config, inputs, now, &report);
    CycleOutput {
        advice: m.advice,
        drag_ratios: m.drag_ratios,
        offsets: m.offsets,
        setpoints: m.setpoints,
        flight_path: m.flight_path,
        diagnostics: m.diagnostics,
        markers: m.markers,
        state,
        job,
    }
}

/// The leader this cycle: its pose (made up at `now` with relative poses),
/// its flight-path frame's axes and its height, or why it cannot be placed.
fn place_leader(setup: &Setup, inputs: &Inputs, now: Time) -> Result<Leader, Missing> {
    let config = setup.config;
    let t = &inputs.tracks[setup.lead];
    let pose = if config.pose_reference == PoseReference::Leader {
        PoseState {
            stamp: now,
            position: [0.0; 3],
            forward: [1.0, 0.0, 0.0],
            velocity: None,
            track_velocity: None,
        }
    } else if let Some(why) = exclusion(t, now, config) {
        return Err(why);
    } else {
        t.pose.ok_or(Missing::NoData(NoData::NoPose))?
    };
    let invalid = Missing::InvalidInput;
    let axes = flight_path_axes(&pose, config).map_err(invalid)?;
    let (height, no_height) = leader_height(t, now, config).map_err(invalid)?;
    Ok(Leader {
        pose,
        axes,
        height,
        no_height,
    })
}

/// The leader as the `observe` stage placed it.
struct Leader {
    pose: PoseState,
    /// Unit vectors (aft, starboard) of its flight-path frame.
    axes: ([f64; 2], [f64; 2]),
    /// Its height above ground, m (none: ground effect left out).
    height: Option<f64>,
    /// Why its height is unknown when it was to be used.
    no_height: Option<NoHeight>,
}

/// The `observe` stage: the leader's pose, heading and height, and every
/// trailer's offset from it at one instant. An aircraft whose inputs are
/// refused, stale or beyond any formation is marked on `wings` and left
/// out; `None` when the leader itself cannot be placed (every wing then
/// says why).
fn observe(setup: &Setup, inputs: &Inputs, now: Time, wings: &mut [Wing]) -> Option<Observed> {
    let (config, lead) = (setup.config, setup.lead);
    let relative = config.pose_reference == PoseReference::Leader;
    let leader = match place_leader(setup, inputs, now) {
        Ok(l) => l,
        Err(why) => {
            wait_for_leader(config, lead, wings, why);
            return None;
        }
    };
    // The leader's height, when used, is an input of this instant too.
    let height_stamp = (inputs.tracks[lead].height)
        .filter(|_| leader.no_height.is_none() && leader.height.is_some())
        .map_or(Time::default(), |hs| hs.stamp);
    // The newest of the leader's inputs used: its pose with world poses,
    // its height when used.
    let own = (if relative { Time::default() } else { leader.pose.stamp }).max(height_stamp);
    if !relative {
        wings[lead].input_age = Some(age(now, leader.pose.stamp));
    }
    let trailers = trailer_poses(config, inputs, now, lead, wings);
    // Every position at the newest input's instant (the leader's pose
    // counts with world poses, a relative one being made up at `now`; its
    // height counts when used), so that the advice's stamp and its
    // setpoints' and frame's are one instant.
    let instant = (trailers.iter().map(|(_, p)| p.stamp)).fold(own, Time::max);
    let lp = aligned(&leader.pose, instant, config);
    let (members, newest) = members_at(setup, &lp, leader.axes, instant, trailers, wings);
    let path = (!relative).then_some(FlightPath {
        origin: lp.position,
        aft: leader.axes.0,
        starboard: leader.axes.1,
        stamp: instant,
    });
    Some(Observed {
        members,
        height: leader.height,
        notes: leader.no_height.iter().map(NoHeight::to_string).collect(),
        newest: newest.max(own),
        path,
    })
}

/// The members of the model at `instant`: the leader, then each of
/// `trailers` (by index into `aircraft_ids`) at its offset from the
/// leader's pose `leader` in its flight-path frame (`axes`), with the
/// newest of their stamps; a trailer beyond any formation is marked on
/// `wings` and left out.
fn members_at(
    setup: &Setup,
    leader: &PoseState,
    axes: ([f64; 2], [f64; 2]),
    instant: Time,
    trailers: Vec<(usize, PoseState)>,
    wings: &mut [Wing],
) -> (Vec<Member>, Time) {
    let config = setup.config;
    let mut members = vec![Member {
        index: setup.lead,
        offset: [0.0; 3],
    }];
    let mut newest = Time::default();
    let reach = MAX_OFFSET_SPANS * config.wing_of(&config.leader).span;
    for (i, p) in trailers {
        let o = offset(&aligned(&p, instant, config), leader, axes, config);
        if !o.iter().all(|v| v.abs() <= reach) {
            // Beyond any formation: left out, and says where it is.
            let why = Invalid::OutOfReach {
                distance: norm(o),
                spans: MAX_OFFSET_SPANS,
            };
            wings[i] = Wing::missing(Missing::InvalidInput(why));
            continue;
        }
        newest = newest.max(p.stamp);
        members.push(Member { index: i, offset: o });
    }
    (members, newest)
}

/// Every wing when the leader cannot be placed: the leader says `why`, and
/// the trailers wait for it (nothing failed: there is no formation to
/// model yet).
fn wait_for_leader(config: &NodeConfig, lead: usize, wings: &mut [Wing], why: Missing) {
    for (i, w) in wings.iter_mut().enumerate() {
        *w = if i == lead {
            Wing::missing(why.clone())
        } else {
            Wing::missing(Missing::Waiting {
                leader: config.leader.clone(),
                why: Box::new(why.clone()),
            })
        };
    }
}

/// The trailers whose poses can be used this cycle, by index into
/// `aircraft_ids`, with the age of each on its wing; the others are marked
/// on `wings` with why not.
fn trailer_poses(
    config: &NodeConfig,
    inputs: &Inputs,
    now: Time,
    lead: usize,
    wings: &mut [Wing],
) -> Vec<(usize, PoseState)> {
    let mut trailers = Vec::new();
    for (i, t) in inputs.tracks.iter().enumerate() {
        if i == lead {
            continue;
        }
        if let Some(why) = exclusion(t, now, config) {
            wings[i] = Wing::missing(why);
            continue;
        }
        let Some(p) = t.pose else { continue };
        wings[i].input_age = Some(age(now, p.stamp));
        trailers.push((i, p));
    }
    trailers
}

/// The `model` stage: the scene of the members, its ratios now in the
/// optimiser's model and, inline, the optimiser's step (its advice into
/// `state`). An aircraft the model cannot take (a trailer below the
/// ground, or one that no incidence trims) is left out and flagged; the
/// leader's height at fault leaves ground effect out; the others are
/// modelled without them.
fn model(
    setup: &Setup,
    mut observed: Observed,
    warm: Option<&WarmStart>,
    wings: &mut [Wing],
    state: &mut CycleState,
) -> Modelled {
    let ids = &setup.config.aircraft_ids;
    loop {
        let scene = scene_of(setup.config, &observed.members, observed.height);
        let e = match solve(setup, &scene, observed.newest, warm, state) {
            Ok((now_solution, placed)) => {
                let job = Some(Job {
                    scene,
                    stamp: observed.newest,
                    placed,
                });
                return Modelled {
                    observed,
                    present: Some(now_solution),
                    job,
                };
            }
            Err(e) => e,
        };
        match culprit(&e, &observed.members, ids) {
            Some(k) if k > 0 => {
                let m = observed.members.remove(k);
                wings[m.index] = Wing::missing(Missing::ModelFailed(ModelFailure::LeftOut(Arc::new(e))));
            }
            Some(_) if observed.height.is_some() => {
                observed.height = None;
                observed.notes.push(format!("ground effect left out: {e}"));
            }
            _ => {
                let e = Arc::new(e);
                for m in &observed.members {
                    wings[m.index].state = WingState::Excluded(Missing::ModelFailed(ModelFailure::Failed(e.clone())));
                }
                return Modelled {
                    observed,
                    present: None,
                    job: None,
                };
            }
        }
    }
}

/// The ratios now of `scene` (poses stamped `stamp`) from the last trim
/// `warm`, the trim going into `state`; inline, with the optimiser's next
/// step, its recommendation into `state` too; beside, with the formation
/// placed for the optimiser's next step.
fn solve(
    setup: &Setup,
    scene: &Scene,
    stamp: Time,
    warm: Option<&WarmStart>,
    state: &mut CycleState,
) -> Result<(Solution, Option<Arc<Placed>>), AdviceError> {
    let settings = setup.settings;
    let (now_solution, placed, w) = match setup.optimiser {
        Optimizer::Inline { iterations } => advise_from(scene, &settings.step(iterations), warm).map(|(a, w)| {
            let now = a.now.clone();
            let last = state.latest.take();
            state.latest = Some(Recommendation::new(stamp, a, scene, settings, last.as_ref()));
            (now, None, w)
        })?,
        Optimizer::Beside(_) => {
            let (placed, w) = ratios_from(scene, settings, warm)?;
            (placed.solution().clone(), Some(Arc::new(placed)), w)
        }
    };
    state.warm = Some(w);
    Ok((now_solution, placed))
}

/// The `fill` stage: the members' figures now, and the latest
/// recommendation for each trailer it has, matched by aircraft id, with
/// its sweet spot once it has settled. Returns the formation's figures
/// (none when the model failed).
fn fill(
    setup: &Setup,
    wings: &mut [Wing],
    modelled: &Modelled,
    recommendation: Option<&Recommendation>,
) -> Option<Totals> {
    let solution = modelled.present.as_ref()?;
    let observed = &modelled.observed;
    for member in &observed.members {
        let id = &setup.config.aircraft_ids[member.index];
        let now = Present::of(solution, id, member.offset, observed.height);
        let wing = &mut wings[member.index];
        if member.index == setup.lead {
            let notes = observed.notes.clone();
            wing.state = WingState::Leader { now, notes };
        } else if let Some(now) = now {
            let advice = recommendation.and_then(|r| Advised::of(r, id));
            wing.state = WingState::Trailer { now, advice };
        }
    }
    Some(Totals {
        ratio: solution.total_cd_ratio,
        total_drag: solution.total_drag_ratio,
        recommended: recommendation.map(|r| Predicted {
            ratio: r.advice.total_cd_ratio_recommended,
            total_drag: r.advice.total_drag_ratio_recommended,
            evaluations: r.advice.evaluations,
        }),
    })
}
