//! The sparse Cholesky factorization `P A P^T = L L^T` of a symmetric positive definite
//! matrix, supernodal and left-looking (T. A. Davis, "Direct Methods for Sparse Linear
//! Systems", SIAM 2006, chapters 4 and 6; Ng and Peyton, "Block sparse Cholesky algorithms
//! on advanced uniprocessor computers", SIAM J. Sci. Comput. 14, 1993).
//!
//! The symbolic analysis, kept for matrices of one pattern: a fill-reducing order
//! ([`nested_dissection`]) made a postorder of its elimination tree, the factor's column
//! counts from the rows' patterns, and supernodes: runs of columns with one row pattern,
//! relaxed to take in a few explicit zeros, stored as dense blocks. The numeric factorization
//! then works on dense blocks: each supernode gathers the updates of the supernodes below
//! it as small dense products and factors its block, so most of the arithmetic runs on
//! contiguous memory instead of through an index per operation.

use super::ordering::{nested_dissection, Graph};

const NONE: u32 = u32::MAX;

#[derive(Debug, PartialEq)]
pub(crate) enum FactorError {
    /// A buffer of the factorization could not be allocated.
    OutOfMemory,
    /// A pivot was not positive (or not a number).
    NotPositiveDefinite,
    /// The matrix has an entry the recorded pattern lacks.
    PatternDiffers,
}

/// What a matrix's sparsity pattern decides.
pub(crate) struct Symbolic {
    /// `order[k]` is the unknown eliminated `k`-th; `position` is its inverse.
    order: Vec<u32>,
    position: Vec<u32>,
    /// Supernode `s` is columns `first[s]..first[s + 1]`; its rows (its own columns, then
    /// those below, ascending) are `rows[row_starts[s]..row_starts[s + 1]]`, and its block
    /// of `L`, column-major with one entry per row, starts at `block_starts[s]`.
    first: Vec<u32>,
    row_starts: Vec<usize>,
    rows: Vec<u32>,
    block_starts: Vec<usize>,
    /// The supernode of each column.
    supernode: Vec<u32>,
}

/// The values of `L`, supernode by supernode.
pub(crate) struct Factor {
    blocks: Vec<f64>,
}

fn reserve<T>(v: &mut Vec<T>, n: usize) -> Result<(), FactorError> {
    v.try_reserve_exact(n).map_err(|_| FactorError::OutOfMemory)
}

fn filled<T: Clone>(value: T, n: usize) -> Result<Vec<T>, FactorError> {
    let mut v = Vec::new();
    reserve(&mut v, n)?;
    v.resize(n, value);
    Ok(v)
}

/// One triangle of `P A P^T` by columns (rows unsorted, repeats added), from the
/// lower-triangle entries `(row, column, value)` with `row >= column`: the upper triangle
/// (column `k` holds rows `i <= k`) or the lower (rows `i >= k`).
struct Triangle {
    starts: Vec<usize>,
    rows: Vec<u32>,
    values: Vec<f64>,
}

impl Triangle {
    fn new(
        n: usize,
        lower: &[(u32, u32, f64)],
        position: &[u32],
        upper: bool,
    ) -> Result<Triangle, FactorError> {
        let mut starts = filled(0usize, n + 1)?;
        let place = |&(r, c, _): &(u32, u32, f64)| {
            let (i, j) = (position[r as usize], position[c as usize]);
            let (low, high) = (i.min(j), i.max(j));
            if upper {
                (low, high as usize)
            } else {
                (high, low as usize)
            }
        };
        for e in lower {
            starts[place(e).1 + 1] += 1;
        }
        for k in 0..n {
            starts[k + 1] += starts[k];
        }
        let mut next = starts.clone();
        let mut rows = filled(0u32, lower.len())?;
        let mut values = filled(0.0, lower.len())?;
        for e in lower {
            let (row, column) = place(e);
            rows[next[column]] = row;
            values[next[column]] = e.2;
            next[column] += 1;
        }
        // Repeats added in place, each column compacted.
        let mut at = filled(usize::MAX, n)?;
        let mut out = 0;
        for k in 0..n {
            let first = out;
            for p in starts[k]..starts[k + 1] {
                let r = rows[p] as usize;
                if at[r] != usize::MAX && at[r] >= first {
                    values[at[r]] += values[p];
                } else {
                    at[r] = out;
                    rows[out] = rows[p];
                    values[out] = values[p];
                    out += 1;
                }
            }
            starts[k] = first;
        }
        starts[n] = out;
        Ok(Triangle {
            starts,
            rows,
            values,
        })
    }

    fn column(&self, k: usize) -> impl Iterator<Item = (u32, f64)> + '_ {
        let range = self.starts[k]..self.starts[k + 1];
        self.rows[range.clone()]
            .iter()
            .copied()
            .zip(self.values[range].iter().copied())
    }
}

/// The columns `i < k` with `L[k][i] != 0`, written to the end of `stack`; returns where
/// they start. `upper` is the upper triangle, `parent` its elimination tree.
fn row_pattern(
    upper: &Triangle,
    k: usize,
    parent: &[u32],
    mark: &mut [u32],
    stack: &mut [u32],
) -> Result<usize, FactorError> {
    let n = stack.len();
    let mut top = n;
    mark[k] = k as u32;
    for (row, _) in upper.column(k) {
        let mut i = row;
        let mut len = 0;
        // Up the tree to a column already in the pattern (the tree leads every row index
        // of column k to k itself).
        while mark[i as usize] != k as u32 {
            stack[len] = i;
            len += 1;
            mark[i as usize] = k as u32;
            i = parent[i as usize];
            if i == NONE || len >= top {
                return Err(FactorError::PatternDiffers);
            }
        }
        while len > 0 {
            len -= 1;
            top -= 1;
            stack[top] = stack[len];
        }
    }
    Ok(top)
}

/// The parent of each column in the elimination tree of the matrix whose upper triangle is
/// `upper` (Liu's algorithm, with path compression through `ancestor`).
fn elimination_tree(upper: &Triangle) -> Result<Vec<u32>, FactorError> {
    let n = upper.starts.len() - 1;
    let mut parent = filled(NONE, n)?;
    let mut ancestor = filled(NONE, n)?;
    for k in 0..n {
        for (row, _) in upper.column(k) {
            let mut i = row;
            while i != NONE && (i as usize) < k {
                let next = ancestor[i as usize];
                ancestor[i as usize] = k as u32;
                if next == NONE {
                    parent[i as usize] = k as u32;
                }
                i = next;
            }
        }
    }
    Ok(parent)
}

/// A postorder of the forest `parent` (children in increasing order): subtrees become
/// runs of consecutive columns, which supernodes need.
fn postorder(parent: &[u32]) -> Result<Vec<u32>, FactorError> {
    let n = parent.len();
    // Children as linked lists, built backwards so each list ascends.
    let mut head = filled(NONE, n)?;
    let mut next = filled(NONE, n)?;
    for j in (0..n).rev() {
        if parent[j] != NONE {
            next[j] = head[parent[j] as usize];
            head[parent[j] as usize] = j as u32;
        }
    }
    let mut post = Vec::new();
    reserve(&mut post, n)?;
    let mut stack = Vec::new();
    for root in (0..n).filter(|&j| parent[j] == NONE) {
        stack.push(root as u32);
        while let Some(&j) = stack.last() {
            let child = head[j as usize];
            if child == NONE {
                stack.pop();
                post.push(j);
            } else {
                head[j as usize] = next[child as usize];
                stack.push(child);
            }
        }
    }
    Ok(post)
}

/// Whether a run of `width` columns stored as one block may hold `zeros` explicit zeros
/// out of `stored` entries (CHOLMOD's relaxation: small blocks always, larger ones with
/// fewer zeros the wider they are).
fn relaxed(width: usize, zeros: usize, stored: usize) -> bool {
    let share = zeros as f64 / stored as f64;
    width <= 4 || (width <= 16 && share <= 0.8) || (width <= 48 && share <= 0.1) || share <= 0.05
}

impl Symbolic {
    /// Orders the matrix whose lower-triangle entries are `lower` and analyses the pattern.
    pub(crate) fn new(n: usize, lower: &[(u32, u32, f64)]) -> Result<Symbolic, FactorError> {
        let dissected = nested_dissection(&adjacency(n, lower)?.graph());
        let mut position = filled(0u32, n)?;
        let inverse = |order: &[u32], position: &mut [u32]| {
            for (k, &v) in order.iter().enumerate() {
                position[v as usize] = k as u32;
            }
        };
        inverse(&dissected, &mut position);
        let tree = elimination_tree(&Triangle::new(n, lower, &position, true)?)?;
        let order: Vec<u32> = postorder(&tree)?
            .iter()
            .map(|&k| dissected[k as usize])
            .collect();
        inverse(&order, &mut position);
        let upper = Triangle::new(n, lower, &position, true)?;
        let parent = elimination_tree(&upper)?;

        // Column counts (the diagonal included) from the rows' patterns.
        let mut counts = filled(1usize, n)?;
        let mut children = filled(0u32, n)?;
        let mut mark = filled(NONE, n)?;
        let mut stack = filled(0u32, n)?;
        for k in 0..n {
            let top = row_pattern(&upper, k, &parent, &mut mark, &mut stack)?;
            for &i in &stack[top..] {
                counts[i as usize] += 1;
            }
            if parent[k] != NONE {
                children[parent[k] as usize] += 1;
            }
        }

        // Runs of columns, each column's parent the next: a column joins the run before it
        // when it is its only child's parent and its pattern is the child's less the child
        // (a fundamental supernode), or when the explicit zeros that storing the run as one
        // block would add are few enough for `relaxed`. Either way a run's rows are its
        // columns and its last column's pattern below it.
        let mut first: Vec<u32> = Vec::new();
        let mut real = 0usize;
        for j in 0..n {
            let fundamental = j > 0
                && parent[j - 1] == j as u32
                && counts[j - 1] == counts[j] + 1
                && children[j] == 1;
            let merge = j > 0 && !fundamental && {
                // Judged one column at a time, as if the run ended at `j`.
                let f = *first.last().unwrap() as usize;
                let width = j + 1 - f;
                let rows = width + counts[j] - 1;
                let stored = width * rows - width * (width - 1) / 2;
                parent[j - 1] == j as u32
                    && relaxed(width, stored.saturating_sub(real + counts[j]), stored)
            };
            if j == 0 || !(fundamental || merge) {
                first.push(j as u32);
                real = 0;
            }
            real += counts[j];
        }
        first.push(n as u32);
        let supernodes = first.len() - 1;
        let mut supernode = filled(0u32, n)?;
        for s in 0..supernodes {
            supernode[first[s] as usize..first[s + 1] as usize].fill(s as u32);
        }

        // Each supernode's rows: its columns, then its last column's pattern below it.
        let mut row_starts = filled(0usize, supernodes + 1)?;
        let mut block_starts = filled(0usize, supernodes + 1)?;
        for s in 0..supernodes {
            let (f, l) = (first[s] as usize, first[s + 1] as usize);
            let rows = l - f + counts[l - 1] - 1;
            let block = rows.checked_mul(l - f).ok_or(FactorError::OutOfMemory)?;
            row_starts[s + 1] = row_starts[s] + rows;
            block_starts[s + 1] = block_starts[s]
                .checked_add(block)
                .ok_or(FactorError::OutOfMemory)?;
        }
        let mut rows = filled(0u32, row_starts[supernodes])?;
        let mut next: Vec<usize> = Vec::new();
        reserve(&mut next, supernodes)?;
        for s in 0..supernodes {
            let (f, l) = (first[s], first[s + 1]);
            let at = row_starts[s];
            for (k, c) in (f..l).enumerate() {
                rows[at + k] = c;
            }
            next.push(at + (l - f) as usize);
        }
        mark.fill(NONE);
        for k in 0..n {
            let top = row_pattern(&upper, k, &parent, &mut mark, &mut stack)?;
            for &i in &stack[top..] {
                let s = supernode[i as usize] as usize;
                if i + 1 == first[s + 1] {
                    rows[next[s]] = k as u32;
                    next[s] += 1;
                }
            }
        }
        Ok(Symbolic {
            order,
            position,
            first,
            row_starts,
            rows,
            block_starts,
            supernode,
        })
    }

    /// The number of unknowns.
    pub(crate) fn size(&self) -> usize {
        self.order.len()
    }

    /// The number of entries stored for `L` (its nonzeros and the supernodes' zeros).
    pub(crate) fn factor_size(&self) -> usize {
        *self.block_starts.last().unwrap()
    }

    fn supernodes(&self) -> usize {
        self.first.len() - 1
    }

    /// Supernode `s`'s first column, width, and rows.
    fn columns(&self, s: usize) -> (usize, usize, &[u32]) {
        let f = self.first[s] as usize;
        let rows = &self.rows[self.row_starts[s]..self.row_starts[s + 1]];
        (f, self.first[s + 1] as usize - f, rows)
    }

    /// Factors the matrix of `lower` (its pattern that of the analysed matrix, or part of it).
    pub(crate) fn factor(&self, lower: &[(u32, u32, f64)]) -> Result<Factor, FactorError> {
        let n = self.order.len();
        let a = Triangle::new(n, lower, &self.position, false)?;
        let mut blocks = filled(0.0, self.factor_size())?;
        // Where each row sits in the current supernode's rows.
        let mut local = filled(0u32, n)?;
        // Supernodes waiting to update supernode s: a list through `link` from `head[s]`,
        // each with `cursor`, the first of its rows not yet used.
        let supernodes = self.supernodes();
        let mut head = filled(NONE, supernodes)?;
        let mut link = filled(NONE, supernodes)?;
        let mut cursor = filled(0usize, supernodes)?;
        let mut product = Vec::new();
        for s in 0..supernodes {
            let (f, width, rows) = self.columns(s);
            let m = rows.len();
            for (i, &r) in rows.iter().enumerate() {
                local[r as usize] = i as u32;
            }
            let (done, rest) = blocks.split_at_mut(self.block_starts[s]);
            let block = &mut rest[..m * width];
            for j in 0..width {
                for (r, v) in a.column(f + j) {
                    let i = local[r as usize] as usize;
                    if i >= m || rows[i] != r {
                        return Err(FactorError::PatternDiffers);
                    }
                    block[j * m + i] += v;
                }
            }
            let mut waiting = head[s];
            while waiting != NONE {
                let d = waiting as usize;
                waiting = link[d];
                let (_, d_width, d_rows) = self.columns(d);
                let d_block = &done[self.block_starts[d]..self.block_starts[d + 1]];
                let start = cursor[d];
                let end = start + d_rows[start..].partition_point(|&r| (r as usize) < f + width);
                update(
                    block,
                    m,
                    &local,
                    f,
                    d_block,
                    d_width,
                    d_rows,
                    start,
                    end,
                    &mut product,
                )?;
                cursor[d] = end;
                if end < d_rows.len() {
                    let t = self.supernode[d_rows[end] as usize] as usize;
                    link[d] = head[t];
                    head[t] = d as u32;
                }
            }
            factor_block(block, m, width)?;
            cursor[s] = width;
            if width < m {
                let t = self.supernode[rows[width] as usize] as usize;
                link[s] = head[t];
                head[t] = s as u32;
            }
        }
        Ok(Factor { blocks })
    }

    /// Overwrites `b` with `A^-1 b`, `A` the matrix `factor` was made from.
    pub(crate) fn solve(&self, factor: &Factor, b: &mut [f64]) {
        let mut y: Vec<f64> = self.order.iter().map(|&v| b[v as usize]).collect();
        for s in 0..self.supernodes() {
            let (f, width, rows) = self.columns(s);
            let block = &factor.blocks[self.block_starts[s]..self.block_starts[s + 1]];
            let m = rows.len();
            for k in 0..width {
                let column = &block[k * m..(k + 1) * m];
                let yk = y[f + k] / column[k];
                y[f + k] = yk;
                for (&r, &l) in rows[k + 1..].iter().zip(&column[k + 1..]) {
                    y[r as usize] -= l * yk;
                }
            }
        }
        for s in (0..self.supernodes()).rev() {
            let (f, width, rows) = self.columns(s);
            let block = &factor.blocks[self.block_starts[s]..self.block_starts[s + 1]];
            let m = rows.len();
            for k in (0..width).rev() {
                let column = &block[k * m..(k + 1) * m];
                let mut yk = y[f + k];
                for (&r, &l) in rows[k + 1..].iter().zip(&column[k + 1..]) {
                    yk -= l * y[r as usize];
                }
                y[f + k] = yk / column[k];
            }
        }
        for (&v, yk) in self.order.iter().zip(y) {
            b[v as usize] = yk;
        }
    }
}

/// Subtracts from supernode `s`'s block (`m` rows, placed by `local`, columns from `f`) the
/// update of supernode `d`: `L_d[i] . L_d[j]` for its rows `i >= start` and `j` in
/// `start..end` (the rows that are columns of `s`), computed as a dense product first.
#[allow(clippy::too_many_arguments)]
fn update(
    block: &mut [f64],
    m: usize,
    local: &[u32],
    f: usize,
    d_block: &[f64],
    d_width: usize,
    d_rows: &[u32],
    start: usize,
    end: usize,
    product: &mut Vec<f64>,
) -> Result<(), FactorError> {
    let d_m = d_rows.len();
    let height = d_m - start;
    product.clear();
    reserve(product, height * (end - start))?;
    product.resize(height * (end - start), 0.0);
    for (jj, out) in product.chunks_exact_mut(height).enumerate() {
        let column = |t: usize| &d_block[t * d_m + start + jj..(t + 1) * d_m];
        subtract_columns(&mut out[jj..], d_width, column, -1.0);
    }
    for (jj, out) in product.chunks_exact(height).enumerate() {
        let column = &mut block[(d_rows[start + jj] as usize - f) * m..];
        for (&r, &p) in d_rows[start + jj..].iter().zip(&out[jj..]) {
            column[local[r as usize] as usize] -= p;
        }
    }
    Ok(())
}

/// Factors a supernode's block in place: `m` rows by `width` columns, the top square its
/// diagonal block (Cholesky), the rows below divided by its transpose. Left-looking, column
/// by column: each column takes the earlier ones' updates, then its pivot.
fn factor_block(block: &mut [f64], m: usize, width: usize) -> Result<(), FactorError> {
    for j in 0..width {
        let (done, rest) = block.split_at_mut(j * m);
        let target = &mut rest[j..m];
        subtract_columns(target, j, |k| &done[k * m + j..(k + 1) * m], 1.0);
        // A NaN pivot fails as well.
        if target[0].is_nan() || target[0] <= 0.0 {
            return Err(FactorError::NotPositiveDefinite);
        }
        let pivot = target[0].sqrt();
        target[0] = pivot;
        target[1..].iter_mut().for_each(|v| *v /= pivot);
    }
    Ok(())
}

/// `target -= sign * sum_k column(k) * column(k)[0]` over `k < count`, each column as long
/// as `target`: four columns a pass, so `target` is loaded and stored a quarter as often.
fn subtract_columns<'a>(
    target: &mut [f64],
    count: usize,
    column: impl Fn(usize) -> &'a [f64],
    sign: f64,
) {
    let mut k = 0;
    while k + 4 <= count {
        let c = [column(k), column(k + 1), column(k + 2), column(k + 3)];
        let a = c.map(|c| sign * c[0]);
        if a != [0.0; 4] {
            for (i, t) in target.iter_mut().enumerate() {
                *t -= c[0][i] * a[0] + c[1][i] * a[1] + c[2][i] * a[2] + c[3][i] * a[3];
            }
        }
        k += 4;
    }
    for k in k..count {
        let c = column(k);
        let a = sign * c[0];
        if a != 0.0 {
            for (t, &l) in target.iter_mut().zip(c) {
                *t -= l * a;
            }
        }
    }
}

/// The off-diagonal pattern of the matrix as a graph, each edge once per direction.
struct Adjacency {
    starts: Vec<usize>,
    neighbours: Vec<u32>,
}

impl Adjacency {
    fn graph(&self) -> Graph<'_> {
        Graph {
            starts: &self.starts,
            neighbours: &self.neighbours,
        }
    }
}

fn adjacency(n: usize, lower: &[(u32, u32, f64)]) -> Result<Adjacency, FactorError> {
    let mut starts = filled(0usize, n + 1)?;
    for &(r, c, _) in lower {
        if r != c {
            starts[r as usize + 1] += 1;
            starts[c as usize + 1] += 1;
        }
    }
    for k in 0..n {
        starts[k + 1] += starts[k];
    }
    let mut next = starts.clone();
    let mut neighbours = filled(0u32, starts[n])?;
    for &(r, c, _) in lower {
        if r != c {
            neighbours[next[r as usize]] = c;
            next[r as usize] += 1;
            neighbours[next[c as usize]] = r;
            next[c as usize] += 1;
        }
    }
    // Repeats (an edge given twice) dropped, each list compacted.
    let mut mark = filled(NONE, n)?;
    let mut out = 0;
    for v in 0..n {
        let first = out;
        for p in starts[v]..starts[v + 1] {
            let w = neighbours[p];
            if mark[w as usize] != v as u32 {
                mark[w as usize] = v as u32;
                neighbours[out] = w;
                out += 1;
            }
        }
        starts[v] = first;
    }
    starts[n] = out;
    neighbours.truncate(out);
    Ok(Adjacency { starts, neighbours })
}
