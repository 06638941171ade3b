//! The paper's constant-lift condition: each trimmed aircraft is pitched
//! about its pivot until its lift coefficient equals its target; with
//! `trim: lift_and_roll` its ailerons also turn until its rolling moment
//! is zero (a pilot holding the wings level in a leader's upwash gradient).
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
use super::target::Target;

/// Lift-coefficient error at which trim stops.
pub const TRIM_TOLERANCE: f64 = 1e-11;
/// Pitch step (rad) below which Broyden updates stop.
const BROYDEN_MIN_STEP: f64 = 1e-7;
const MAX_ITERATIONS: usize = 40;
/// Largest pitch change of one Newton step, radians.
const MAX_STEP: f64 = 0.1;
/// Largest incidence a trimmed surface may reach, degrees.
const MAX_ALPHA_DEG: f64 = 45.0;
/// Largest aileron deflection the roll trim may reach, degrees.
const MAX_AILERON_DEG: f64 = 30.0;

/// A trim variable and the residual it zeroes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Unknown {
    /// The aircraft's trim rotation, for its lift coefficient.
    Pitch(usize),
    /// The aircraft's aileron deflection, for its rolling moment.
    Aileron(usize),
}

impl Unknown {
    /// The aircraft it trims.
    pub fn aircraft(self) -> usize {
        match self {
            Unknown::Pitch(a) | Unknown::Aileron(a) => a,
        }
    }

    /// Its index in the trim variables of `na` aircraft (see
    /// [`Formation::trim_variables`]).
    pub fn slot(self, na: usize) -> usize {
        match self {
            Unknown::Pitch(a) => a,
            Unknown::Aileron(a) => na + a,
        }
    }
}

/// The trim's unknowns: each trimmed aircraft's pitch, then, when the trim
/// holds the wings level, its aileron.
pub(crate) fn unknowns(f: &Formation, targets: &[Target]) -> Vec<Unknown> {
    let trimmed: Vec<usize> = (0..f.aircraft_count())
        .filter(|&a| targets[a] != Target::Free)
        .collect();
    let ailerons = trimmed.iter().filter(|_| f.roll_trim).map(|&a| Unknown::Aileron(a));
    trimmed.iter().map(|&a| Unknown::Pitch(a)).chain(ailerons).collect()
}

/// A trimmed evaluation.
#[derive(Clone)]
pub struct Trimmed {
    /// The trim variables: the trim rotation of each aircraft about its
    /// pivot, radians, positive nose up (zero for an untrimmed one); then,
    /// with `trim: lift_and_roll`, each aircraft's aileron deflection,
    /// radians, positive starboard trailing edge down.
    pub delta: Vec<f64>,
    /// The evaluation at those rotations: circulations and loads.
    pub eval: Evaluation,
    /// Full evaluations used.
    pub iterations: usize,
    /// Largest residual left: lift-coefficient error, or rolling-moment
    /// coefficient.
    pub residual: f64,
    /// The (Broyden-updated) Jacobian of the residuals in the trim
    /// variables, for a warm start of a nearby trim.
    pub(crate) jacobian: Option<DMatrix<f64>>,
}

fn residuals(f: &Formation, e: &Evaluation, targets: &[Target], unknowns: &[Unknown]) -> DVector<f64> {
    let cl = f.aircraft_cl(e);
    let roll = if f.roll_trim { f.aircraft_roll(e) } else { Vec::new() };
    DVector::from_iterator(
        unknowns.len(),
        unknowns.iter().map(|&u| match u {
            Unknown::Pitch(a) => targets[a].residual(a, f.leader, |b| cl[b], false),
            Unknown::Aileron(a) => roll[a],
        }),
    )
}

/// The boundary condition's right-hand side change per unit of a trim
/// variable, the geometry frozen: pitching by dδ turns each normal of the
/// aircraft by `ŷ × n`, an aileron its aileron strips' by `±b̂ × n`; the
/// right-hand side is `−x̂·n`.
fn frozen_rhs(f: &Formation, e: &Evaluation, delta: &[f64], u: Unknown) -> Vec<f64> {
    let mut rhs = vec![0.0; e.system.unknowns()];
    match u {
        Unknown::Pitch(b) => {
            for s in f.surfaces_of(b) {
                let off = e.system.offsets[s];
                for (i, nrm) in e.lattices[s].normals.iter().enumerate() {
                    rhs[off + i] = -nrm[2];
                }
            }
        }
        Unknown::Aileron(b) => {
            let s = f.aircraft_main[b];
            let off = e.system.offsets[s];
            for (i, rate) in f.aileron_rates(&e.lattices[s], delta, b).iter().enumerate() {
                rhs[off + i] = -rate[0];
            }
        }
    }
    rhs
}

/// `∂ residual / ∂ trim variable` with the geometry and induced velocity
/// frozen.
fn frozen_jacobian(
    f: &Formation,
    e: &mut Evaluation,
    delta: &[f64],
    targets: &[Target],
    unknowns: &[Unknown],
) -> Result<DMatrix<f64>, SolveError> {
    let na = f.aircraft_count();
    // dCL[a] and dC_roll[a] / d variable for all aircraft a.
    let mut dcl = DMatrix::zeros(na, unknowns.len());
    let mut droll = DMatrix::zeros(na, unknowns.len());
    for (col, &u) in unknowns.iter().enumerate() {
        let dg = e.solver.solve(&frozen_rhs(f, e, delta, u))?;
        for (s, l) in e.lattices.iter().enumerate() {
            let (off, a) = (e.system.offsets[s], f.aircraft_of[s]);
            let pivot = f.pivot(a);
            let (mut dlift, mut dmx) = (0.0, 0.0);
            for (i, b) in l.bound.iter().enumerate() {
                // The force Γ (x̂ × b) = Γ (0, −b_z, b_y), and its moment.
                let arm: [f64; 3] = std::array::from_fn(|d| l.stations.get(i)[d] - pivot[d]);
                dlift += dg[off + i] * b[1];
                dmx += dg[off + i] * (arm[1] * b[1] + arm[2] * b[2]);
            }
            let main = f.aircraft_main[a];
            dcl[(a, col)] += 2.0 * dlift / f.area(main);
            droll[(a, col)] += f.roll_coefficient(main, dmx);
        }
    }
    let mut j = DMatrix::zeros(unknowns.len(), unknowns.len());
    for (row, &u) in unknowns.iter().enumerate() {
        for col in 0..unknowns.len() {
            j[(row, col)] = match u {
                Unknown::Pitch(a) if targets[a] == Target::Leader => dcl[(a, col)] - dcl[(f.leader, col)],
                Unknown::Pitch(a) => dcl[(a, col)],
                Unknown::Aileron(a) => droll[(a, col)],
            };
        }
    }
    Ok(j)
}

/// Trims the formation to the targets (one per aircraft, as
/// [`crate::solve::targets`] gives them) until every trimmed aircraft's
/// lift coefficient is within [`TRIM_TOLERANCE`] of its target (and, with
/// `trim: lift_and_roll`, its rolling-moment coefficient within it of 0).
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
    let unknowns = unknowns(f, targets);
    let na = f.aircraft_count();
    let (mut delta, guess, warm_j) = match start {
        Some(s) if s.delta.len() == f.trim_variables() => (s.delta.to_vec(), Some(s.gamma), s.jacobian),
        _ => (vec![0.0; f.trim_variables()], None, None),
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
        _ => frozen_jacobian(f, &mut eval, &delta, targets, &unknowns)?,
    };
    while iterations < MAX_ITERATIONS {
        let step = j.clone().lu().solve(&(-&r)).ok_or(SolveError::TrimSingular)?;
        let scale = (MAX_STEP / step.amax().max(f64::MIN_POSITIVE)).min(1.0);
        let step = step * scale;
        for (k, &u) in unknowns.iter().enumerate() {
            let (a, slot) = (u.aircraft(), u.slot(na));
            delta[slot] += step[k];
            let aircraft = f.aircraft_ids[a].clone();
            match u {
                Unknown::Pitch(_) => {
                    let alpha = f.specs[f.aircraft_main[a]].alpha_deg + delta[slot].to_degrees();
                    if alpha.abs() > MAX_ALPHA_DEG {
                        return Err(SolveError::TrimOutOfRange {
                            aircraft,
                            alpha_deg: alpha,
                        });
                    }
                }
                Unknown::Aileron(_) => {
                    let aileron_deg = delta[slot].to_degrees();
                    if aileron_deg.abs() > MAX_AILERON_DEG {
                        return Err(SolveError::AileronOutOfRange { aircraft, aileron_deg });
                    }
                }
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
