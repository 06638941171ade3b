//! What a cycle costs, from the formation's size, so that the node can say
//! at start-up (and at each change of rate) when `rate_hz` cannot be held,
//! and give its watchdog a limit that a legitimately slow cycle stays under.
//!
//! A cycle's cost grows with the number of strips in the model, `N` =
//! aircraft × `model.panels`: the influence of every strip on every other
//! (`N²` kernel evaluations, and the block Gauss-Seidel sweeps over them)
//! dominates, and what grows faster (memory traffic, more sweeps) shows
//! from a few thousand strips. `c·N^2.1` goes through the fastest median
//! cycle times measured on the development machine (2 shared x86 cores,
//! release build, the optimiser beside the cycles, a drifting formation):
//! 50 × 40 strips and the soak's 10 × 40, which holds 20 Hz; the other
//! sizes measured took up to 1.6 times longer (docs/speed.md, "Scale"). It is a
//! low estimate on purpose: the node warns only of a rate that even a
//! quiet machine of that speed cannot hold.

use std::time::Duration;

use super::config::NodeConfig;

/// Seconds for one strip: the cost's scale.
const SCALE_S: f64 = 1.52e-7;
/// How the cost grows with the strips.
const EXPONENT: f64 = 2.1;

/// The expected time of one cycle of `aircraft` wings of `strips` strips.
pub fn cycle_cost(aircraft: usize, strips: usize) -> Duration {
    let n = (aircraft * strips) as f64;
    Duration::from_secs_f64(SCALE_S * n.powf(EXPONENT))
}

/// The expected time of one cycle of `config`'s formation.
pub fn config_cost(config: &NodeConfig) -> Duration {
    cycle_cost(config.aircraft_ids.len(), config.model.panels)
}

/// Why `config`'s rate cannot be held: a cycle is expected to take longer
/// than its period.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "{aircraft} aircraft × {strips} strips: a cycle is expected to take about {:.2} s, over the period of rate_hz {rate_hz} ({:.3} s); expect about {:.2} advice per second (fewer aircraft, or a smaller model.panels, hold the rate)",
    .cost.as_secs_f64(), 1.0 / .rate_hz, 1.0 / .cost.as_secs_f64()
)]
pub struct RateTooHigh {
    /// Aircraft in the formation, the leader included.
    pub aircraft: usize,
    /// Strips per wing, `model.panels`.
    pub strips: usize,
    /// The rate asked for, `rate_hz`, Hz.
    pub rate_hz: f64,
    /// The expected time of one cycle.
    pub cost: Duration,
}

/// `Err` when a cycle of `config`'s formation is expected to outlast its
/// period.
pub fn check_rate(config: &NodeConfig) -> Result<Duration, RateTooHigh> {
    let cost = config_cost(config);
    if cost.as_secs_f64() * config.rate_hz > 1.0 {
        return Err(RateTooHigh {
            aircraft: config.aircraft_ids.len(),
            strips: config.model.panels,
            rate_hz: config.rate_hz,
            cost,
        });
    }
    Ok(cost)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(aircraft: usize, strips: usize, rate_hz: f64) -> NodeConfig {
        let mut c = NodeConfig::default();
        c.aircraft_ids = (0..aircraft).map(|k| format!("a{k}")).collect();
        c.leader = c.aircraft_ids[0].clone();
        c.model.panels = strips;
        c.rate_hz = rate_hz;
        c
    }

    /// The shipped configuration holds its 20 Hz, and so does the soak's
    /// 10 aircraft; 50 × 40 cannot hold even 1 Hz, and the warning says
    /// what to expect.
    #[test]
    fn shipped_holds_large_does_not() {
        assert!(check_rate(&config(5, 40, 20.0)).is_ok());
        assert!(check_rate(&config(10, 40, 20.0)).is_ok());
        let e = check_rate(&config(50, 40, 1.0)).unwrap_err();
        assert_eq!((e.aircraft, e.strips), (50, 40));
        assert!(e.cost > Duration::from_secs(1), "{e}");
        assert!(
            e.to_string()
                .starts_with("50 aircraft × 40 strips: a cycle is expected to take about"),
            "{e}"
        );
    }

    /// The cost grows a little faster than the square of the strips; it
    /// is at most the medians measured (docs/speed.md, "Scale"), and at least 0.5
    /// of each (the shipped size's is mostly fixed costs).
    #[test]
    fn cost_is_a_low_estimate_of_the_measured() {
        let small = cycle_cost(10, 100).as_secs_f64();
        let large = cycle_cost(10, 400).as_secs_f64();
        assert!(large > 16.0 * small && large < 64.0 * small, "{small} → {large}");
        assert_eq!(cycle_cost(0, 40), Duration::ZERO);
        for (aircraft, strips, measured) in [(20, 40, 0.281), (10, 150, 1.006), (50, 40, 1.32)] {
            let c = cycle_cost(aircraft, strips).as_secs_f64();
            assert!(
                c <= measured && c >= 0.5 * measured,
                "{aircraft} × {strips}: {c} s against {measured} s"
            );
        }
        assert!(cycle_cost(5, 40).as_secs_f64() <= 0.0196);
    }
}
