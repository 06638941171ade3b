//! One cycle of the node, as a pure function of the configuration, the
//! inputs received so far and the time: the live node and the bag replay
//! both call [`run`], so that they give the same numbers.
//!
//! Each cycle computes every aircraft's trimmed drag ratio where it is now
//! (one trimmed evaluation of the optimiser's model, warm-started), and
//! reports the optimiser's latest recommendation beside it. The optimiser
//! runs either inside the cycle, a fixed number of iterations per cycle
//! from its own state ([`Optimiser::Inline`]: simulated time and bag
//! replay, so that the output is a function of the inputs), or beside it
//! ([`Optimiser::Beside`]: the live node's background task, whose latest
//! result the cycle is handed), so that the ratios never wait for it.
//!
//! Offsets are from the leader's root quarter chord, in metres, in the
//! leader's flight-path frame: x aft, y starboard, z up (the model's
//! formation frame). The heading is the leader's velocity's when it flies
//! faster than `min_heading_speed` (odometry), else its body x axis's.

use super::config::{AltitudeSource, NodeConfig, PoseReference};
use super::flight_path::{FlightPath, setpoint, world_frame};
use super::inputs::{InputError, Inputs, PoseState, Track, age, ahead};
use super::msgs::{
    ColorRgba, DiagnosticArray, DiagnosticStatus, Float64, FormationAdvice, Header, KeyValue, Marker, MarkerArray,
    Point, Pose, PoseStamped, Quaternion, Time, TransformStamped, Vector3Stamped, WingAdvice,
};
use super::tf::flight_path_transform;
use formation_drag::advice::settings::{Objective, ValidSettings};
use formation_drag::advice::{Advice, AdviceStatus, WarmStart, advise_from, ratios_from};
use formation_drag::scene::Scene;
use formation_drag::solve::Solution;

use super::sweet_spot::{KEEP, Spot, moved, spots};

/// Where a cycle's recommendation comes from.
#[derive(Clone, Copy, Debug)]
pub enum Optimiser<'a> {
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

/// What one cycle leaves for the next.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CycleState {
    /// The last trim, and inline the optimiser's state.
    warm: Option<WarmStart>,
    /// Inline: the latest recommendation.
    latest: Option<Recommendation>,
}

/// The formation one cycle modelled, for an optimiser that runs beside the
/// cycles: its scene and the stamp of its poses.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// The formation the cycle modelled, leader first, each aircraft at its
    /// offset in the leader's flight-path frame.
    pub scene: Scene,
    /// The newest stamp among the inputs it used: the cycle's `header.stamp`.
    pub stamp: Time,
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

/// The frame id of the offsets: the leader's flight-path frame.
pub fn flight_path_frame(config: &NodeConfig) -> String {
    format!("{}/flight_path", config.leader)
}

/// Why a wing's numbers are missing this cycle (all of them: [`nan_wing`];
/// or its recommendation: [`Missing::mark`]): the status it is published
/// with (`WingAdvice::STATUS_*`, in one place: [`Missing::status`]) and the
/// message that says why.
#[derive(Clone, Debug, PartialEq)]
enum Missing {
    /// No input received yet (the message empty, or naming what is missing).
    NoData(String),
    /// The newest input is older than `stale_timeout_s`.
    Stale(String),
    /// An input refused, or a position no formation has.
    InvalidInput(String),
    /// The model failed with the wing in it.
    ModelFailed(String),
    /// Nothing failed: the formation this wing flies in cannot be modelled
    /// yet (no leader).
    Waiting(String),
}

impl Missing {
    /// The status the wing is published with.
    fn status(&self) -> u8 {
        match self {
            Missing::NoData(_) => WingAdvice::STATUS_NO_DATA,
            Missing::Stale(_) => WingAdvice::STATUS_STALE,
            Missing::InvalidInput(_) => WingAdvice::STATUS_INVALID_INPUT,
            Missing::ModelFailed(_) => WingAdvice::STATUS_MODEL_FAILED,
            Missing::Waiting(_) => WingAdvice::STATUS_WAITING,
        }
    }

    /// Marks `w` with this status and message, its numbers as they are.
    fn mark(self, w: &mut WingAdvice) {
        w.status = self.status();
        w.message = self.message().to_owned();
    }

    /// Why, as the wing's message says it.
    fn message(&self) -> &str {
        match self {
            Missing::NoData(m)
            | Missing::Stale(m)
            | Missing::InvalidInput(m)
            | Missing::ModelFailed(m)
            | Missing::Waiting(m) => m,
        }
    }
}

/// Why an aircraft is out of this cycle's model.
fn exclusion(track: &Track, now: Time, config: &NodeConfig) -> Option<Missing> {
    if let Some(r) = &track.pose_rejected
        && !matches!(r.why, InputError::OutOfOrder { .. })
    {
        return Some(Missing::InvalidInput(format!("pose refused: {}", r.why)));
    }
    let Some(p) = &track.pose else {
        return Some(Missing::NoData("no pose received".into()));
    };
    let a = age(now, p.stamp);
    if a > config.stale_timeout_s {
        return Some(Missing::Stale(format!(
            "pose {a:.3} s old, over stale_timeout_s {}",
            config.stale_timeout_s
        )));
    }
    if let Some(by) = ahead(p.stamp, now, config.stale_timeout_s) {
        return Some(Missing::InvalidInput(format!("pose {}", InputError::FutureStamp(by))));
    }
    None
}

/// Unit vectors (aft, starboard) of the leader's flight-path frame, in
/// the frame its pose is in, or why there is none.
fn flight_path_axes(leader: &PoseState, config: &NodeConfig) -> Result<([f64; 2], [f64; 2]), LeaderError> {
    let horizontal = |v: [f64; 3]| {
        let n = v[0].hypot(v[1]);
        (n, [v[0] / n, v[1] / n])
    };
    let along = match leader.velocity.map(horizontal) {
        Some((speed, d)) if speed >= config.min_heading_speed && speed > 0.0 => d,
        _ => {
            let (n, d) = horizontal(leader.forward);
            if n < 1e-6 {
                return Err(LeaderError::NoHeading);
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

/// Why the leader cannot be placed this cycle: its formation then has no
/// frame (its `Display` is the message its wing says it with).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
enum LeaderError {
    /// Too slow for a heading from its velocity, and its body x axis
    /// vertical.
    #[error("the leader points vertically: no heading")]
    NoHeading,
    /// Its pose refused for the height (altitude from the pose: not above
    /// `ground_elevation`).
    #[error("pose refused: {0}")]
    PoseRefused(InputError),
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
fn leader_height(
    track: &Track,
    now: Time,
    config: &NodeConfig,
) -> Result<(Option<f64>, Option<NoHeight>), LeaderError> {
    match config.altitude_source {
        AltitudeSource::None => Ok((None, None)),
        AltitudeSource::PoseZ => {
            let z = track.pose.map_or(f64::NAN, |p| p.position[2]);
            let h = z - config.ground_elevation;
            if h > 0.0 {
                Ok((Some(h), None))
            } else {
                Err(LeaderError::PoseRefused(InputError::BelowGround(-h)))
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

/// Wing `id` with no numbers (NaN, as WingAdvice.msg documents), for the
/// reason `why`.
fn nan_wing(id: &str, why: Missing) -> WingAdvice {
    let n = f64::NAN;
    let mut w = WingAdvice {
        id: id.into(),
        status: 0,
        message: String::new(),
        drag_ratio: n,
        cl: n,
        alpha_deg: n,
        roll_moment: n,
        height: n,
        input_age: n,
        dx: n,
        dy: n,
        dz: n,
        recommended_dy: n,
        recommended_dz: n,
        correction_dy: n,
        correction_dz: n,
        predicted_drag_ratio: n,
        aileron_deg: n,
        total_drag_ratio: n,
        predicted_total_drag_ratio: n,
        predicted_fuel_saving: n,
        sweet_spot_angle: n,
        sweet_spot_90_long: n,
        sweet_spot_90_short: n,
        sweet_spot_50_long: n,
        sweet_spot_50_short: n,
    };
    why.mark(&mut w);
    w
}

/// A settling trailer's message: how far the optimiser's last step moved
/// its recommendation.
fn settling(moved: f64) -> String {
    match moved.is_finite() {
        true => format!("settling: the optimiser's last step moved the recommendation {moved:.2} m"),
        false => "settling: the optimiser's first steps for this trailer".into(),
    }
}

fn status_code(s: AdviceStatus) -> u8 {
    match s {
        AdviceStatus::Converged => WingAdvice::STATUS_OK,
        AdviceStatus::AtBound => WingAdvice::STATUS_AT_BOUND,
        AdviceStatus::TrustRegion => WingAdvice::STATUS_TRUST_REGION,
        AdviceStatus::Infeasible => WingAdvice::STATUS_INFEASIBLE,
        // The node's optimiser runs a few iterations per step: stopping at
        // that budget is its anytime state, not a failure.
        AdviceStatus::NotConverged => WingAdvice::STATUS_SETTLING,
        AdviceStatus::Stalled | AdviceStatus::NumericalFailure => WingAdvice::STATUS_NOT_CONVERGED,
        // A status this node does not know yet (the enum is non-exhaustive):
        // its recommendation is no optimum it can vouch for.
        _ => WingAdvice::STATUS_NOT_CONVERGED,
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

/// The scene of the members, leader first: the paper's singular model
/// (the advice flies it with its own core, `advice.core_radius`, and its own
/// trim rotation).
fn scene_of(config: &NodeConfig, members: &[Member], height: Option<f64>) -> Scene {
    Scene {
        wake: config.model.wake,
        // Checked with the configuration.
        rollup: config.model.rollup().unwrap_or_default(),
        core_radius: 0.0,
        core_model: Default::default(),
        ground_height: height,
        trim: config.model.trim,
        trim_rotation: Default::default(),
        near_field: config.model.near_field,
        leader: Some(config.leader.clone()),
        surfaces: members
            .iter()
            .map(|m| config.surface(&config.aircraft_ids[m.index], m.offset))
            .collect(),
    }
}

/// What the inputs say this cycle (the `observe` stage): the aircraft
/// that can be modelled, leader first, their offsets in the flight-path
/// frame, the leader's height, and the newest stamp among what was used.
struct Observed {
    members: Vec<Member>,
    height: Option<f64>,
    newest: Time,
    /// With world poses, where the flight-path frame is.
    path: Option<FlightPath>,
}

/// What the model made of the members (the `model` stage): the ratios now
/// in the optimiser's model, and what the members and the height became
/// when an aircraft had to be left out.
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

/// Runs one cycle at `now` (the node's clock: wall or simulated) from the
/// previous cycle's state, the recommendation from `optimiser`: `observe`
/// (inputs → members, with refusals), `model` (scene → ratios and advice),
/// then the messages.
pub fn run(
    config: &NodeConfig,
    settings: &ValidSettings,
    inputs: &Inputs,
    now: Time,
    previous: Option<&CycleState>,
    optimiser: Optimiser,
) -> CycleOutput {
    let ids = &config.aircraft_ids;
    let lead = ids.iter().position(|id| *id == config.leader).unwrap_or(0);
    let mut wings: Vec<WingAdvice> = ids
        .iter()
        .map(|id| nan_wing(id, Missing::NoData(String::new())))
        .collect();
    let mut state = CycleState {
        warm: None,
        latest: previous.and_then(|p| p.latest.clone()),
    };
    let warm = previous.and_then(|p| p.warm.as_ref());
    let modelled = observe(config, inputs, now, lead, &mut wings)
        .map(|o| model(config, settings, o, warm, optimiser, lead, &mut wings, &mut state));
    let recommendation = match optimiser {
        Optimiser::Inline { .. } => state.latest.as_ref(),
        Optimiser::Beside(r) => r,
    };
    let total = fill(&mut wings, modelled.as_ref(), recommendation, lead);
    let model_warnings =
        (modelled.as_ref().and_then(|m| m.present.as_ref())).map_or_else(Vec::new, |s| s.warnings.clone());
    let path = modelled.as_ref().and_then(|m| m.observed.path);
    let setpoints = wings
        .iter()
        .enumerate()
        .map(|(i, w)| path.and_then(|p| setpoint(&p, w, i == lead, config)))
        .collect();
    let frame = flight_path_frame(config);
    let flight_path = path.map(|p| flight_path_transform(&p, world_frame(config), &frame));
    let (newest, present, job) = match modelled {
        Some(m) => (m.observed.newest, m.present.is_some(), m.job),
        None => (Time::default(), false, None),
    };
    let header = Header {
        stamp: newest,
        frame_id: frame.clone(),
    };
    let drag_ratios = wings.iter().map(|w| Float64 { data: w.drag_ratio }).collect();
    let offsets = wings
        .iter()
        .map(|w| Vector3Stamped {
            header: header.clone(),
            vector: Point {
                x: w.dx,
                y: w.recommended_dy,
                z: w.recommended_dz,
            },
        })
        .collect();
    let rec_stamp = recommendation.map_or(Time::default(), |r| r.stamp);
    let rec_age = recommendation.map_or(f64::NAN, |r| age(header.stamp, r.stamp));
    let summary = Summary {
        model: present,
        ratio: total.ratio,
        evaluations: total.evaluations,
        recommendation_age: rec_age,
        warnings: model_warnings,
    };
    let diagnostics = diagnostics(config, inputs, &wings, &header, now, &summary);
    let markers = markers(config, &wings, lead, &header);
    CycleOutput {
        advice: FormationAdvice {
            header,
            leader_id: config.leader.clone(),
            objective: match settings.objective {
                Objective::Formation => FormationAdvice::OBJECTIVE_FORMATION,
                Objective::Own => FormationAdvice::OBJECTIVE_OWN,
            },
            wings,
            formation_drag_ratio: total.ratio,
            predicted_formation_drag_ratio: total.predicted,
            formation_total_drag_ratio: total.total_drag,
            predicted_formation_total_drag_ratio: total.predicted_total_drag,
            evaluations: total.evaluations,
            cycle_time: 0.0,
            recommendation_stamp: rec_stamp,
            recommendation_age: rec_age,
            skipped_ticks: 0,
        },
        drag_ratios,
        offsets,
        setpoints,
        flight_path,
        diagnostics,
        markers,
        state,
        job,
    }
}

/// The `observe` stage: the leader's pose, heading and height, and every
/// trailer's offset from it at one instant. An aircraft whose inputs are
/// refused, stale or beyond any formation is marked on `wings` and left
/// out; `None` when the leader itself cannot be placed (every wing then
/// says why).
fn observe(config: &NodeConfig, inputs: &Inputs, now: Time, lead: usize, wings: &mut [WingAdvice]) -> Option<Observed> {
    let ids = &config.aircraft_ids;
    let relative = config.pose_reference == PoseReference::Leader;
    let leader_state = if relative {
        Ok(PoseState {
            stamp: now,
            position: [0.0; 3],
            forward: [1.0, 0.0, 0.0],
            velocity: None,
            track_velocity: None,
        })
    } else {
        let t = &inputs.tracks[lead];
        match exclusion(t, now, config) {
            Some(why) => Err(why),
            None => t.pose.ok_or(Missing::NoData("no pose received".into())),
        }
    };
    let leader_state = leader_state.and_then(|p| {
        let invalid = |e: LeaderError| Missing::InvalidInput(e.to_string());
        let axes = flight_path_axes(&p, config).map_err(invalid)?;
        let h = leader_height(&inputs.tracks[lead], now, config).map_err(invalid)?;
        Ok((p, axes, h))
    });
    let (lp, axes, (height, note)) = match leader_state {
        Ok(l) => l,
        Err(why) => {
            for (i, w) in wings.iter_mut().enumerate() {
                *w = if i == lead {
                    nan_wing(&config.leader, why.clone())
                } else {
                    // Nothing failed: there is no formation to model yet.
                    let wait = format!("waiting for the leader {}: {}", config.leader, why.message());
                    nan_wing(&ids[i], Missing::Waiting(wait))
                };
            }
            return None;
        }
    };
    let mut newest = Time::default();
    if !relative {
        newest = newest.max(lp.stamp);
    }
    // The leader's height, when used, is an input of this instant too.
    let height_stamp = (inputs.tracks[lead].height)
        .filter(|_| note.is_none() && height.is_some())
        .map_or(Time::default(), |hs| hs.stamp);
    newest = newest.max(height_stamp);
    let mut members = vec![Member {
        index: lead,
        offset: [0.0; 3],
    }];
    wings[lead].status = WingAdvice::STATUS_LEADER;
    wings[lead].message = note.map(|n| n.to_string()).unwrap_or_default();
    if !relative {
        wings[lead].input_age = age(now, lp.stamp);
    }
    let mut trailers = Vec::new();
    for (i, t) in inputs.tracks.iter().enumerate() {
        if i == lead {
            continue;
        }
        if let Some(why) = exclusion(t, now, config) {
            wings[i] = nan_wing(&ids[i], why);
            continue;
        }
        let Some(p) = t.pose else { continue };
        wings[i].input_age = age(now, p.stamp);
        trailers.push((i, p));
    }
    // Every position at the newest input's instant (the leader's pose
    // counts with world poses, a relative one being made up at `now`; its
    // height counts when used), so that the advice's stamp and its
    // setpoints' and frame's are one instant.
    let first = if relative { Time::default() } else { lp.stamp };
    let instant = (trailers.iter().map(|(_, p)| p.stamp)).fold(first.max(height_stamp), Time::max);
    let lp = aligned(&lp, instant, config);
    let reach = MAX_OFFSET_SPANS * config.wing_of(&config.leader).span;
    for (i, p) in trailers {
        let o = offset(&aligned(&p, instant, config), &lp, axes, config);
        if !o.iter().all(|v| v.abs() <= reach) {
            // Beyond any formation: left out, and says where it is.
            let why = format!("{:.3e} m from the leader, beyond {MAX_OFFSET_SPANS} spans", norm(o));
            wings[i] = nan_wing(&ids[i], Missing::InvalidInput(why));
            continue;
        }
        newest = newest.max(p.stamp);
        members.push(Member { index: i, offset: o });
    }
    let path = (!relative).then_some(FlightPath {
        origin: lp.position,
        aft: axes.0,
        starboard: axes.1,
        stamp: instant,
    });
    Some(Observed {
        members,
        height,
        newest,
        path,
    })
}

/// The `model` stage: the scene of the members, its ratios now in the
/// optimiser's model and, inline, the optimiser's step (its advice into
/// `state`). An aircraft the model cannot take (a trailer below the
/// ground, or one that no incidence trims) is left out and flagged; the
/// leader's height at fault leaves ground effect out; the others are
/// modelled without them.
#[allow(clippy::too_many_arguments)] // the stage's inputs, each once
fn model(
    config: &NodeConfig,
    settings: &ValidSettings,
    mut observed: Observed,
    warm: Option<&WarmStart>,
    optimiser: Optimiser,
    lead: usize,
    wings: &mut [WingAdvice],
    state: &mut CycleState,
) -> Modelled {
    let ids = &config.aircraft_ids;
    loop {
        let Observed {
            members,
            height,
            newest,
            ..
        } = &mut observed;
        let scene = scene_of(config, members, *height);
        let modelled = match optimiser {
            Optimiser::Inline { iterations } => advise_from(&scene, &settings.step(iterations), warm).map(|(a, w)| {
                let now = a.now.clone();
                let last = state.latest.take();
                state.latest = Some(Recommendation::new(*newest, a, &scene, settings, last.as_ref()));
                (now, w)
            }),
            Optimiser::Beside(_) => ratios_from(&scene, settings, warm),
        };
        let e = match modelled {
            Ok((now_solution, w)) => {
                state.warm = Some(w);
                let job = Some(Job { scene, stamp: *newest });
                return Modelled {
                    observed,
                    present: Some(now_solution),
                    job,
                };
            }
            Err(e) => e,
        };
        match culprit(&e, members, ids) {
            Some(k) if k > 0 => {
                let m = members.remove(k);
                wings[m.index] = nan_wing(&ids[m.index], Missing::ModelFailed(format!("left out: {e}")));
            }
            Some(_) if height.is_some() => {
                *height = None;
                let note = format!("ground effect left out: {e}");
                let w = &mut wings[lead];
                w.message = if w.message.is_empty() {
                    note
                } else {
                    format!("{}; {note}", w.message)
                };
            }
            _ => {
                for m in members.iter() {
                    Missing::ModelFailed(format!("the model failed: {e}")).mark(&mut wings[m.index]);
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

/// The formation's figures of one cycle (the `fill` stage's result).
#[derive(Clone, Copy, Debug)]
struct Totals {
    /// `Σ D / Σ D_s` now, and at the recommended offsets.
    ratio: f64,
    predicted: f64,
    /// The total-drag (fuel-flow) ratio now, and at the recommended
    /// offsets (NaN without drag polars).
    total_drag: f64,
    predicted_total_drag: f64,
    /// Trimmed solves the optimiser used for the recommendation.
    evaluations: u32,
}

/// Fills in the members' numbers: the ratios now, and the latest
/// recommendation for each trailer it has, matched by aircraft id, with its
/// sweet spot once it has settled. Returns the formation's figures.
fn fill(
    wings: &mut [WingAdvice],
    modelled: Option<&Modelled>,
    recommendation: Option<&Recommendation>,
    lead: usize,
) -> Totals {
    let mut total = Totals {
        ratio: f64::NAN,
        predicted: f64::NAN,
        total_drag: f64::NAN,
        predicted_total_drag: f64::NAN,
        evaluations: 0,
    };
    let Some((m, now_solution)) = modelled.and_then(|m| Some((m, m.present.as_ref()?))) else {
        return total;
    };
    total.ratio = now_solution.total_cd_ratio.unwrap_or(f64::NAN);
    total.total_drag = now_solution.total_drag_ratio.unwrap_or(f64::NAN);
    if let Some(r) = recommendation {
        total.predicted = r.advice.total_cd_ratio_recommended;
        total.predicted_total_drag = r.advice.total_drag_ratio_recommended.unwrap_or(f64::NAN);
        total.evaluations = r.advice.evaluations as u32;
    }
    let height = m.observed.height;
    for member in &m.observed.members {
        let w = &mut wings[member.index];
        let found = now_solution.aircraft.iter().find(|a| a.id == w.id);
        let main = now_solution.surfaces.iter().find(|s| s.aircraft == w.id);
        let (Some(now_a), Some(now_s)) = (found, main) else {
            continue;
        };
        w.drag_ratio = now_a.cd_ratio.unwrap_or(f64::NAN);
        w.cl = now_a.cl;
        w.alpha_deg = now_s.alpha_deg;
        w.roll_moment = now_a.cl_roll;
        w.aileron_deg = now_a.aileron_deg;
        w.total_drag_ratio = now_a.total_drag_ratio.unwrap_or(f64::NAN);
        w.height = height.map_or(f64::NAN, |h| h + member.offset[2]);
        [w.dx, w.dy, w.dz] = member.offset;
        if member.index == lead {
            [w.recommended_dy, w.recommended_dz, w.correction_dy, w.correction_dz] = [0.0; 4];
            w.predicted_drag_ratio = w.drag_ratio;
            w.predicted_total_drag_ratio = w.total_drag_ratio;
            w.predicted_fuel_saving = 1.0 - w.total_drag_ratio;
        } else if let Some((r, k, t)) = recommendation.and_then(|r| {
            let (k, t) = r.advice.trailers.iter().enumerate().find(|(_, t)| t.id == w.id)?;
            Some((r, k, t))
        }) {
            [w.recommended_dy, w.recommended_dz] = t.recommended;
            [w.correction_dy, w.correction_dz] =
                [t.recommended[0] - member.offset[1], t.recommended[1] - member.offset[2]];
            w.predicted_drag_ratio = t.cd_ratio_recommended;
            w.predicted_total_drag_ratio = t.total_drag_ratio_recommended.unwrap_or(f64::NAN);
            w.predicted_fuel_saving = 1.0 - w.predicted_total_drag_ratio;
            w.status = status_code(t.status);
            w.message = match w.status {
                WingAdvice::STATUS_SETTLING => settling(r.moved.get(k).copied().unwrap_or(f64::NAN)),
                _ => t.status.describe().into(),
            };
            if let Some(s) = r.sweet.iter().find(|s| s.spot.id == w.id) {
                fill_sweet_spot(w, s);
            }
        } else {
            Missing::Waiting("waiting for the optimiser's first recommendation for this formation".into()).mark(w);
        }
    }
    total
}

/// A trailer's sweet spot on its wing: the long axis's angle and the
/// semi-axes of each share in [`KEEP`] (NaN where the quadratic model has
/// no ellipse).
fn fill_sweet_spot(w: &mut WingAdvice, s: &Spot) {
    let Some(first) = s.spot.levels.first() else {
        return;
    };
    // `axes` are the stiffer first: the long axis is the second.
    let long = first.axes[1];
    w.sweet_spot_angle = long[1].atan2(long[0]);
    for l in &s.spot.levels {
        let semi = [l.ellipse[1], l.ellipse[0]];
        if l.keep == KEEP[0] {
            [w.sweet_spot_90_long, w.sweet_spot_90_short] = semi;
        } else if l.keep == KEEP[1] {
            [w.sweet_spot_50_long, w.sweet_spot_50_short] = semi;
        }
    }
}

fn kv(key: &str, value: impl std::fmt::Display) -> KeyValue {
    KeyValue {
        key: key.into(),
        value: value.to_string(),
    }
}

/// The cycle's own figures in `/diagnostics`.
struct Summary {
    /// Whether the formation could be modelled.
    model: bool,
    /// The formation's drag ratio now.
    ratio: f64,
    /// The optimiser's trimmed solves for the recommendation.
    evaluations: u32,
    /// Its age, s (NaN: none yet).
    recommendation_age: f64,
    /// What the model's solution warns of (a kinked wing's near-field
    /// artefact, an aircraft without a solo flight, a chord wake through
    /// the ground).
    warnings: Vec<String>,
}

/// `/diagnostics`: the cycle, then one status per aircraft's inputs, named
/// by task ([`super::diagnostics::Updater`] prefixes the node's name), the
/// hardware the aircraft (the cycle's: the leader, whose formation it is).
fn diagnostics(
    config: &NodeConfig,
    inputs: &Inputs,
    wings: &[WingAdvice],
    header: &Header,
    now: Time,
    summary: &Summary,
) -> DiagnosticArray {
    let modelled = wings.iter().filter(|w| w.drag_ratio.is_finite()).count();
    let failed = wings.iter().any(|w| w.status == WingAdvice::STATUS_MODEL_FAILED);
    let level = if !summary.model || failed {
        DiagnosticStatus::ERROR
    } else if modelled < wings.len() || !summary.warnings.is_empty() {
        DiagnosticStatus::WARN
    } else {
        DiagnosticStatus::OK
    };
    let mut status = vec![DiagnosticStatus {
        level,
        name: "cycle".into(),
        message: match level {
            DiagnosticStatus::OK => "every aircraft modelled".into(),
            DiagnosticStatus::WARN if modelled < wings.len() => {
                format!("{modelled} of {} aircraft modelled", wings.len())
            }
            DiagnosticStatus::WARN => format!(
                "every aircraft modelled; the model warns: {}",
                summary.warnings.join("; ")
            ),
            _ => "no advice this cycle".into(),
        },
        hardware_id: config.leader.clone(),
        values: vec![
            kv("cycle_time_s", "0"),
            kv("aircraft_modelled", modelled),
            kv("skipped_ticks", 0),
            kv("evaluations", summary.evaluations),
            kv("formation_drag_ratio", summary.ratio),
            kv("recommendation_age_s", summary.recommendation_age),
            kv("newest_input_stamp_s", header.stamp.to_nanos() as f64 * 1e-9),
        ],
    }];
    status[0]
        .values
        .extend(summary.warnings.iter().map(|w| kv("model_warning", w)));
    for ((id, t), w) in config.aircraft_ids.iter().zip(&inputs.tracks).zip(wings) {
        // A height from a −inf range, clamped to the sensor's minimum.
        let clamped = t
            .height
            .filter(|h| h.clamped && t.height_rejected.is_none())
            .and_then(|h| h.height);
        let level = match w.status {
            WingAdvice::STATUS_STALE | WingAdvice::STATUS_NO_DATA => DiagnosticStatus::STALE,
            WingAdvice::STATUS_INVALID_INPUT | WingAdvice::STATUS_MODEL_FAILED => DiagnosticStatus::ERROR,
            // A refused sample the aircraft goes on without (an
            // out-of-order pose, a refused height) is a warning.
            _ if t.pose_rejected.is_some() || t.height_rejected.is_some() || clamped.is_some() => {
                DiagnosticStatus::WARN
            }
            // The optimiser's normal states, whose message says how it is
            // getting on.
            WingAdvice::STATUS_SETTLING | WingAdvice::STATUS_WAITING => DiagnosticStatus::OK,
            _ if !w.message.is_empty() => DiagnosticStatus::WARN,
            _ => DiagnosticStatus::OK,
        };
        let ages = |s: Option<Time>| s.map_or("none".to_string(), |s| format!("{:.3}", age(now, s)));
        // The speed from the last two poses: what aligns them unless an
        // odometry twist does (see `aligned`).
        let speed = t.pose.and_then(|p| p.track_velocity).map_or("none".to_string(), |v| {
            format!("{:.3}", v.iter().map(|c| c * c).sum::<f64>().sqrt())
        });
        let mut values = vec![
            kv("pose_age_s", ages(t.pose.map(|p| p.stamp))),
            kv("altitude_age_s", ages(t.height.map(|h| h.stamp))),
            kv("track_speed_mps", speed),
            kv("inputs_refused", t.rejections),
        ];
        if let Some(r) = t.pose_rejected.as_ref().or(t.height_rejected.as_ref()) {
            values.push(kv("last_refusal", &r.why));
        }
        let clamp_note = clamped.map(|h| {
            values.push(kv("altitude_clamped_m", h));
            format!("the altitude reads -inf (closer than its sensor measures): height clamped to min_range {h} m")
        });
        status.push(DiagnosticStatus {
            level,
            name: format!("{id} inputs"),
            message: match (w.message.is_empty(), clamp_note) {
                (true, None) => "ok".into(),
                (true, Some(note)) => note,
                (false, None) => w.message.clone(),
                (false, Some(note)) => format!("{}; {note}", w.message),
            },
            hardware_id: id.clone(),
            values,
        });
    }
    DiagnosticArray {
        header: header.clone(),
        status,
    }
}

/// RViz markers in the flight-path frame: each wing now (solid) and where
/// it is advised to fly (translucent), with its drag ratio as text, and
/// around the recommendation its sweet spot's 50 % and 90 % ellipses.
fn markers(config: &NodeConfig, wings: &[WingAdvice], lead: usize, header: &Header) -> MarkerArray {
    let mut out = vec![Marker {
        header: header.clone(),
        action: Marker::DELETEALL,
        ..Marker::default()
    }];
    // The flight-path frame's x is aft and y starboard; RViz draws it as a
    // right-handed frame, so the wings appear as they fly.
    let wing_marker = |id: i32, w: &WingAdvice, at: [f64; 3], alpha: f32| {
        let g = config.wing_of(&w.id);
        Marker {
            header: header.clone(),
            ns: "wings".into(),
            id,
            r#type: Marker::CUBE,
            action: Marker::ADD,
            pose: Pose {
                position: Point {
                    x: at[0],
                    y: at[1],
                    z: at[2],
                },
                orientation: Quaternion::default(),
            },
            scale: Point {
                x: g.root_chord,
                y: g.span,
                z: 0.05 * g.root_chord,
            },
            color: ColorRgba {
                r: 0.2,
                g: 0.5,
                b: 1.0,
                a: alpha,
            },
            ..Marker::default()
        }
    };
    for (k, w) in wings.iter().enumerate() {
        if !w.dx.is_finite() {
            continue;
        }
        let k = k as i32;
        out.push(wing_marker(3 * k, w, [w.dx, w.dy, w.dz], 1.0));
        if k as usize != lead && w.recommended_dy.is_finite() {
            out.push(wing_marker(
                3 * k + 1,
                w,
                [w.dx, w.recommended_dy, w.recommended_dz],
                0.35,
            ));
        }
        if k as usize != lead {
            out.extend(sweet_spot_markers(w, 2 * k, header));
        }
        out.push(Marker {
            header: header.clone(),
            ns: "labels".into(),
            id: 3 * k + 2,
            r#type: Marker::TEXT_VIEW_FACING,
            action: Marker::ADD,
            pose: Pose {
                position: Point {
                    x: w.dx,
                    y: w.dy,
                    z: w.dz + 1.0,
                },
                orientation: Quaternion::default(),
            },
            scale: Point { x: 0.0, y: 0.0, z: 0.8 },
            color: ColorRgba {
                r: 1.0,
                g: 1.0,
                b: 1.0,
                a: 1.0,
            },
            text: format!("{} {:.3}", w.id, w.drag_ratio),
            ..Marker::default()
        });
    }
    MarkerArray { markers: out }
}

/// A trailer's sweet-spot ellipses (ids `id` and `id + 1` of the
/// `sweet_spot` namespace), flat discs across the flight path around its
/// recommendation: none until it has settled.
fn sweet_spot_markers(w: &WingAdvice, id: i32, header: &Header) -> Vec<Marker> {
    // A cylinder's axis is its z: turned a quarter about y onto the flight
    // path (x), then by the long axis's angle about x, so that its y is
    // the long axis.
    let (s, c) = (0.5 * w.sweet_spot_angle).sin_cos();
    let r = std::f64::consts::FRAC_1_SQRT_2;
    let orientation = Quaternion {
        x: r * s,
        y: r * c,
        z: r * s,
        w: r * c,
    };
    let levels = [
        (w.sweet_spot_50_long, w.sweet_spot_50_short, 0.2, 0),
        (w.sweet_spot_90_long, w.sweet_spot_90_short, 0.45, 1),
    ];
    let drawn = levels
        .into_iter()
        .filter(|(long, short, ..)| long.is_finite() && short.is_finite());
    drawn
        .map(|(long, short, alpha, k)| Marker {
            header: header.clone(),
            ns: "sweet_spot".into(),
            id: id + k,
            r#type: Marker::CYLINDER,
            action: Marker::ADD,
            pose: Pose {
                position: Point {
                    x: w.dx,
                    y: w.recommended_dy,
                    z: w.recommended_dz,
                },
                orientation,
            },
            scale: Point {
                x: 2.0 * short,
                y: 2.0 * long,
                z: 0.02 * long,
            },
            color: ColorRgba {
                r: 0.1,
                g: 0.8,
                b: 0.3,
                a: alpha,
            },
            ..Marker::default()
        })
        .collect()
}
