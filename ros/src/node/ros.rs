//! The node on ROS 2: ros2-client (RustDDS) under tokio. It subscribes to
//! every aircraft's inputs, runs [`cycle::run`] on a timer (wall time, or
//! `/clock` with `use_sim_time`), publishes the outputs and serves its
//! parameters, validating every change before it is applied. It takes
//! `/tf` and `/tf_static` ([`super::tf`]), broadcasts the leader's
//! flight-path frame, and, managed, follows its lifecycle
//! (`super::managed`).
//!
//! The tick loop never waits on anything but its wake-ups: a cycle runs on
//! a `Worker` while the loop goes on listening, so that a signal ends the
//! node at once whatever the cycle's size, a change of time source re-arms
//! it within [`HOUSEKEEPING`], and the `Watchdog` sees a cycle that never
//! returns as it sees one that never publishes, and a DDS participant whose
//! threads ended.

use std::pin::Pin;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use futures::StreamExt;
use ros2_client::{
    Node, NodeName, NodeOptions, ParameterValue, Publisher, QosProfile,
    qos::{Durability, History, Reliability, WhenFull},
};
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::args::{Naming, RosArgs};
use super::clock::{Jump, NodeClock};
use super::config::NodeConfig;
use super::cycle::{self, CycleOutput, NODE_NAME};
use super::dds::{domain_id, publisher, qos_inputs, qos_outputs, topic, wall_now};
use super::diagnostics::Updater;
use super::error::NodeError;
use super::error::ros;
use super::inputs::{InputError, InputMsg, Inputs, Writer};
use super::lifecycle::Lifecycle;
use super::logging::Rosout;
use super::managed;
use super::msgs::{
    Clock, DiagnosticArray, DiagnosticStatus, Float64, FormationAdvice, Header, MarkerArray, PoseStamped, TfMessage,
    Time, Vector3Stamped,
};
use super::optimizer::Background;
use super::params::{self, ParamError, Parameters};
use super::scale;
use super::security::{self, SecurityEnv};
use super::tf::TfBuffer;
use super::topics::{self, Kind, OutputTopics, RosType};
use super::watchdog::{Stalled, Watchdog};
use super::worker::{Share, Worker, WorkerError};
use formation_drag::advice::ValidSettings;

/// How often the tick loop reads `use_sim_time` (ros2-client tells no
/// callback of it) and asks the watchdog.
pub const HOUSEKEEPING: Duration = Duration::from_millis(100);

/// What the command line and the environment say, checked.
pub struct Launch {
    /// The parameters, files first, then `-p` overrides.
    pub params: Parameters,
    /// The configuration the parameters make, validated.
    pub config: NodeConfig,
    /// The node's namespace, name and topic remaps.
    pub naming: Naming,
    /// The DDS domain, from `ROS_DOMAIN_ID` (default 0).
    pub domain_id: u16,
    /// The `ROS_SECURITY_*` environment.
    pub security: SecurityEnv,
    /// `--enclave`, if given.
    pub enclave: Option<String>,
}

impl Launch {
    /// Reads `--ros-args` (files first, then `-p`, as rcl does),
    /// `ROS_DOMAIN_ID` and the `ROS_SECURITY_*` variables.
    pub fn from_args(args: RosArgs) -> Result<Self, NodeError> {
        let naming = Naming::new(&args, NODE_NAME);
        let params = Parameters::load(&args.params_files, &args.overrides, &naming.fqn())?;
        let config = params.config()?;
        topics::check(&config, &naming)?;
        Ok(Launch {
            params,
            config,
            naming,
            domain_id: domain_id()?,
            security: SecurityEnv::from_env()?,
            enclave: args.enclave,
        })
    }
}

/// What the parameter callbacks and the cycle share.
struct Shared {
    params: Parameters,
    /// Shared, not copied: every input message reads it.
    config: Arc<NodeConfig>,
    settings: ValidSettings,
    /// Before the node runs, ros2-client replays every declared value
    /// through the callbacks; those are accepted as loaded.
    running: bool,
}

/// Spawns a task that hands every message on `fqn` to `f`, with its
/// writer's GUID.
fn subscribe<M, F, G>(
    rt: &tokio::runtime::Handle,
    node: &mut Node,
    fqn: &str,
    ty: RosType,
    qos: &QosProfile,
    (mut f, mut undecodable): (F, G),
) -> Result<(), NodeError>
where
    M: DeserializeOwned + 'static + Send + Sync,
    F: FnMut(M, Writer) + Send + 'static,
    G: FnMut(String) + Send + 'static,
{
    let t = topic(node, fqn, ty, qos)?;
    let sub = node
        .create_subscription::<M>(&t, Some(qos.clone()))
        .map_err(ros("create subscription"))?;
    let name = fqn.to_owned();
    rt.spawn(async move {
        let stream = sub.async_stream();
        futures::pin_mut!(stream);
        let mut warnings = RateLimited::new(std::time::Duration::from_secs(10));
        while let Some(r) = stream.next().await {
            match r {
                Ok((m, info)) => {
                    tracing::trace!("{name}: message");
                    f(m, Some(info.publisher_gid().to_bytes16()))
                }
                // A sample that does not decode is refused like a bad one
                // (flagged in the advice, as the replay does), and said
                // in the log at most every ten seconds.
                Err(e) => {
                    let why = crate::bounded::echo(&format!("{e:?}"));
                    if let Some(quiet) = warnings.allow(Instant::now()) {
                        let since = if quiet > 0 {
                            format!(" ({quiet} more since the last warning)")
                        } else {
                            String::new()
                        };
                        tracing::warn!("{name}: cannot read a message: {why}{since}");
                    }
                    undecodable(why)
                }
            }
        }
    });
    Ok(())
}

/// A warning let through at most once per `every`, counting those held.
struct RateLimited {
    every: std::time::Duration,
    last: Option<Instant>,
    held: u64,
}

impl RateLimited {
    fn new(every: std::time::Duration) -> Self {
        RateLimited {
            every,
            last: None,
            held: 0,
        }
    }

    /// `Some(held since the last)` when a warning may go out at `now`.
    fn allow(&mut self, now: Instant) -> Option<u64> {
        if self.last.is_some_and(|l| now.duration_since(l) < self.every) {
            self.held += 1;
            return None;
        }
        self.last = Some(now);
        Some(std::mem::take(&mut self.held))
    }
}

/// The node's publishers.
struct Outputs {
    advice: Publisher<FormationAdvice>,
    drag_ratio: Vec<Publisher<Float64>>,
    offset: Vec<Publisher<Vector3Stamped>>,
    setpoint: Vec<Publisher<PoseStamped>>,
    /// `/tf`: the leader's flight-path frame.
    tf: Publisher<TfMessage>,
    diagnostics: Publisher<DiagnosticArray>,
    markers: Option<Publisher<MarkerArray>>,
}

impl Outputs {
    /// The publishers of every output topic of `config`.
    fn new(node: &mut Node, config: &NodeConfig, naming: &Naming) -> Result<Self, NodeError> {
        let q = qos_outputs();
        let names = OutputTopics::new(config, naming);
        Ok(Outputs {
            advice: publisher(node, &names.advice, topics::ADVICE, &q)?,
            drag_ratio: names
                .drag_ratio
                .iter()
                .map(|n| publisher(node, n, topics::FLOAT64, &q))
                .collect::<Result<_, _>>()?,
            offset: names
                .offset
                .iter()
                .map(|n| publisher(node, n, topics::VECTOR3_STAMPED, &q))
                .collect::<Result<_, _>>()?,
            setpoint: names
                .setpoint
                .iter()
                .map(|n| publisher(node, n, topics::POSE, &q))
                .collect::<Result<_, _>>()?,
            tf: publisher(node, topics::TF_TOPIC, topics::TF, &tf_qos(false))?,
            diagnostics: publisher(node, &names.diagnostics, topics::DIAGNOSTICS, &q)?,
            markers: match &names.markers {
                Some(n) => Some(publisher(node, n, topics::MARKERS, &q)?),
                None => None,
            },
        })
    }

    /// Publishes a cycle's messages, and `/diagnostics` when they are
    /// due; whether its advice went out.
    fn publish(&self, out: CycleOutput, diagnostics: Option<DiagnosticArray>) -> bool {
        fn send<M: Serialize + std::fmt::Debug>(p: &Publisher<M>, m: M, what: &str) -> bool {
            p.publish(m)
                .map_err(|e| tracing::warn!("cannot publish {what}: {e:?}"))
                .is_ok()
        }
        for (p, m) in self.drag_ratio.iter().zip(out.drag_ratios) {
            send(p, m, "a drag ratio");
        }
        for (p, m) in self.offset.iter().zip(out.offsets) {
            send(p, m, "an offset");
        }
        if let Some(t) = out.flight_path {
            send(&self.tf, TfMessage { transforms: vec![t] }, "the flight-path frame");
        }
        for (p, m) in self.setpoint.iter().zip(out.setpoints) {
            if let Some(m) = m {
                send(p, m, "a setpoint");
            }
        }
        if let Some(d) = diagnostics {
            send(&self.diagnostics, d, "diagnostics");
        }
        if let Some(p) = &self.markers {
            send(p, out.markers, "markers");
        }
        send(&self.advice, out.advice, "the advice")
    }
}

/// Locks `m`, a poisoned lock taken as it is (a panicked cycle leaves the
/// inputs and the configuration whole: each is replaced at once).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The node's options: its parameters declared with their descriptors
/// ([`params::descriptor`]), and the callbacks that
/// validate a change (`validator`) and apply it, waking the cycle loop
/// (`changed`) so that a new rate applies at once.
fn node_options(params: &Parameters, shared: &Arc<Mutex<Shared>>, changed: &Arc<tokio::sync::Notify>) -> NodeOptions {
    let mut options = NodeOptions::new().enable_rosout(true);
    for (name, value) in params.iter() {
        options = options.declare_parameter_with_descriptor(name, value.clone(), params::descriptor(name, value));
    }
    let (v, a, notify) = (shared.clone(), shared.clone(), changed.clone());
    options
        .parameter_validator(Box::new(move |name, value| {
            let s = v.lock().map_err(|_| "state poisoned".to_string())?;
            if !s.running || name == "use_sim_time" {
                return Ok(());
            }
            s.params
                .with_runtime_change(name, value)
                .map(|_| ())
                .map_err(|e| e.to_string())
        }))
        .parameter_set_action(Box::new(move |name, value| {
            let mut s = a.lock().map_err(|_| "state poisoned".to_string())?;
            if !s.running {
                return Ok(());
            }
            let (params, config) = s.params.with_runtime_change(name, value).map_err(|e| e.to_string())?;
            s.settings = config.advice_settings().map_err(|e| e.to_string())?;
            s.params = params;
            s.config = Arc::new(config);
            notify.notify_one();
            tracing::info!("parameter {name} set to {value:?}");
            Ok(())
        }))
}

/// What the input and `/clock` callbacks share with the tick loop.
#[derive(Clone)]
struct Live {
    shared: Arc<Mutex<Shared>>,
    inputs: Arc<Mutex<Inputs>>,
    /// What `/tf` and `/tf_static` told.
    tf: Arc<Mutex<TfBuffer>>,
    clock: Arc<Mutex<NodeClock>>,
    watchdog: Arc<Mutex<Watchdog>>,
}

impl Live {
    /// Clears the input history after `jump`, with one warning, and the
    /// watchdog's time of the last advice.
    fn forget(&self, jump: Jump) {
        tracing::warn!("{jump}: the input history is cleared");
        let config = lock(&self.shared).config.clone();
        *lock(&self.inputs) = Inputs::new(&config);
        lock(&self.tf).restart();
        lock(&self.watchdog).time_jumped();
    }
}

/// Subscribes to every aircraft's inputs: each message is applied to
/// `inputs` at the node's time (`/clock`'s with `use_sim_time`), an
/// undecodable one refused and flagged.
fn subscribe_inputs(
    rt: &tokio::runtime::Handle,
    node: &mut Node,
    (config, naming): (&NodeConfig, &Naming),
    live: &Live,
) -> Result<(), NodeError> {
    let qos_in = qos_inputs(config);
    for input in topics::inputs(config, naming) {
        let l = live.clone();
        let a = input.aircraft;
        // Runs `f` on the inputs at the node's time now, with the
        // configuration as it is now.
        let with_inputs = Arc::new(move |f: &dyn Fn(&mut Inputs, Time, &NodeConfig, &TfBuffer)| {
            let config = lock(&l.shared).config.clone();
            let clock = *lock(&l.clock);
            if !clock.sim() {
                lock(&l.watchdog).input(Instant::now());
            }
            let now = clock.now(wall_now()).unwrap_or_default();
            f(&mut lock(&l.inputs), now, &config, &lock(&l.tf));
        });
        let apply = with_inputs.clone();
        let feed = move |m: InputMsg, w: Writer| apply(&|i, t, c, tf| i.apply(a, (&m, w), t, (c, tf)));
        let pose = input.kind != Kind::Range;
        let refuse = move |why: String| {
            with_inputs(&|i, t, _, _| i.tracks[a].refuse(pose, t, InputError::Undecodable(why.clone())))
        };
        let (name, ty) = (&input.name, input.kind.ros_type());
        match input.kind {
            Kind::Pose => subscribe(
                rt,
                node,
                name,
                ty,
                &qos_in,
                (move |m, w| feed(InputMsg::Pose(m), w), refuse),
            )?,
            Kind::Odometry => subscribe(
                rt,
                node,
                name,
                ty,
                &qos_in,
                (move |m, w| feed(InputMsg::Odometry(m), w), refuse),
            )?,
            Kind::Range => subscribe(
                rt,
                node,
                name,
                ty,
                &qos_in,
                (move |m, w| feed(InputMsg::Range(m), w), refuse),
            )?,
        }
    }
    Ok(())
}

/// Subscribes to `/clock`, as rosbag2 and simulators publish it: each tick
/// goes to the node's clock (a jump back clears the inputs), the watchdog
/// and the returned receiver.
fn subscribe_clock(
    rt: &tokio::runtime::Handle,
    node: &mut Node,
    live: &Live,
) -> Result<tokio::sync::watch::Receiver<Option<Time>>, NodeError> {
    let (clock_tx, clock_rx) = tokio::sync::watch::channel(None::<Time>);
    let live = live.clone();
    let qos = QosProfile::subscription_default()
        .reliability(Reliability::BestEffort)
        .history(History::KeepLast { depth: 1 });
    let tick = move |m: Clock, _: Writer| {
        let (jump, sim) = {
            let mut c = lock(&live.clock);
            (c.tick(m.clock), c.sim())
        };
        if let Some(jump) = jump {
            live.forget(jump);
        }
        if sim {
            let period = cycle::period_ns(lock(&live.shared).config.rate_hz);
            lock(&live.watchdog).clock(Instant::now(), m.clock, period);
        }
        clock_tx.send_replace(Some(m.clock));
    };
    subscribe::<Clock, _, _>(rt, node, "/clock", topics::CLOCK, &qos, (tick, |_| ()))?;
    Ok(clock_rx)
}

/// Subscribes to `/tf` and `/tf_static` with tf2's listener QoS (reliable,
/// keep last 100; the static ones transient local): each transform goes to
/// the buffer, one it refuses is said in the log (at most every ten
/// seconds).
fn subscribe_tf(rt: &tokio::runtime::Handle, node: &mut Node, live: &Live) -> Result<(), NodeError> {
    for (name, is_static) in [(topics::TF_TOPIC, false), (topics::TF_STATIC_TOPIC, true)] {
        let tf = live.tf.clone();
        let mut warnings = RateLimited::new(Duration::from_secs(10));
        let take = move |m: TfMessage, _: Writer| {
            let refused = lock(&tf).add(&m, is_static);
            if let Some(first) = refused.first()
                && warnings.allow(Instant::now()).is_some()
            {
                tracing::warn!("{name}: {first} (refused; {} in this message)", refused.len());
            }
        };
        subscribe::<TfMessage, _, _>(rt, node, name, topics::TF, &tf_qos(is_static), (take, |_| ()))?;
    }
    Ok(())
}

/// tf2's QoS: reliable, keep last 100; `/tf_static` transient local.
fn tf_qos(is_static: bool) -> QosProfile {
    let q = QosProfile::publisher_default()
        .reliability(Reliability::Reliable {
            when_full: WhenFull::DEFAULT,
        })
        .history(History::KeepLast { depth: 100 });
    if is_static {
        q.durability(Durability::TransientLocal)
    } else {
        q.durability(Durability::Volatile)
    }
}

/// Runs the node until Ctrl-C (SIGINT) or SIGTERM: sets up its entities
/// (its log then also on `/rosout`), then runs the tick loop. Ends with
/// `NodeError::Stalled` when the watchdog finds it silent.
pub fn run(launch: Launch, rosout: &Rosout) -> Result<(), NodeError> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .map_err(|e| NodeError::Ros(format!("tokio: {e}")))?;
    let Launch {
        params,
        config,
        naming,
        domain_id,
        security,
        enclave,
    } = launch;
    let settings = config.advice_settings().map_err(ParamError::from)?;
    let shared = Arc::new(Mutex::new(Shared {
        params: params.clone(),
        config: Arc::new(config.clone()),
        settings,
        running: false,
    }));
    let changed = Arc::new(tokio::sync::Notify::new());

    let (context, secured) = security::context(domain_id, &security, enclave.as_deref())?;
    let options = node_options(&params, &shared, &changed);
    let mut node = context
        .new_node(
            NodeName::new(&naming.namespace, &naming.node).map_err(ros("node name"))?,
            options,
        )
        .map_err(ros("node"))?;
    rosout.attach(node.logging_handle());
    secured.log(&naming.fqn());
    if config.use_sim_time {
        node.set_parameter("use_sim_time", ParameterValue::Boolean(true))
            .map_err(NodeError::Ros)?;
    }
    let cost = scale::config_cost(&config);
    let live = Live {
        shared,
        inputs: Arc::new(Mutex::new(Inputs::new(&config))),
        tf: Arc::new(Mutex::new(TfBuffer::default())),
        clock: Arc::new(Mutex::new(NodeClock::new(config.use_sim_time))),
        watchdog: Arc::new(Mutex::new(Watchdog::new(
            Instant::now(),
            Duration::from_secs_f64(1.0 / config.rate_hz),
            cost,
        ))),
    };
    let handle = rt.handle().clone();
    subscribe_inputs(&handle, &mut node, (&config, &naming), &live)?;
    let clock = subscribe_clock(&handle, &mut node, &live)?;
    subscribe_tf(&handle, &mut node, &live)?;
    let outputs = Outputs::new(&mut node, &config, &naming)?;
    let lifecycle = config.managed.then(|| Arc::new(Mutex::new(Lifecycle::default())));
    if let Some(l) = &lifecycle {
        managed::start(&handle, &mut node, &naming.fqn(), l, &changed)?;
    }

    let spinner = node.spinner().map_err(ros("spinner"))?;
    rt.spawn(async move {
        if let Err(e) = spinner.spin().await {
            tracing::error!("the ROS spinner stopped: {e:?}");
        }
    });
    lock(&live.shared).running = true;
    tracing::info!(
        "{} on domain {domain_id}: {} aircraft, leader {}, {} Hz, {} strips a wing (a cycle expected to take {:.3} s){}",
        naming.fqn(),
        config.aircraft_ids.len(),
        config.leader,
        config.rate_hz,
        config.model.panels,
        cost.as_secs_f64(),
        if config.use_sim_time { ", sim time" } else { "" }
    );
    let ticks = Ticks {
        live,
        participant: context.domain_participant(),
        changed,
        clock,
        outputs,
        updater: Updater::new(&naming),
        lifecycle,
        worker: Worker::spawn("fd cycle", Share::Full)?,
        background: Background::spawn(&rt, Worker::spawn("fd optimiser", Share::Leftover)?),
    };
    let ended = rt.block_on(ticks.run(&node));
    // Readers and writers first (they live in the runtime's tasks), then the
    // node, then the participant: so that RustDDS can retire each in turn.
    // A cycle or an optimiser step still running is left to the process's
    // exit (its worker is not the runtime's).
    node.stop_spinner();
    rt.shutdown_timeout(Duration::from_secs(2));
    drop(node);
    drop(context);
    ended
}

/// The tick loop's state: what it shares with the callbacks, its wake-ups
/// and its publishers.
struct Ticks {
    live: Live,
    /// Watched: its threads must live.
    participant: ros2_client::dds::rustdds::DomainParticipant,
    /// A parameter changed.
    changed: Arc<tokio::sync::Notify>,
    /// `/clock`'s ticks.
    clock: tokio::sync::watch::Receiver<Option<Time>>,
    outputs: Outputs,
    /// Which cycles publish `/diagnostics`, named how.
    updater: Updater,
    /// A managed node's lifecycle: it cycles only while active.
    lifecycle: Option<Arc<Mutex<Lifecycle>>>,
    /// Where cycles run.
    worker: Worker,
    background: Background,
}

/// A cycle on the worker.
struct Pending {
    out: Pin<Box<dyn Future<Output = Result<CycleOutput, WorkerError>> + Send>>,
    now: Time,
    started: Instant,
    skipped: u32,
    /// The optimiser runs beside the cycles: the cycle's formation goes to it.
    beside: Option<(ValidSettings, usize)>,
}

/// What woke the tick loop.
enum Wake {
    /// A cycle is due at this time.
    Tick(Time),
    /// The cycle in flight ended.
    Done(Box<Result<CycleOutput, WorkerError>>),
    /// Look again: a parameter, the time source, the watchdog.
    Again,
}

/// The cycles' timing across wake-ups, started afresh at a jump of the
/// node's clock.
#[derive(Default)]
struct Timing {
    ticker: cycle::Ticker,
    last_tick: Option<Time>,
    state: Option<cycle::CycleState>,
    jumps: u64,
}

impl Ticks {
    /// Runs a cycle on every tick of the rate's timer (or of `/clock` with
    /// `use_sim_time`) until a signal, or a stall.
    async fn run(mut self, node: &Node) -> Result<(), NodeError> {
        let mut timing = Timing::default();
        let mut pending: Option<Pending> = None;
        let mut interval_rate = 0.0;
        let mut interval = tokio::time::interval(Duration::from_secs(1));
        let mut housekeeping = tokio::time::interval(HOUSEKEEPING);
        housekeeping.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        // Listeners made once, so that a signal during a cycle is kept.
        let listen = |kind| tokio::signal::unix::signal(kind).map_err(|e| NodeError::Ros(format!("signal: {e}")));
        let mut sigterm = listen(tokio::signal::unix::SignalKind::terminate())?;
        let mut sigint = listen(tokio::signal::unix::SignalKind::interrupt())?;
        let mut was_active = true;
        loop {
            let active = self.active();
            if active && !was_active {
                lock(&self.live.watchdog).resumed(Instant::now());
            }
            was_active = active;
            let config = lock(&self.live.shared).config.clone();
            let rate_hz = config.rate_hz;
            let use_sim = matches!(node.get_parameter("use_sim_time"), Some(ParameterValue::Boolean(true)));
            let jump = lock(&self.live.clock).set_source(use_sim);
            if let Some(jump) = jump {
                self.live.forget(jump);
            }
            let jumps = lock(&self.live.clock).jumps();
            if jumps != timing.jumps {
                timing = Timing {
                    jumps,
                    ..Timing::default()
                };
            }
            if rate_hz != interval_rate {
                interval_rate = rate_hz;
                interval = tokio::time::interval(Duration::from_secs_f64(1.0 / rate_hz));
                interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
                let period = Duration::from_secs_f64(1.0 / rate_hz);
                let cost = match scale::check_rate(&config) {
                    Ok(cost) => cost,
                    Err(e) => {
                        tracing::warn!("rate_hz {rate_hz} cannot be held: {e}");
                        e.cost
                    }
                };
                lock(&self.live.watchdog).set_rate(period, cost);
            }
            let period = cycle::period_ns(rate_hz);
            let idle = pending.is_none();
            let wake = tokio::select! {
                _ = sigint.recv() => break,
                _ = sigterm.recv() => break,
                out = async { pending.as_mut().expect("guarded by idle").out.as_mut().await }, if !idle => Wake::Done(Box::new(out)),
                _ = self.changed.notified() => Wake::Again,
                _ = housekeeping.tick() => Wake::Again,
                _ = interval.tick(), if !use_sim && idle => Wake::Tick(wall_now()),
                changed = self.clock.changed(), if use_sim && idle => {
                    if changed.is_err() { break; }
                    match *self.clock.borrow_and_update() {
                        Some(t) if timing.ticker.due(t.to_nanos(), period) => Wake::Tick(t),
                        _ => Wake::Again,
                    }
                }
            };
            match wake {
                // Inactive: no cycle, nothing published.
                Wake::Tick(_) if !active => timing.last_tick = None,
                Wake::Tick(now) => {
                    // Ticks that passed since the last cycle without one: a
                    // cycle overran, and the timer skipped them rather than
                    // queue them.
                    let skipped = timing.last_tick.map_or(0, |l| {
                        let periods = (now.to_nanos() - l.to_nanos()) as f64 / period as f64;
                        (periods.round() as i64 - 1).clamp(0, u32::MAX as i64) as u32
                    });
                    timing.last_tick = Some(now);
                    pending = Some(self.start(now, timing.state.take(), skipped, use_sim));
                }
                Wake::Done(out) => {
                    if let Some(p) = pending.take() {
                        timing.state = self.finish(p, *out);
                    }
                }
                Wake::Again => {}
            }
            let dds_alive = self.participant.threads_alive();
            let stalled = if active {
                lock(&self.live.watchdog).stalled(Instant::now(), dds_alive)
            } else {
                (!dds_alive).then_some(Stalled::DdsStopped)
            };
            if let Some(stalled) = stalled {
                self.report(&stalled);
                return Err(stalled.into());
            }
        }
        if pending.is_some() {
            tracing::info!("shutting down (the cycle in flight abandoned)");
        } else {
            tracing::info!("shutting down");
        }
        Ok(())
    }

    /// Whether the node publishes: always, unless it is a managed node not
    /// active.
    fn active(&self) -> bool {
        self.lifecycle.as_ref().is_none_or(|l| lock(l).active())
    }

    /// Starts a cycle at `now` on the worker, on the inputs and the
    /// configuration as of this tick.
    fn start(&self, now: Time, previous: Option<cycle::CycleState>, skipped: u32, use_sim: bool) -> Pending {
        let (config, settings) = {
            let s = lock(&self.live.shared);
            (s.config.clone(), s.settings.clone())
        };
        let snapshot = lock(&self.live.inputs).clone();
        let iterations = config.optimizer.iterations_per_cycle;
        let background = config.optimizer.background && !use_sim;
        let latest = if background { self.background.latest() } else { None };
        let beside = background.then(|| (settings.clone(), iterations));
        let out = self.worker.run(move || {
            let optimiser = if background {
                cycle::Optimizer::Beside(latest.as_ref())
            } else {
                cycle::Optimizer::Inline { iterations }
            };
            cycle::run(&config, &settings, &snapshot, now, previous.as_ref(), optimiser)
        });
        Pending {
            out: Box::pin(out),
            now,
            started: Instant::now(),
            skipped,
            beside,
        }
    }

    /// Publishes a cycle's messages and hands its formation to the
    /// background optimiser. Returns the state for the next.
    fn finish(&mut self, p: Pending, out: Result<CycleOutput, WorkerError>) -> Option<cycle::CycleState> {
        let mut out = match out {
            Ok(out) => out,
            Err(e) => {
                tracing::error!("the cycle failed: {e}");
                return None;
            }
        };
        let state = std::mem::take(&mut out.state);
        if !self.active() {
            // Deactivated while the cycle ran: a managed node's inactive
            // publishers drop what they are given.
            return Some(state);
        }
        if let (Some(job), Some((settings, iterations))) = (out.job.take(), &p.beside) {
            self.background.submit(job, settings, *iterations);
        }
        out.set_timing(p.started.elapsed().as_secs_f64(), p.skipped);
        tracing::debug!(
            "cycle at {:.3} s took {:.3} s",
            p.now.to_nanos() as f64 * 1e-9,
            out.advice.cycle_time
        );
        let config = lock(&self.live.shared).config.clone();
        let diagnostics = self.updater.due(&out.diagnostics, p.now, &config);
        if self.outputs.publish(out, diagnostics) {
            lock(&self.live.watchdog).published(Instant::now(), p.now);
        }
        Some(state)
    }

    /// Says in the log and on `/diagnostics` that the node stalled.
    fn report(&self, stalled: &Stalled) {
        tracing::error!("{stalled}");
        let config = lock(&self.live.shared).config.clone();
        let status = DiagnosticStatus {
            level: DiagnosticStatus::ERROR,
            name: self.updater.name("watchdog", &config),
            message: stalled.to_string(),
            hardware_id: config.leader.clone(),
            values: Vec::new(),
        };
        let diagnostics = DiagnosticArray {
            header: Header {
                stamp: wall_now(),
                frame_id: String::new(),
            },
            status: vec![status],
        };
        if let Err(e) = self.outputs.diagnostics.publish(diagnostics) {
            tracing::warn!("cannot publish the watchdog's diagnostics: {e:?}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The log's warnings about undecodable samples: the first at once,
    /// then one per interval saying how many were held back.
    #[test]
    fn warnings_are_rate_limited() {
        let mut w = RateLimited::new(std::time::Duration::from_secs(10));
        let t0 = Instant::now();
        assert_eq!(w.allow(t0), Some(0));
        for k in 1..1000u64 {
            assert_eq!(w.allow(t0 + std::time::Duration::from_millis(k)), None);
        }
        assert_eq!(w.allow(t0 + std::time::Duration::from_secs(10)), Some(999));
        assert_eq!(w.allow(t0 + std::time::Duration::from_secs(11)), None);
    }
}
