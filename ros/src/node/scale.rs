//! What a cycle costs, from the formation's size, so that the node can say
//! at start-up (and at each change of rate) when `rate_hz` cannot be held,
//! and give its watchdog a limit that a legitimately slow cycle stays under.
//!
//! A cycle's cost grows with the number of strips in the model, `N` =
//! aircraft × `model.panels`: the influence of every strip on every other
//! (`N²` kernel evaluations, and the block Gauss-Seidel sweeps over them)
//! dominates, and what grows faster (memory traffic, more sweeps) shows
//! from a thousand strips. `c·N^2.3` lies under the median cycle times
//! measured on the development machine (2 shared x86 cores, release
//! build, the optimiser beside the cycles on its own pool, a drifting
//! formation) from 20 × 40 to 10 × 350, at 0.65–0.8 of each in a slow
//! sitting, and at the fastest 20 × 40 measured in a quick one
//! (docs/speed.md, "Scale"). It is a low estimate on purpose: the node
//! warns only of a rate that even a quiet machine of that speed cannot
//! hold.

use std::time::Duration;

use super::config::NodeConfig;

/// Seconds for one strip: the cost's scale.
const SCALE_S: f64 = 6.0e-9;
/// How the cost grows with the strips.
const EXPONENT: f64 = 2.3;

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

    /// The shipped configuration holds its 20 Hz, and so do the soak's
    /// 10 aircraft and 20 × 40 (measured at 19.8–20.0 Hz); 50 × 40, whose
    /// cycle's median was 0.30 s, cannot hold 5 Hz, and the warning says
    /// what to expect.
    #[test]
    fn shipped_holds_large_does_not() {
        assert!(check_rate(&config(5, 40, 20.0)).is_ok());
        assert!(check_rate(&config(10, 40, 20.0)).is_ok());
        assert!(check_rate(&config(20, 40, 20.0)).is_ok());
        let e = check_rate(&config(50, 40, 5.0)).unwrap_err();
        assert_eq!((e.aircraft, e.strips), (50, 40));
        assert!(e.cost > Duration::from_millis(200), "{e}");
        assert!(
            e.to_string()
                .starts_with("50 aircraft × 40 strips: a cycle is expected to take about"),
            "{e}"
        );
    }

    /// The cost grows faster than the square of the strips; it is at most
    /// the medians measured in one sitting (docs/speed.md, "Scale"), and at
    /// least 0.5 of each (the shipped size's is mostly fixed costs).
    #[test]
    fn cost_is_a_low_estimate_of_the_measured() {
        let small = cycle_cost(10, 100).as_secs_f64();
        let large = cycle_cost(10, 400).as_secs_f64();
        assert!(large > 16.0 * small && large < 64.0 * small, "{small} → {large}");
        assert_eq!(cycle_cost(0, 40), Duration::ZERO);
        let measured = [
            (20, 40, 0.044),
            (30, 40, 0.102),
            (10, 150, 0.152),
            (50, 40, 0.297),
            (10, 350, 1.312),
        ];
        for (aircraft, strips, measured) in measured {
            let c = cycle_cost(aircraft, strips).as_secs_f64();
            assert!(
                c <= measured && c >= 0.5 * measured,
                "{aircraft} × {strips}: {c} s against {measured} s"
            );
        }
        assert!(cycle_cost(5, 40).as_secs_f64() <= 0.0035);
    }
}
