//! What one cycle knows of each wing, in the model's terms: whether it is
//! the leader, a trailer with its figures now and its recommendation, or
//! left out and why ([`WingState`]). The cycle's stages (`super::cycle`)
//! produce these; [`super::publish`] alone turns them into messages, so
//! that a wing's state is a type here and a status code and NaNs only on
//! the wire.
//!
//! Offsets are from the leader's root quarter chord, in metres, in the
//! leader's flight-path frame: x aft, y starboard, z up.

use std::sync::Arc;

use formation_drag::advice::{AdviceError, AdviceStatus};
use formation_drag::solve::Solution;

use super::inputs::InputError;
use super::sweet_spot::{KEEP, Spot};

/// Why a wing's numbers are missing this cycle; its `Display` is the
/// message the wing says it with, its class the status it is published
/// with ([`super::publish`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub(super) enum Missing {
    /// No input received yet, or no numbers for it yet.
    #[error("{0}")]
    NoData(NoData),
    /// The newest pose is older than `stale_timeout_s`.
    #[error("pose {age:.3} s old, over stale_timeout_s {timeout}")]
    Stale {
        /// The pose's age at the cycle, s.
        age: f64,
        /// The node's `stale_timeout_s`.
        timeout: f64,
    },
    /// An input refused, or a position no formation has.
    #[error("{0}")]
    InvalidInput(Invalid),
    /// The model failed with the wing in it.
    #[error("{0}")]
    ModelFailed(ModelFailure),
    /// Nothing failed: the formation this wing flies in cannot be modelled
    /// yet, as its leader cannot be placed.
    #[error("waiting for the leader {leader}: {why}")]
    Waiting {
        /// The leader's id.
        leader: String,
        /// Why the leader cannot be placed.
        why: Box<Missing>,
    },
}

/// Why there are no numbers for a wing (yet).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub(super) enum NoData {
    /// Not reached yet by this cycle's stages (no message).
    #[error("")]
    NotYet,
    /// No pose of it has arrived.
    #[error("no pose received")]
    NoPose,
}

/// An input the cycle cannot use, or a placement no formation has.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub(super) enum Invalid {
    /// Its newest pose was refused (not for its order: an out-of-order
    /// pose is dropped and the newer one used).
    #[error("pose refused: {0}")]
    PoseRefused(InputError),
    /// Its pose is stamped ahead of the cycle by this many seconds.
    #[error("pose {}", InputError::FutureStamp(*.0))]
    FutureStamp(f64),
    /// The leader is too slow for a heading from its velocity, and its body
    /// x axis vertical: its formation has no frame.
    #[error("the leader points vertically: no heading")]
    NoHeading,
    /// A trailer this far from the leader, m: beyond any formation.
    #[error("{distance:.3e} m from the leader, beyond {spans} spans")]
    OutOfReach {
        /// Its distance from the leader, m.
        distance: f64,
        /// The reach of a formation, leader spans.
        spans: f64,
    },
}

/// How the model failed with a wing in it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub(super) enum ModelFailure {
    /// The wing was left out of the formation's model because of this
    /// failure (the others are modelled without it).
    #[error("left out: {0}")]
    LeftOut(Arc<AdviceError>),
    /// The formation's model failed as a whole.
    #[error("the model failed: {0}")]
    Failed(Arc<AdviceError>),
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
            WingState::Excluded(why) => why.to_string(),
            WingState::Leader { notes, .. } => notes.join("; "),
            WingState::Trailer { advice: None, .. } => {
                "waiting for the optimiser's first recommendation for this formation".into()
            }
            WingState::Trailer { advice: Some(a), .. } => a.message(),
        }
    }

    /// Where it is advised to fly (its x offset now, the recommended y and
    /// z, m), once its recommendation is settled: an optimum, converged or
    /// on a bound of the allowed offsets (not a trust-region step on the
    /// way to one, nor the best point of an optimiser that stopped). None
    /// for the leader, which is advised to fly where it is.
    pub(super) fn settled_target(&self) -> Option<[f64; 3]> {
        let WingState::Trailer { now, advice: Some(a) } = &self.state else {
            return None;
        };
        let settled = matches!(a.status, AdviceStatus::Converged | AdviceStatus::AtBound);
        let target = [now.offset[0], a.recommended[0], a.recommended[1]];
        (settled && target.iter().all(|v| v.is_finite())).then_some(target)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The reasons read as the wire's `message` spells them (an operator's
    /// `ros2 topic echo` and the golden bags hold these words).
    #[test]
    fn reasons_say_what_the_wire_says() {
        let stale = Missing::Stale {
            age: 0.61249,
            timeout: 0.5,
        };
        assert_eq!(stale.to_string(), "pose 0.612 s old, over stale_timeout_s 0.5");
        let ahead = Missing::InvalidInput(Invalid::FutureStamp(2.0));
        assert_eq!(
            ahead.to_string(),
            "pose stamped 2.000 s ahead of the node's clock (a wall stamp under sim time, or the reverse?)"
        );
        let far = Invalid::OutOfReach {
            distance: 1.25e6,
            spans: 1000.0,
        };
        assert_eq!(far.to_string(), "1.250e6 m from the leader, beyond 1000 spans");
        let refused = Invalid::PoseRefused(InputError::BelowGround(3.0));
        let waiting = Missing::Waiting {
            leader: "lead".into(),
            why: Box::new(Missing::InvalidInput(refused.clone())),
        };
        assert_eq!(
            waiting.to_string(),
            format!(
                "waiting for the leader lead: pose refused: {}",
                InputError::BelowGround(3.0)
            )
        );
        assert_eq!(Missing::NoData(NoData::NotYet).to_string(), "");
    }

    /// A trailer 11 m aft, advised 8 m starboard and 1 m up.
    fn advised(status: AdviceStatus, recommended: [f64; 2]) -> Wing {
        let now = Present {
            offset: [11.0, 7.0, 0.5],
            drag_ratio: Some(0.8),
            cl: 0.5,
            alpha_deg: 4.0,
            roll_moment: 0.0,
            aileron_deg: 0.0,
            total_drag_ratio: None,
            height: None,
        };
        let advice = Advised {
            recommended,
            drag_ratio: 0.7,
            total_drag_ratio: None,
            status,
            moved: None,
            sweet: None,
        };
        Wing {
            input_age: Some(0.0),
            state: WingState::Trailer {
                now,
                advice: Some(advice),
            },
        }
    }

    /// Only an optimum is a setpoint: converged, or on a bound.
    #[test]
    fn only_a_settled_recommendation_is_a_target() {
        for status in [AdviceStatus::Converged, AdviceStatus::AtBound] {
            assert_eq!(advised(status, [8.0, 1.0]).settled_target(), Some([11.0, 8.0, 1.0]));
        }
        for status in [
            AdviceStatus::TrustRegion,
            AdviceStatus::NotConverged,
            AdviceStatus::Stalled,
            AdviceStatus::Infeasible,
            AdviceStatus::NumericalFailure,
        ] {
            assert_eq!(advised(status, [8.0, 1.0]).settled_target(), None, "{status:?}");
        }
        assert_eq!(advised(AdviceStatus::Converged, [8.0, f64::NAN]).settled_target(), None);
        let leader = Wing {
            input_age: None,
            state: WingState::Leader {
                now: None,
                notes: vec![],
            },
        };
        assert_eq!(leader.settled_target(), None);
        assert_eq!(Wing::missing(Missing::NoData(NoData::NoPose)).settled_target(), None);
    }
}
