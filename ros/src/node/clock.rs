//! The node's clock: the wall clock, or the newest `/clock` under
//! `use_sim_time`, and its jumps, handled as tf2's buffer handles them
//! (`tf2_ros::Buffer::onTimeJump`): a change of time source, or a `/clock`
//! that goes back (a bag played again, `--loop`), clears the input history
//! with one warning. Every stamp kept was taken on the other clock, or lies
//! ahead of the new time, so that each input would be refused as "stamped
//! ahead of the node's clock" until the clock caught up again.
//!
//! ros2-client keeps `use_sim_time` to itself (its parameter callbacks never
//! see it), so the tick loop reads it and hands it to [`NodeClock::set_source`].

use super::msgs::Time;

/// A jump of the node's clock that makes the input history meaningless.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Jump {
    /// `/clock` went back, under sim time.
    #[error("/clock went back from {:.3} s to {:.3} s", .from.to_nanos() as f64 * 1e-9, .to.to_nanos() as f64 * 1e-9)]
    Back {
        /// The newest `/clock` before.
        from: Time,
        /// The `/clock` that went back from it.
        to: Time,
    },
    /// The time source changed (`use_sim_time` set to the other value).
    #[error("the time source changed to {}", if *.sim { "/clock (use_sim_time true)" } else { "the wall clock (use_sim_time false)" })]
    Source {
        /// Whether the new source is `/clock` (else the wall clock).
        sim: bool,
    },
}

/// The time source and the newest `/clock`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NodeClock {
    sim: bool,
    /// The newest `/clock`, kept under either source (rclcpp keeps it too,
    /// for when sim time is switched on).
    latest: Option<Time>,
    /// How many jumps so far: the tick loop starts its cycles afresh when
    /// this changes.
    jumps: u64,
}

impl NodeClock {
    /// A clock on `/clock` (`sim`) or the wall clock, with no `/clock` yet.
    pub fn new(sim: bool) -> Self {
        NodeClock {
            sim,
            ..NodeClock::default()
        }
    }

    /// Whether the node follows `/clock`.
    pub fn sim(&self) -> bool {
        self.sim
    }

    /// The node's time, given the wall clock's `wall`: `None` under sim time
    /// before the first `/clock`.
    pub fn now(&self, wall: Time) -> Option<Time> {
        if self.sim { self.latest } else { Some(wall) }
    }

    /// The jumps so far.
    pub fn jumps(&self) -> u64 {
        self.jumps
    }

    /// A `/clock` message at `t`: the jump when it goes back under sim time.
    pub fn tick(&mut self, t: Time) -> Option<Jump> {
        let from = self.latest.replace(t);
        let jump = match from {
            Some(from) if self.sim && t < from => Some(Jump::Back { from, to: t }),
            _ => None,
        };
        self.count(jump)
    }

    /// The time source is `/clock` (`sim`) or the wall clock: the jump when
    /// that is a change.
    pub fn set_source(&mut self, sim: bool) -> Option<Jump> {
        let changed = std::mem::replace(&mut self.sim, sim) != sim;
        self.count(changed.then_some(Jump::Source { sim }))
    }

    fn count(&mut self, jump: Option<Jump>) -> Option<Jump> {
        self.jumps += u64::from(jump.is_some());
        jump
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(sec: i32) -> Time {
        Time { sec, nanosec: 0 }
    }

    /// A bag played again: its /clock goes back, once; forward and equal
    /// ticks are no jump.
    #[test]
    fn clock_going_back_is_one_jump() {
        let mut c = NodeClock::new(true);
        assert_eq!(c.now(s(5)), None, "no /clock yet");
        assert_eq!(c.tick(s(1000)), None);
        assert_eq!(c.tick(s(1001)), None);
        assert_eq!(c.tick(s(1001)), None);
        assert_eq!(c.now(s(5)), Some(s(1001)));
        assert_eq!(
            c.tick(s(1000)),
            Some(Jump::Back {
                from: s(1001),
                to: s(1000)
            })
        );
        assert_eq!(c.tick(s(1000)), None);
        assert_eq!(c.jumps(), 1);
        assert_eq!(c.now(s(5)), Some(s(1000)));
    }

    /// A /clock that goes back while the node runs on the wall clock is
    /// no jump of the node's clock.
    #[test]
    fn clock_going_back_on_wall_time_is_none() {
        let mut c = NodeClock::new(false);
        assert_eq!(c.tick(s(1001)), None);
        assert_eq!(c.tick(s(1000)), None);
        assert_eq!(c.now(s(5)), Some(s(5)));
        assert_eq!(c.jumps(), 0);
    }

    /// Every change of source is a jump, setting the same one is not; the
    /// newest /clock kept under wall time is the time once sim is on.
    #[test]
    fn source_changes_are_jumps() {
        let mut c = NodeClock::new(false);
        assert_eq!(c.set_source(false), None);
        c.tick(s(1000));
        assert_eq!(c.set_source(true), Some(Jump::Source { sim: true }));
        assert_eq!(c.now(s(5)), Some(s(1000)));
        assert_eq!(c.set_source(true), None);
        assert_eq!(c.set_source(false), Some(Jump::Source { sim: false }));
        assert_eq!(c.now(s(5)), Some(s(5)));
        assert_eq!(c.jumps(), 2);
        assert_eq!(
            Jump::Back {
                from: s(1001),
                to: s(1000)
            }
            .to_string(),
            "/clock went back from 1001.000 s to 1000.000 s"
        );
    }
}
