//! One log filter for every binary (the node, `sim`, `echo`, `replay` and
//! the model commands), so that a healthy run prints no WARN or ERROR line:
//! our own messages at the level the binary chooses, and the DDS stack's
//! known noise off. `RUST_LOG` overrides it all.
//!
//! `--log-level` ([`LogLevels`]) sets levels as rcl does: a bare level is
//! every logger's default (the DDS stack's known noise stays off); a
//! logger's own, `NAME:=LEVEL`, wins over it. The node's logger is named
//! as rcl names it (`formation_drag_node`, `ns.formation_drag_node`) and
//! holds all of this project's messages; any other name is the `tracing`
//! target of that name (`rustdds`, `ros2_client.node`), so that the DDS
//! stack's logging can be turned up too.
//!
//! The noise, and why it is not ours to fix:
//! - `rustdds::discovery::discovery_db`: ros2-client's spinner reads
//!   `/clock` as `builtin_interfaces/msg/Time` while the node reads it as
//!   `rosgraph_msgs/msg/Clock` (the same bytes), and every discovery update
//!   logs the two type names as an error;
//! - `rustdds::network::udp_sender` warns of every sample larger than a
//!   datagram it fragments (the advice of five wings is 2–9 kB);
//! - `ros2_client::distributions` errs when `ROS_DISTRO` is not the distro
//!   it was built for (jazzy); the wire protocol is the same from Iron to
//!   Kilted (`tests/interop` runs against both);
//! - `ros2_client::node` errs at shutdown that its spinner already stopped.
//!
//! Every other RustDDS message at ERROR, and ros2-client's at WARN, still
//! shows.
//!
//! The node's own messages also go to `/rosout` (`rcl_interfaces/msg/Log`,
//! named after the node), as rclcpp's and rclpy's do, once the node exists
//! ([`Rosout::attach`]): `ros2 topic echo /rosout` and rqt_console show
//! them. Only this project's messages go there, at the level the filter
//! lets through, so that the DDS stack's own logging never loops back
//! through its writer.

use std::sync::{Arc, OnceLock};

use ros2_client::{NodeLoggingHandle, RosoutRaw};

use super::args::{LogLevel, LogLevels};
use tracing_subscriber::layer::SubscriberExt as _;
use tracing_subscriber::util::SubscriberInitExt as _;

/// The DDS stack's filter directives. `ros2_client::rosout` is the echo,
/// on stderr, of what is written to `/rosout`: already printed once.
pub const DEPENDENCIES: &str = "rustdds=error,rustdds::discovery::discovery_db=off,rustdds::network::udp_sender=off,\
ros2_client=warn,ros2_client::distributions=off,ros2_client::node=off,ros2_client::rosout=off";

/// This project's log targets (both crates' modules).
const OURS: &str = "formation_drag";

fn tracing_level(level: LogLevel) -> &'static str {
    match level {
        LogLevel::Debug => "debug",
        LogLevel::Info => "info",
        LogLevel::Warn => "warn",
        // `tracing` has no level above error.
        LogLevel::Error | LogLevel::Fatal => "error",
    }
}

/// The filter's directives: `ours` (`info`, `warn`, …) for every target,
/// or the `--log-level` default; then [`DEPENDENCIES`]; then each named
/// logger's level, the logger `node` being this project's targets. A
/// later directive for a target replaces an earlier one.
pub fn directives(ours: &str, levels: &LogLevels, node: &str) -> String {
    let mut out: Vec<(String, &str)> = DEPENDENCIES
        .split(',')
        .filter_map(|d| d.split_once('='))
        .map(|(t, l)| (t.to_owned(), l))
        .collect();
    for (name, level) in &levels.loggers {
        let target = if name == node {
            OURS.to_owned()
        } else {
            name.replace('.', "::")
        };
        out.retain(|(t, _)| *t != target);
        out.push((target, tracing_level(*level)));
    }
    let default: &str = levels.default.map_or(ours, |l| tracing_level(l));
    std::iter::once(default.to_owned())
        .chain(out.into_iter().map(|(t, l)| format!("{t}={l}")))
        .collect::<Vec<_>>()
        .join(",")
}

/// Logs to stderr at `ours` (`info`, `warn`, …) for this project, the
/// DDS stack filtered as [`DEPENDENCIES`] says, the levels of `--log-level`
/// applied ([`directives`]; `node` is the node's logger name), unless
/// `RUST_LOG` is set; returns the `/rosout` sink, for a node to attach.
pub fn init(ours: &str, levels: &LogLevels, node: &str) -> Rosout {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(directives(ours, levels, node)));
    let rosout = Rosout::default();
    tracing_subscriber::registry()
        .with(filter)
        .with(tracing_subscriber::fmt::layer().with_writer(std::io::stderr))
        .with(rosout.clone())
        .init();
    rosout
}

/// The log's `/rosout` output: nothing until a node is attached.
#[derive(Clone, Default)]
pub struct Rosout(Arc<OnceLock<NodeLoggingHandle>>);

impl Rosout {
    /// Sends this project's messages to `node`'s `/rosout` writer from now
    /// on (the first node attached keeps it).
    pub fn attach(&self, node: NodeLoggingHandle) {
        let _ = self.0.set(node);
    }
}

/// A message's text: its `message` field, then the others as `name=value`.
#[derive(Default)]
struct Text(String);

impl tracing::field::Visit for Text {
    fn record_debug(&mut self, field: &tracing::field::Field, value: &dyn std::fmt::Debug) {
        use std::fmt::Write as _;
        let sep = if self.0.is_empty() { "" } else { " " };
        let _ = if field.name() == "message" {
            write!(self.0, "{sep}{value:?}")
        } else {
            write!(self.0, "{sep}{}={value:?}", field.name())
        };
    }

    fn record_str(&mut self, field: &tracing::field::Field, value: &str) {
        if field.name() == "message" {
            let sep = if self.0.is_empty() { "" } else { " " };
            self.0 = format!("{}{sep}{value}", self.0);
        } else {
            self.record_debug(field, &value);
        }
    }
}

impl<S: tracing::Subscriber> tracing_subscriber::Layer<S> for Rosout {
    fn on_event(&self, event: &tracing::Event<'_>, _: tracing_subscriber::layer::Context<'_, S>) {
        let meta = event.metadata();
        let Some(node) = self.0.get().filter(|_| meta.target().starts_with(OURS)) else {
            return;
        };
        let mut text = Text::default();
        event.record(&mut text);
        let level = match *meta.level() {
            tracing::Level::ERROR => ros2_client::log::LogLevel::Error,
            tracing::Level::WARN => ros2_client::log::LogLevel::Warn,
            tracing::Level::INFO => ros2_client::log::LogLevel::Info,
            _ => ros2_client::log::LogLevel::Debug,
        };
        node.rosout_raw(
            ros2_client::builtin_interfaces::Time::now(),
            level,
            node.base_name(),
            &text.0,
            meta.file().unwrap_or(""),
            meta.module_path().unwrap_or(""),
            meta.line().unwrap_or(0),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_levels_become_directives() {
        let none = LogLevels::default();
        assert_eq!(directives("info", &none, "n"), format!("info,{DEPENDENCIES}"));
        let levels = LogLevels {
            default: Some(LogLevel::Warn),
            loggers: vec![
                ("ns.n".into(), LogLevel::Debug),
                ("rustdds".into(), LogLevel::Info),
                ("ros2_client.node".into(), LogLevel::Fatal),
                ("ns.n".into(), LogLevel::Error),
            ],
        };
        let d = directives("info", &levels, "ns.n");
        let parts: Vec<&str> = d.split(',').collect();
        assert_eq!(parts[0], "warn");
        // Every directive for `target`.
        let of = |target: &str| {
            let prefix = format!("{target}=");
            parts
                .iter()
                .filter(|p| p.starts_with(&prefix))
                .copied()
                .collect::<Vec<_>>()
        };
        // The later level of the node's logger wins; a dependency's level
        // replaces the built-in one.
        assert_eq!(of("formation_drag"), ["formation_drag=error"]);
        assert_eq!(of("rustdds"), ["rustdds=info"]);
        assert_eq!(of("ros2_client::node"), ["ros2_client::node=error"]);
        assert!(parts.contains(&"rustdds::network::udp_sender=off"), "{d}");
        tracing_subscriber::EnvFilter::try_new(&d).unwrap();
    }
}
