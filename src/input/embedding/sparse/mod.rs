//! Symmetric positive definite sparse systems, solved by a sparse Cholesky factorization
//! (`LL^T` with a nested dissection order, [`cholesky`]).
//!
//! The systems here are graph Laplacians with fixed (Dirichlet) vertices: symmetric, positive
//! definite, a few nonzeros per row. The maps solve many of them with one sparsity pattern
//! (Tutte embeddings reweighted round after round) or one matrix against many right-hand
//! sides (ARAP's global steps), so the ordering and symbolic analysis are done once per
//! pattern and the numeric factorization once per matrix. BENCHMARKS.md has the comparison
//! with conjugate gradients that chose a direct solver (12 to 15 times faster on these
//! systems, and exact where the reweighted systems are ill-conditioned), and with faer's
//! supernodal factorization, which this one replaced.

mod cholesky;
mod ordering;

use crate::model::Error;
use cholesky::{Factor, FactorError, Symbolic};
use std::sync::Arc;

/// The ordering and symbolic analysis of one sparsity pattern, for factoring matrices that
/// share it.
#[derive(Clone)]
pub(crate) struct Pattern(Arc<Symbolic>);

/// A factored symmetric positive definite matrix.
pub(crate) struct Cholesky {
    symbolic: Arc<Symbolic>,
    factor: Factor,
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
        let fail = |e: FactorError| Error::InvalidArgument {
            argument: "parametrization",
            message: format!(
                "the map's linear system of {n} unknowns could not be {}",
                match e {
                    FactorError::OutOfMemory => "factored (out of memory)",
                    FactorError::NotPositiveDefinite => "factored (it is not positive definite)",
                    FactorError::PatternDiffers => "factored (its pattern changed)",
                }
            ),
        };
        // An entry outside the matrix would index past the order's arrays.
        if entries
            .iter()
            .any(|e| e.0 as usize >= n || e.1 as usize >= n)
        {
            return Err(fail(FactorError::PatternDiffers));
        }
        let mut lower = Vec::new();
        lower
            .try_reserve_exact(entries.iter().filter(|e| e.0 >= e.1).count())
            .map_err(|_| fail(FactorError::OutOfMemory))?;
        lower.extend(entries.iter().filter(|e| e.0 >= e.1).copied());
        let symbolic = match pattern.as_ref().and_then(|p| p.as_ref()) {
            Some(Pattern(s)) => s.clone(),
            None => Arc::new(Symbolic::new(n, &lower).map_err(fail)?),
        };
        if symbolic.size() != n {
            return Err(fail(FactorError::PatternDiffers));
        }
        if let Some(p) = pattern {
            p.get_or_insert_with(|| Pattern(symbolic.clone()));
        }
        let factor = symbolic.factor(&lower).map_err(fail)?;
        Ok(Cholesky {
            symbolic,
            factor,
            n,
        })
    }

    /// Overwrites `x`, a right-hand side, with the solution.
    pub(crate) fn solve(&self, x: &mut [f64]) {
        debug_assert_eq!(x.len(), self.n);
        self.symbolic.solve(&self.factor, x);
    }
}

#[cfg(test)]
mod tests {
    use super::cholesky::{FactorError, Symbolic};
    use super::{Cholesky, Pattern};
    use crate::test_support::Rng;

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

    /// A weighted 5-point Laplacian on a `w x h` grid whose first row is fixed (moved to the
    /// right-hand side), both halves given, with the weights from `rng` spanning two decades
    /// as the reweighted maps' do.
    fn grid_laplacian(w: u32, h: u32, rng: &mut Rng) -> Vec<(u32, u32, f64)> {
        let mut entries = Vec::new();
        let free = |x: u32, y: u32| (y > 0).then(|| (y - 1) * w + x);
        for y in 0..h {
            for x in 0..w {
                for (x2, y2) in [(x + 1, y), (x, y + 1)] {
                    if x2 >= w || y2 >= h {
                        continue;
                    }
                    let weight = 10f64.powf(2.0 * rng.unit() - 1.0);
                    let (a, b) = (free(x, y), free(x2, y2));
                    for (i, j) in [(a, b), (b, a)] {
                        if let Some(i) = i {
                            entries.push((i, i, weight));
                            if let Some(j) = j {
                                entries.push((i, j, -weight));
                            }
                        }
                    }
                }
            }
        }
        entries
    }

    /// `A x` for the entries (both halves).
    fn multiply(n: usize, entries: &[(u32, u32, f64)], x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; n];
        for &(r, c, v) in entries {
            y[r as usize] += v * x[c as usize];
        }
        y
    }

    tests! {
        fn cholesky_solves_a_weighted_grid_laplacian() {
            let mut rng = Rng::new(7);
            let (w, h) = (90, 61);
            let n = (w * (h - 1)) as usize;
            let entries = grid_laplacian(w, h, &mut rng);
            let matrix = Cholesky::factor(n, &entries, None).unwrap();
            let exact: Vec<f64> = (0..n).map(|_| rng.unit() - 0.5).collect();
            let mut x = multiply(n, &entries, &exact);
            matrix.solve(&mut x);
            let worst = x.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(worst < 1e-9, "largest error {worst:e}");
        }

        fn nested_dissection_fills_less_than_a_band() {
            // A band order of a w x h grid (row by row) fills about n w; nested dissection
            // about 31/8 n log2(n) (George's bound for grids).
            let (w, h) = (120, 121);
            let n = (w * (h - 1)) as usize;
            let lower: Vec<_> = grid_laplacian(w, h, &mut Rng::new(1))
                .into_iter()
                .filter(|e| e.0 >= e.1)
                .collect();
            let size = Symbolic::new(n, &lower).unwrap().factor_size();
            let band = n * w as usize;
            let bound = 31.0 / 8.0 * n as f64 * (n as f64).log2();
            assert!((size as f64) < bound, "{size} nonzeros, bound {bound}, band {band}");
            assert!(size < band / 2, "{size} nonzeros, band {band}");
        }

        fn a_pattern_refuses_a_matrix_it_does_not_cover() {
            let mut pattern: Option<Pattern> = None;
            let n = 30;
            Cholesky::factor(n, &path_laplacian(n as u32, 2.0), Some(&mut pattern)).unwrap();
            // The path closed into a cycle: an entry the path's tree cannot place.
            let mut cycle = path_laplacian(n as u32, 3.0);
            cycle.push((n as u32 - 1, 0, -1.0));
            let e = Cholesky::factor(n, &cycle, Some(&mut pattern)).err().unwrap().to_string();
            assert!(e.contains("pattern"), "{e}");
            let lower: Vec<_> = cycle.into_iter().filter(|e| e.0 >= e.1).collect();
            let symbolic = Symbolic::new(n, &path_laplacian(n as u32, 2.0)).unwrap();
            assert_eq!(symbolic.factor(&lower).err(), Some(FactorError::PatternDiffers));
        }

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
