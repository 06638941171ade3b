//! Sequential quadratic programming with the problem's derivatives, each
//! quadratic subproblem solved by clarabel.
//!
//! Minimises `f(x)` subject to `g(x) ≤ 0` and `lower ≤ x ≤ upper`. Each
//! iteration linearises the constraints, solves
//! `min ½ pᵀBp + ∇fᵀp  s.t.  g + J p ≤ 0,  lower ≤ x + p ≤ upper`,
//! searches along `p` on the ℓ₁ merit function `f + μ Σ max(0, gᵢ)`, and
//! updates `B` by Powell's damped BFGS formula on the Lagrangian. `B`
//! starts from a given matrix (a previous run's, for a warm start) or from
//! the identity scaled at the first update by `yᵀy/sᵀy` (Shanno and Phua),
//! so that the first steps are not at the scale of the gradient alone.
//!
//! A run that ends on its iteration limit right after a step does not take
//! the derivatives there just to update `B`: it returns the update it owes
//! ([`Secant`]), and the next run, which takes the derivatives at its start
//! anyway, may make it with them. An optimisation spread over cycles of a
//! few iterations each (the node's inline optimiser, 2 a cycle) saves a
//! gradient per cycle that way, its largest cost after the placements. The
//! caller passes the update on only where the problem has not changed in
//! between (the advice: the formation has not moved): across a change the
//! difference of the gradients is the change's as much as the step's, and
//! near an optimum, where the steps are short, it ruins `B` (on a drifting
//! 5 × 40 replay the optimiser then never settled; without the update it
//! settles where it did with it made at the old point).

use clarabel::algebra::{BlockConcatenate, CscMatrix, MatrixMathMut};
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use nalgebra::DMatrix;

/// Powell's damping: the BFGS update is damped when `sᵀy` falls below
/// this fraction of `sᵀBs`, to keep `B` positive definite (Nocedal and
/// Wright, Procedure 18.2).
const DAMPING_THRESHOLD: f64 = 0.2;

/// `1 − DAMPING_THRESHOLD`, written out (the difference is not 0.8 to the
/// last bit): a damped update then has `sᵀr = DAMPING_THRESHOLD · sᵀBs`.
const DAMPED: f64 = 0.8;

/// Below this `sᵀBs` (or damped `sᵀr`) the BFGS update is skipped: a step
/// of nothing says nothing of the curvature.
const CURVATURE_FLOOR: f64 = 1e-300;

/// The merit's penalty `μ` is at least this many times the largest
/// multiplier, so that the ℓ₁ merit is exact with a margin.
const PENALTY_MARGIN: f64 = 1.5;

/// Armijo's sufficient-decrease fraction of the merit's predicted slope.
const ARMIJO: f64 = 1e-4;

/// Each backtracking step halves `α`, at most this many times (to 2⁻¹¹).
const BACKTRACKS: usize = 12;

/// A predicted decrease of the merit below this multiple of `1 + |f|` is
/// round-off: a line search that then finds none has converged.
const ROUND_OFF_SLOPE: f64 = 1e-9;

/// A problem of `dim` variables, with inequality constraints `g(x) ≤ 0`.
pub trait Problem {
    /// What a failed evaluation returns.
    type Error;
    /// The number of variables.
    fn dim(&self) -> usize;
    /// `f(x)` and `g(x)` (`g ≤ 0` is feasible).
    fn evaluate(&mut self, x: &[f64]) -> Result<(f64, Vec<f64>), Self::Error>;
    /// `∇f(x)` and the Jacobian of `g` (row `i` = `∇gᵢ`), at a point that
    /// was evaluated last.
    fn derivatives(&mut self, x: &[f64]) -> Result<Derivatives, Self::Error>;
}

/// How an optimisation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SqpStatus {
    /// The step and the constraint violation fell below the tolerances.
    Converged,
    /// The iteration limit was reached first.
    MaxIterations,
    /// The linearised constraints have no solution within the bounds.
    Infeasible,
    /// No step along the search direction decreased the merit function
    /// while the predicted decrease was still above round-off: progress
    /// stalled.
    Stalled,
    /// The quadratic subproblem could not be solved (a numerical failure
    /// of the QP solver, not an infeasible one), or the problem gave a
    /// derivative that is not finite.
    NumericalFailure,
}

/// How a quadratic subproblem ended, when it gave no step.
enum QpFailure {
    Infeasible,
    Numerical,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SqpSettings {
    pub max_iterations: usize,
    /// Converged when every component of the step is below this.
    pub step_tolerance: f64,
    /// Largest constraint violation accepted at convergence.
    pub feasibility_tolerance: f64,
}

impl Default for SqpSettings {
    fn default() -> Self {
        SqpSettings {
            max_iterations: 50,
            step_tolerance: 1e-6,
            feasibility_tolerance: 1e-8,
        }
    }
}

/// The quasi-Newton update a run owes for its last step, made by the next
/// run from its own start: the point the step left, the Lagrangian's
/// gradient there and the multipliers it was taken with.
#[derive(Clone, Debug, PartialEq)]
pub struct Secant {
    x: Vec<f64>,
    lagrangian: Vec<f64>,
    lambda: Vec<f64>,
}

/// The result of [`minimize_owed`].
#[derive(Clone, Debug, PartialEq)]
pub struct SqpResult {
    pub x: Vec<f64>,
    pub f: f64,
    pub g: Vec<f64>,
    pub iterations: usize,
    /// Calls of [`Problem::evaluate`].
    pub evaluations: usize,
    pub status: SqpStatus,
    /// The quasi-Newton matrix at the end, to start a nearby run from.
    pub hessian: DMatrix<f64>,
    /// The update of `hessian` still owed for the last step, when the run
    /// stopped on its iteration limit right after it.
    pub owed: Option<Secant>,
}

/// `∇f` and the Jacobian of `g`, one row per constraint (a matrix of no
/// rows without constraints).
pub type Derivatives = (Vec<f64>, DMatrix<f64>);

struct Counted<'a, P: Problem> {
    p: &'a mut P,
    count: usize,
}

impl<P: Problem> Counted<'_, P> {
    fn eval(&mut self, x: &[f64]) -> Result<(f64, Vec<f64>), P::Error> {
        self.count += 1;
        self.p.evaluate(x)
    }
}

/// Solves the QP subproblem: the step and the constraints' multipliers.
fn qp_step(
    b: &DMatrix<f64>,
    grad: &[f64],
    g: &[f64],
    jac: &DMatrix<f64>,
    lo: &[f64],
    hi: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), QpFailure> {
    let (n, m) = (grad.len(), g.len());
    // P: the upper triangle of B.
    let p = csc(b).to_triu();
    // A p ≤ c: the constraints' rows, then p ≤ hi, then −p ≤ −lo.
    let mut minus = CscMatrix::identity(n);
    minus.negate();
    let bounds = CscMatrix::vcat(&CscMatrix::identity(n), &minus);
    let a = match m {
        0 => bounds,
        _ => bounds.and_then(|b| CscMatrix::vcat(&csc(jac), &b)),
    }
    .map_err(|_| QpFailure::Numerical)?;
    let mut c: Vec<f64> = g.iter().map(|v| -v).collect();
    c.extend(hi.iter().copied());
    c.extend(lo.iter().map(|v| -v));
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let cones = [NonnegativeConeT(m + 2 * n)];
    let mut solver = DefaultSolver::new(&p, grad, &a, &c, &cones, settings).map_err(|_| QpFailure::Numerical)?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Ok((solver.solution.x.clone(), solver.solution.z[..m].to_vec()))
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Err(QpFailure::Infeasible),
        _ => Err(QpFailure::Numerical),
    }
}

/// `m` as clarabel's compressed sparse columns, its zeros left out
/// (clarabel reads it row by row: the rows of `m` are the columns of its
/// transpose, contiguous).
fn csc(m: &DMatrix<f64>) -> CscMatrix {
    CscMatrix::from(m.transpose().as_slice().chunks(m.ncols().max(1)))
}

/// `v` within `[lo, hi]`; `hi` when the bounds cross (they never should:
/// the caller's bounds are checked, but a panic must not be the answer).
fn clip(v: f64, lo: f64, hi: f64) -> f64 {
    v.max(lo).min(hi)
}

fn violation(g: &[f64]) -> f64 {
    g.iter().map(|v| v.max(0.0)).sum()
}

/// [`minimize_owed`] owing no update.
#[cfg(test)]
pub fn minimize<P: Problem>(
    p: &mut P,
    x0: &[f64],
    bounds: (&[f64], &[f64]),
    hessian: Option<&DMatrix<f64>>,
    s: &SqpSettings,
) -> Result<SqpResult, P::Error> {
    minimize_owed(p, x0, bounds, (hessian, None), s)
}

/// Minimises `p` from `x0` within `[lower, upper]`, the quasi-Newton matrix
/// starting from `hessian` when one of the right size is given, updated
/// first by the update `owed` by the run it came from (if it fits).
/// Errors of the problem's evaluation at the start are returned; during a
/// line search a failed evaluation counts as a rejected step.
pub fn minimize_owed<P: Problem>(
    p: &mut P,
    x0: &[f64],
    (lower, upper): (&[f64], &[f64]),
    (hessian, owed): (Option<&DMatrix<f64>>, Option<&Secant>),
    s: &SqpSettings,
) -> Result<SqpResult, P::Error> {
    let n = p.dim();
    let mut c = Counted { p, count: 0 };
    let x: Vec<f64> = (0..n).map(|i| clip(x0[i], lower[i], upper[i])).collect();
    let (f, g) = c.eval(&x)?;
    let start = hessian.filter(|h| h.shape() == (n, n));
    let b = start.cloned().unwrap_or_else(|| DMatrix::identity(n, n));
    // An update owed by a run of another size, or without its matrix, is
    // dropped.
    let owed = owed.filter(|o| start.is_some() && o.x.len() == n);
    let mut it = Iterate { x, f, g, b, owed: None };
    let (status, iterations) = iterate(&mut c, &mut it, (lower, upper), (start.is_some(), owed), s)?;
    Ok(SqpResult {
        x: it.x,
        f: it.f,
        g: it.g,
        iterations,
        evaluations: c.count,
        status,
        hessian: it.b,
        owed: it.owed,
    })
}

/// Where the iteration stands: the point, its objective and constraints,
/// the quasi-Newton matrix and the update it owes.
struct Iterate {
    x: Vec<f64>,
    f: f64,
    g: Vec<f64>,
    b: DMatrix<f64>,
    owed: Option<Secant>,
}

/// `∇f + Jᵀλ`: the Lagrangian's gradient.
fn lagrangian(grad: &[f64], jac: &DMatrix<f64>, lambda: &[f64]) -> Vec<f64> {
    (0..grad.len())
        .map(|i| grad[i] + (jac.column(i).iter().zip(lambda)).map(|(j, l)| l * j).sum::<f64>())
        .collect()
}

/// Powell's damped BFGS update of `b` for the step `sv` and the change
/// `yv` of the Lagrangian's gradient; the first one scales `b` by
/// `yᵀy/sᵀy` unless it is `scaled` already.
fn damped_bfgs(b: &mut DMatrix<f64>, sv: &[f64], yv: &[f64], scaled: &mut bool) {
    let n = sv.len();
    let sy: f64 = sv.iter().zip(yv).map(|(a, b)| a * b).sum();
    if !*scaled && sy > 0.0 {
        let yy: f64 = yv.iter().map(|v| v * v).sum();
        b.iter_mut().for_each(|v| *v *= yy / sy);
        *scaled = true;
    }
    let bs: Vec<f64> = (0..n).map(|i| (0..n).map(|j| b[(i, j)] * sv[j]).sum()).collect();
    let sbs: f64 = sv.iter().zip(&bs).map(|(a, b)| a * b).sum();
    if sbs > CURVATURE_FLOOR {
        let theta = if sy >= DAMPING_THRESHOLD * sbs {
            1.0
        } else {
            DAMPED * sbs / (sbs - sy)
        };
        let r: Vec<f64> = (0..n).map(|i| theta * yv[i] + (1.0 - theta) * bs[i]).collect();
        let sr: f64 = sv.iter().zip(&r).map(|(a, b)| a * b).sum();
        if sr > CURVATURE_FLOOR {
            for i in 0..n {
                for j in 0..n {
                    b[(i, j)] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
                }
            }
        }
    }
}

/// The SQP iterations from `it`, which they leave at the best point; how
/// they ended, and after how many. `scaled`: `B` needs no first scaling
/// (it was given); `owed`: the update the run it came from owes, made with
/// the derivatives at the start.
fn iterate<P: Problem>(
    c: &mut Counted<'_, P>,
    it: &mut Iterate,
    (lower, upper): (&[f64], &[f64]),
    (mut scaled, owed): (bool, Option<&Secant>),
    s: &SqpSettings,
) -> Result<(SqpStatus, usize), P::Error> {
    let n = it.x.len();
    let Iterate { x, f, g, b, owed: owes } = it;
    if n == 0 || (0..n).all(|i| lower[i] >= upper[i]) {
        // Nothing can move: the start is the answer.
        let status = if violation(g) <= s.feasibility_tolerance {
            SqpStatus::Converged
        } else {
            SqpStatus::Infeasible
        };
        return Ok((status, 0));
    }
    let (mut grad, mut jac) = c.p.derivatives(x)?;
    if let Some(o) = owed.filter(|o| o.lambda.len() == jac.nrows()) {
        let sv: Vec<f64> = (0..n).map(|i| x[i] - o.x[i]).collect();
        let l1 = lagrangian(&grad, &jac, &o.lambda);
        let yv: Vec<f64> = (0..n).map(|i| l1[i] - o.lagrangian[i]).collect();
        damped_bfgs(b, &sv, &yv, &mut scaled);
    }
    let mut mu = 1.0;
    for iteration in 1..=s.max_iterations {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&grad) && finite(jac.as_slice()) && finite(g) && f.is_finite()) {
            // A derivative the model cannot give (a failed or singular
            // evaluation nearby): stop at the best point so far.
            return Ok((SqpStatus::NumericalFailure, iteration));
        }
        let lo: Vec<f64> = (0..n).map(|i| lower[i] - x[i]).collect();
        let hi: Vec<f64> = (0..n).map(|i| upper[i] - x[i]).collect();
        let (step, lambda) = match qp_step(b, &grad, g, &jac, &lo, &hi) {
            Ok(step) => step,
            Err(QpFailure::Infeasible) => return Ok((SqpStatus::Infeasible, iteration)),
            Err(QpFailure::Numerical) => return Ok((SqpStatus::NumericalFailure, iteration)),
        };
        let small = step.iter().all(|v| v.abs() < s.step_tolerance);
        tracing::debug!(iteration, f = *f, evaluations = c.count, ?step, "sqp");
        if small && violation(g) <= s.feasibility_tolerance {
            return Ok((SqpStatus::Converged, iteration));
        }
        mu = f64::max(mu, PENALTY_MARGIN * lambda.iter().fold(0.0, |a: f64, l| a.max(l.abs())));
        let merit = *f + mu * violation(g);
        let slope: f64 = grad.iter().zip(&step).map(|(a, b)| a * b).sum::<f64>() - mu * violation(g);
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..BACKTRACKS {
            let xn: Vec<f64> = (0..n)
                .map(|i| clip(x[i] + alpha * step[i], lower[i], upper[i]))
                .collect();
            if let Ok((fn_, gn)) = c.eval(&xn)
                && fn_.is_finite()
                && fn_ + mu * violation(&gn) <= merit + ARMIJO * alpha * slope.min(0.0)
            {
                accepted = Some((xn, fn_, gn));
                break;
            }
            alpha *= 0.5;
        }
        let Some((xn, fn_, gn)) = accepted else {
            // No decrease to be had any more: the predicted one is at the
            // level of round-off.
            let exhausted = slope.abs() <= ROUND_OFF_SLOPE * (1.0 + f.abs()) && violation(g) <= s.feasibility_tolerance;
            let status = if small || exhausted {
                SqpStatus::Converged
            } else {
                SqpStatus::Stalled
            };
            return Ok((status, iteration));
        };
        let l0 = lagrangian(&grad, &jac, &lambda);
        if iteration == s.max_iterations {
            // The last step: the next run makes its update.
            *owes = Some(Secant {
                x: std::mem::replace(x, xn),
                lagrangian: l0,
                lambda,
            });
            (*f, *g) = (fn_, gn);
            break;
        }
        let (grad_n, jac_n) = c.p.derivatives(&xn)?;
        // Damped BFGS on the Lagrangian gradient.
        let l1 = lagrangian(&grad_n, &jac_n, &lambda);
        let sv: Vec<f64> = (0..n).map(|i| xn[i] - x[i]).collect();
        let yv: Vec<f64> = (0..n).map(|i| l1[i] - l0[i]).collect();
        damped_bfgs(b, &sv, &yv, &mut scaled);
        (*x, *f, *g, grad, jac) = (xn, fn_, gn, grad_n, jac_n);
    }
    Ok((SqpStatus::MaxIterations, s.max_iterations))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's function inside the disc x² + y² ≤ 2 has its minimum
    /// at (1, 1), on the boundary (Hock–Schittkowski style).
    struct Rosen;
    impl Problem for Rosen {
        type Error = ();
        fn dim(&self) -> usize {
            2
        }
        fn evaluate(&mut self, x: &[f64]) -> Result<(f64, Vec<f64>), ()> {
            let f = (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
            Ok((f, vec![x[0] * x[0] + x[1] * x[1] - 2.0]))
        }
        fn derivatives(&mut self, x: &[f64]) -> Result<Derivatives, ()> {
            let q = x[1] - x[0] * x[0];
            let grad = vec![-2.0 * (1.0 - x[0]) - 400.0 * x[0] * q, 200.0 * q];
            Ok((grad, DMatrix::from_row_slice(1, 2, &[2.0 * x[0], 2.0 * x[1]])))
        }
    }

    #[test]
    fn rosenbrock_in_a_disc() {
        let s = SqpSettings {
            max_iterations: 200,
            ..Default::default()
        };
        let r = minimize(&mut Rosen, &[-1.2, 1.0], (&[-3.0, -3.0], &[3.0, 3.0]), None, &s).unwrap();
        assert_eq!(r.status, SqpStatus::Converged, "{r:?}");
        assert!((r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] - 1.0).abs() < 1e-4, "{:?}", r.x);
    }

    /// A bound-constrained quadratic: the minimum is clipped by the box.
    struct Bowl;
    impl Problem for Bowl {
        type Error = ();
        fn dim(&self) -> usize {
            2
        }
        fn evaluate(&mut self, x: &[f64]) -> Result<(f64, Vec<f64>), ()> {
            Ok(((x[0] - 3.0).powi(2) + 2.0 * (x[1] + 1.0).powi(2), vec![]))
        }
        fn derivatives(&mut self, x: &[f64]) -> Result<Derivatives, ()> {
            Ok((vec![2.0 * (x[0] - 3.0), 4.0 * (x[1] + 1.0)], DMatrix::zeros(0, 2)))
        }
    }

    /// No free variable (all held): the start is returned, no QP is posed.
    #[test]
    fn nothing_to_move_returns_the_start() {
        let r = minimize(
            &mut Bowl,
            &[0.5, 0.2],
            (&[0.5, 0.2], &[0.5, 0.2]),
            None,
            &SqpSettings::default(),
        )
        .unwrap();
        assert_eq!(
            (r.status, r.x.clone(), r.iterations),
            (SqpStatus::Converged, vec![0.5, 0.2], 0)
        );
    }

    #[test]
    fn box_clips_the_optimum() {
        let bounds: (&[f64], &[f64]) = (&[-1.0, -0.5], &[1.0, 1.0]);
        let r = minimize(&mut Bowl, &[0.0, 0.0], bounds, None, &SqpSettings::default()).unwrap();
        assert_eq!(r.status, SqpStatus::Converged);
        assert!((r.x[0] - 1.0).abs() < 1e-7 && (r.x[1] + 0.5).abs() < 1e-7, "{:?}", r.x);
    }

    /// Started from the bowl's exact Hessian, the first step is Newton's:
    /// the minimum at once, and a second iteration that finds no step.
    #[test]
    fn a_warm_hessian_takes_the_newton_step() {
        let exact = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 4.0]);
        let bounds: (&[f64], &[f64]) = (&[-10.0, -10.0], &[10.0, 10.0]);
        let s = SqpSettings::default();
        let r = minimize(&mut Bowl, &[0.0, 0.0], bounds, Some(&exact), &s).unwrap();
        assert_eq!(
            (r.status, r.iterations, r.evaluations),
            (SqpStatus::Converged, 2, 2),
            "{r:?}"
        );
        assert!((r.x[0] - 3.0).abs() < 1e-7 && (r.x[1] + 1.0).abs() < 1e-7, "{:?}", r.x);
        let cold = minimize(&mut Bowl, &[0.0, 0.0], bounds, None, &s).unwrap();
        assert!(cold.iterations > r.iterations, "{cold:?}");
    }

    /// Bounds that cross (a caller's mistake) give an answer at the upper
    /// bound, not a panic.
    #[test]
    fn crossed_bounds_do_not_panic() {
        let r = minimize(
            &mut Bowl,
            &[0.0, 0.0],
            (&[1.0, -1.0], &[0.5, -2.0]),
            None,
            &SqpSettings::default(),
        )
        .unwrap();
        assert_eq!(r.x, vec![0.5, -2.0]);
    }
}
