//! As-rigid-as-possible flattening with a free boundary (Liu, Zhang, Xu, Gotsman and
//! Gortler, "A local/global approach to mesh parameterization", 2008), kept fold-free: each
//! global step is taken only as far as no triangle turns over.

use super::sparse::Cholesky;
use super::TriangleMesh;
use glam::{DMat2, DVec2};

/// Local/global rounds at most.
const ROUNDS: usize = 10;

/// Improves the fold-free parameters `uv` of a disk-like `mesh` towards an isometry,
/// boundary free; every triangle that is positively oriented in `uv` stays so.
pub(crate) fn arap(mesh: &TriangleMesh, uv: &mut [DVec2]) {
    let n = uv.len();
    if n < 3 || mesh.triangles.is_empty() {
        return;
    }
    // Each triangle in a 2-D frame of its own (an isometric copy), and its cotangents.
    let frames: Vec<[DVec2; 3]> = mesh.triangles.iter().map(|t| flat(mesh, t)).collect();
    let cotangents: Vec<[f64; 3]> = frames.iter().map(cotangents).collect();
    // The cotangent Laplacian with vertex 0 pinned: symmetric positive definite.
    let pinned = mesh.triangles[0][0] as usize;
    let mut entries = Vec::with_capacity(12 * mesh.triangles.len());
    // The pinned vertex's terms in its neighbours' rows, moved to the right-hand side.
    let mut to_pinned = Vec::new();
    for (t, cot) in mesh.triangles.iter().zip(&cotangents) {
        for k in 0..3 {
            let (i, j) = (t[k] as usize, t[(k + 1) % 3] as usize);
            let w = 0.5 * cot[(k + 2) % 3];
            for (a, b) in [(i, j), (j, i)] {
                if a != pinned {
                    entries.push((a as u32, a as u32, w));
                    if b != pinned {
                        entries.push((a as u32, b as u32, -w));
                    } else {
                        to_pinned.push((a, w));
                    }
                }
            }
        }
    }
    entries.push((pinned as u32, pinned as u32, 1.0));
    // One factorization serves every round: the matrix depends on the mesh alone.
    let Ok(matrix) = Cholesky::factor(n, &entries, None) else {
        return;
    };
    let signs: Vec<f64> = mesh.triangles.iter().map(|t| signed_area(uv, t)).collect();
    let mut previous = energy(mesh, &frames, &cotangents, uv);
    for _ in 0..ROUNDS {
        // Local step: the rotation nearest each triangle's map from its frame.
        let rotations: Vec<DMat2> = mesh
            .triangles
            .iter()
            .zip(&frames)
            .zip(&cotangents)
            .map(|((t, x), cot)| nearest_rotation(covariance(uv, t, x, cot)))
            .collect();
        // Global step: the parameters that best follow the rotated frames.
        let mut rhs = vec![DVec2::ZERO; n];
        for ((t, x), (cot, r)) in mesh
            .triangles
            .iter()
            .zip(&frames)
            .zip(cotangents.iter().zip(&rotations))
        {
            for k in 0..3 {
                let (i, j) = (k, (k + 1) % 3);
                let w = 0.5 * cot[(k + 2) % 3];
                let d = *r * (x[i] - x[j]);
                rhs[t[i] as usize] += w * d;
                rhs[t[j] as usize] -= w * d;
            }
        }
        for &(a, w) in &to_pinned {
            rhs[a] += w * uv[pinned];
        }
        rhs[pinned] = uv[pinned];
        let mut target = uv.to_vec();
        for d in 0..2 {
            let mut x: Vec<f64> = rhs.iter().map(|r| r[d]).collect();
            matrix.solve(&mut x);
            for (p, xk) in target.iter_mut().zip(x) {
                p[d] = xk;
            }
        }
        // As far towards it as keeps every triangle the way it was turned.
        let mut step = 1.0;
        let mut moved = false;
        for _ in 0..12 {
            let candidate: Vec<DVec2> = uv
                .iter()
                .zip(&target)
                .map(|(a, b)| *a + step * (*b - *a))
                .collect();
            let kept = mesh
                .triangles
                .iter()
                .zip(&signs)
                .all(|(t, s)| signed_area(&candidate, t) * s.signum() > 0.0);
            if kept {
                let e = energy(mesh, &frames, &cotangents, &candidate);
                if e < previous {
                    uv.copy_from_slice(&candidate);
                    moved = previous - e > 1e-4 * previous;
                    previous = e;
                }
                break;
            }
            step *= 0.5;
        }
        if !moved {
            break;
        }
    }
}

/// Triangle `t` of `mesh` laid flat: its first corner at the origin, its first edge along x.
fn flat(mesh: &TriangleMesh, t: &[u32; 3]) -> [DVec2; 3] {
    let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
    let (ab, ac) = (b - a, c - a);
    let x = ab.length().max(f64::MIN_POSITIVE);
    let e1 = ab / x;
    let along = ac.dot(e1);
    let across = (ac - along * e1).length();
    [DVec2::ZERO, DVec2::new(x, 0.0), DVec2::new(along, across)]
}

/// The cotangent of each corner's angle (corner k faces edge k+1 -> k+2).
fn cotangents(x: &[DVec2; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| {
        let (o, p, q) = (x[k], x[(k + 1) % 3], x[(k + 2) % 3]);
        let (u, v) = (p - o, q - o);
        u.dot(v) / u.perp_dot(v).abs().max(1e-300)
    })
}

fn signed_area(uv: &[DVec2], t: &[u32; 3]) -> f64 {
    let [a, b, c] = t.map(|v| uv[v as usize]);
    (b - a).perp_dot(c - a)
}

/// `sum of cot * (u_i - u_j) (x_i - x_j)^T` over triangle `t`'s edges: the matrix whose
/// nearest rotation maps its frame `x` closest to its parameters.
fn covariance(uv: &[DVec2], t: &[u32; 3], x: &[DVec2; 3], cot: &[f64; 3]) -> DMat2 {
    let mut s = DMat2::ZERO;
    for k in 0..3 {
        let (i, j) = (k, (k + 1) % 3);
        let du = uv[t[i] as usize] - uv[t[j] as usize];
        let dx = x[i] - x[j];
        s += cot[(k + 2) % 3] * DMat2::from_cols(du * dx.x, du * dx.y);
    }
    s
}

/// The rotation nearest `s` (polar decomposition in 2-D).
fn nearest_rotation(s: DMat2) -> DMat2 {
    let (a, b) = (s.x_axis.x + s.y_axis.y, s.x_axis.y - s.y_axis.x);
    let norm = (a * a + b * b).sqrt();
    if norm > 0.0 {
        let (c, sn) = (a / norm, b / norm);
        DMat2::from_cols(DVec2::new(c, sn), DVec2::new(-sn, c))
    } else {
        DMat2::IDENTITY
    }
}

/// The ARAP energy: how far each triangle's map is from a rotation, weighted by cotangents.
fn energy(
    mesh: &TriangleMesh,
    frames: &[[DVec2; 3]],
    cotangents: &[[f64; 3]],
    uv: &[DVec2],
) -> f64 {
    let mut e = 0.0;
    for ((t, x), cot) in mesh.triangles.iter().zip(frames).zip(cotangents) {
        let r = nearest_rotation(covariance(uv, t, x, cot));
        for k in 0..3 {
            let (i, j) = (k, (k + 1) % 3);
            let du = uv[t[i] as usize] - uv[t[j] as usize];
            e += 0.5 * cot[(k + 2) % 3] * (du - r * (x[i] - x[j])).length_squared();
        }
    }
    e
}
