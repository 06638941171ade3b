//! The node's watchdog: when no cycle has published its advice for
//! [`Watchdog::limit`] while the node had reason to (inputs arriving on wall
//! time; `/clock` passing cycle boundaries under sim time), or when the DDS
//! participant's own threads have ended (its event loop ended on EINTR
//! before the vendored fix; then no input arrives either, so silence alone
//! would not show it), the node says so in `/diagnostics` and the log, and
//! exits non-zero.
//!
//! Why exit rather than rebuild: what stops a live node is below it (a DDS
//! event loop that ended, as RustDDS's did on EINTR; a cycle that never
//! returns; a lock never released), and from inside the process it cannot
//! tell which part, nor trust that a rebuilt participant would not share
//! the fault. A fresh process is the one state known good. A supervisor
//! restarts it: `ros2 launch` with `respawn=True` on the node's action,
//! systemd's `Restart=on-failure`.
//! Silence with nothing to advise on (no inputs, a paused bag) is not a
//! fault, and is left alone.

use std::time::{Duration, Instant};

use super::msgs::Time;

/// Periods without advice, while inputs arrive, before the node gives up.
pub const PERIODS: u32 = 10;
/// The shortest limit: a fast rate's ten periods are within the scheduling
/// noise of a loaded machine.
pub const MIN_LIMIT: Duration = Duration::from_secs(5);
/// A cycle's expected cost times this is the shortest limit too: the
/// estimate is low on purpose (`scale`), a first cycle (cold, the
/// optimiser's first step beside it) took up to three times the median,
/// and machines differ about threefold.
pub const CYCLES: u32 = 10;

/// The node stopped advising while it had reason to, or cannot advise.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum Stalled {
    /// No advice published for longer than the limit while the node had
    /// reason to advise.
    #[error(
        "no advice published for {:.1} s while inputs arrived (limit {:.1} s): the node stopped working and exits for its supervisor to restart it",
        .silent.as_secs_f64(), .limit.as_secs_f64()
    )]
    Silent {
        /// Since the last advice published (or the start).
        silent: Duration,
        /// The limit it outlasted, [`Watchdog::limit`].
        limit: Duration,
    },
    /// The DDS participant's event loop or discovery thread has ended.
    #[error(
        "the DDS participant's event loop or discovery thread has ended: the node can neither hear nor publish, and exits for its supervisor to restart it"
    )]
    DdsStopped,
}

/// The time of the last advice published, and of the last reason to advise.
#[derive(Clone, Debug)]
pub struct Watchdog {
    limit: Duration,
    published: Instant,
    /// The node's time of the last advice published.
    published_at: Option<Time>,
    activity: Option<Instant>,
}

impl Watchdog {
    /// Started at `now`, with no advice yet, cycles every `period` and each
    /// expected to take `cycle_cost`.
    pub fn new(now: Instant, period: Duration, cycle_cost: Duration) -> Self {
        let mut w = Watchdog {
            limit: MIN_LIMIT,
            published: now,
            published_at: None,
            activity: None,
        };
        w.set_rate(period, cycle_cost);
        w
    }

    /// The limit: the longest of [`PERIODS`] periods, [`CYCLES`] cycles and
    /// [`MIN_LIMIT`].
    pub fn set_rate(&mut self, period: Duration, cycle_cost: Duration) {
        self.limit = (period * PERIODS).max(cycle_cost * CYCLES).max(MIN_LIMIT);
    }

    /// A cycle at the node's time `t` published its advice at `now`.
    pub fn published(&mut self, now: Instant, t: Time) {
        self.published = now;
        self.published_at = Some(t);
    }

    /// The node's clock jumped (`clock::Jump`): the time of the last advice
    /// is on the old clock, and says nothing of the new one.
    pub fn time_jumped(&mut self) {
        self.published_at = None;
    }

    /// The node starts advising again at `now` (a managed node activated):
    /// its silence before was asked for.
    pub fn resumed(&mut self, now: Instant) {
        self.published = now;
        self.published_at = None;
        self.activity = None;
    }

    /// An input arrived at `now` (on wall time).
    pub fn input(&mut self, now: Instant) {
        self.activity = Some(now);
    }

    /// A `/clock` at `t` arrived at `now` (under sim time): a reason to
    /// advise once it is two periods (`period_ns`) past the last advice.
    pub fn clock(&mut self, now: Instant, t: Time, period_ns: i64) {
        if self
            .published_at
            .is_none_or(|p| t.to_nanos() >= p.to_nanos() + 2 * period_ns)
        {
            self.activity = Some(now);
        }
    }

    /// The stall at `now`: the DDS participant's threads not all alive
    /// (`dds_alive`), or no advice for longer than the limit and a reason to
    /// advise within it.
    pub fn stalled(&self, now: Instant, dds_alive: bool) -> Option<Stalled> {
        if !dds_alive {
            return Some(Stalled::DdsStopped);
        }
        let silent = now.saturating_duration_since(self.published);
        let busy = self
            .activity
            .is_some_and(|a| a > self.published && now.saturating_duration_since(a) <= self.limit);
        (busy && silent > self.limit).then_some(Stalled::Silent {
            silent,
            limit: self.limit,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    fn t(ms: i64) -> Time {
        Time::from_nanos(ms * 1_000_000)
    }

    /// Inputs arriving and no advice for longer than the limit: a stall,
    /// not before; an advice resets it.
    #[test]
    fn inputs_without_advice_stall() {
        let t0 = Instant::now();
        let mut w = Watchdog::new(t0, 100 * MS, 10 * MS);
        assert_eq!(w.limit, MIN_LIMIT);
        for k in 0..80u32 {
            w.input(t0 + k * 100 * MS);
        }
        assert_eq!(w.stalled(t0 + 4999 * MS, true), None);
        assert_eq!(
            w.stalled(t0 + 7900 * MS, true),
            Some(Stalled::Silent {
                silent: 7900 * MS,
                limit: MIN_LIMIT
            })
        );
        w.published(t0 + 7950 * MS, t(7950));
        assert_eq!(w.stalled(t0 + 8000 * MS, true), None);
    }

    /// Silence with nothing to advise on, or inputs that stopped before the
    /// limit's window, is no stall.
    #[test]
    fn silence_without_inputs_is_no_stall() {
        let t0 = Instant::now();
        let mut w = Watchdog::new(t0, 100 * MS, 10 * MS);
        assert_eq!(w.stalled(t0 + 60_000 * MS, true), None);
        w.input(t0 + 1000 * MS);
        assert_eq!(
            w.stalled(t0 + 5500 * MS, true),
            Some(Stalled::Silent {
                silent: 5500 * MS,
                limit: MIN_LIMIT
            })
        );
        assert_eq!(w.stalled(t0 + 6001 * MS, true), None, "the inputs stopped 5 s before");
    }

    /// A DDS participant whose threads ended is a stall at once, busy or
    /// not.
    #[test]
    fn dds_threads_ended_stall_at_once() {
        let t0 = Instant::now();
        let w = Watchdog::new(t0, 100 * MS, 10 * MS);
        assert_eq!(w.stalled(t0, false), Some(Stalled::DdsStopped));
        assert_eq!(w.stalled(t0, true), None);
    }

    /// The limit follows the rate and the cycle's cost.
    #[test]
    fn limit_is_periods_or_cycles() {
        let t0 = Instant::now();
        let mut w = Watchdog::new(t0, 2000 * MS, 10 * MS);
        assert_eq!(w.limit, 20_000 * MS);
        w.set_rate(50 * MS, 3000 * MS);
        assert_eq!(w.limit, 30_000 * MS);
    }

    /// Under sim time, a /clock standing within two periods of the last
    /// advice (a paused bag) is no reason to advise; one beyond is.
    #[test]
    fn clock_is_activity_past_two_periods() {
        let t0 = Instant::now();
        let mut w = Watchdog::new(t0, 100 * MS, 10 * MS);
        w.published(t0, t(1000));
        w.clock(t0 + 6000 * MS, t(1150), 100_000_000);
        assert_eq!(w.stalled(t0 + 6000 * MS, true), None);
        w.clock(t0 + 6000 * MS, t(1200), 100_000_000);
        assert!(w.stalled(t0 + 6000 * MS, true).is_some());
    }

    /// After a jump back (a bag played again) a /clock behind the last
    /// advice's time is a reason to advise, as any is before the first.
    #[test]
    fn clock_after_a_jump_back_is_activity() {
        let t0 = Instant::now();
        let mut w = Watchdog::new(t0, 100 * MS, 10 * MS);
        w.published(t0, t(2000));
        w.clock(t0 + 6000 * MS, t(1000), 100_000_000);
        assert_eq!(w.stalled(t0 + 6000 * MS, true), None);
        w.time_jumped();
        w.clock(t0 + 6000 * MS, t(1000), 100_000_000);
        assert!(w.stalled(t0 + 6000 * MS, true).is_some());
    }
}
