//! What each aircraft's lift is trimmed to: nothing, a given lift
//! coefficient, or the leader's. A file of its own, below both the
//! formation model (which keeps the fixed targets) and the trim (which
//! holds them), so that neither depends on the other for it.

use crate::scene::Trim;

/// What an aircraft's lift coefficient is held at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// Not trimmed: flies at its own incidence.
    Free,
    /// A given lift coefficient.
    Fixed(f64),
    /// The leader's lift coefficient, whatever it is.
    Leader,
}

impl Target {
    /// The trim residual `C_L − target` of aircraft `a`, from `cl` of every
    /// aircraft (`leader` the leader's index). For a change of the lifts
    /// (`change`), a fixed target's constant drops out.
    pub(crate) fn residual(self, a: usize, leader: usize, cl: impl Fn(usize) -> f64, change: bool) -> f64 {
        match self {
            Target::Fixed(t) if !change => cl(a) - t,
            Target::Fixed(_) => cl(a),
            Target::Leader => cl(a) - cl(leader),
            Target::Free => 0.0,
        }
    }
}

/// What each aircraft is trimmed to under `trim`, from each aircraft's own
/// `cl_target` (its main surface's) and the leader's index.
pub(crate) fn of(trim: Trim, cl_targets: &[Option<f64>], leader: usize) -> Vec<Target> {
    (cl_targets.iter().enumerate())
        .map(|(a, cl)| match (trim, *cl) {
            (Trim::None, _) => Target::Free,
            (Trim::ConstantLift | Trim::LiftAndRoll, Some(cl)) => Target::Fixed(cl),
            (Trim::ConstantLift | Trim::LiftAndRoll, None) if a == leader => Target::Free,
            (Trim::ConstantLift | Trim::LiftAndRoll, None) => Target::Leader,
        })
        .collect()
}
