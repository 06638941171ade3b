//! `/diagnostics` as diagnostic_updater publishes them: every
//! `diagnostic_updater.period` seconds of the node's clock (1 s by default;
//! simulated with `use_sim_time`, the bag's in the replay), each status
//! named `<node name>: <task>` after `__node` remapping (with
//! `diagnostic_updater.use_fqn`, the fully qualified name), stamped with
//! the clock then. The cycle fills the statuses under their task names
//! (`cycle`, `<id> inputs`) every cycle; this decides which cycles publish
//! them, so that two instances in one graph are told apart and an
//! aggregator is not flooded at the cycle rate.
//!
//! Written here, not taken from a crate: ros2-client has no updater, and
//! what it takes is a name prefix and the cycle's own [`Ticker`].

use super::args::Naming;
use super::config::NodeConfig;
use super::cycle::Ticker;
use super::msgs::{DiagnosticArray, Time};

/// Which cycles publish `/diagnostics`, and under which name.
#[derive(Clone, Debug, PartialEq)]
pub struct Updater {
    /// The node's name, after remapping.
    name: String,
    /// `/ns/name`.
    fqn: String,
    ticker: Ticker,
}

impl Updater {
    /// An updater for the node `naming` names, its first report due at once.
    pub fn new(naming: &Naming) -> Self {
        Updater {
            name: naming.node.clone(),
            fqn: naming.fqn(),
            ticker: Ticker::default(),
        }
    }

    /// The name of a status of `task`.
    pub fn name(&self, task: &str, config: &NodeConfig) -> String {
        let node = if config.diagnostic_updater.use_fqn {
            &self.fqn
        } else {
            &self.name
        };
        format!("{node}: {task}")
    }

    /// `statuses` (named by task) as they go out at `now`: named, stamped.
    pub fn named(&self, statuses: &DiagnosticArray, now: Time, config: &NodeConfig) -> DiagnosticArray {
        let mut out = statuses.clone();
        out.header.stamp = now;
        for s in &mut out.status {
            s.name = self.name(&s.name, config);
        }
        out
    }

    /// The message to publish at the cycle at `now`, if one is due: at the
    /// first cycle, then once a period has passed since the last (on
    /// period boundaries, as the cycles' own ticks), or when the clock went
    /// back.
    pub fn due(&mut self, statuses: &DiagnosticArray, now: Time, config: &NodeConfig) -> Option<DiagnosticArray> {
        let period = (config.diagnostic_updater.period * 1e9) as i64;
        self.ticker
            .due(now.to_nanos(), period)
            .then(|| self.named(statuses, now, config))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::args::RosArgs;
    use crate::node::msgs::DiagnosticStatus;

    fn statuses() -> DiagnosticArray {
        DiagnosticArray {
            status: ["cycle", "lead inputs"]
                .map(|n| DiagnosticStatus {
                    name: n.into(),
                    ..DiagnosticStatus::default()
                })
                .to_vec(),
            ..DiagnosticArray::default()
        }
    }

    /// Cycles at 20 Hz from 10.05 s publish at the first, then at each
    /// whole second (1 s default) or half second; a clock gone back
    /// publishes at once. Names carry the remapped node name, or with
    /// use_fqn its namespace too.
    #[test]
    fn diagnostics_go_out_once_a_period_under_the_nodes_name() {
        let args = RosArgs {
            node_name: Some("fd_b".into()),
            namespace: Some("/two".into()),
            ..RosArgs::default()
        };
        let naming = Naming::new(&args, "formation_drag_node");
        let mut c = NodeConfig::default();
        let published = |c: &NodeConfig, ticks: &[i64]| {
            let mut u = Updater::new(&naming);
            let s = statuses();
            ticks
                .iter()
                .filter_map(|&t| u.due(&s, Time::from_nanos(t), c).map(|d| (t, d)))
                .collect::<Vec<_>>()
        };
        let ticks: Vec<i64> = (201..=260).map(|k| k * 50_000_000).collect();
        let at = |p: &[(i64, DiagnosticArray)]| p.iter().map(|(t, _)| *t).collect::<Vec<_>>();
        let once = published(&c, &ticks);
        assert_eq!(
            at(&once),
            [10_050_000_000, 11_000_000_000, 12_000_000_000, 13_000_000_000]
        );
        let (t, d) = &once[1];
        assert_eq!(d.header.stamp, Time::from_nanos(*t));
        assert_eq!(d.status[0].name, "fd_b: cycle");
        assert_eq!(d.status[1].name, "fd_b: lead inputs");
        c.diagnostic_updater.period = 0.5;
        assert_eq!(published(&c, &ticks).len(), 7);
        c.diagnostic_updater.use_fqn = true;
        assert_eq!(published(&c, &ticks)[0].1.status[0].name, "/two/fd_b: cycle");
        let back = published(&c, &[5_000_000_000, 5_050_000_000, 1_000_000_000]);
        assert_eq!(at(&back), [5_000_000_000, 1_000_000_000]);
    }
}
