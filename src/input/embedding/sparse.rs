//! Symmetric positive definite sparse systems, solved by a sparse Cholesky factorization
//! (faer's `LL^T`, simplicial or supernodal as it judges, with a fill-reducing ordering).
//!
//! The systems here are graph Laplacians with fixed (Dirichlet) vertices: symmetric, positive
//! definite, a few nonzeros per row. The maps solve many of them with one sparsity pattern
//! (Tutte embeddings reweighted round after round) or one matrix against many right-hand
//! sides (ARAP's global steps), so the ordering and symbolic analysis are done once per
//! pattern and the numeric factorization once per matrix. BENCHMARKS.md has the comparison
//! with conjugate gradients that chose this (12 to 15 times faster on these systems, and
//! exact where the reweighted systems are ill-conditioned).

use crate::model::Error;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::linalg::LltError;
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Side};

/// The ordering and symbolic analysis of one sparsity pattern, for factoring matrices that
/// share it.
#[derive(Clone)]
pub(crate) struct Pattern(SymbolicLlt<usize>);

/// A factored symmetric positive definite matrix.
pub(crate) struct Cholesky {
    factor: Llt<usize, f64>,
    n: usize,
}

impl Cholesky {
    /// Factors the `n x n` matrix given by `(row, column, value)` entries (repeats are added;
    /// only those with `row >= column` are read, so a caller may give both halves). With
    /// `pattern`, its analysis is used when it has one and recorded when it is empty: the
    /// entries' rows and columns must then be those of the matrix it was recorded for.
    pub(crate) fn factor(
        n: usize,
        entries: &[(u32, u32, f64)],
        pattern: Option<&mut Option<Pattern>>,
    ) -> Result<Cholesky, Error> {
        let fail = |what: &str| Error::InvalidArgument {
            argument: "parametrization",
            message: format!("the map's linear system of {n} unknowns could not be {what}"),
        };
        let mut lower = Vec::new();
        lower
            .try_reserve_exact(entries.iter().filter(|e| e.0 >= e.1).count())
            .map_err(|_| fail("stored (out of memory)"))?;
        lower.extend(
            entries
                .iter()
                .filter(|e| e.0 >= e.1)
                .map(|&(r, c, v)| Triplet::new(r as usize, c as usize, v)),
        );
        let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &lower)
            .map_err(|_| fail("stored (out of memory)"))?;
        let symbolic = match pattern.as_ref().and_then(|p| p.as_ref()) {
            Some(Pattern(s)) => s.clone(),
            None => SymbolicLlt::try_new(matrix.symbolic(), Side::Lower)
                .map_err(|_| fail("ordered (out of memory)"))?,
        };
        if let Some(p) = pattern {
            p.get_or_insert_with(|| Pattern(symbolic.clone()));
        }
        let factor = Llt::try_new_with_symbolic(symbolic, matrix.as_ref(), Side::Lower).map_err(
            |e| match e {
                LltError::Numeric(_) => fail("factored (it is not positive definite)"),
                LltError::Generic(_) => fail("factored (out of memory)"),
            },
        )?;
        Ok(Cholesky { factor, n })
    }

    /// Overwrites `x`, a right-hand side, with the solution.
    pub(crate) fn solve(&self, x: &mut [f64]) {
        debug_assert_eq!(x.len(), self.n);
        self.factor
            .solve_in_place(MatMut::from_column_major_slice_mut(x, self.n, 1));
    }
}

#[cfg(test)]
mod tests {
    use super::{Cholesky, Pattern};

    /// `-x[k-1] + c x[k] - x[k+1]` over `n` unknowns, both halves given.
    fn path_laplacian(n: u32, c: f64) -> Vec<(u32, u32, f64)> {
        let mut entries = Vec::new();
        for k in 0..n {
            entries.push((k, k, c));
            if k > 0 {
                entries.push((k, k - 1, -1.0));
                entries.push((k - 1, k, -1.0));
            }
        }
        entries
    }

    tests! {
        fn cholesky_solves_a_path_laplacian() {
            // x[-1] = 0 and x[n] = 1 moved to the right: the solution is the straight line
            // x[k] = (k + 1) / (n + 1).
            let n = 200;
            let matrix = Cholesky::factor(n, &path_laplacian(n as u32, 2.0), None).unwrap();
            let mut x = vec![0.0; n];
            x[n - 1] = 1.0;
            matrix.solve(&mut x);
            for (k, xk) in x.iter().enumerate() {
                let exact = (k + 1) as f64 / (n + 1) as f64;
                assert!((xk - exact).abs() < 1e-12, "x[{k}] = {xk}, exact {exact}");
            }
        }

        fn a_recorded_pattern_factors_other_values() {
            let n = 50;
            let mut pattern: Option<Pattern> = None;
            Cholesky::factor(n, &path_laplacian(n as u32, 2.0), Some(&mut pattern)).unwrap();
            assert!(pattern.is_some());
            // 3 on the diagonal: x = A^-1 b checked by multiplying back.
            let entries = path_laplacian(n as u32, 3.0);
            let matrix = Cholesky::factor(n, &entries, Some(&mut pattern)).unwrap();
            let b: Vec<f64> = (0..n).map(|k| (k as f64 * 0.3).sin()).collect();
            let mut x = b.clone();
            matrix.solve(&mut x);
            let mut back = vec![0.0; n];
            for &(r, c, v) in &entries {
                back[r as usize] += v * x[c as usize];
            }
            for k in 0..n {
                assert!((back[k] - b[k]).abs() < 1e-13, "row {k}: {} against {}", back[k], b[k]);
            }
        }

        fn a_singular_matrix_is_refused() {
            // A Laplacian with nothing fixed has the constants in its kernel.
            let mut entries = path_laplacian(10, 2.0);
            entries.push((0, 0, -1.0));
            entries.push((9, 9, -1.0));
            let e = Cholesky::factor(10, &entries, None).err().unwrap().to_string();
            assert!(e.contains("positive definite"), "{e}");
        }
    }
}
