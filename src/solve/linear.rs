//! The linear system `A Γ = b` of the boundary conditions.
//!
//! `A` has one diagonal block per surface (its own horseshoes and their
//! ground image) and off-diagonal blocks for the interactions. Wakes run
//! downstream, so upstream surfaces feel downstream ones only weakly: block
//! Gauss–Seidel in streamwise order, with each diagonal block factored once,
//! usually converges in a few sweeps and costs `O(J·N³ + sweeps·(JN)²)`
//! instead of the `O((JN)³)` of one dense factorisation. When it does not
//! converge (strongly coupled surfaces) the solver falls back to a dense LU
//! of the whole matrix, so the answer is always the exact solution.

use std::ops::Range;

use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};

/// Relative change of Γ between sweeps at which Gauss–Seidel stops.
const SWEEP_TOLERANCE: f64 = 1e-14;
/// Relative residual `‖AΓ − b‖∞ / ‖b‖∞` an answer must meet.
const RESIDUAL_TOLERANCE: f64 = 1e-9;
const MAX_SWEEPS: usize = 60;

/// The system has no unique solution.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LinearError {
    #[error(
        "the boundary-condition system is singular (relative residual {residual:.1e}): two surfaces coincide, or a control point lies on a vortex line"
    )]
    Singular { residual: f64 },
}

/// How the last solve was done.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// One surface: one LU.
    Single,
    /// Block Gauss–Seidel, with the number of sweeps of the last solve.
    BlockGaussSeidel { sweeps: usize },
    /// Dense LU of the whole system.
    Dense,
}

/// A factored system, reusable for several right-hand sides.
pub struct BlockSolver {
    n: usize,
    /// Row-major `n × n`.
    a: Vec<f64>,
    blocks: Vec<Range<usize>>,
    /// Order of the blocks in a sweep (upstream first).
    order: Vec<usize>,
    diag: Vec<PartialPivLu<f64>>,
    dense: Option<PartialPivLu<f64>>,
    method: Method,
}

fn lu_of(a: &[f64], n: usize, r: &Range<usize>) -> PartialPivLu<f64> {
    let m = r.len();
    let block = Mat::from_fn(m, m, |i, j| a[(r.start + i) * n + r.start + j]);
    block.partial_piv_lu()
}

fn solve_with(lu: &PartialPivLu<f64>, x: &mut [f64]) {
    let m = x.len();
    let mut col = faer::MatMut::from_column_major_slice_mut(x, m, 1);
    lu.solve_in_place(col.as_mut());
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl BlockSolver {
    /// Factors the diagonal blocks of the row-major `n × n` matrix `a`.
    /// `blocks` partition `0..n`; `order` lists them upstream first.
    pub fn new(a: Vec<f64>, blocks: Vec<Range<usize>>, order: Vec<usize>) -> Self {
        let n = blocks.last().map(|r| r.end).unwrap_or(0);
        assert_eq!(a.len(), n * n, "BlockSolver: matrix size");
        let (diag, dense, method) = if blocks.len() == 1 {
            (Vec::new(), Some(lu_of(&a, n, &(0..n))), Method::Single)
        } else {
            let diag = blocks.iter().map(|r| lu_of(&a, n, r)).collect();
            (diag, None, Method::BlockGaussSeidel { sweeps: 0 })
        };
        BlockSolver { n, a, blocks, order, diag, dense, method }
    }

    /// How the last right-hand side was solved.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The matrix, row-major.
    pub fn matrix(&self) -> &[f64] {
        &self.a
    }

    /// `‖A x − b‖∞ / max(‖b‖∞, tiny)`.
    fn residual(&self, x: &[f64], b: &[f64]) -> f64 {
        let r = (0..self.n)
            .map(|i| {
                let row = &self.a[i * self.n..(i + 1) * self.n];
                (row.iter().zip(x).map(|(a, x)| a * x).sum::<f64>() - b[i]).abs()
            })
            .fold(0.0, f64::max);
        if r.is_finite() { r / inf_norm(b).max(f64::MIN_POSITIVE) } else { f64::INFINITY }
    }

    fn solve_dense(&mut self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        let a = &self.a;
        let lu = self.dense.get_or_insert_with(|| lu_of(a, n, &(0..n)));
        let mut x = b.to_vec();
        solve_with(lu, &mut x);
        x
    }

    fn gauss_seidel(&self, b: &[f64]) -> Option<(Vec<f64>, usize)> {
        let n = self.n;
        let mut x = vec![0.0; n];
        let mut growth = 0;
        let mut last_change = f64::INFINITY;
        for sweep in 1..=MAX_SWEEPS {
            let mut change: f64 = 0.0;
            for &s in &self.order {
                let r = self.blocks[s].clone();
                let mut rhs: Vec<f64> = b[r.clone()].to_vec();
                for (k, i) in r.clone().enumerate() {
                    let row = &self.a[i * n..(i + 1) * n];
                    let mut acc = 0.0;
                    for (t, rt) in self.blocks.iter().enumerate() {
                        if t != s {
                            acc += row[rt.clone()].iter().zip(&x[rt.clone()]).map(|(a, x)| a * x).sum::<f64>();
                        }
                    }
                    rhs[k] -= acc;
                }
                solve_with(&self.diag[s], &mut rhs);
                for (k, i) in r.enumerate() {
                    change = change.max((rhs[k] - x[i]).abs());
                    x[i] = rhs[k];
                }
            }
            let scale = inf_norm(&x).max(f64::MIN_POSITIVE);
            if !change.is_finite() {
                return None;
            }
            if change <= SWEEP_TOLERANCE * scale {
                return Some((x, sweep));
            }
            growth = if change > last_change { growth + 1 } else { 0 };
            if growth >= 3 {
                return None;
            }
            last_change = change;
        }
        None
    }

    /// Solves `A x = b`.
    pub fn solve(&mut self, b: &[f64]) -> Result<Vec<f64>, LinearError> {
        assert_eq!(b.len(), self.n, "BlockSolver::solve: right-hand side length");
        if self.method == Method::Dense || self.method == Method::Single {
            let x = self.solve_dense(b);
            return self.checked(x, b);
        }
        if let Some((x, sweeps)) = self.gauss_seidel(b)
            && self.residual(&x, b) <= RESIDUAL_TOLERANCE
        {
            self.method = Method::BlockGaussSeidel { sweeps };
            return Ok(x);
        }
        self.method = Method::Dense;
        let x = self.solve_dense(b);
        self.checked(x, b)
    }

    fn checked(&self, x: Vec<f64>, b: &[f64]) -> Result<Vec<f64>, LinearError> {
        let residual = self.residual(&x, b);
        if residual <= RESIDUAL_TOLERANCE {
            Ok(x)
        } else {
            Err(LinearError::Singular { residual })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(coupling: f64) -> (Vec<f64>, Vec<f64>) {
        // Three 3×3 diagonally strong blocks with couplings.
        let n = 9;
        let a: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                if i == j {
                    4.0 + i as f64 * 0.1
                } else if i / 3 == j / 3 {
                    0.5 / (1.0 + (i + 2 * j) as f64)
                } else {
                    coupling * (((i * 7 + j * 3) % 5) as f64 - 2.0)
                }
            })
            .collect();
        let b = (0..n).map(|i| 1.0 + i as f64).collect();
        (a, b)
    }

    #[test]
    fn gauss_seidel_and_dense_agree() {
        for coupling in [0.1, 3.0] {
            let (a, b) = system(coupling);
            let blocks = vec![0..3, 3..6, 6..9];
            let mut s = BlockSolver::new(a.clone(), blocks, vec![2, 0, 1]);
            let x = s.solve(&b).unwrap();
            let dense = {
                let m = Mat::from_fn(9, 9, |i, j| a[i * 9 + j]);
                let mut x = b.clone();
                solve_with(&m.partial_piv_lu(), &mut x);
                x
            };
            for (p, q) in x.iter().zip(&dense) {
                assert!((p - q).abs() < 1e-12, "coupling {coupling}");
            }
            let expect_gs = coupling < 1.0;
            assert_eq!(matches!(s.method(), Method::BlockGaussSeidel { .. }), expect_gs, "{:?}", s.method());
        }
    }

    #[test]
    fn singular_system_is_an_error() {
        let a = vec![1.0, 2.0, 2.0, 4.0];
        let mut s = BlockSolver::new(a, vec![0..2], vec![0]);
        assert!(matches!(s.solve(&[1.0, 1.0]), Err(LinearError::Singular { .. })));
    }
}
