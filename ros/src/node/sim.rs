//! A simulated formation: N aircraft in a V behind a leader flying a
//! straight track, each trailer drifting slowly (sinusoids) about its
//! nominal place, with Gaussian noise on every position and height;
//! deterministic for a seed. [`Formation::step`] gives the messages the
//! aircraft would publish at simulated time `t`.
//!
//! World frame ENU (REP 103), frame id `world`; each aircraft's body x
//! along the track. Offsets are (aft, starboard, up) from the leader.

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};

use super::msgs::{Header, PoseStamped, Quaternion, Range, Time};

/// How the simulated formation flies.
#[derive(Clone, Debug, PartialEq)]
pub struct SimSettings {
    /// Aircraft, the leader included.
    pub count: usize,
    /// Seed of the drifts' periods and phases, and of the noise: the same seed
    /// flies the same formation.
    pub seed: u64,
    /// Standard deviation of the position and height noise, m.
    pub noise: f64,
    /// Amplitude of the lateral and longitudinal drift, m (half of it
    /// vertically).
    pub drift: f64,
    /// Track, degrees counter-clockwise from east.
    pub heading_deg: f64,
    /// Ground speed, m/s.
    pub speed: f64,
    /// The leader's height above ground, m.
    pub altitude: f64,
    /// Distance between rows, aft, m.
    pub row_spacing: f64,
    /// Lateral step per row, m.
    pub lateral_step: f64,
    /// The altimeters' `max_range`, m.
    pub max_range: f64,
    /// The frame id of the poses, an ENU world frame (`world`).
    pub frame_id: String,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            count: 5,
            seed: 0,
            noise: 0.05,
            drift: 1.0,
            heading_deg: 0.0,
            speed: 50.0,
            altitude: 20.0,
            row_spacing: 11.0,
            lateral_step: 8.0,
            max_range: 1000.0,
            frame_id: "world".into(),
        }
    }
}

/// `lead`, `left1`, `right1`, `left2`, … : the ids of the default config.
pub fn aircraft_ids(count: usize) -> Vec<String> {
    (0..count)
        .map(|i| match i {
            0 => "lead".to_string(),
            i if i % 2 == 1 => format!("left{}", i.div_ceil(2)),
            i => format!("right{}", i / 2),
        })
        .collect()
}

/// One aircraft's drift: (amplitude m, angular frequency rad/s, phase) per
/// axis (aft, starboard, up).
type Drift = [(f64, f64, f64); 3];

/// The formation and its random streams.
pub struct Formation {
    settings: SimSettings,
    /// The aircraft ids, leader first ([`aircraft_ids`]).
    pub ids: Vec<String>,
    drift: Vec<Drift>,
    noise: StdRng,
}

/// What every aircraft publishes at one step.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Each aircraft's pose, in `frame_id` (ENU), ids' order.
    pub poses: Vec<PoseStamped>,
    /// Each aircraft's altimeter reading, the height above ground with noise,
    /// in `<id>/altimeter`.
    pub ranges: Vec<Range>,
}

impl Formation {
    /// The formation `settings` describe, its drifts drawn from their seed.
    pub fn new(settings: SimSettings) -> Self {
        let ids = aircraft_ids(settings.count);
        let mut rng = StdRng::seed_from_u64(settings.seed);
        let drift = ids
            .iter()
            .map(|_| {
                [1.0, 1.0, 0.5].map(|scale| {
                    let period = rng.random_range(20.0..60.0);
                    (
                        scale * settings.drift,
                        std::f64::consts::TAU / period,
                        rng.random_range(0.0..std::f64::consts::TAU),
                    )
                })
            })
            .collect();
        let noise = StdRng::seed_from_u64(settings.seed ^ 0x006e_6f69_7365);
        Formation {
            settings,
            ids,
            drift,
            noise,
        }
    }

    /// (aft, starboard, up) of aircraft `i` at time `t`, noise-free.
    pub fn offset(&self, i: usize, t: f64) -> [f64; 3] {
        if i == 0 {
            return [0.0; 3];
        }
        let row = i.div_ceil(2) as f64;
        let side = if i % 2 == 1 { -1.0 } else { 1.0 };
        let base = [
            row * self.settings.row_spacing,
            side * row * self.settings.lateral_step,
            0.0,
        ];
        std::array::from_fn(|d| {
            let (a, w, ph) = self.drift[i][d];
            base[d] + a * (w * t + ph).sin()
        })
    }

    /// The messages at simulated time `t` s, stamped `stamp`.
    pub fn step(&mut self, t: f64, stamp: Time) -> Step {
        let s = &self.settings;
        let h = s.heading_deg.to_radians();
        let (c, sn) = (h.cos(), h.sin());
        let lead = [s.speed * t * c, s.speed * t * sn, s.altitude];
        let normal = Normal::new(0.0, s.noise.max(0.0)).unwrap_or_else(|_| Normal::new(0.0, 0.0).expect("σ = 0"));
        let q = Quaternion::from_yaw(h);
        let mut step = Step {
            poses: vec![],
            ranges: vec![],
        };
        for i in 0..self.ids.len() {
            let [aft, stbd, up] = self.offset(i, t);
            let mut p = [
                lead[0] - aft * c + stbd * sn,
                lead[1] - aft * sn - stbd * c,
                lead[2] + up,
            ];
            let mut height = p[2];
            for v in p.iter_mut() {
                *v += normal.sample(&mut self.noise);
            }
            height += normal.sample(&mut self.noise);
            step.poses.push(PoseStamped::new(&s.frame_id, stamp, p, q));
            step.ranges.push(Range {
                header: Header {
                    stamp,
                    frame_id: format!("{}/altimeter", self.ids[i]),
                },
                radiation_type: 1,
                field_of_view: 0.05,
                min_range: 0.0,
                max_range: s.max_range as f32,
                range: height as f32,
                variance: (s.noise * s.noise) as f32,
            });
        }
        step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_follow_the_config() {
        assert_eq!(aircraft_ids(5), ["lead", "left1", "right1", "left2", "right2"]);
    }

    #[test]
    fn a_noise_free_v_heading_north_has_left_to_the_west() {
        let mut f = Formation::new(SimSettings {
            noise: 0.0,
            drift: 0.0,
            heading_deg: 90.0,
            ..SimSettings::default()
        });
        let s = f.step(2.0, Time::default());
        let lead = s.poses[0].pose.position;
        assert!((lead.y - 100.0).abs() < 1e-9 && lead.x.abs() < 1e-9);
        // left1: 11 m behind (south), 8 m to port (west).
        let l1 = s.poses[1].pose.position;
        assert!((l1.x + 8.0).abs() < 1e-9 && (l1.y - 89.0).abs() < 1e-9, "{l1:?}");
        assert_eq!(s.ranges[0].range, 20.0);
    }

    #[test]
    fn the_same_seed_flies_the_same_formation() {
        let run = |seed| {
            let mut f = Formation::new(SimSettings {
                seed,
                ..SimSettings::default()
            });
            (0..3).map(|k| f.step(k as f64, Time::default())).collect::<Vec<_>>()
        };
        assert_eq!(run(1), run(1));
        assert_ne!(run(1), run(2));
    }
}
