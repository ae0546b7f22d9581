//! Times raglines' sparse Cholesky (its own source files, included) against faer's and
//! against Jacobi-preconditioned conjugate gradients on the sphere map's Tutte system: a closed mesh (an OBJ file) punctured at its first triangle,
//! whose corners are fixed, with cotangent weights floored positive. The second argument
//! reweights the edges by a smooth factor per vertex over that many decades, as the later
//! reweighting rounds do, which makes the system worse conditioned.
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use std::time::Instant;

// raglines' factorization, compiled here from the crate's own files.
#[allow(dead_code)]
#[path = "../../../src/input/embedding/sparse/cholesky.rs"]
mod cholesky;
#[allow(dead_code)]
#[path = "../../../src/input/embedding/sparse/ordering.rs"]
mod ordering;

fn read_obj(path: &str) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let text = std::fs::read_to_string(path).unwrap();
    let (mut p, mut t) = (vec![], vec![]);
    for l in text.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        match w.first() {
            Some(&"v") => p.push([
                w[1].parse().unwrap(),
                w[2].parse().unwrap(),
                w[3].parse().unwrap(),
            ]),
            Some(&"f") => t.push([0, 1, 2].map(|k| w[k + 1].parse::<usize>().unwrap() - 1)),
            _ => {}
        }
    }
    (p, t)
}
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

struct Csr {
    starts: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    diag: Vec<f64>,
}
fn csr(n: usize, mut e: Vec<(usize, usize, f64)>) -> Csr {
    e.sort_unstable_by_key(|x| (x.0, x.1));
    let mut starts = vec![0; n + 1];
    let (mut cols, mut vals) = (vec![], vec![]);
    let mut diag = vec![0.0; n];
    for g in e.chunk_by(|a, b| (a.0, a.1) == (b.0, b.1)) {
        let v: f64 = g.iter().map(|x| x.2).sum();
        if g[0].0 == g[0].1 {
            diag[g[0].0] = v;
        }
        cols.push(g[0].1);
        vals.push(v);
        starts[g[0].0 + 1] += 1;
    }
    for r in 0..n {
        starts[r + 1] += starts[r];
    }
    Csr {
        starts,
        cols,
        vals,
        diag,
    }
}
fn pcg(a: &Csr, b: &[f64], x: &mut [f64], tol: f64) -> usize {
    let n = b.len();
    let mul = |x: &[f64], o: &mut [f64]| {
        for r in 0..n {
            o[r] = (a.starts[r]..a.starts[r + 1])
                .map(|k| a.vals[k] * x[a.cols[k]])
                .sum();
        }
    };
    let d = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
    let mut r = vec![0.0; n];
    mul(x, &mut r);
    for k in 0..n {
        r[k] = b[k] - r[k];
    }
    let mut z: Vec<f64> = r.iter().zip(&a.diag).map(|(r, d)| r / d).collect();
    let mut p = z.clone();
    let mut q = vec![0.0; n];
    let mut rz = d(&r, &z);
    let goal = tol * d(b, b).sqrt();
    for it in 0..20 * n {
        if d(&r, &r).sqrt() <= goal {
            return it;
        }
        mul(&p, &mut q);
        let al = rz / d(&p, &q);
        for k in 0..n {
            x[k] += al * p[k];
            r[k] -= al * q[k];
        }
        for k in 0..n {
            z[k] = r[k] / a.diag[k];
        }
        let rn = d(&r, &z);
        let be = rn / rz;
        rz = rn;
        for k in 0..n {
            p[k] = z[k] + be * p[k];
        }
    }
    20 * n
}

fn main() {
    let path = std::env::args().nth(1).unwrap();
    let spread: f64 = std::env::args().nth(2).map_or(0.0, |s| s.parse().unwrap());
    let (p, t) = read_obj(&path);
    let n = p.len();
    // Cotangent weights floored positive; the first triangle removed and its corners fixed.
    let mut w = std::collections::HashMap::new();
    for tri in &t[1..] {
        for k in 0..3 {
            let (i, j, o) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
            let (u, v) = (sub(p[i], p[o]), sub(p[j], p[o]));
            let c = dot(u, v) / (dot(cross(u, v), cross(u, v)).sqrt().max(1e-300));
            *w.entry((i.min(j), i.max(j))).or_insert(0.0) += 0.5 * c;
        }
    }
    // Reweighting as later rounds do: a smooth factor per vertex over `spread` decades.
    let factor: Vec<f64> = p
        .iter()
        .map(|q| 10f64.powf(spread * (q[0] * 1.3 + q[2]).sin()))
        .collect();
    let fixed: Vec<Option<[f64; 2]>> = (0..n)
        .map(|v| {
            t[0].iter().position(|&c| c == v).map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 3.0;
                [a.cos(), -a.sin()]
            })
        })
        .collect();
    let mut index = vec![usize::MAX; n];
    let mut m = 0;
    for v in 0..n {
        if fixed[v].is_none() {
            index[v] = m;
            m += 1;
        }
    }
    let mut entries = vec![];
    let mut rhs = vec![[0.0; 2]; m];
    for (&(i, j), &c) in &w {
        let c = c.max(1e-3) / (factor[i] * factor[j]);
        for (a, b) in [(i, j), (j, i)] {
            if index[a] == usize::MAX {
                continue;
            }
            entries.push((index[a], index[a], c));
            match fixed[b] {
                Some(q) => {
                    rhs[index[a]][0] += c * q[0];
                    rhs[index[a]][1] += c * q[1];
                }
                None => entries.push((index[a], index[b], -c)),
            }
        }
    }
    println!(
        "{path}: {n} vertices, {m} unknowns, {} entries, spread {spread}",
        entries.len()
    );
    let a = csr(m, entries.clone());
    let b: Vec<Vec<f64>> = (0..2).map(|d| rhs.iter().map(|r| r[d]).collect()).collect();
    let s = Instant::now();
    let mut xs = vec![];
    let mut its = vec![];
    for d in 0..2 {
        let mut x = vec![0.0; m];
        its.push(pcg(&a, &b[d], &mut x, 1e-11));
        xs.push(x);
    }
    println!(
        "pcg jacobi 1e-11, 2 rhs from zero: {:.3} s, iterations {:?}",
        s.elapsed().as_secs_f64(),
        its
    );
    let triplets: Vec<Triplet<usize, usize, f64>> = entries
        .iter()
        .filter(|e| e.0 >= e.1)
        .map(|e| Triplet::new(e.0, e.1, e.2))
        .collect();
    let s = Instant::now();
    let mat = SparseColMat::<usize, f64>::try_new_from_triplets(m, m, &triplets).unwrap();
    let t_build = s.elapsed().as_secs_f64();
    let s = Instant::now();
    let sym = SymbolicLlt::try_new(mat.symbolic(), Side::Lower).unwrap();
    let t_sym = s.elapsed().as_secs_f64();
    let s = Instant::now();
    let llt = Llt::try_new_with_symbolic(sym.clone(), mat.as_ref(), Side::Lower).unwrap();
    let t_num = s.elapsed().as_secs_f64();
    let s = Instant::now();
    let mut r = Mat::<f64>::zeros(m, 2);
    for d in 0..2 {
        for k in 0..m {
            r[(k, d)] = b[d][k];
        }
    }
    llt.solve_in_place(r.as_mut());
    let t_solve = s.elapsed().as_secs_f64();
    let diff = (0..2)
        .flat_map(|d| (0..m).map(move |k| (d, k)))
        .map(|(d, k)| (r[(k, d)] - xs[d][k]).abs())
        .fold(0.0, f64::max);
    // residual of the Cholesky solve
    let mut res: f64 = 0.0;
    for d in 0..2 {
        let x: Vec<f64> = (0..m).map(|k| r[(k, d)]).collect();
        let mut o = vec![0.0; m];
        for row in 0..m {
            o[row] = (a.starts[row]..a.starts[row + 1])
                .map(|k| a.vals[k] * x[a.cols[k]])
                .sum();
        }
        let rr = o
            .iter()
            .zip(&b[d])
            .map(|(o, b)| (o - b) * (o - b))
            .sum::<f64>()
            .sqrt()
            / b[d].iter().map(|x| x * x).sum::<f64>().sqrt();
        res = res.max(rr);
    }
    let nnz_faer = faer::sparse::linalg::cholesky::factorize_symbolic_cholesky(
        mat.symbolic(),
        Side::Lower,
        Default::default(),
        Default::default(),
    )
    .unwrap()
    .len_val();
    let lower: Vec<(u32, u32, f64)> = entries
        .iter()
        .filter(|e| e.0 >= e.1)
        .map(|e| (e.0 as u32, e.1 as u32, e.2))
        .collect();
    let s = Instant::now();
    let ours = cholesky::Symbolic::new(m, &lower).unwrap();
    let o_sym = s.elapsed().as_secs_f64();
    let s = Instant::now();
    let factor = ours.factor(&lower).unwrap();
    let o_num = s.elapsed().as_secs_f64();
    let s = Instant::now();
    let mut ox = b.clone();
    for x in &mut ox {
        ours.solve(&factor, x);
    }
    let o_solve = s.elapsed().as_secs_f64();
    let o_diff = (0..2)
        .flat_map(|d| (0..m).map(move |k| (d, k)))
        .map(|(d, k)| (r[(k, d)] - ox[d][k]).abs())
        .fold(0.0, f64::max);
    println!(
        "raglines llt: symbolic {o_sym:.3} s, numeric {o_num:.3} s, 2 solves {o_solve:.4} s; \
         nonzeros {} (faer {nnz_faer}); max |x_raglines - x_faer| {o_diff:.1e}",
        ours.factor_size()
    );
    println!("faer llt: matrix {:.3} s, symbolic {:.3} s, numeric {:.3} s, 2 solves {:.4} s; max |x_llt - x_pcg| {:.1e}, rel residual {:.1e}", t_build, t_sym, t_num, t_solve, diff, res);
}
