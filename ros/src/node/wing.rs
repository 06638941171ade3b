//! What one cycle knows of each wing, in the model's terms: whether it is
//! the leader, a trailer with its figures now and its recommendation, or
//! left out and why ([`WingState`]). The cycle's stages (`super::cycle`)
//! produce these; [`super::publish`] alone turns them into messages, so
//! that a wing's state is a type here and a status code and NaNs only on
//! the wire.
//!
//! Offsets are from the leader's root quarter chord, in metres, in the
//! leader's flight-path frame: x aft, y starboard, z up.

use formation_drag::advice::AdviceStatus;
use formation_drag::solve::Solution;

use super::sweet_spot::{KEEP, Spot};

/// Why a wing's numbers are missing this cycle, with the message that says
/// why (the status each is published with: [`super::publish`]).
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Missing {
    /// No input received yet, or no numbers for it yet (the message empty,
    /// or naming what is missing).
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
    /// Why, as the wing's message says it.
    pub(super) fn message(&self) -> &str {
        match self {
            Missing::NoData(m)
            | Missing::Stale(m)
            | Missing::InvalidInput(m)
            | Missing::ModelFailed(m)
            | Missing::Waiting(m) => m,
        }
    }
}

/// One wing in one cycle.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Wing {
    /// How old the pose it was placed from is at the cycle's time, s (none:
    /// no pose of it was used: the leader with relative poses, or a wing
    /// left out of the model).
    pub(super) input_age: Option<f64>,
    /// What the cycle made of it.
    pub(super) state: WingState,
}

impl Wing {
    /// A wing of which nothing is known, for the reason `why`.
    pub(super) fn missing(why: Missing) -> Self {
        Wing {
            input_age: None,
            state: WingState::Excluded(why),
        }
    }

    /// The wing's message: why it is left out, what its model left out,
    /// or how its recommendation is getting on (empty: nothing to say).
    pub(super) fn message(&self) -> String {
        match &self.state {
            WingState::Excluded(why) => why.message().to_owned(),
            WingState::Leader { notes, .. } => notes.join("; "),
            WingState::Trailer { advice: None, .. } => {
                "waiting for the optimiser's first recommendation for this formation".into()
            }
            WingState::Trailer { advice: Some(a), .. } => a.message(),
        }
    }

    /// Its figures where it is now, once the model has given them.
    pub(super) fn present(&self) -> Option<&Present> {
        match &self.state {
            WingState::Leader { now, .. } => now.as_ref(),
            WingState::Trailer { now, .. } => Some(now),
            WingState::Excluded(_) => None,
        }
    }
}

/// What the cycle made of a wing.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum WingState {
    /// Out of this cycle's model, in a model that failed, or not given
    /// numbers (yet): why.
    Excluded(Missing),
    /// The formation's leader, placed: its figures once modelled (it is
    /// advised to fly where it is), and what its formation's model left out
    /// (ground effect), each said once.
    Leader {
        /// Its figures now (none until the model has given them).
        now: Option<Present>,
        /// What the model left out, and why.
        notes: Vec<String>,
    },
    /// A trailer the model gave figures for: with the optimiser's
    /// recommendation for it, or none yet.
    Trailer {
        /// Its figures now.
        now: Present,
        /// The latest recommendation for it (none: waiting for the
        /// optimiser's first for this formation).
        advice: Option<Advised>,
    },
}

/// A wing's figures where it is now, in the optimiser's trimmed model.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Present {
    /// Its offset from the leader, m (x aft, y starboard, z up).
    pub(super) offset: [f64; 3],
    /// Its induced-drag ratio `C_D/C_D,s` (none without a solo flight).
    pub(super) drag_ratio: Option<f64>,
    /// Its trimmed lift coefficient.
    pub(super) cl: f64,
    /// Its main surface's angle of attack, degrees.
    pub(super) alpha_deg: f64,
    /// Its rolling-moment coefficient, positive starboard wing down.
    pub(super) roll_moment: f64,
    /// The aileron deflection the trim holds it level with, degrees,
    /// positive starboard trailing edge down.
    pub(super) aileron_deg: f64,
    /// Its total-drag (fuel-flow) ratio (none without drag polars).
    pub(super) total_drag_ratio: Option<f64>,
    /// Its height above the ground, m (none: ground effect left out).
    pub(super) height: Option<f64>,
}

impl Present {
    /// The figures of aircraft `id` at `offset` in `solution`, its height
    /// from the leader's `height` above ground (m); none when the solution
    /// has no aircraft `id` or no surface of it.
    pub(super) fn of(solution: &Solution, id: &str, offset: [f64; 3], height: Option<f64>) -> Option<Self> {
        let a = solution.aircraft.iter().find(|a| a.id == id)?;
        let main = solution.surfaces.iter().find(|s| s.aircraft == id)?;
        Some(Present {
            offset,
            drag_ratio: a.cd_ratio,
            cl: a.cl,
            alpha_deg: main.alpha_deg,
            roll_moment: a.cl_roll,
            aileron_deg: a.aileron_deg,
            total_drag_ratio: a.total_drag_ratio,
            height: height.map(|h| h + offset[2]),
        })
    }
}

/// The optimiser's recommendation for one trailer.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Advised {
    /// The recommended (y, z) offset, m; x is held.
    pub(super) recommended: [f64; 2],
    /// The predicted induced-drag ratio there (NaN without one).
    pub(super) drag_ratio: f64,
    /// The predicted total-drag ratio there (none without drag polars).
    pub(super) total_drag_ratio: Option<f64>,
    /// Whether it is an optimum, and if not why.
    pub(super) status: AdviceStatus,
    /// How far the optimiser's last step moved it, m (none: its first).
    pub(super) moved: Option<f64>,
    /// Its sweet spot, once it has settled.
    pub(super) sweet: Option<SpotShape>,
}

impl Advised {
    /// Whether the optimiser is still on its way to an optimum: it stopped
    /// at its per-cycle budget, its anytime state.
    pub(super) fn settling(&self) -> bool {
        self.status == AdviceStatus::NotConverged
    }

    /// How the recommendation is getting on, as the wing's message says it.
    fn message(&self) -> String {
        match (self.settling(), self.moved) {
            (true, Some(m)) => format!("settling: the optimiser's last step moved the recommendation {m:.2} m"),
            (true, None) => "settling: the optimiser's first steps for this trailer".into(),
            (false, _) => self.status.describe().into(),
        }
    }
}

/// A sweet spot's ellipses on the plane across the flight path, around the
/// recommendation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct SpotShape {
    /// The long axis's angle from y toward z, rad.
    pub(super) angle: f64,
    /// The (long, short) semi-axes, m, of the region that keeps each share
    /// in [`KEEP`] of the saving, in that order (none: no such level; NaN:
    /// the quadratic model has no ellipse there).
    pub(super) semi: [Option<[f64; 2]>; 2],
}

impl SpotShape {
    /// The shape of `s` (none when it has no levels).
    pub(super) fn of(s: &Spot) -> Option<Self> {
        let first = s.spot.levels.first()?;
        // `axes` are the stiffer first: the long axis is the second.
        let long = first.axes[1];
        let mut semi = [None; 2];
        for l in &s.spot.levels {
            if let Some(k) = KEEP.iter().position(|&keep| l.keep == keep) {
                semi[k] = Some([l.ellipse[1], l.ellipse[0]]);
            }
        }
        Some(SpotShape {
            angle: long[1].atan2(long[0]),
            semi,
        })
    }
}
