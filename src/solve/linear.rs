//! The linear system `A Γ = b` of the boundary conditions.
//!
//! `A` has one diagonal block per group of surfaces side by side (their own
//! horseshoes and ground images) and off-diagonal blocks for the
//! interactions. Wakes run downstream, so upstream surfaces feel downstream
//! ones only weakly: block Gauss–Seidel in streamwise order, with each
//! diagonal block factored once,
//! usually converges in a few sweeps and costs `O(J·N³ + sweeps·(JN)²)`
//! instead of the `O((JN)³)` of one dense factorisation. When it does not
//! converge (strongly coupled surfaces) the solver falls back to a dense LU
//! of the whole matrix, so the answer is always the exact solution.

use std::ops::Range;

use crate::util::dot;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Conj, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;

/// Relative change of Γ between sweeps at which Gauss–Seidel stops.
const SWEEP_TOLERANCE: f64 = 1e-14;
/// Relative residual `‖AΓ − b‖∞ / ‖b‖∞` an answer must meet.
const RESIDUAL_TOLERANCE: f64 = 1e-9;
const MAX_SWEEPS: usize = 60;

/// The system has no unique solution.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum LinearError {
    /// Neither block Gauss–Seidel nor an LU of the whole system gives an
    /// answer to the residual required: two surfaces coincide, or a
    /// control point lies on a vortex line.
    #[error(
        "the boundary-condition system is singular (relative residual {residual:.1e}): two surfaces coincide, or a control point lies on a vortex line"
    )]
    Singular {
        /// The LU's relative residual `‖AΓ − b‖∞ / ‖b‖∞` (of `Aᵀ` for
        /// the adjoint system), above the 1e-9 required.
        residual: f64,
    },
}

/// How the last solve was done.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    /// One surface: one LU.
    Single,
    /// Block Gauss–Seidel, with the number of sweeps of the last solve.
    BlockGaussSeidel { sweeps: usize },
    /// Dense LU of the whole system.
    Dense,
}

/// A factored system, reusable for several right-hand sides.
#[derive(Clone)]
pub(crate) struct BlockSolver {
    n: usize,
    /// Row-major `n × n`.
    a: Vec<f64>,
    /// The unknowns of each block, in sweep order (upstream first).
    blocks: Vec<Vec<usize>>,
    /// The same unknowns as runs of consecutive indices.
    runs: Vec<Vec<Range<usize>>>,
    diag: Vec<Lu>,
    dense: Option<Lu>,
    method: Method,
}

/// A dense LU factorisation with partial pivoting, run sequentially: at
/// these sizes faer's own threading costs more than it gains, and the
/// kernels already use both cores.
#[derive(Clone)]
struct Lu {
    lu: Mat<f64>,
    fwd: Vec<usize>,
    bwd: Vec<usize>,
}

impl Lu {
    fn new(mut lu: Mat<f64>) -> Self {
        let m = lu.nrows();
        let (mut fwd, mut bwd) = (vec![0usize; m], vec![0usize; m]);
        let req = factor::lu_in_place_scratch::<usize, f64>(m, m, Par::Seq, Default::default());
        let mut buf = MemBuffer::new(req);
        factor::lu_in_place(
            lu.as_mut(),
            &mut fwd,
            &mut bwd,
            Par::Seq,
            MemStack::new(&mut buf),
            Default::default(),
        );
        Lu { lu, fwd, bwd }
    }

    /// Solves `M y = x` in place for the factored `M`.
    fn solve(&self, x: &mut [f64]) {
        self.solve_in_place(x, false)
    }

    /// Solves `Mᵀ y = x` in place for the factored `M`.
    fn solve_transposed(&self, x: &mut [f64]) {
        self.solve_in_place(x, true)
    }

    fn solve_in_place(&self, x: &mut [f64], transposed: bool) {
        let m = x.len();
        let perm = PermRef::new_checked(&self.fwd, &self.bwd, m);
        let (scratch, run) = if transposed {
            (
                solve::solve_transpose_in_place_scratch::<usize, f64>(m, 1, Par::Seq),
                solve::solve_transpose_in_place_with_conj::<usize, f64> as SolveFn,
            )
        } else {
            (
                solve::solve_in_place_scratch::<usize, f64>(m, 1, Par::Seq),
                solve::solve_in_place_with_conj::<usize, f64> as SolveFn,
            )
        };
        let mut buf = MemBuffer::new(scratch);
        let rhs = MatMut::from_column_major_slice_mut(x, m, 1);
        // L (unit lower) and U share the factored matrix.
        run(
            self.lu.as_ref(),
            self.lu.as_ref(),
            perm,
            Conj::No,
            rhs,
            Par::Seq,
            MemStack::new(&mut buf),
        );
    }
}

/// faer's in-place LU solve, plain or transposed.
type SolveFn = fn(MatRef<'_, f64>, MatRef<'_, f64>, PermRef<'_, usize>, Conj, MatMut<'_, f64>, Par, &mut MemStack);

fn lu_of(a: &[f64], n: usize, idx: &[usize]) -> Lu {
    let m = idx.len();
    Lu::new(Mat::from_fn(m, m, |i, j| a[idx[i] * n + idx[j]]))
}

/// Row products of at least this many multiply-adds are spread over both
/// cores (below it, the threads' start-up costs more than it saves).
const PARALLEL_WORK: usize = 30_000;

/// Runs of consecutive indices in a list.
fn runs_of(idx: &[usize]) -> Vec<Range<usize>> {
    let mut runs: Vec<Range<usize>> = Vec::new();
    for &i in idx {
        match runs.last_mut() {
            Some(r) if r.end == i => r.end += 1,
            _ => runs.push(i..i + 1),
        }
    }
    runs
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl BlockSolver {
    /// Factors the diagonal blocks of the row-major `n × n` matrix `a`.
    /// `blocks` partition `0..n` and are listed in sweep order.
    pub fn new(a: Vec<f64>, blocks: Vec<Vec<usize>>) -> Self {
        let n = blocks.iter().map(Vec::len).sum();
        assert_eq!(a.len(), n * n, "BlockSolver: matrix size");
        let (diag, dense, method) = if blocks.len() == 1 {
            (Vec::new(), Some(lu_of(&a, n, &blocks[0])), Method::Single)
        } else {
            let diag = blocks.par_iter().map(|idx| lu_of(&a, n, idx)).collect();
            (diag, None, Method::BlockGaussSeidel { sweeps: 0 })
        };
        let runs = blocks.iter().map(|b| runs_of(b)).collect();
        BlockSolver {
            n,
            a,
            blocks,
            runs,
            diag,
            dense,
            method,
        }
    }

    /// How the last right-hand side was solved.
    pub fn method(&self) -> Method {
        self.method
    }

    /// `‖A x − b‖∞ / max(‖b‖∞, tiny)`.
    fn residual(&self, x: &[f64], b: &[f64]) -> f64 {
        if x.iter().any(|v| !v.is_finite()) {
            return f64::INFINITY;
        }
        let row_residual = |i: usize| (dot(&self.a[i * self.n..(i + 1) * self.n], x) - b[i]).abs();
        let r = if self.n * self.n >= PARALLEL_WORK {
            (0..self.n).into_par_iter().map(row_residual).reduce(|| 0.0, f64::max)
        } else {
            (0..self.n).map(row_residual).fold(0.0, f64::max)
        };
        if r.is_finite() {
            r / inf_norm(b).max(f64::MIN_POSITIVE)
        } else {
            f64::INFINITY
        }
    }

    fn solve_dense(&mut self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        let a = &self.a;
        if self.method == Method::Single {
            // The one block may list the unknowns in any order.
            let idx = &self.blocks[0];
            let lu = self.dense.get_or_insert_with(|| lu_of(a, n, idx));
            let mut y: Vec<f64> = idx.iter().map(|&i| b[i]).collect();
            lu.solve(&mut y);
            let mut x = vec![0.0; n];
            idx.iter().zip(y).for_each(|(&i, v)| x[i] = v);
            return x;
        }
        let all: Vec<usize> = (0..n).collect();
        let lu = self.dense.get_or_insert_with(|| lu_of(a, n, &all));
        let mut x = b.to_vec();
        lu.solve(&mut x);
        x
    }

    fn gauss_seidel(&self, b: &[f64], guess: Option<&[f64]>) -> Option<(Vec<f64>, usize)> {
        let n = self.n;
        let mut x = match guess {
            Some(g) if g.len() == n => g.to_vec(),
            _ => vec![0.0; n],
        };
        let mut growth = 0;
        let mut last_change = f64::INFINITY;
        for sweep in 1..=MAX_SWEEPS {
            let mut change: f64 = 0.0;
            for ((idx, lu), runs) in self.blocks.iter().zip(&self.diag).zip(&self.runs) {
                // rhs = b − (A x − A_bb x_b) over the block's rows.
                let row_rhs = |&i: &usize| {
                    let row = &self.a[i * n..(i + 1) * n];
                    let own: f64 = runs.iter().map(|r| dot(&row[r.clone()], &x[r.clone()])).sum();
                    b[i] - (dot(row, &x) - own)
                };
                let mut rhs: Vec<f64> = if idx.len() * n >= PARALLEL_WORK {
                    idx.par_iter().map(row_rhs).collect()
                } else {
                    idx.iter().map(row_rhs).collect()
                };
                lu.solve(&mut rhs);
                for (k, &i) in idx.iter().enumerate() {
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
        self.solve_from(b, None)
    }

    /// Solves `A x = b`, Gauss–Seidel starting from `guess` (a nearby
    /// solution, e.g. the previous cycle's) instead of zero.
    pub fn solve_from(&mut self, b: &[f64], guess: Option<&[f64]>) -> Result<Vec<f64>, LinearError> {
        assert_eq!(b.len(), self.n, "BlockSolver::solve: right-hand side length");
        if self.method == Method::Dense || self.method == Method::Single {
            let x = self.solve_dense(b);
            return self.checked(x, b);
        }
        if let Some((x, sweeps)) = self.gauss_seidel(b, guess)
            && self.residual(&x, b) <= RESIDUAL_TOLERANCE
        {
            self.method = Method::BlockGaussSeidel { sweeps };
            return Ok(x);
        }
        self.fall_back(b)
    }

    /// Solves with the dense LU, the method from then on.
    fn fall_back(&mut self, b: &[f64]) -> Result<Vec<f64>, LinearError> {
        self.method = Method::Dense;
        let x = self.solve_dense(b);
        self.checked(x, b)
    }

    /// Solves `A x = b` for several right-hand sides, Gauss–Seidel on both
    /// cores, each falling back to the dense LU on its own.
    pub fn solve_many(&mut self, bs: &[&[f64]]) -> Result<Vec<Vec<f64>>, LinearError> {
        if self.method == Method::Dense || self.method == Method::Single {
            return bs.iter().map(|b| self.solve(b)).collect();
        }
        let tries: Vec<Option<(Vec<f64>, usize)>> = bs
            .par_iter()
            .map(|b| {
                self.gauss_seidel(b, None)
                    .filter(|(x, _)| self.residual(x, b) <= RESIDUAL_TOLERANCE)
            })
            .collect();
        bs.iter()
            .zip(tries)
            .map(|(b, t)| match t {
                Some((x, sweeps)) => {
                    self.method = Method::BlockGaussSeidel { sweeps };
                    Ok(x)
                }
                None => self.fall_back(b),
            })
            .collect()
    }

    /// Solves `Aᵀ y = c`, the adjoint system: block Gauss–Seidel on `Aᵀ`
    /// in the reverse of the sweep order (the transpose couples downstream
    /// to upstream), each diagonal block's factors solved transposed, with
    /// the dense LU as the fallback.
    pub fn solve_transpose(&mut self, c: &[f64]) -> Result<Vec<f64>, LinearError> {
        assert_eq!(c.len(), self.n, "BlockSolver::solve_transpose: right-hand side length");
        if matches!(self.method, Method::BlockGaussSeidel { .. }) {
            if let Some(y) = self.gauss_seidel_transposed(c)
                && self.residual_transposed(&y, c) <= RESIDUAL_TOLERANCE
            {
                return Ok(y);
            }
            self.method = Method::Dense;
        }
        let y = self.solve_dense_transposed(c);
        let residual = self.residual_transposed(&y, c);
        if residual <= RESIDUAL_TOLERANCE {
            Ok(y)
        } else {
            Err(LinearError::Singular { residual })
        }
    }

    /// `Σ_r y_r A[r, j]` over the rows `r` outside the block `idx`, for its
    /// columns `j` (the runs of `idx`), as a full-length vector.
    fn transposed_rows(&self, y: &[f64], idx: &[usize], runs: &[Range<usize>]) -> Vec<f64> {
        let n = self.n;
        let mut acc = vec![0.0; n];
        let mut inside = vec![false; n];
        idx.iter().for_each(|&i| inside[i] = true);
        for (r, &yr) in y.iter().enumerate() {
            if inside[r] || yr == 0.0 {
                continue;
            }
            let row = &self.a[r * n..(r + 1) * n];
            for run in runs {
                acc[run.clone()]
                    .iter_mut()
                    .zip(&row[run.clone()])
                    .for_each(|(o, a)| *o += yr * a);
            }
        }
        acc
    }

    fn gauss_seidel_transposed(&self, c: &[f64]) -> Option<Vec<f64>> {
        let n = self.n;
        let mut y = vec![0.0; n];
        let mut growth = 0;
        let mut last_change = f64::INFINITY;
        for _ in 1..=MAX_SWEEPS {
            let mut change: f64 = 0.0;
            for ((idx, lu), runs) in self.blocks.iter().zip(&self.diag).zip(&self.runs).rev() {
                let off = self.transposed_rows(&y, idx, runs);
                let mut rhs: Vec<f64> = idx.iter().map(|&i| c[i] - off[i]).collect();
                lu.solve_transposed(&mut rhs);
                for (k, &i) in idx.iter().enumerate() {
                    change = change.max((rhs[k] - y[i]).abs());
                    y[i] = rhs[k];
                }
            }
            let scale = inf_norm(&y).max(f64::MIN_POSITIVE);
            if !change.is_finite() {
                return None;
            }
            if change <= SWEEP_TOLERANCE * scale {
                return Some(y);
            }
            growth = if change > last_change { growth + 1 } else { 0 };
            if growth >= 3 {
                return None;
            }
            last_change = change;
        }
        None
    }

    fn solve_dense_transposed(&mut self, c: &[f64]) -> Vec<f64> {
        let n = self.n;
        let a = &self.a;
        let idx: Vec<usize> = match self.method {
            Method::Single => self.blocks[0].clone(),
            _ => (0..n).collect(),
        };
        let lu = self.dense.get_or_insert_with(|| lu_of(a, n, &idx));
        // `M = A[idx, idx]`: `Aᵀ y = c` is `Mᵀ u = c[idx]`, `y[idx] = u`.
        let mut u: Vec<f64> = idx.iter().map(|&i| c[i]).collect();
        lu.solve_transposed(&mut u);
        let mut y = vec![0.0; n];
        idx.iter().zip(u).for_each(|(&i, v)| y[i] = v);
        y
    }

    /// `‖Aᵀ y − c‖∞ / max(‖c‖∞, tiny)`.
    fn residual_transposed(&self, y: &[f64], c: &[f64]) -> f64 {
        if y.iter().any(|v| !v.is_finite()) {
            return f64::INFINITY;
        }
        let n = self.n;
        let mut aty = vec![0.0; n];
        for (r, &yr) in y.iter().enumerate() {
            aty.iter_mut()
                .zip(&self.a[r * n..(r + 1) * n])
                .for_each(|(o, a)| *o += yr * a);
        }
        let r = aty.iter().zip(c).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        if r.is_finite() {
            r / inf_norm(c).max(f64::MIN_POSITIVE)
        } else {
            f64::INFINITY
        }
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
            let blocks = vec![vec![6, 7, 8], vec![0, 1, 2], vec![3, 4, 5]];
            let mut s = BlockSolver::new(a.clone(), blocks);
            let x = s.solve(&b).unwrap();
            let dense = {
                use faer::linalg::solvers::Solve;
                let m = Mat::from_fn(9, 9, |i, j| a[i * 9 + j]);
                m.partial_piv_lu()
                    .solve(faer::Col::from_fn(9, |i| b[i]))
                    .iter()
                    .copied()
                    .collect::<Vec<f64>>()
            };
            for (p, q) in x.iter().zip(&dense) {
                assert!((p - q).abs() < 1e-12, "coupling {coupling}");
            }
            let expect_gs = coupling < 1.0;
            assert_eq!(
                matches!(s.method(), Method::BlockGaussSeidel { .. }),
                expect_gs,
                "{:?}",
                s.method()
            );
        }
    }

    /// The transposed solve against the dense transpose, for a weakly
    /// coupled system (Gauss–Seidel) and a strongly coupled one (the
    /// dense fallback), and for a single block.
    #[test]
    fn transposed_solves_agree_with_the_dense_transpose() {
        use faer::linalg::solvers::Solve;
        for coupling in [0.1, 3.0] {
            let (a, c) = system(coupling);
            let dense: Vec<f64> = Mat::from_fn(9, 9, |i, j| a[j * 9 + i])
                .partial_piv_lu()
                .solve(faer::Col::from_fn(9, |i| c[i]))
                .iter()
                .copied()
                .collect();
            for blocks in [
                vec![vec![6, 7, 8], vec![0, 1, 2], vec![3, 4, 5]],
                vec![vec![4, 0, 8, 1, 2, 3, 5, 6, 7]],
            ] {
                let mut s = BlockSolver::new(a.clone(), blocks);
                let y = s.solve_transpose(&c).unwrap();
                for (p, q) in y.iter().zip(&dense) {
                    assert!((p - q).abs() < 1e-12, "coupling {coupling}: {p} vs {q}");
                }
            }
        }
    }

    #[test]
    fn singular_system_is_an_error() {
        let a = vec![1.0, 2.0, 2.0, 4.0];
        let mut s = BlockSolver::new(a, vec![vec![1, 0]]);
        assert!(matches!(s.solve(&[1.0, 1.0]), Err(LinearError::Singular { .. })));
    }
}
