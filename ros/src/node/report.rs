//! What one cycle made of the formation, before any message: the wings'
//! states and the formation's figures. The cycle's stages (`super::cycle`)
//! build a [`CycleReport`]; `super::publish` alone maps it to the
//! messages, so that neither depends on the other's types.

use formation_drag::advice::Objective;

use super::flight_path::FlightPath;
use super::msgs::Time;
use super::wing::Wing;

/// What one cycle made of the formation, before any message: the stages'
/// result, which `super::publish` maps to the messages.
pub(super) struct CycleReport {
    /// Each aircraft's wing, in `aircraft_ids` order.
    pub(super) wings: Vec<Wing>,
    /// The newest stamp among the inputs the model used (zero: no model).
    pub(super) stamp: Time,
    /// With world poses, where the leader's flight-path frame is (none when
    /// the leader could not be placed).
    pub(super) path: Option<FlightPath>,
    /// The formation's figures, when it could be modelled.
    pub(super) totals: Option<Totals>,
    /// What the model's solution warns of (a kinked wing's near-field
    /// artefact, an aircraft without a solo flight, a chord wake through
    /// the ground).
    pub(super) warnings: Vec<String>,
    /// The stamp of the recommendation reported beside the ratios (none
    /// yet).
    pub(super) recommendation: Option<Time>,
    /// Whose drag the optimiser minimises.
    pub(super) objective: Objective,
}

/// The formation's figures of one cycle (the `fill` stage's result).
pub(super) struct Totals {
    /// `Σ D / Σ D_s` now (none: an aircraft has no solo flight).
    pub(super) ratio: Option<f64>,
    /// The total-drag (fuel-flow) ratio now (none without drag polars).
    pub(super) total_drag: Option<f64>,
    /// At the recommended offsets (none: no recommendation yet).
    pub(super) recommended: Option<Predicted>,
}

/// The formation's figures predicted at the recommended offsets.
pub(super) struct Predicted {
    /// `Σ D / Σ D_s`.
    pub(super) ratio: f64,
    /// The total-drag (fuel-flow) ratio (none without drag polars).
    pub(super) total_drag: Option<f64>,
    /// Trimmed solves the optimiser used for the recommendation.
    pub(super) evaluations: usize,
}
