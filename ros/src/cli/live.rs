//! `formation-drag sim` and `formation-drag echo`: a simulated formation
//! that publishes poses and heights over DDS, and a printer of the node's
//! advice, so that the node can be run and watched with nothing but cargo.
//!
//! `echo` prints what anyone on the domain may publish: every string of an
//! advice is escaped and bounded before it reaches the terminal, and at
//! most [`ECHO_WINGS`] wings of one advice are printed.

use std::time::{Duration, Instant};

use futures::StreamExt;
use ros2_client::{Context, Node, NodeName, NodeOptions, QosProfile, qos::History};

use super::CliError;
use crate::bounded::{echo as escaped, echo_within};
use crate::node::dds::{domain_id, publisher, qos_outputs, topic, wall_now};
use crate::node::msgs::{Clock, FormationAdvice, PoseStamped, Range, Time, WingAdvice};
use crate::node::security::{self, SecurityEnv};
use crate::node::sim::{Formation, SimSettings};
use crate::node::topics;

fn ros<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Ros(e.to_string())
}

/// A plain node on `ROS_DOMAIN_ID`, secured as the `ROS_SECURITY_*`
/// environment says (with `enclave`, from `--enclave`), with its spinner
/// running on a runtime of its own, taken down in the order RustDDS retires
/// entities (as the node does): the spinner stopped and the runtime's tasks
/// ended, then the node, then the participant. Publishers and subscriptions made from it
/// must be dropped first (declared after it).
struct Live {
    rt: Option<tokio::runtime::Runtime>,
    node: Option<Node>,
    ctx: Option<Context>,
}

impl Live {
    fn new(name: &str, enclave: Option<&str>) -> Result<Self, CliError> {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .enable_all()
            .build()
            .map_err(ros)?;
        let security = SecurityEnv::from_env().map_err(ros)?;
        let (ctx, secured) = security::context(domain_id().map_err(ros)?, &security, enclave).map_err(ros)?;
        secured.log(name);
        let mut node = ctx
            .new_node(
                NodeName::new("/", name).map_err(|e| ros(format!("{e:?}")))?,
                NodeOptions::new().enable_rosout(false).start_parameter_services(false),
            )
            .map_err(|e| ros(format!("{e:?}")))?;
        let spinner = node.spinner().map_err(|e| ros(format!("{e:?}")))?;
        rt.spawn(async move { spinner.spin().await });
        Ok(Live {
            rt: Some(rt),
            node: Some(node),
            ctx: Some(ctx),
        })
    }

    fn node(&mut self) -> &mut Node {
        self.node
            .as_mut()
            .unwrap_or_else(|| unreachable!("the node lives until drop"))
    }

    fn block_on<F: std::future::Future>(&self, f: F) -> F::Output {
        self.rt
            .as_ref()
            .unwrap_or_else(|| unreachable!("the runtime lives until drop"))
            .block_on(f)
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        if let Some(node) = &self.node {
            node.stop_spinner();
        }
        if let Some(rt) = self.rt.take() {
            rt.shutdown_timeout(Duration::from_secs(2));
        }
        drop(self.node.take());
        drop(self.ctx.take());
    }
}

/// `namespace` + `/` + `name`.
fn under(namespace: &str, name: &str) -> String {
    format!("{}/{name}", namespace.trim_end_matches('/'))
}

/// How long and in which time the simulator flies.
pub struct SimRun {
    /// How the formation flies: its aircraft, noise, drift, track and speed.
    pub settings: SimSettings,
    /// Poses and altitudes published per second of wall time, Hz.
    pub rate_hz: f64,
    /// Simulated seconds; `None`: until killed.
    pub duration: Option<f64>,
    /// Publish `/clock` and stamp with the simulated clock (starting at 1 s).
    pub sim_time: bool,
    /// The namespace the `<id>/pose` and `<id>/altitude` topics are under.
    pub namespace: String,
    /// The SROS2 enclave (`--enclave`).
    pub enclave: Option<String>,
}

/// Flies the formation, publishing `<id>/pose` and `<id>/altitude` with
/// sensor-data QoS (and `/clock`), at `rate_hz` of wall time.
pub fn sim(run: SimRun) -> Result<String, CliError> {
    crate::node::config::within("--rate", run.rate_hz, crate::node::config::RATE_HZ_RANGE)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let mut live = Live::new("formation_sim", run.enclave.as_deref())?;
    let node = live.node();
    let sensor = QosProfile::subscription_default().history(History::KeepLast { depth: 5 });
    let mut formation = Formation::new(run.settings.clone());
    let mut poses = Vec::new();
    let mut ranges = Vec::new();
    for id in &formation.ids {
        poses.push(
            publisher::<PoseStamped>(
                node,
                &under(&run.namespace, &format!("{id}/pose")),
                topics::POSE,
                &sensor,
            )
            .map_err(ros)?,
        );
        ranges.push(
            publisher::<Range>(
                node,
                &under(&run.namespace, &format!("{id}/altitude")),
                topics::RANGE,
                &sensor,
            )
            .map_err(ros)?,
        );
    }
    let clock = if run.sim_time {
        Some(publisher::<Clock>(node, "/clock", topics::CLOCK, &qos_outputs()).map_err(ros)?)
    } else {
        None
    };
    {
        eprintln!(
            "formation-drag sim: {} aircraft at {} Hz on domain {}{}",
            formation.ids.len(),
            run.rate_hz,
            domain_id().map_err(ros)?,
            if run.sim_time { ", /clock" } else { "" }
        );
    }
    let dt = 1.0 / run.rate_hz;
    let start = Instant::now();
    for k in 0u64.. {
        let t = k as f64 * dt;
        if run.duration.is_some_and(|d| t > d) {
            break;
        }
        let stamp = if run.sim_time {
            Time::from_nanos(((1.0 + t) * 1e9).round() as i64)
        } else {
            wall_now()
        };
        if let Some(c) = &clock {
            c.publish(Clock { clock: stamp }).map_err(|e| ros(format!("{e:?}")))?;
        }
        let step = formation.step(t, stamp);
        for ((p, r), (pm, rm)) in poses.iter().zip(&ranges).zip(step.poses.into_iter().zip(step.ranges)) {
            p.publish(pm).map_err(|e| ros(format!("{e:?}")))?;
            r.publish(rm).map_err(|e| ros(format!("{e:?}")))?;
        }
        let next = start + Duration::from_secs_f64((k + 1) as f64 * dt);
        std::thread::sleep(next.saturating_duration_since(Instant::now()));
    }
    Ok(String::new())
}

/// The most wings `echo` prints of one advice: far more than a formation
/// the node can model at its rate; a forged advice of 3000 wings printed
/// megabytes.
pub const ECHO_WINGS: usize = 64;

/// `a` fit for a terminal: its strings escaped and bounded (ids to 32
/// bytes), its wings cut to [`ECHO_WINGS`]; with how many were cut.
pub fn printable(mut a: FormationAdvice) -> (FormationAdvice, usize) {
    let cut = a.wings.len().saturating_sub(ECHO_WINGS);
    a.wings.truncate(ECHO_WINGS);
    a.header.frame_id = escaped(&a.header.frame_id);
    a.leader_id = echo_within(&a.leader_id, 32);
    for w in &mut a.wings {
        w.id = echo_within(&w.id, 32);
        w.message = escaped(&w.message);
    }
    (a, cut)
}

/// One advice as a table: a line per wing.
pub fn table(a: &FormationAdvice) -> String {
    // "–" for what has no value yet (no recommendation: nothing predicted).
    let or_dash = |v: f64, f: &dyn Fn(f64) -> String| if v.is_finite() { f(v) } else { "–".into() };
    let fuel_line = match a.formation_total_drag_ratio.is_finite() {
        true => format!(
            ", fuel saved {:.1} % → {}",
            100.0 * (1.0 - a.formation_total_drag_ratio),
            or_dash(a.predicted_formation_total_drag_ratio, &|r| format!(
                "{:.1} %",
                100.0 * (1.0 - r)
            ))
        ),
        false => String::new(),
    };
    let age = match a.recommendation_age.is_finite() {
        true => format!(", recommendation {:.2} s old", a.recommendation_age),
        false => String::new(),
    };
    let mut s = format!(
        "t = {:.2} s  formation C_D/C_D,s {:.4} → {}{fuel_line}  ({} solves, {:.0} ms{age})\n",
        a.header.stamp.to_nanos() as f64 * 1e-9,
        a.formation_drag_ratio,
        or_dash(a.predicted_formation_drag_ratio, &|r| format!("{r:.4}")),
        a.evaluations,
        a.cycle_time * 1e3
    );
    s += "  id        status         ratio   dx      dy → rec      dz → rec     predicted  fuel  90 % spot\n";
    for w in &a.wings {
        s += &format!(
            "  {:<9} {:<13} {:>7.4} {:>6.2} {:>7.2} → {:>6.2} {:>6.2} → {:>6.2} {:>8.4} {} {}{}\n",
            w.id,
            WingAdvice::status_name(w.status),
            w.drag_ratio,
            w.dx,
            w.dy,
            w.recommended_dy,
            w.dz,
            w.recommended_dz,
            w.predicted_drag_ratio,
            fuel(w.predicted_fuel_saving),
            spot(w.sweet_spot_90_long, w.sweet_spot_90_short),
            if w.message.is_empty() || w.status == WingAdvice::STATUS_OK {
                String::new()
            } else {
                format!("  ({})", w.message)
            }
        );
    }
    s
}

/// A fuel-flow saving as a percentage, five wide ("    –" without a drag
/// polar).
fn fuel(saving: f64) -> String {
    match saving.is_finite() {
        true => format!("{:>4.1}%", 100.0 * saving),
        false => "    –".into(),
    }
}

/// A sweet spot's semi-axes, m ("–" before the recommendation settles).
fn spot(long: f64, short: f64) -> String {
    match long.is_finite() && short.is_finite() {
        true => format!("±{long:.2} × ±{short:.2} m"),
        false => "–".into(),
    }
}

/// How long `echo` waits in silence before it says what it is waiting for.
const WAIT_NOTICE: Duration = Duration::from_secs(3);

/// What `echo` says when no advice has come: what it listens to, and the
/// usual reasons nothing comes.
fn waiting_notice(topic_name: &str) -> String {
    // The domain echo joined (it could not have started on a bad one).
    let domain = domain_id().unwrap_or_default();
    format!(
        "echo: waiting for advice on {} (domain {domain}): no node has published there yet. Is formation_drag_node \
         running, on this ROS_DOMAIN_ID, and in this namespace? (A node started with -r __ns:=/NS publishes \
         on /NS/drag_advice: give --topic /NS/drag_advice.)",
        escaped(topic_name),
    )
}

/// Prints `count` advice messages from `topic_name` (all: `None`), as a
/// table or as YAML like `ros2 topic echo`.
pub fn echo(
    topic_name: &str,
    count: Option<usize>,
    yaml: bool,
    timeout: Option<f64>,
    enclave: Option<&str>,
) -> Result<String, CliError> {
    let mut live = Live::new("formation_drag_echo", enclave)?;
    let node = live.node();
    let q = qos_outputs();
    let t = topic(node, topic_name, topics::ADVICE, &q).map_err(ros)?;
    let sub = node
        .create_subscription::<FormationAdvice>(&t, Some(q))
        .map_err(|e| ros(format!("{e:?}")))?;
    live.block_on(async {
        let stream = sub.async_stream();
        futures::pin_mut!(stream);
        let mut seen = 0;
        let deadline = timeout.map(|s| tokio::time::Instant::now() + Duration::from_secs_f64(s));
        let mut told = false;
        while count.is_none_or(|c| seen < c) {
            let mut next = std::pin::pin!(stream.next());
            let got = loop {
                let expire = async {
                    match deadline {
                        Some(d) => tokio::time::sleep_until(d).await,
                        None => std::future::pending().await,
                    }
                };
                tokio::select! {
                    got = &mut next => break got,
                    () = expire => return Err(CliError::Usage(format!("no advice on {topic_name} within the timeout"))),
                    () = tokio::time::sleep(WAIT_NOTICE), if seen == 0 && !told => {
                        told = true;
                        eprintln!("{}", waiting_notice(topic_name));
                    }
                }
            };
            match got {
                Some(Ok((a, _))) => {
                    let (a, cut) = printable(a);
                    let more = if cut > 0 {
                        format!("# {cut} more wings not printed\n")
                    } else {
                        String::new()
                    };
                    if yaml {
                        println!("{}{more}---", serde_norway::to_string(&a).map_err(ros)?);
                    } else {
                        println!("{}{more}", table(&a));
                    }
                    seen += 1;
                }
                Some(Err(e)) => eprintln!("cannot read an advice: {e:?}"),
                None => break,
            }
        }
        Ok(String::new())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A forged advice of 3000 wings, its ids and messages long and full
    /// of terminal escapes, prints a bounded table with no escape left.
    #[test]
    fn a_forged_advice_prints_bounded_and_inert() {
        let evil = format!("\u{1b}]2;pwned\u{7}\u{1b}[2J{}", "A".repeat(100_000));
        let wing = WingAdvice {
            id: evil.clone(),
            message: evil.clone(),
            status: 2,
            ..WingAdvice::default()
        };
        let a = FormationAdvice {
            leader_id: evil.clone(),
            wings: vec![wing; 3000],
            ..FormationAdvice::default()
        };
        let (a, cut) = printable(a);
        assert_eq!((a.wings.len(), cut), (ECHO_WINGS, 3000 - ECHO_WINGS));
        let text = table(&a) + &serde_norway::to_string(&a).unwrap();
        assert!(
            !text.contains('\u{1b}') && !text.contains('\u{7}'),
            "an escape got through"
        );
        assert!(text.contains("\\u{1b}]2;pwned"), "the escape is shown, not lost");
        assert!(text.len() < 2 * ECHO_WINGS * 1024, "{} bytes", text.len());
    }

    /// The table says what state each trailer is in, by the same names as
    /// the message's constants, and how old the recommendation is; what has
    /// no value yet is a dash, not NaN.
    #[test]
    fn the_table_names_the_anytime_states_and_the_recommendation_age() {
        let wing = |id: &str, status: u8, message: &str| WingAdvice {
            id: id.into(),
            status,
            message: message.into(),
            ..WingAdvice::default()
        };
        let mut a = FormationAdvice {
            wings: vec![
                wing(
                    "a",
                    WingAdvice::STATUS_WAITING,
                    "waiting for the leader lead: no pose received",
                ),
                wing("b", WingAdvice::STATUS_SETTLING, "settling: moved"),
            ],
            formation_drag_ratio: 0.5,
            predicted_formation_drag_ratio: f64::NAN,
            formation_total_drag_ratio: 0.9,
            predicted_formation_total_drag_ratio: f64::NAN,
            recommendation_age: f64::NAN,
            ..FormationAdvice::default()
        };
        let t = table(&a);
        assert!(
            t.contains("formation C_D/C_D,s 0.5000 → –, fuel saved 10.0 % → –  (0 solves, 0 ms)"),
            "{t}"
        );
        assert!(
            t.contains("  a         waiting  ") && t.contains("(waiting for the leader lead"),
            "{t}"
        );
        assert!(
            t.contains("  b         settling ") && t.contains("(settling: moved)"),
            "{t}"
        );
        a.recommendation_age = 0.25;
        assert!(table(&a).contains("(0 solves, 0 ms, recommendation 0.25 s old)"));
        assert_eq!(WingAdvice::status_name(WingAdvice::STATUS_SETTLING), "settling");
        assert_eq!(WingAdvice::status_name(200), "unknown");
    }
}
