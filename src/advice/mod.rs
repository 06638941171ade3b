//! Formation advice: for the current geometry, each aircraft's trimmed
//! drag ratio, and for every trailer the offset (Δy, Δz) to the leader that
//! minimises the chosen objective, found by SQP (`sqp`) within the
//! bounds, the trust region around the current position, the minimum
//! separation and the roll limit.
//!
//! The optimiser flies the model with a vortex core
//! ([`settings::AdviceSettings::core_radius`]): with a singular vortex the
//! drag of a trailer whose lattice is cut by the leader's trailing legs does
//! not converge with the mesh, and its "optimum" would be an artefact.
//! Every number in an [`Advice`] is of that cored model.
//!
//! By default the model's trim turns the normals, not the lattices
//! ([`crate::solve::trim_rotation::TrimRotation::Normals`]): each placement of the
//! formation computes its influence coefficients once
//! (`solve::frame`) and every trim iteration on it is linear
//! algebra. The optimiser's gradients are then exact derivatives of the
//! trimmed model (`solve::sensitivity`; with `trim_rotation:
//! geometry` the trim rotation's terms are central differences, as is one
//! term of a rolled-up wake over a ground: docs/advice.md, "Gradients"):
//! by the adjoint method (one solve
//! for the objective, one per trim rotation) unless a roll limit needs the
//! derivatives of every trailer's roll too, then by the direct method.
//! [`advise_from`] starts from the previous cycle's [`WarmStart`], and
//! [`advise_placed`] from the formation a cycle has already placed and
//! trimmed for its ratios ([`Placed`], from [`ratios_from`]).

mod clearance;
mod placed;
pub(crate) mod settings;
pub(crate) mod sqp;
pub(crate) mod sweet_spot;

pub use placed::Placed;
use placed::advice_model;
pub use settings::{AdviceSettings, Objective, ValidSettings};
pub use sweet_spot::{Check, SpotLevel, SweetSpot, sweet_spots};

use std::f64::consts::FRAC_PI_4;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::InvalidValue;
use crate::geometry::lattice::Wake;
use crate::scene::Scene;
use crate::solve::model::Formation;
use crate::solve::sensitivity::{objective_gradient, sensitivities};
use crate::solve::target::Target;
use crate::solve::trim::{Start, TRIM_TOLERANCE, Trimmed, trim_from};
use crate::solve::{FarField, Solution, SolveError, solution};
use clearance::Clearance;
use sqp::{Derivatives, Problem, Secant, SqpResult, SqpSettings, SqpStatus, minimize_owed};

/// Lift-coefficient error of the optimiser's trims: it moves the drag by
/// ~3e-11, far below the optimiser's tolerance, and saves an iteration
/// per trim (a full evaluation with the geometric trim, a fifth of one on
/// a frame). Reported numbers are trimmed to [`TRIM_TOLERANCE`].
const INNER_TRIM_TOLERANCE: f64 = 1e-9;

/// Step of the central differences of the geometric trim's rotation terms
/// of the derivatives, leader spans (the normals' trim has them exact):
/// their truncation error is ~1e-8 relative with a core of a quarter
/// chord, their round-off ~1e-11.
const SENSITIVITY_STEP: f64 = 1e-5;

/// Advice could not be given.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum AdviceError {
    /// The optimiser's (cored) model of the scene could not be solved,
    /// where the aircraft are or at a point the optimiser needed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// A value does not allow advice: settings that are not valid, or an
    /// aircraft without lift, whose drag ratio cannot be minimised (key
    /// `surfaces`).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
}

/// Where a trailer's recommendation stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum AdviceStatus {
    /// An optimum inside the allowed region.
    Converged,
    /// The optimum lies on a bound of `dy_range`/`dz_range`.
    AtBound,
    /// The optimum is further than the trust radius: fly to the
    /// recommendation, the next advice goes on from there.
    TrustRegion,
    /// No offset satisfies the separation and roll constraints.
    Infeasible,
    /// The optimiser stopped at its iteration limit before converging; the
    /// recommendation is its best point.
    NotConverged,
    /// No step decreased the drag any more before the optimiser converged;
    /// the recommendation is its best point.
    Stalled,
    /// The optimiser's subproblem failed numerically; the recommendation is
    /// its best point.
    NumericalFailure,
}

impl AdviceStatus {
    /// What the status tells a pilot, in a few words (empty when converged).
    pub fn describe(self) -> &'static str {
        match self {
            AdviceStatus::Converged => "",
            AdviceStatus::AtBound => "the optimum lies on a dy/dz bound",
            AdviceStatus::TrustRegion => "the optimum is beyond one step: fly the correction, then re-advise",
            AdviceStatus::Infeasible => "no offset meets the separation and roll limits",
            AdviceStatus::NotConverged => "the optimiser stopped at its iteration limit: its best point",
            AdviceStatus::Stalled => "the optimiser stalled before converging: its best point",
            AdviceStatus::NumericalFailure => "the optimiser's subproblem failed numerically: its best point",
        }
    }
}

/// The advice for one trailing aircraft. Offsets are of its pivot (its
/// main surface's root quarter chord) from the leader's, in the formation
/// frame and the scene's length unit; ratios and moments are of the
/// optimiser's cored model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrailerAdvice {
    /// The trailer's aircraft id.
    pub id: String,
    /// Current (Δx, Δy, Δz).
    pub offset: [f64; 3],
    /// Its drag ratio `C_D/C_D,s` where it is now (NaN without one).
    pub cd_ratio: f64,
    /// Its rolling-moment coefficient where it is now, positive starboard
    /// wing down.
    pub cl_roll: f64,
    /// Recommended (Δy, Δz); Δx is held.
    pub recommended: [f64; 2],
    /// Recommended minus current (Δy, Δz): the correction to fly.
    pub correction: [f64; 2],
    /// Predicted drag ratio at the recommendation (NaN without one).
    pub cd_ratio_recommended: f64,
    /// Predicted rolling-moment coefficient at the recommendation.
    pub cl_roll_recommended: f64,
    /// Its total-drag (fuel-flow) ratio where it is now, from its drag
    /// polar ([`crate::solve::AircraftResult::total_drag_ratio`]; absent
    /// without a polar).
    pub total_drag_ratio: Option<f64>,
    /// The same at the recommendation.
    pub total_drag_ratio_recommended: Option<f64>,
    /// Its roll-trim aileron at the recommendation, degrees, positive
    /// starboard trailing edge down (0 unless `trim: lift_and_roll`).
    pub aileron_deg_recommended: f64,
    /// Whether the recommendation is an optimum, and if not why.
    pub status: AdviceStatus,
}

/// Advice for the whole formation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Advice {
    /// The leader's aircraft id.
    pub leader: String,
    /// What the recommendations minimise.
    pub objective: Objective,
    /// Every aircraft but the leader, in the scene's order.
    pub trailers: Vec<TrailerAdvice>,
    /// The formation's `Σ D / Σ D_s` where the aircraft are now (NaN
    /// without one).
    pub total_cd_ratio: f64,
    /// The same with every trailer at its recommendation.
    pub total_cd_ratio_recommended: f64,
    /// The formation's total-drag (fuel-flow) ratio `Σ D_total / Σ
    /// D_total,s` where the aircraft are now (absent unless every aircraft
    /// has a drag polar).
    pub total_drag_ratio: Option<f64>,
    /// The same with every trailer at its recommendation.
    pub total_drag_ratio_recommended: Option<f64>,
    /// Trimmed solves the optimiser used.
    pub evaluations: usize,
    /// The cored model's trimmed solution where the aircraft are now: every
    /// aircraft's C_L, α, rolling moment and drag ratio, the leader's too.
    #[serde(skip)]
    pub now: Solution,
}

/// What one advice leaves for the next cycle's [`advise_from`]: the trim at
/// the recommendation and the optimiser's curvature. It fits the same
/// formation only (the same aircraft and strips); given another, it is
/// ignored and the advice starts cold.
#[derive(Clone, Debug, PartialEq)]
pub struct WarmStart {
    /// Aircraft ids and the number of horseshoes it was made for.
    aircraft: Vec<String>,
    unknowns: usize,
    /// Trailers' (Δy, Δz) at the recommendation.
    offsets: Vec<f64>,
    /// Trim rotations, circulations and trim Jacobian there.
    delta: Vec<f64>,
    gamma: Vec<f64>,
    jacobian: Option<DMatrix<f64>>,
    /// `dδ/d(offsets)` there, when known.
    slope: Option<DMatrix<f64>>,
    /// The quasi-Newton matrix of each optimisation (one for the formation
    /// objective, one per trailer for their own), and the update the
    /// formation objective's still owes for its last step (see [`sqp`]).
    hessians: Vec<DMatrix<f64>>,
    owed: Vec<Option<Secant>>,
    /// Every surface's position at the recommendation: the owed updates
    /// are made only where the next advice starts at that same placement
    /// (the formation has not moved), since across a move the change of
    /// the gradient is the move's as much as the step's.
    placed: Vec<[f64; 3]>,
}

/// The formation as a function of the trailers' offsets.
struct Model<'a> {
    base: Formation,
    targets: Vec<Target>,
    trailers: Vec<usize>,
    /// The offsets now, and each aircraft's pivot now.
    x0: Vec<f64>,
    pivots: Vec<[f64; 3]>,
    /// Drag `D/(ρV²)` of each aircraft alone at the start's lift.
    solo_drag: Vec<f64>,
    /// Span of the leader, for the separation constraint.
    span: f64,
    /// The pairs of wings that must not pass through each other.
    clearance: Clearance,
    settings: &'a AdviceSettings,
    /// The last trimmed state, to answer for it again and start the next
    /// trim from.
    here: Option<Here>,
    /// Trimmed solves so far.
    solves: usize,
}

/// A trimmed state of the model.
struct Here {
    x: Vec<f64>,
    formation: Formation,
    trimmed: Trimmed,
    /// `dδ/dx` (aircraft × offsets) here or at an earlier state nearby.
    slope: Option<DMatrix<f64>>,
}

/// The trim rotations predicted at offsets `x` from those at `from`, moved
/// along their derivative `slope` when it is known.
fn predicted(delta: &[f64], from: &[f64], slope: Option<&DMatrix<f64>>, x: &[f64]) -> Vec<f64> {
    let mut delta = delta.to_vec();
    if let Some(slope) = slope.filter(|s| s.nrows() == delta.len() && s.ncols() == x.len()) {
        let dx = DVector::from_iterator(x.len(), x.iter().zip(from).map(|(a, b)| a - b));
        delta.iter_mut().zip((slope * dx).iter()).for_each(|(d, s)| *d += s);
    }
    delta
}

/// A trim at offsets `from` to start a nearby one from.
struct Near<'a> {
    from: &'a [f64],
    delta: &'a [f64],
    gamma: &'a [f64],
    jacobian: Option<&'a DMatrix<f64>>,
    /// `dδ/dx` there, if known.
    slope: Option<&'a DMatrix<f64>>,
}

impl Here {
    fn near(&self) -> Near<'_> {
        Near {
            from: &self.x,
            delta: &self.trimmed.delta,
            gamma: &self.trimmed.eval.gamma,
            jacobian: self.trimmed.jacobian.as_ref(),
            slope: self.slope.as_ref(),
        }
    }
}

impl WarmStart {
    /// Whether the state was made for these aircraft and horseshoes.
    fn fits(&self, aircraft: &[String], unknowns: usize, offsets: usize) -> bool {
        self.aircraft == aircraft && self.unknowns == unknowns && self.offsets.len() == offsets
    }

    fn near(&self) -> Near<'_> {
        Near {
            from: &self.offsets,
            delta: &self.delta,
            gamma: &self.gamma,
            jacobian: self.jacobian.as_ref(),
            slope: self.slope.as_ref(),
        }
    }
}

/// Trims `f` (the formation at offsets `x`) to `tolerance`, starting from
/// the trim `near` when there is one.
fn trim_near(
    f: &Formation,
    targets: &[Target],
    x: &[f64],
    near: Option<Near>,
    tolerance: f64,
) -> Result<Trimmed, SolveError> {
    match near {
        Some(n) => {
            let delta = predicted(n.delta, n.from, n.slope, x);
            let start = Start {
                delta: &delta,
                gamma: n.gamma,
                jacobian: n.jacobian,
            };
            trim_from(f, targets, Some(start), tolerance)
        }
        None => trim_from(f, targets, None, tolerance),
    }
}

/// Whose drag ratio an optimisation minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Minimised {
    /// The formation's, `Σ D / Σ D_s` ([`Objective::Formation`]).
    Formation,
    /// One aircraft's own, by its index in the formation ([`Objective::Own`]).
    Aircraft(usize),
}

/// Where trailer `k`'s offset along `axis` (0: Δy, 1: Δz) sits in the
/// optimiser's vector `[Δy₀, Δz₀, Δy₁, …]`.
const fn at(k: usize, axis: usize) -> usize {
    2 * k + axis
}

/// Trailer `k`'s `[Δy, Δz]` in the optimiser's vector `x`.
fn pair(x: &[f64], k: usize) -> [f64; 2] {
    [x[at(k, 0)], x[at(k, 1)]]
}

/// An aircraft's drag and rolling moment in one trimmed state.
struct State {
    drag: Vec<f64>,
    roll: Vec<f64>,
}

impl Model<'_> {
    /// How far each aircraft has moved with the trailers at offsets `x`
    /// (`[Δy₀, Δz₀, Δy₁, …]`): exactly zero at the offsets now.
    fn shifts(&self, x: &[f64]) -> Vec<[f64; 3]> {
        let mut shift = vec![[0.0; 3]; self.pivots.len()];
        for (k, &a) in self.trailers.iter().enumerate() {
            let ([dy, dz], [y0, z0]) = (pair(x, k), pair(&self.x0, k));
            shift[a] = [0.0, dy - y0, dz - z0];
        }
        shift
    }

    /// Every aircraft's pivot with the trailers at offsets `x`.
    fn pivots_at(&self, x: &[f64]) -> Vec<[f64; 3]> {
        let shift = self.shifts(x);
        (self.pivots.iter().zip(shift))
            .map(|(p, s)| std::array::from_fn(|d| p[d] + s[d]))
            .collect()
    }

    /// Every surface's root quarter chord with the trailers at offsets `x`:
    /// an aircraft's surfaces move together.
    fn positions_at(&self, x: &[f64]) -> Vec<[f64; 3]> {
        let shift = self.shifts(x);
        let f = &self.base;
        (0..f.specs.len())
            .map(|s| std::array::from_fn(|d| f.specs[s].position[d] + shift[f.aircraft_of[s]][d]))
            .collect()
    }

    /// The trimmed state at `x`: the last one again, or a trim started
    /// from it.
    fn here_at(&mut self, x: &[f64]) -> Result<&mut Here, SolveError> {
        match self.here.take() {
            Some(h) if h.x == x => Ok(self.here.insert(h)),
            last => {
                // Moved from the last placement rather than from the base,
                // a placement keeps the blocks of the aircraft that stayed
                // (one trailer moves alone when it minimises its own drag).
                let from = last.as_ref().map_or(&self.base, |h| &h.formation);
                let moved = from.with_positions(&self.positions_at(x));
                let near = last.as_ref().map(Here::near);
                match trim_near(&moved, &self.targets, x, near, INNER_TRIM_TOLERANCE) {
                    Ok(trimmed) => {
                        tracing::trace!(evaluations = trimmed.iterations, residual = trimmed.residual, "trim");
                        self.solves += 1;
                        let slope = last.and_then(|h| h.slope);
                        Ok(self.here.insert(Here {
                            x: x.to_vec(),
                            formation: moved,
                            trimmed,
                            slope,
                        }))
                    }
                    Err(e) => {
                        self.here = last;
                        Err(e)
                    }
                }
            }
        }
    }

    fn state(&mut self, x: &[f64]) -> Result<State, SolveError> {
        let h = self.here_at(x)?;
        Ok(State {
            drag: h.formation.aircraft_drag(&h.trimmed.eval),
            roll: h.formation.aircraft_roll(&h.trimmed.eval),
        })
    }

    /// Weights of the aircraft's drags in the ratio minimised.
    fn weights(&self, of: Minimised) -> Vec<f64> {
        let total: f64 = self.solo_drag.iter().sum();
        (0..self.solo_drag.len())
            .map(|a| match of {
                Minimised::Aircraft(w) if w == a => 1.0 / self.solo_drag[a],
                Minimised::Aircraft(_) => 0.0,
                Minimised::Formation => 1.0 / total,
            })
            .collect()
    }

    fn ratio(&self, st: &State, of: Minimised) -> f64 {
        st.drag.iter().zip(self.weights(of)).map(|(d, w)| d * w).sum()
    }

    /// The gradient of the ratio over the offsets of `movers` (indices
    /// into the trailers), and the derivatives of every aircraft's roll
    /// (aircraft × offsets of the movers; zero when no roll limit needs
    /// them), at `x`.
    fn gradient(&mut self, x: &[f64], movers: &[usize], of: Minimised) -> Result<(Vec<f64>, DMatrix<f64>), SolveError> {
        let aircraft: Vec<usize> = movers.iter().map(|&t| self.trailers[t]).collect();
        let weights = self.weights(of);
        let (step, targets, n) = (SENSITIVITY_STEP * self.span, self.targets.clone(), x.len());
        let adjoint = self.settings.max_roll.is_none();
        let h = self.here_at(x)?;
        if adjoint && h.trimmed.eval.frame.is_some() {
            // One weighted drag and no roll limit: the adjoint, one solve
            // for the objective whatever the number of movers. (With the
            // trim on a frame its iterations are cheap, so no `dδ/dx` is
            // kept to predict the next trim from.)
            let g = objective_gradient(&h.formation, &mut h.trimmed, &targets, &aircraft, &weights, step)?;
            h.trimmed.jacobian = g.trim_jacobian;
            return Ok((
                g.gradient,
                DMatrix::zeros(h.formation.aircraft_count(), 2 * movers.len()),
            ));
        }
        let s = sensitivities(&h.formation, &mut h.trimmed, &targets, &aircraft, step)?;
        let slope = h.slope.get_or_insert_with(|| DMatrix::zeros(s.delta.nrows(), n));
        for (k, &t) in movers.iter().enumerate() {
            for d in 0..2 {
                slope.set_column(at(t, d), &s.delta.column(at(k, d)));
            }
        }
        h.trimmed.jacobian = s.trim_jacobian;
        let grad = (0..s.drag.ncols())
            .map(|c| s.drag.column(c).iter().zip(&weights).map(|(d, w)| d * w).sum())
            .collect();
        Ok((grad, s.roll))
    }

    /// The ratio expected when every trailer's (Δy, Δz) errs by independent
    /// Gaussians of deviation `sigma` spans: the cubature
    /// `E f ≈ (1/2n) Σᵢ f(x ± σ√n eᵢ)` over the `n` coordinates, exact for
    /// polynomials of degree 3.
    fn expected_ratio(&mut self, x: &[f64], sigma: f64, of: Minimised) -> Result<f64, SolveError> {
        let points = self.cubature(x, sigma);
        let mut sum = 0.0;
        for p in &points {
            let st = self.state(p)?;
            sum += self.ratio(&st, of);
        }
        Ok(sum / points.len() as f64)
    }

    /// The points `x ± σ√n eᵢ` of [`Model::expected_ratio`]'s cubature.
    fn cubature(&self, x: &[f64], sigma: f64) -> Vec<Vec<f64>> {
        let n = x.len();
        let r = sigma * self.span * (n as f64).sqrt();
        (0..n)
            .flat_map(|i| {
                [-1.0, 1.0].map(|sign| {
                    let mut p = x.to_vec();
                    p[i] += sign * r;
                    p
                })
            })
            .collect()
    }

    /// The pairs of aircraft whose separation is constrained (none without
    /// a minimum separation), and the squared minimum.
    fn pairs(&self) -> (Vec<(usize, usize)>, f64) {
        let s2 = (self.settings.min_separation * self.span).powi(2);
        let n = if s2 > 0.0 { self.pivots.len() } else { 0 };
        ((0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j))).collect(), s2)
    }

    /// Constraints `g ≤ 0`: separation of every pair, the wings' clearance
    /// ([`Clearance`]), then the roll limits of `aircraft` (indices into the
    /// formation's aircraft, not into the trailers as `movers` elsewhere).
    fn constraints(&self, x: &[f64], st: &State, aircraft: &[usize]) -> Vec<f64> {
        let p = self.pivots_at(x);
        let (pairs, s2) = self.pairs();
        let mut g: Vec<f64> = pairs
            .iter()
            .map(|&(i, j)| 1.0 - (0..3).map(|d| (p[i][d] - p[j][d]).powi(2)).sum::<f64>() / s2)
            .collect();
        g.extend(self.clearance.rows(&self.shifts(x)).iter().map(|r| r.value));
        if let Some(m) = self.settings.max_roll {
            for &a in aircraft {
                g.push((st.roll[a] - m) / m);
                g.push((-st.roll[a] - m) / m);
            }
        }
        g
    }

    /// The row over the offsets of `movers` of a constraint on the pair of
    /// aircraft `[i, j]`, whose derivatives in `i`'s (y, z) are `first`:
    /// `j`'s are their negatives, every other aircraft's zero.
    fn pair_row(&self, movers: &[usize], [i, j]: [usize; 2], first: [f64; 2]) -> Vec<f64> {
        movers
            .iter()
            .flat_map(|&t| {
                let a = self.trailers[t];
                let side = f64::from(u8::from(a == i)) - f64::from(u8::from(a == j));
                first.map(|g| side * g)
            })
            .collect()
    }

    /// The Jacobian of [`Model::constraints`] over the offsets of `movers`
    /// (indices into the trailers), given the roll derivatives.
    fn constraint_jacobian(&self, x: &[f64], roll: &DMatrix<f64>, movers: &[usize]) -> DMatrix<f64> {
        let p = self.pivots_at(x);
        let (pairs, s2) = self.pairs();
        let mut jac: Vec<Vec<f64>> = pairs
            .iter()
            .map(|&(i, j)| self.pair_row(movers, [i, j], [1, 2].map(|d| -2.0 * (p[i][d] - p[j][d]) / s2)))
            .collect();
        jac.extend(
            (self.clearance.rows(&self.shifts(x)).iter()).map(|r| self.pair_row(movers, r.aircraft, r.gradient)),
        );
        if let Some(m) = self.settings.max_roll {
            for &t in movers {
                let a = self.trailers[t];
                let row: Vec<f64> = roll.row(a).iter().map(|r| r / m).collect();
                jac.push(row.clone());
                jac.push(row.iter().map(|r| -r).collect());
            }
        }
        DMatrix::from_fn(jac.len(), 2 * movers.len(), |i, j| jac[i][j])
    }
}

/// One optimisation: the trailers `movers` (indices into the trailers)
/// vary, the rest of `x` is held.
struct Sub<'a, 'b> {
    model: &'a mut Model<'b>,
    x: Vec<f64>,
    movers: Vec<usize>,
    of: Minimised,
}

impl Sub<'_, '_> {
    fn full(&self, v: &[f64]) -> Vec<f64> {
        let mut x = self.x.clone();
        for (k, &t) in self.movers.iter().enumerate() {
            x[at(t, 0)] = v[at(k, 0)];
            x[at(t, 1)] = v[at(k, 1)];
        }
        x
    }
}

impl Problem for Sub<'_, '_> {
    type Error = SolveError;
    fn dim(&self) -> usize {
        2 * self.movers.len()
    }
    fn evaluate(&mut self, v: &[f64]) -> Result<(f64, Vec<f64>), SolveError> {
        let x = self.full(v);
        let st = self.model.state(&x)?;
        let aircraft: Vec<usize> = self.movers.iter().map(|&t| self.model.trailers[t]).collect();
        let g = self.model.constraints(&x, &st, &aircraft);
        let f = match self.model.settings.robust_sigma {
            None => self.model.ratio(&st, self.of),
            Some(sigma) => self.model.expected_ratio(&x, sigma, self.of)?,
        };
        Ok((f, g))
    }
    fn derivatives(&mut self, v: &[f64]) -> Result<Derivatives, SolveError> {
        let x = self.full(v);
        let (nominal, roll) = self.model.gradient(&x, &self.movers, self.of)?;
        let grad = match self.model.settings.robust_sigma {
            None => nominal,
            // The cubature's gradient: the mean of its points' gradients.
            Some(sigma) => {
                let points = self.model.cubature(&x, sigma);
                let mut sum = vec![0.0; v.len()];
                for p in &points {
                    let (g, _) = self.model.gradient(p, &self.movers, self.of)?;
                    sum.iter_mut().zip(g).for_each(|(s, g)| *s += g);
                }
                sum.iter().map(|s| s / points.len() as f64).collect()
            }
        };
        Ok((grad, self.model.constraint_jacobian(&x, &roll, &self.movers)))
    }
}

/// Every aircraft's trimmed drag ratio where it is now, in the optimiser's
/// model (its core and trim), without optimising: what the advice reports
/// as [`Advice::now`], for a cycle that publishes ratios while the
/// optimiser runs elsewhere ([`Placed::solution`]; the same state starts
/// that optimiser's [`advise_placed`]). The trim starts from `warm` (the
/// previous call's, or an advice's) when it fits, and the returned state
/// starts the next call; it carries `warm`'s optimiser state on.
pub fn ratios_from(
    scene: &Scene,
    settings: &ValidSettings,
    warm: Option<&WarmStart>,
) -> Result<(Placed, WarmStart), AdviceError> {
    let p = Placed::new(scene, settings, warm)?;
    let warm = p.fitting(warm);
    let next = WarmStart {
        aircraft: p.base.aircraft_ids.clone(),
        unknowns: p.unknowns,
        offsets: p.x0.clone(),
        delta: p.now_trim.delta.clone(),
        gamma: p.now_trim.eval.gamma.clone(),
        jacobian: p.now_trim.jacobian.clone(),
        slope: None,
        hessians: warm.map(|w| w.hessians.clone()).unwrap_or_default(),
        owed: warm.map(|w| w.owed.clone()).unwrap_or_default(),
        placed: warm.map(|w| w.placed.clone()).unwrap_or_default(),
    };
    Ok((p, next))
}

/// Advice for a scene: its surfaces where they are now, optimised as
/// `settings` allow.
pub fn advise(scene: &Scene, settings: &ValidSettings) -> Result<Advice, AdviceError> {
    advise_from(scene, settings, None).map(|(advice, _)| advice)
}

/// As [`advise`], starting from the previous cycle's [`WarmStart`] (its trim
/// and the optimiser's curvature), and returning this cycle's. Without
/// one, the same as [`advise`]; with one, the same advice to the
/// optimiser's tolerance, in fewer trimmed solves. The same scene,
/// settings and warm start give the same answer to the bit.
pub fn advise_from(
    scene: &Scene,
    settings: &ValidSettings,
    warm: Option<&WarmStart>,
) -> Result<(Advice, WarmStart), AdviceError> {
    optimise(Placed::new(scene, settings, warm)?, settings, warm)
}

/// As [`advise_from`], from the formation already placed and trimmed where
/// its aircraft are (a cycle's [`ratios_from`]) instead of its scene: the
/// same advice to the trim's tolerance, without placing the formation
/// again. The state is copied (its frame shared); placed in another model
/// (another core or trim rotation than `settings`'), it is placed again.
pub fn advise_placed(
    placed: &Placed,
    settings: &ValidSettings,
    warm: Option<&WarmStart>,
) -> Result<(Advice, WarmStart), AdviceError> {
    optimise(placed.for_settings(settings, warm)?, settings, warm)
}

/// The optimisation of [`advise_from`] from the formation `placed`, with
/// `warm` when it fits it.
fn optimise(
    placed: Placed,
    settings: &ValidSettings,
    warm: Option<&WarmStart>,
) -> Result<(Advice, WarmStart), AdviceError> {
    let warm = placed.fitting(warm);
    let Placed {
        cored,
        base,
        targets,
        trailers,
        pivots,
        x0,
        unknowns,
        now_trim,
        now,
    } = placed;
    let span = base.span(base.aircraft_main[base.leader]);
    let solo_drag: Vec<f64> = now
        .aircraft
        .iter()
        .enumerate()
        .map(|(a, r)| r.cd_solo.unwrap_or(f64::NAN) * base.area(base.aircraft_main[a]) / 2.0)
        .collect();
    if solo_drag.iter().any(|d| !d.is_finite() || *d <= 0.0) {
        return Err(AdviceError::Invalid(InvalidValue::new(
            "surfaces",
            "every aircraft must carry lift for a drag ratio to be minimised",
        )));
    }
    let here = Here {
        x: x0.clone(),
        formation: base.shared_copy(),
        trimmed: now_trim,
        slope: warm.and_then(|w| w.slope.clone()),
    };
    let (lower, upper) = bounds(&x0, settings, span);
    let clearance = Clearance::new(&base, span, &reach(&base, &trailers, &x0, (&lower, &upper)));
    let mut model = Model {
        base,
        targets,
        trailers: trailers.clone(),
        x0: x0.clone(),
        pivots,
        solo_drag,
        span,
        clearance,
        settings,
        here: Some(here),
        solves: 0,
    };
    let sqp = SqpSettings {
        max_iterations: settings.max_iterations,
        step_tolerance: settings.tolerance * span,
        ..SqpSettings::default()
    };
    let hessian = |k: usize| warm.and_then(|w| w.hessians.get(k));
    let owed = |k: usize| warm.and_then(|w| w.owed.get(k).cloned().flatten());
    // Warm, the optimiser goes on from the previous recommendation (within
    // this cycle's bounds), so that a few iterations per cycle track the
    // optimum as the formation moves (a real-time iteration scheme).
    // Cold, it starts in the wakes when the trailers are not already there
    // and that start lies within the bounds (a start clipped by the trust
    // region says little of where in it the optimum is), is feasible, and
    // is better than where the trailers are:
    // the optimiser's first iterations then refine a place near the
    // optimum instead of crawling towards it. Held offsets stay held.
    let clip = |v: &[f64]| -> Vec<f64> { (0..x0.len()).map(|i| v[i].clamp(lower[i], upper[i])).collect() };
    let mut x = match warm {
        Some(w) => clip(&w.offsets),
        None => {
            let start: Vec<f64> = (wake_start(&model, WAKE_OVERLAP).into_iter().enumerate())
                .map(|(i, v)| if lower[i] == upper[i] { lower[i] } else { v })
                .collect();
            let inside = (0..x0.len()).all(|i| (lower[i]..=upper[i]).contains(&start[i]));
            let start = clip(&start);
            let here = model.state(&x0)?;
            let now_state = model.here.take();
            let aircraft: Vec<usize> = model.trailers.clone();
            // Already in the wakes, the trailers are as good a start.
            let near = (0..x0.len()).all(|i| (start[i] - x0[i]).abs() <= WAKE_NEAR * span);
            let better = inside
                && !near
                && model.state(&start).is_ok_and(|there| {
                    let feasible = model.constraints(&start, &there, &aircraft).iter().all(|g| *g <= 0.0);
                    feasible && model.ratio(&there, Minimised::Formation) < model.ratio(&here, Minimised::Formation)
                });
            if better {
                start
            } else {
                // The state where the trailers are serves the optimiser's
                // first iteration again.
                model.here = now_state;
                x0.clone()
            }
        }
    };
    let unmoved = warm.is_some_and(|w| w.placed == model.positions_at(&x));
    let owed = |k: usize| owed(k).filter(|_| unmoved);
    let mut statuses = vec![SqpStatus::Converged; trailers.len()];
    let mut hessians = Vec::new();
    let mut owes = Vec::new();
    let all: Vec<usize> = (0..trailers.len()).collect();
    match settings.objective {
        Objective::Formation => {
            let start = (hessian(0), owed(0));
            let r = run(
                &mut model,
                &x,
                (&all, Minimised::Formation),
                (&lower, &upper),
                start,
                &sqp,
            )?;
            statuses.iter_mut().for_each(|s| *s = r.status);
            x = r.x_full;
            hessians.push(r.hessian);
            owes.push(r.owed);
        }
        Objective::Own => {
            hessians = (0..trailers.len())
                .map(|k| hessian(k).cloned().unwrap_or_else(|| DMatrix::zeros(0, 0)))
                .collect();
            // Each turn changes the others' problems: no update is owed
            // from one turn to the next (see `sqp`).
            for _round in 0..settings.max_iterations {
                let before = x.clone();
                for k in 0..trailers.len() {
                    let own = (&[k][..], Minimised::Aircraft(trailers[k]));
                    let start = (Some(&hessians[k]), None);
                    let r = run(&mut model, &x, own, (&lower, &upper), start, &sqp)?;
                    statuses[k] = r.status;
                    x = r.x_full;
                    hessians[k] = r.hessian;
                }
                let moved = x.iter().zip(&before).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                if moved <= sqp.step_tolerance {
                    break;
                }
            }
        }
    }
    let slope = model.here.as_ref().filter(|h| h.x == x).and_then(|h| h.slope.clone());
    let (rec, rec_trim) = recommendation(&cored, &mut model, &x, (&now, &x0))?;
    let advice = report(&model, &x, (&x0, &lower, &upper), (&now, &rec), &statuses, &sqp);
    let placed = model.positions_at(&x);
    let warm_out = WarmStart {
        aircraft: model.base.aircraft_ids.clone(),
        unknowns,
        offsets: x,
        delta: rec_trim.delta,
        gamma: rec_trim.eval.gamma,
        jacobian: rec_trim.jacobian,
        slope,
        hessians,
        owed: owes,
        placed,
    };
    Ok((advice, warm_out))
}

/// The tip overlap of a cold start in the sheet wakes, spans of the wing
/// ahead: the middle of the optima of the cored model (0.066–0.099 span
/// over the advice bench's V and Table 1 with Δy free). The `chord` and
/// `freestream` legs do not roll up, so the π/4 spacing of a rolled-up pair
/// does not apply to them; a `rollup` wake's start uses it.
const WAKE_OVERLAP: f64 = 0.08;

/// How close to the wake start (spans, every offset) the trailers may be
/// for it to be passed over: there they are already in the wakes.
const WAKE_NEAR: f64 = 0.05;

/// A start in the wakes: each trailer, taken from the front, placed with
/// its wing tip `overlap` spans inboard of the tip of the aircraft ahead of
/// it that is nearest in span, on its side, at the height of that
/// aircraft's wake where the trailer is (its trailing edge's for the
/// freestream wake; the chord line's, at the trailer, for the chord wake).
/// In a rolled-up wake the trailer's own vortex on that side (at `π/4` of
/// its semispan) is put on the vortex of the one ahead.
fn wake_start(model: &Model, overlap: f64) -> Vec<f64> {
    let f = &model.base;
    let lead = model.pivots[f.leader];
    let mut placed: Vec<(usize, [f64; 3])> = vec![(f.leader, lead)];
    let mut order: Vec<usize> = (0..model.trailers.len()).collect();
    order.sort_by(|&a, &b| model.pivots[model.trailers[a]][0].total_cmp(&model.pivots[model.trailers[b]][0]));
    let mut x = model.x0.clone();
    for k in order {
        let a = model.trailers[k];
        let p = model.pivots[a];
        let ahead = placed
            .iter()
            .filter(|(_, q)| q[0] < p[0] - f.specs[f.aircraft_main[a]].root_chord)
            .min_by(|(_, q), (_, r)| (p[1] - q[1]).abs().total_cmp(&(p[1] - r[1]).abs()));
        let Some(&(j, q)) = ahead else { continue };
        let (bj, bk) = (f.span(f.aircraft_main[j]), f.span(f.aircraft_main[a]));
        let side = if p[1] >= q[1] { 1.0 } else { -1.0 };
        let y = q[1] + side * (0.5 * (bj + bk) - overlap * bj);
        let spec = &f.specs[f.aircraft_main[j]];
        let alpha = spec.alpha_deg.to_radians();
        let te = q[2] - 0.75 * spec.root_chord * alpha.sin();
        let (y, z) = match f.wake {
            Wake::Freestream => (y, te),
            Wake::Chord => (y, q[2] - (p[0] - q[0]) * alpha.tan()),
            // The trailer's own vortex on the one ahead, where that is.
            Wake::Rollup => match f.rolled_vortices(f.aircraft_main[j], p[0]) {
                Ok(Some(v)) => {
                    let (near, own) = (v[usize::from(side > 0.0)], FRAC_PI_4 * 0.5 * bk);
                    (near[1] + side * own, near[2])
                }
                _ => (y, te),
            },
        };
        x[at(k, 0)] = y - lead[1];
        x[at(k, 1)] = z - lead[2];
        placed.push((a, [p[0], y, z]));
    }
    x
}

/// The bounds of the offsets `x0` (`[Δy₀, Δz₀, Δy₁, …]`): each range
/// intersected with the trust region around where the trailer is. A
/// trailer further than one trust radius outside its range is bounded to
/// the one move of a trust radius towards it, so that it is advised back
/// (and the others are advised as usual).
fn bounds(x0: &[f64], settings: &ValidSettings, span: f64) -> (Vec<f64>, Vec<f64>) {
    let reach = settings.trust_radius * span;
    (0..x0.len())
        .map(|i| {
            let here = x0[i];
            let range = if i % 2 == 0 {
                settings.dy_range
            } else {
                settings.dz_range
            };
            let (lo, hi) = (range[0] * span, range[1] * span);
            if i % 2 == 0 && settings.hold_dy {
                (here, here)
            } else if here + reach < lo {
                (here + reach, here + reach)
            } else if here - reach > hi {
                (here - reach, here - reach)
            } else {
                (lo.max(here - reach), hi.min(here + reach))
            }
        })
        .unzip()
}

/// How far each aircraft may move from where it is, in y and in z, within
/// the bounds `[lower, upper]` of the offsets `x0` (0 for the leader).
fn reach(base: &Formation, trailers: &[usize], x0: &[f64], (lower, upper): (&[f64], &[f64])) -> Vec<[f64; 2]> {
    let mut reach = vec![[0.0; 2]; base.aircraft_count()];
    for (k, &a) in trailers.iter().enumerate() {
        reach[a] = [0, 1].map(|d| (upper[at(k, d)] - x0[at(k, d)]).max(x0[at(k, d)] - lower[at(k, d)]));
    }
    reach
}

/// The solution at the recommendation `x`, trimmed to [`TRIM_TOLERANCE`]
/// from the optimiser's last state, and its trim; the solution and trim now
/// when the recommendation is to stay (the model's first state, trimmed to
/// that tolerance).
fn recommendation(
    cored: &Scene,
    model: &mut Model,
    x: &[f64],
    (now, x0): (&Solution, &[f64]),
) -> Result<(Solution, Trimmed), SolveError> {
    if x == x0
        && let Some(h) = model.here.take_if(|h| h.x == x0)
    {
        return Ok((now.clone(), h.trimmed));
    }
    let positions = model.positions_at(x);
    // The optimiser's last state is usually at `x`: its placement (and
    // frame) serves again.
    let at = match &model.here {
        Some(h) if h.x == x => h.formation.with_positions(&positions),
        _ => model.base.with_positions(&positions),
    };
    let t = trim_near(
        &at,
        &model.targets,
        x,
        model.here.as_ref().map(Here::near),
        TRIM_TOLERANCE,
    )?;
    let mut scene = cored.clone();
    scene
        .surfaces
        .iter_mut()
        .zip(positions)
        .for_each(|(spec, p)| spec.position = p);
    // Only its ratios are read (`report`): no far-field checks.
    Ok((solution(&scene, &at, &t, FarField::Skipped)?, t))
}

/// The advice of every trailer at the recommendation `x`.
fn report(
    model: &Model,
    x: &[f64],
    (x0, lower, upper): (&[f64], &[f64], &[f64]),
    (now, rec): (&Solution, &Solution),
    statuses: &[SqpStatus],
    sqp: &SqpSettings,
) -> Advice {
    let settings = model.settings;
    let span = model.span;
    let leader = model.base.leader;
    let ids = &model.base.aircraft_ids;
    let out = model
        .trailers
        .iter()
        .enumerate()
        .map(|(k, &a)| {
            let [dy, dz] = pair(x, k);
            let bounds = [0, 1].map(|d| (lower[at(k, d)], upper[at(k, d)], d));
            let tol = 10.0 * sqp.step_tolerance;
            // Held variables (lower = upper) are not limits the optimum met.
            let pinned = bounds.iter().filter(|(lo, hi, d)| {
                let v = x[at(k, *d)];
                lo < hi && ((v - lo).abs() < tol || (v - hi).abs() < tol)
            });
            let on_range = pinned.clone().any(|(lo, hi, d)| {
                let r = if *d == 0 { settings.dy_range } else { settings.dz_range };
                let v = x[at(k, *d)];
                ((v - lo).abs() < tol && (lo - r[0] * span).abs() < 1e-12)
                    || ((v - hi).abs() < tol && (hi - r[1] * span).abs() < 1e-12)
            });
            // Bounds that meet but for a held Δy: the one move of a trust
            // radius back towards a range the trailer is far outside.
            let outside = bounds
                .iter()
                .any(|(lo, hi, d)| lo == hi && !(*d == 0 && settings.hold_dy));
            let status = match statuses[k] {
                SqpStatus::Infeasible => AdviceStatus::Infeasible,
                SqpStatus::MaxIterations => AdviceStatus::NotConverged,
                SqpStatus::Stalled => AdviceStatus::Stalled,
                SqpStatus::NumericalFailure => AdviceStatus::NumericalFailure,
                // Outside its range, a trailer is advised back towards it
                // by at most the trust radius.
                _ if outside => AdviceStatus::TrustRegion,
                SqpStatus::Converged if on_range => AdviceStatus::AtBound,
                SqpStatus::Converged if pinned.count() > 0 => AdviceStatus::TrustRegion,
                SqpStatus::Converged => AdviceStatus::Converged,
            };
            TrailerAdvice {
                id: ids[a].clone(),
                offset: [model.pivots[a][0] - model.pivots[leader][0], x0[at(k, 0)], x0[at(k, 1)]],
                cd_ratio: now.aircraft[a].cd_ratio.unwrap_or(f64::NAN),
                cl_roll: now.aircraft[a].cl_roll,
                recommended: [dy, dz],
                correction: [dy - x0[at(k, 0)], dz - x0[at(k, 1)]],
                cd_ratio_recommended: rec.aircraft[a].cd_ratio.unwrap_or(f64::NAN),
                cl_roll_recommended: rec.aircraft[a].cl_roll,
                total_drag_ratio: now.aircraft[a].total_drag_ratio,
                total_drag_ratio_recommended: rec.aircraft[a].total_drag_ratio,
                aileron_deg_recommended: rec.aircraft[a].aileron_deg,
                status,
            }
        })
        .collect();
    Advice {
        leader: ids[leader].clone(),
        objective: settings.objective,
        trailers: out,
        total_cd_ratio: now.total_cd_ratio.unwrap_or(f64::NAN),
        total_cd_ratio_recommended: rec.total_cd_ratio.unwrap_or(f64::NAN),
        total_drag_ratio: now.total_drag_ratio,
        total_drag_ratio_recommended: rec.total_drag_ratio,
        evaluations: model.solves,
        now: now.clone(),
    }
}

/// An SQP result with the full offset vector.
struct Run {
    x_full: Vec<f64>,
    status: SqpStatus,
    hessian: DMatrix<f64>,
    owed: Option<Secant>,
}

/// One optimisation of the offsets of `movers` (indices into the
/// trailers) for the ratio of `of`, the
/// other offsets held at `x`, from the quasi-Newton matrix and the update
/// it owes of the previous run (`start`).
fn run(
    model: &mut Model,
    x: &[f64],
    (movers, of): (&[usize], Minimised),
    (lower, upper): (&[f64], &[f64]),
    (hessian, owed): (Option<&DMatrix<f64>>, Option<Secant>),
    s: &SqpSettings,
) -> Result<Run, SolveError> {
    let pick = |v: &[f64]| movers.iter().flat_map(|&t| pair(v, t)).collect::<Vec<f64>>();
    let mut sub = Sub {
        model,
        x: x.to_vec(),
        movers: movers.to_vec(),
        of,
    };
    let bounds = (&pick(lower)[..], &pick(upper)[..]);
    let r: SqpResult = minimize_owed(&mut sub, &pick(x), bounds, (hessian, owed.as_ref()), s)?;
    Ok(Run {
        x_full: sub.full(&r.x),
        status: r.status,
        hessian: r.hessian,
        owed: r.owed,
    })
}
