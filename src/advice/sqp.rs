//! Sequential quadratic programming with finite-difference derivatives,
//! each quadratic subproblem solved by clarabel.
//!
//! Minimises `f(x)` subject to `g(x) ≤ 0` and `lower ≤ x ≤ upper`. Each
//! iteration linearises the constraints, solves
//! `min ½ pᵀBp + ∇fᵀp  s.t.  g + J p ≤ 0,  lower ≤ x + p ≤ upper`,
//! searches along `p` on the ℓ₁ merit function `f + μ Σ max(0, gᵢ)`, and
//! updates `B` by Powell's damped BFGS formula on the Lagrangian. Gradients
//! are central differences, or one-sided ones with
//! [`SqpSettings::forward_differences`] (inward at a bound either way).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};

/// A problem: `dim` variables, `constraints` inequality constraints.
pub trait Problem {
    type Error;
    fn dim(&self) -> usize;
    fn constraints(&self) -> usize;
    /// `f(x)` and `g(x)` (`g ≤ 0` is feasible).
    fn evaluate(&mut self, x: &[f64]) -> Result<(f64, Vec<f64>), Self::Error>;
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
    /// No step along the search direction decreased the merit function.
    LineSearchFailed,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SqpSettings {
    pub max_iterations: usize,
    /// Converged when every component of the step is below this.
    pub step_tolerance: f64,
    /// Largest constraint violation accepted at convergence.
    pub feasibility_tolerance: f64,
    /// Finite-difference step.
    pub fd_step: f64,
    /// One-sided differences (n evaluations a gradient instead of 2n).
    pub forward_differences: bool,
}

impl Default for SqpSettings {
    fn default() -> Self {
        SqpSettings {
            max_iterations: 50,
            step_tolerance: 1e-6,
            feasibility_tolerance: 1e-8,
            fd_step: 1e-5,
            forward_differences: false,
        }
    }
}

/// The result of [`minimize`].
#[derive(Clone, Debug, PartialEq)]
pub struct SqpResult {
    pub x: Vec<f64>,
    pub f: f64,
    pub g: Vec<f64>,
    pub iterations: usize,
    /// Calls of [`Problem::evaluate`].
    pub evaluations: usize,
    pub status: SqpStatus,
}

/// `∇f` and the Jacobian of `g`, one row per constraint.
type Derivatives = (Vec<f64>, Vec<Vec<f64>>);

struct Counted<'a, P: Problem> {
    p: &'a mut P,
    count: usize,
}

impl<P: Problem> Counted<'_, P> {
    fn eval(&mut self, x: &[f64]) -> Result<(f64, Vec<f64>), P::Error> {
        self.count += 1;
        self.p.evaluate(x)
    }

    /// `∇f` and the Jacobian of `g` (row `i` = `∇gᵢ`) by differences.
    /// `∇f` and the Jacobian of `g` at `x`, where `f0, g0` are the values,
    /// by central differences or, with `forward_differences`, one-sided ones (half the
    /// evaluations; inward at a bound either way).
    fn derivatives(
        &mut self,
        x: &[f64],
        (f0, g0): (f64, &[f64]),
        bounds: (&[f64], &[f64]),
        s: &SqpSettings,
    ) -> Result<Derivatives, P::Error> {
        let (lower, upper) = bounds;
        let (n, m, h) = (x.len(), self.p.constraints(), s.fd_step);
        let mut grad = vec![0.0; n];
        let mut jac = vec![vec![0.0; n]; m];
        for i in 0..n {
            let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
            xp[i] = (x[i] + h).min(upper[i]);
            xm[i] = (x[i] - h).max(lower[i]);
            if xp[i] - xm[i] <= 0.0 {
                continue;
            }
            let ((fp, gp), (fm, gm), width) = if s.forward_differences {
                let (xs, sign) = if xp[i] > x[i] { (xp, 1.0) } else { (xm, -1.0) };
                let width = sign * (xs[i] - x[i]);
                let (fs, gs) = self.eval(&xs)?;
                if sign > 0.0 {
                    ((fs, gs), (f0, g0.to_vec()), width)
                } else {
                    ((f0, g0.to_vec()), (fs, gs), width)
                }
            } else {
                let width = xp[i] - xm[i];
                (self.eval(&xp)?, self.eval(&xm)?, width)
            };
            grad[i] = (fp - fm) / width;
            for k in 0..m {
                jac[k][i] = (gp[k] - gm[k]) / width;
            }
        }
        Ok((grad, jac))
    }
}

/// Solves the QP subproblem; `None` if it is infeasible or fails.
fn qp_step(
    b: &[Vec<f64>],
    grad: &[f64],
    g: &[f64],
    jac: &[Vec<f64>],
    lo: &[f64],
    hi: &[f64],
) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = grad.len();
    let m = g.len();
    // P: upper triangle of B, column by column.
    let mut p_cols = vec![0usize];
    let (mut p_rows, mut p_vals) = (Vec::new(), Vec::new());
    for j in 0..n {
        for (i, row) in b.iter().enumerate().take(j + 1) {
            if row[j] != 0.0 {
                p_rows.push(i);
                p_vals.push(row[j]);
            }
        }
        p_cols.push(p_rows.len());
    }
    let p = CscMatrix::new(n, n, p_cols, p_rows, p_vals);
    // A p ≤ c: constraint rows, then p ≤ hi, then −p ≤ −lo.
    let rows = m + 2 * n;
    let mut a_cols = vec![0usize];
    let (mut a_rows, mut a_vals) = (Vec::new(), Vec::new());
    for j in 0..n {
        for (k, jr) in jac.iter().enumerate() {
            if jr[j] != 0.0 {
                a_rows.push(k);
                a_vals.push(jr[j]);
            }
        }
        a_rows.push(m + j);
        a_vals.push(1.0);
        a_rows.push(m + n + j);
        a_vals.push(-1.0);
        a_cols.push(a_rows.len());
    }
    let a = CscMatrix::new(rows, n, a_cols, a_rows, a_vals);
    let mut c: Vec<f64> = g.iter().map(|v| -v).collect();
    c.extend(hi.iter().copied());
    c.extend(lo.iter().map(|v| -v));
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let cones = [NonnegativeConeT(rows)];
    let mut solver = DefaultSolver::new(&p, grad, &a, &c, &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Some((solver.solution.x.clone(), solver.solution.z[..m].to_vec()))
        }
        _ => None,
    }
}

fn violation(g: &[f64]) -> f64 {
    g.iter().map(|v| v.max(0.0)).sum()
}

/// Minimises `p` from `x0` within `[lower, upper]`. Errors of the problem's
/// evaluation at the start are returned; during a line search a failed
/// evaluation counts as a rejected step.
pub fn minimize<P: Problem>(
    p: &mut P,
    x0: &[f64],
    lower: &[f64],
    upper: &[f64],
    s: &SqpSettings,
) -> Result<SqpResult, P::Error> {
    let n = p.dim();
    let mut c = Counted { p, count: 0 };
    let mut x: Vec<f64> = (0..n).map(|i| x0[i].clamp(lower[i], upper[i])).collect();
    let (mut f, mut g) = c.eval(&x)?;
    if n == 0 || (0..n).all(|i| lower[i] >= upper[i]) {
        // Nothing can move: the start is the answer.
        let status = if violation(&g) <= s.feasibility_tolerance {
            SqpStatus::Converged
        } else {
            SqpStatus::Infeasible
        };
        return Ok(SqpResult {
            x,
            f,
            g,
            iterations: 0,
            evaluations: c.count,
            status,
        });
    }
    let (mut grad, mut jac) = c.derivatives(&x, (f, &g), (lower, upper), s)?;
    let mut b: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    let mut mu = 1.0;
    for iteration in 1..=s.max_iterations {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&grad) && jac.iter().all(|r| finite(r)) && finite(&g) && f.is_finite()) {
            // A derivative the model cannot give (a failed or singular
            // evaluation nearby): stop at the best point so far.
            return Ok(SqpResult {
                x,
                f,
                g,
                iterations: iteration,
                evaluations: c.count,
                status: SqpStatus::LineSearchFailed,
            });
        }
        let lo: Vec<f64> = (0..n).map(|i| lower[i] - x[i]).collect();
        let hi: Vec<f64> = (0..n).map(|i| upper[i] - x[i]).collect();
        let Some((step, lambda)) = qp_step(&b, &grad, &g, &jac, &lo, &hi) else {
            return Ok(SqpResult {
                x,
                f,
                g,
                iterations: iteration,
                evaluations: c.count,
                status: SqpStatus::Infeasible,
            });
        };
        let small = step.iter().all(|v| v.abs() < s.step_tolerance);
        if small && violation(&g) <= s.feasibility_tolerance {
            return Ok(SqpResult {
                x,
                f,
                g,
                iterations: iteration,
                evaluations: c.count,
                status: SqpStatus::Converged,
            });
        }
        mu = f64::max(mu, 1.5 * lambda.iter().fold(0.0, |a: f64, l| a.max(l.abs())));
        let merit = f + mu * violation(&g);
        let slope: f64 = grad.iter().zip(&step).map(|(a, b)| a * b).sum::<f64>() - mu * violation(&g);
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..12 {
            let xn: Vec<f64> = (0..n)
                .map(|i| (x[i] + alpha * step[i]).clamp(lower[i], upper[i]))
                .collect();
            if let Ok((fn_, gn)) = c.eval(&xn)
                && fn_.is_finite()
                && fn_ + mu * violation(&gn) <= merit + 1e-4 * alpha * slope.min(0.0)
            {
                accepted = Some((xn, fn_, gn));
                break;
            }
            alpha *= 0.5;
        }
        let Some((xn, fn_, gn)) = accepted else {
            // No decrease to be had any more: the predicted one is at the
            // level of the differences' error.
            let exhausted = slope.abs() <= 1e-9 * (1.0 + f.abs()) && violation(&g) <= s.feasibility_tolerance;
            let status = if small || exhausted {
                SqpStatus::Converged
            } else {
                SqpStatus::LineSearchFailed
            };
            return Ok(SqpResult {
                x,
                f,
                g,
                iterations: iteration,
                evaluations: c.count,
                status,
            });
        };
        let (grad_n, jac_n) = c.derivatives(&xn, (fn_, &gn), (lower, upper), s)?;
        // Damped BFGS on the Lagrangian gradient.
        let lag = |gr: &[f64], jc: &[Vec<f64>]| -> Vec<f64> {
            (0..n)
                .map(|i| gr[i] + jc.iter().zip(&lambda).map(|(row, l)| l * row[i]).sum::<f64>())
                .collect()
        };
        let (l0, l1) = (lag(&grad, &jac), lag(&grad_n, &jac_n));
        let sv: Vec<f64> = (0..n).map(|i| xn[i] - x[i]).collect();
        let yv: Vec<f64> = (0..n).map(|i| l1[i] - l0[i]).collect();
        let bs: Vec<f64> = (0..n).map(|i| (0..n).map(|j| b[i][j] * sv[j]).sum()).collect();
        let sbs: f64 = sv.iter().zip(&bs).map(|(a, b)| a * b).sum();
        let sy: f64 = sv.iter().zip(&yv).map(|(a, b)| a * b).sum();
        if sbs > 1e-300 {
            let theta = if sy >= 0.2 * sbs { 1.0 } else { 0.8 * sbs / (sbs - sy) };
            let r: Vec<f64> = (0..n).map(|i| theta * yv[i] + (1.0 - theta) * bs[i]).collect();
            let sr: f64 = sv.iter().zip(&r).map(|(a, b)| a * b).sum();
            if sr > 1e-300 {
                for i in 0..n {
                    for j in 0..n {
                        b[i][j] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
                    }
                }
            }
        }
        (x, f, g, grad, jac) = (xn, fn_, gn, grad_n, jac_n);
    }
    Ok(SqpResult {
        x,
        f,
        g,
        iterations: s.max_iterations,
        evaluations: c.count,
        status: SqpStatus::MaxIterations,
    })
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
        fn constraints(&self) -> usize {
            1
        }
        fn evaluate(&mut self, x: &[f64]) -> Result<(f64, Vec<f64>), ()> {
            let f = (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
            Ok((f, vec![x[0] * x[0] + x[1] * x[1] - 2.0]))
        }
    }

    #[test]
    fn rosenbrock_in_a_disc() {
        let s = SqpSettings {
            max_iterations: 200,
            ..Default::default()
        };
        let r = minimize(&mut Rosen, &[-1.2, 1.0], &[-3.0, -3.0], &[3.0, 3.0], &s).unwrap();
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
        fn constraints(&self) -> usize {
            0
        }
        fn evaluate(&mut self, x: &[f64]) -> Result<(f64, Vec<f64>), ()> {
            Ok(((x[0] - 3.0).powi(2) + 2.0 * (x[1] + 1.0).powi(2), vec![]))
        }
    }

    /// No free variable (all held): the start is returned, no QP is posed.
    #[test]
    fn nothing_to_move_returns_the_start() {
        let r = minimize(
            &mut Bowl,
            &[0.5, 0.2],
            &[0.5, 0.2],
            &[0.5, 0.2],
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
        let r = minimize(
            &mut Bowl,
            &[0.0, 0.0],
            &[-1.0, -0.5],
            &[1.0, 1.0],
            &SqpSettings::default(),
        )
        .unwrap();
        assert_eq!(r.status, SqpStatus::Converged);
        assert!((r.x[0] - 1.0).abs() < 1e-7 && (r.x[1] + 0.5).abs() < 1e-7, "{:?}", r.x);
    }
}
