//! Spreading a map's areas evenly by reweighted Tutte embeddings: Yoshizawa, Belyaev and
//! Seidel's stretch minimization ("A fast and simple stretch-minimizing mesh
//! parameterization", 2004), with a step control.
//!
//! Each round lowers the weights of the edges at vertices the last map squeezed and embeds
//! again. Every round is a Tutte embedding with positive weights, so none folds (in exact
//! arithmetic); each spreads the squeezed parts further. Full steps overshoot on meshes with
//! long protrusions, so each round steps from the best map so far by a power of its stretch:
//! the power grows after a round that lowers the energy and is halved after one that does not.

use super::TriangleMesh;

/// Rounds at most.
const ROUNDS: usize = 40;

/// The smallest step (power of the stretch) tried before the rounds stop.
const MIN_STEP: f64 = 0.05;

/// The rounds stop once one lowers the energy by less than this fraction.
const MIN_GAIN: f64 = 0.002;

/// How evenly a map spreads the mesh's area: its folded triangles (flat or turned over in the
/// domain), then the energy `sum of share_mesh^2 / share_domain` over the others, 1 where
/// every triangle keeps its share of the area and larger the more unequal the shares are.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Spread {
    pub(crate) folds: usize,
    pub(crate) energy: f64,
}

impl Spread {
    /// The spread of a map whose triangles have the signed areas `domain` in the domain,
    /// for triangles with the shares `share` of the mesh's area.
    pub(crate) fn of(domain: &[f64], share: &[f64]) -> Spread {
        let total: f64 = domain.iter().map(|v| v.max(0.0)).sum();
        let (mut folds, mut energy) = (0, 0.0);
        for (v, s) in domain.iter().zip(share) {
            if *v > 0.0 {
                energy += s * s * total / v;
            } else {
                folds += 1;
            }
        }
        Spread { folds, energy }
    }

    /// No spread at all: what any map is better than.
    pub(crate) const WORST: Spread = Spread {
        folds: usize::MAX,
        energy: f64::INFINITY,
    };

    pub(crate) fn better_than(&self, other: &Spread) -> bool {
        (self.folds, self.energy) < (other.folds, other.energy)
    }
}

/// Each triangle's share of the mesh's area.
pub(crate) fn shares(areas: &[f64]) -> Vec<f64> {
    let total: f64 = areas.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    areas.iter().map(|a| a / total).collect()
}

/// The best of the maps `embed` makes from reweighted `base` weights, with its spread.
/// `embed` maps the mesh with the weights it is given and returns the map and its
/// triangles' signed areas in the domain, or `None` where the solve failed.
pub(crate) fn reweighted<T>(
    mesh: &TriangleMesh,
    base: &[(u32, u32, f64)],
    share: &[f64],
    mut embed: impl FnMut(&[(u32, u32, f64)]) -> Option<(T, Vec<f64>)>,
) -> Option<(Spread, T)> {
    let n = mesh.positions.len();
    let mut weights = base.to_vec();
    let mut step: f64 = 1.0;
    // The factors of this round's weights; those of the best map so far, and its stretch.
    let mut factor = vec![1.0; n];
    let (mut best_factor, mut best_stretch) = (vec![1.0; n], vec![1.0; n]);
    let mut best: Option<(Spread, T)> = None;
    for _ in 0..ROUNDS {
        let Some((map, domain)) = embed(&weights) else {
            break;
        };
        let spread = Spread::of(&domain, share);
        if best.as_ref().is_none_or(|(b, _)| spread.better_than(b)) {
            best_stretch = vertex_stretch(mesh, &domain, share);
            best_factor.clone_from(&factor);
            // Energies compare maps with the same folds (theirs sums the unfolded
            // triangles): a round that unfolds some has gained, whatever its energy.
            let gain = best.as_ref().map_or(1.0, |(b, _)| {
                if spread.folds < b.folds {
                    1.0
                } else {
                    1.0 - spread.energy / b.energy
                }
            });
            best = Some((spread, map));
            step = (1.5 * step).min(1.0);
            if gain < MIN_GAIN {
                break;
            }
        } else {
            // Too far: back to the best factors, a shorter step.
            step *= 0.5;
            if step < MIN_STEP {
                break;
            }
        }
        // At most a factor of 4 a round, so that the solves stay well conditioned.
        for ((f, b), s) in factor.iter_mut().zip(&best_factor).zip(&best_stretch) {
            *f = b * s.clamp(0.25, 4.0).powf(step);
        }
        for (w, b) in weights.iter_mut().zip(base) {
            w.2 = b.2 / (factor[b.0 as usize] * factor[b.1 as usize]);
        }
    }
    best
}

/// How squeezed a map is at each vertex: the root mean square, over its triangles weighted
/// by mesh area, of `sqrt(share of the mesh / share of the domain)` (a length ratio; 1 where
/// areas are kept), from the triangles' signed areas `domain` in the domain.
pub(crate) fn vertex_stretch(mesh: &TriangleMesh, domain: &[f64], share: &[f64]) -> Vec<f64> {
    let total: f64 = domain.iter().map(|v| v.max(0.0)).sum();
    let mut sums = vec![(0.0, 0.0); mesh.positions.len()];
    for ((t, v), s) in mesh.triangles.iter().zip(domain).zip(share) {
        let ratio = s / (v.max(1e-300) / total);
        for &k in t {
            sums[k as usize].0 += s * ratio;
            sums[k as usize].1 += s;
        }
    }
    sums.iter()
        .map(|&(x, w)| {
            if w > 0.0 {
                (x / w).sqrt().clamp(1e-3, 1e3)
            } else {
                1.0
            }
        })
        .collect()
}
