//! The paper's constant-lift condition: each trimmed aircraft is pitched
//! about its pivot until its lift coefficient equals its target.
//!
//! Γ is linear in the boundary condition, so with the geometry frozen the
//! sensitivity of every lift coefficient to every aircraft's pitch follows
//! from one extra solve per aircraft with the factored system. That Jacobian
//! starts a Newton iteration; Broyden updates then account for what it
//! leaves out (the geometry moving, the induced part of the lift), so the
//! iteration converges superlinearly in a few full evaluations.

use nalgebra::{DMatrix, DVector};

use super::SolveError;
use super::model::{Evaluation, Formation};

/// Lift-coefficient error at which trim stops.
pub const TRIM_TOLERANCE: f64 = 1e-11;
/// Pitch step (rad) below which Broyden updates stop.
const BROYDEN_MIN_STEP: f64 = 1e-7;
const MAX_ITERATIONS: usize = 40;
/// Largest pitch change of one Newton step, radians.
const MAX_STEP: f64 = 0.1;
/// Largest incidence a trimmed surface may reach, degrees.
const MAX_ALPHA_DEG: f64 = 45.0;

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

/// A trimmed evaluation.
pub struct Trimmed {
    /// Trim rotation of each aircraft about its pivot, radians, positive
    /// nose up (zero for an untrimmed one).
    pub delta: Vec<f64>,
    /// The evaluation at those rotations: circulations and loads.
    pub eval: Evaluation,
    /// Full evaluations used.
    pub iterations: usize,
    /// Largest lift-coefficient error left.
    pub residual: f64,
    /// The (Broyden-updated) Jacobian of the residuals in the trim
    /// rotations, for a warm start of a nearby trim.
    pub(crate) jacobian: Option<DMatrix<f64>>,
}

fn residuals(f: &Formation, e: &Evaluation, targets: &[Target], unknowns: &[usize]) -> DVector<f64> {
    let cl = f.aircraft_cl(e);
    DVector::from_iterator(
        unknowns.len(),
        unknowns
            .iter()
            .map(|&a| targets[a].residual(a, f.leader, |b| cl[b], false)),
    )
}

/// `∂ residual / ∂ delta` with the geometry and induced lift frozen.
fn frozen_jacobian(
    f: &Formation,
    e: &mut Evaluation,
    targets: &[Target],
    unknowns: &[usize],
) -> Result<DMatrix<f64>, SolveError> {
    let n = e.system.unknowns();
    let na = f.aircraft_count();
    // dCL[a] / d delta[b] for all aircraft a, trimmed b.
    let mut dcl = DMatrix::zeros(na, unknowns.len());
    for (col, &b) in unknowns.iter().enumerate() {
        let mut rhs = vec![0.0; n];
        for s in f.surfaces_of(b) {
            let off = e.system.offsets[s];
            for (i, nrm) in e.lattices[s].normals.iter().enumerate() {
                // Pitching by dδ turns n by ŷ × n; rhs = −x̂·n.
                rhs[off + i] = -nrm[2];
            }
        }
        let dg = e.solver.solve(&rhs)?;
        for (s, l) in e.lattices.iter().enumerate() {
            let off = e.system.offsets[s];
            let dlift: f64 = l.bound.iter().enumerate().map(|(i, b)| dg[off + i] * b[1]).sum();
            let a = f.aircraft_of[s];
            dcl[(a, col)] += 2.0 * dlift / f.area(f.aircraft_main[a]);
        }
    }
    let mut j = DMatrix::zeros(unknowns.len(), unknowns.len());
    for (row, &a) in unknowns.iter().enumerate() {
        for col in 0..unknowns.len() {
            j[(row, col)] = dcl[(a, col)]
                - if targets[a] == Target::Leader {
                    dcl[(f.leader, col)]
                } else {
                    0.0
                };
        }
    }
    Ok(j)
}

/// Trims the formation to the targets (one per aircraft, as
/// [`crate::solve::targets`] gives them) until every trimmed aircraft's
/// lift coefficient is within [`TRIM_TOLERANCE`] of its target.
pub fn trim(f: &Formation, targets: &[Target]) -> Result<Trimmed, SolveError> {
    trim_from(f, targets, None, TRIM_TOLERANCE)
}

/// A previous trim of a nearby formation to start from: its trim rotations
/// and circulations.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Start<'a> {
    pub delta: &'a [f64],
    pub gamma: &'a [f64],
    /// The previous trim's Jacobian, if any.
    pub jacobian: Option<&'a DMatrix<f64>>,
}

/// As [`trim`], starting from a nearby formation's trim (a warm start: the
/// optimiser's line search, and the node's next cycle). `tolerance` is the
/// lift-coefficient error to stop at ([`TRIM_TOLERANCE`] for results; the
/// optimiser's trims stop earlier, at its `INNER_TRIM_TOLERANCE`).
pub(crate) fn trim_from(
    f: &Formation,
    targets: &[Target],
    start: Option<Start>,
    tolerance: f64,
) -> Result<Trimmed, SolveError> {
    let unknowns: Vec<usize> = (0..f.aircraft_count())
        .filter(|&a| targets[a] != Target::Free)
        .collect();
    let (mut delta, guess, warm_j) = match start {
        Some(s) if s.delta.len() == f.aircraft_count() => (s.delta.to_vec(), Some(s.gamma), s.jacobian),
        _ => (vec![0.0; f.aircraft_count()], None, None),
    };
    let mut eval = f.evaluate_from(&delta, guess)?;
    let mut r = residuals(f, &eval, targets, &unknowns);
    let mut iterations = 1;
    if unknowns.is_empty() || r.amax() <= tolerance {
        return Ok(Trimmed {
            delta,
            eval,
            iterations,
            residual: r.amax(),
            jacobian: warm_j.cloned(),
        });
    }
    let mut j = match warm_j {
        Some(j) if j.nrows() == unknowns.len() => j.clone(),
        _ => frozen_jacobian(f, &mut eval, targets, &unknowns)?,
    };
    while iterations < MAX_ITERATIONS {
        let step = j.clone().lu().solve(&(-&r)).ok_or(SolveError::TrimSingular)?;
        let scale = (MAX_STEP / step.amax().max(f64::MIN_POSITIVE)).min(1.0);
        let step = step * scale;
        for (k, &a) in unknowns.iter().enumerate() {
            delta[a] += step[k];
            let alpha = f.specs[f.aircraft_main[a]].alpha_deg + delta[a].to_degrees();
            if alpha.abs() > MAX_ALPHA_DEG {
                return Err(SolveError::TrimOutOfRange {
                    aircraft: f.aircraft_ids[a].clone(),
                    alpha_deg: alpha,
                });
            }
        }
        eval = f.evaluate_from(&delta, Some(&eval.gamma))?;
        iterations += 1;
        let r_new = residuals(f, &eval, targets, &unknowns);
        if r_new.amax() <= tolerance {
            return Ok(Trimmed {
                delta,
                eval,
                iterations,
                residual: r_new.amax(),
                jacobian: Some(j),
            });
        }
        // Broyden's good update, skipped once the steps are so small that
        // the change of the residuals is mostly round-off.
        let dr = &r_new - &r;
        let denom = step.dot(&step);
        if step.amax() > BROYDEN_MIN_STEP {
            j += (dr - &j * &step) * step.transpose() / denom;
        }
        r = r_new;
    }
    Err(SolveError::TrimNotConverged {
        iterations,
        residual: r.amax(),
    })
}
