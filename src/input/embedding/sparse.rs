//! Symmetric positive definite sparse systems, solved by conjugate gradients with a Jacobi
//! preconditioner.
//!
//! The systems here are graph Laplacians with fixed (Dirichlet) vertices: symmetric, positive
//! definite, diagonally dominant, a few nonzeros per row. Conjugate gradients need nothing but
//! products with the matrix, so memory stays at the matrix and four vectors, and the same code
//! runs in wasm32 without a factorization's fill-in.

/// A square sparse matrix in compressed rows, symmetric by construction.
pub(crate) struct SparseMatrix {
    row_starts: Vec<usize>,
    columns: Vec<u32>,
    values: Vec<f64>,
    diagonal: Vec<f64>,
}

impl SparseMatrix {
    /// The matrix of `n` unknowns from `(row, column, value)` entries (repeats are added).
    pub(crate) fn from_entries(n: usize, mut entries: Vec<(u32, u32, f64)>) -> Self {
        entries.sort_unstable_by_key(|&(r, c, _)| (r, c));
        let mut row_starts = vec![0; n + 1];
        let (mut columns, mut values) = (Vec::new(), Vec::new());
        let mut diagonal = vec![0.0; n];
        for group in entries.chunk_by(|a, b| (a.0, a.1) == (b.0, b.1)) {
            let (r, c) = (group[0].0, group[0].1);
            let value: f64 = group.iter().map(|e| e.2).sum();
            if r == c {
                diagonal[r as usize] = value;
            }
            columns.push(c);
            values.push(value);
            row_starts[r as usize + 1] += 1;
        }
        for r in 0..n {
            row_starts[r + 1] += row_starts[r];
        }
        SparseMatrix {
            row_starts,
            columns,
            values,
            diagonal,
        }
    }

    fn multiply(&self, x: &[f64], out: &mut [f64]) {
        for (r, o) in out.iter_mut().enumerate() {
            let range = self.row_starts[r]..self.row_starts[r + 1];
            *o = self.columns[range.clone()]
                .iter()
                .zip(&self.values[range])
                .map(|(&c, &v)| v * x[c as usize])
                .sum();
        }
    }

    /// Solves `A x = b` from the start `x` until the residual is below `tolerance` of `|b|`
    /// (or `max_iterations`); returns the iterations taken.
    pub(crate) fn solve(
        &self,
        b: &[f64],
        x: &mut [f64],
        tolerance: f64,
        max_iterations: usize,
    ) -> usize {
        let n = b.len();
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut r = vec![0.0; n];
        self.multiply(x, &mut r);
        for (ri, bi) in r.iter_mut().zip(b) {
            *ri = bi - *ri;
        }
        let precondition = |r: &[f64], z: &mut [f64]| {
            for ((zi, ri), d) in z.iter_mut().zip(r).zip(&self.diagonal) {
                *zi = ri / d;
            }
        };
        let mut z = vec![0.0; n];
        precondition(&r, &mut z);
        let mut p = z.clone();
        let mut q = vec![0.0; n];
        let mut rz = dot(&r, &z);
        let goal = tolerance * dot(b, b).sqrt().max(f64::MIN_POSITIVE);
        for iteration in 0..max_iterations {
            if dot(&r, &r).sqrt() <= goal {
                return iteration;
            }
            self.multiply(&p, &mut q);
            let alpha = rz / dot(&p, &q);
            for k in 0..n {
                x[k] += alpha * p[k];
                r[k] -= alpha * q[k];
            }
            precondition(&r, &mut z);
            let rz_next = dot(&r, &z);
            let beta = rz_next / rz;
            rz = rz_next;
            for k in 0..n {
                p[k] = z[k] + beta * p[k];
            }
        }
        max_iterations
    }
}

#[cfg(test)]
mod tests {
    use super::SparseMatrix;

    tests! {
        fn conjugate_gradients_solve_a_path_laplacian() {
            // -x[k-1] + 2 x[k] - x[k+1] = 0 with x[-1] = 0 and x[n] = 1 moved to the right:
            // the solution is the straight line x[k] = (k + 1) / (n + 1).
            let n = 200;
            let mut entries = Vec::new();
            for k in 0..n as u32 {
                entries.push((k, k, 2.0));
                if k > 0 {
                    entries.push((k, k - 1, -1.0));
                    entries.push((k - 1, k, -1.0));
                }
            }
            let matrix = SparseMatrix::from_entries(n, entries);
            let mut b = vec![0.0; n];
            b[n - 1] = 1.0;
            let mut x = vec![0.0; n];
            let iterations = matrix.solve(&b, &mut x, 1e-12, 10 * n);
            assert!(iterations <= n + 1, "{iterations} iterations");
            for (k, xk) in x.iter().enumerate() {
                let exact = (k + 1) as f64 / (n + 1) as f64;
                assert!((xk - exact).abs() < 1e-9, "x[{k}] = {xk}, exact {exact}");
            }
        }
    }
}
