//! What the optimiser of the recommended offsets may do. Lengths are in
//! spans or chords of the leader's main surface, so that one setting serves
//! scenes in any unit.

use serde::{Deserialize, Serialize};

use crate::InvalidValue;
use crate::solve::trim_rotation::TrimRotation;

/// What the recommended offsets minimise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// The formation's total induced drag, `Σ D / Σ D_s`.
    #[default]
    Formation,
    /// Each trailer its own drag, the others held: rounds of best responses
    /// until no trailer moves (a Nash equilibrium of the trailers).
    Own,
}

/// Settings of [`super::advise`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdviceSettings {
    /// What the recommended offsets minimise (default: the formation's
    /// total).
    pub objective: Objective,
    /// Allowed Δy of a trailer relative to the leader, leader spans.
    pub dy_range: [f64; 2],
    /// Allowed Δz of a trailer relative to the leader, leader spans.
    pub dz_range: [f64; 2],
    /// Hold every trailer's Δy and optimise Δz alone (the paper's Table 1
    /// holds Δy = 5).
    pub hold_dy: bool,
    /// Largest move of a trailer per advice in Δy and in Δz, leader spans.
    pub trust_radius: f64,
    /// Smallest distance between the root quarter chords of two aircraft,
    /// leader spans. Their wings are kept clear of each other besides, as
    /// a scene requires (`advice::clearance`).
    pub min_separation: f64,
    /// Largest |rolling-moment coefficient| a trailer may be advised into
    /// (its roll-trim authority); absent: no limit.
    pub max_roll: Option<f64>,
    /// Standard deviation of each trailer's position error in Δy and Δz,
    /// leader spans. When set, the objective is the drag expected over
    /// Gaussian errors of every trailer (a degree-3 cubature, exact for
    /// cubic drag landscapes), so the advice is not a knife-edge minimum.
    pub robust_sigma: Option<f64>,
    /// Vortex core radius of the model the optimiser uses, leader root
    /// chords. A singular vortex makes the drag of a trailer cut by the
    /// leader's wake mesh-dependent; a core makes it converge once the
    /// strips where the vortex crosses are narrower than the core. The
    /// default, a quarter chord (2.5 % of an AR 10 span, a tip-vortex core
    /// of the size measured behind wings), converges from 40 cosine strips:
    /// at the Table 1 position (α₁ = 5°, Δx = 30, Δy = 5, in the wake plane)
    /// the trailer's ratio is 0.7901, 0.7911, 0.7936, 0.7938 at N = 40, 60,
    /// 120, 240, where a core of 0.1 chord gives 0.84, 0.78, 0.74, 0.74.
    pub core_radius: f64,
    /// What the trim of the optimiser's model turns. `normals` (the
    /// default) keeps each lattice where the aircraft is and turns its
    /// boundary condition, so that the kernels run once per placement and
    /// the trim's derivatives are exact; `geometry` pitches the lattices,
    /// as the scene's default trim does.
    pub trim_rotation: TrimRotation,
    /// SQP iterations per optimisation; with the `own` objective also the
    /// most rounds of the trailers' turns (each turn one optimisation of
    /// one trailer's offsets, the others held).
    pub max_iterations: usize,
    /// Converged when no offset changes by more than this, leader spans.
    pub tolerance: f64,
}

impl Default for AdviceSettings {
    fn default() -> Self {
        AdviceSettings {
            objective: Objective::Formation,
            dy_range: [-2.0, 2.0],
            dz_range: [-0.5, 0.5],
            hold_dy: false,
            trust_radius: 0.25,
            min_separation: 0.1,
            max_roll: None,
            robust_sigma: None,
            core_radius: 0.25,
            trim_rotation: TrimRotation::Normals,
            max_iterations: 40,
            tolerance: 1e-5,
        }
    }
}

/// Advice settings that passed [`AdviceSettings::validate`]: what the
/// optimiser takes, so that it never checks them again. Read them through
/// `Deref`. Every setting may change at run time (a node's parameter set):
/// the new settings are validated as any are, by [`AdviceSettings::validated`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ValidSettings(AdviceSettings);

impl std::ops::Deref for ValidSettings {
    type Target = AdviceSettings;

    fn deref(&self) -> &AdviceSettings {
        &self.0
    }
}

impl ValidSettings {
    /// The same settings for one step of an optimisation spread over
    /// cycles: at most `iterations` SQP iterations (at least one, and no
    /// more than `max_iterations`).
    pub fn step(&self, iterations: usize) -> ValidSettings {
        ValidSettings(AdviceSettings {
            max_iterations: iterations.clamp(1, self.max_iterations),
            ..self.0.clone()
        })
    }
}

impl AdviceSettings {
    /// These settings, validated ([`AdviceSettings::validate`]).
    pub fn validated(self) -> Result<ValidSettings, InvalidValue> {
        self.validate()?;
        Ok(ValidSettings(self))
    }

    /// Checks every value; the error names the key.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        let bad = |k: &str, why: String| Err(InvalidValue::new(format!("advice.{k}"), why));
        for (k, r) in [("dy_range", self.dy_range), ("dz_range", self.dz_range)] {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
                return bad(k, format!("must be [min, max] with min < max, got {r:?}"));
            }
        }
        for (k, v) in [("trust_radius", self.trust_radius), ("tolerance", self.tolerance)] {
            if !(v.is_finite() && v > 0.0) {
                return bad(k, format!("must be a positive finite number, got {v}"));
            }
        }
        for (k, v) in [
            ("min_separation", self.min_separation),
            ("core_radius", self.core_radius),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(k, format!("must be finite and ≥ 0, got {v}"));
            }
        }
        for (k, v) in [("max_roll", self.max_roll), ("robust_sigma", self.robust_sigma)] {
            if let Some(m) = v
                && !(m.is_finite() && m > 0.0)
            {
                return bad(k, format!("must be a positive finite number, got {m}"));
            }
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", "must be at least 1".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`ValidSettings::default`] holds the defaults unchecked: they must
    /// pass; a bad value is refused with its key.
    #[test]
    fn the_defaults_are_valid_and_a_bad_value_names_its_key() {
        assert_eq!(AdviceSettings::default().validate(), Ok(()));
        let bad = AdviceSettings {
            trust_radius: -1.0,
            ..AdviceSettings::default()
        };
        assert_eq!(bad.validated().unwrap_err().key, "advice.trust_radius");
    }
}
