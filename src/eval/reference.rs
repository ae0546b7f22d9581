//! The exact float64 evaluation of SPEC.md: every line, every image that matters, two passes.
//!
//! This is the yardstick the fast evaluators are tested against. It is written for clarity,
//! not speed: it collects every term, finds the smallest exponent, then sums.

use crate::eval::gaussian::{for_each_image, least_image_exponent, nearest_offset, Exponent};
use crate::eval::online_sums::Term;
use crate::eval::sphere;
use crate::model::{
    sphere_point, sphere_tangents, LineGeometry, LineSet, Sample, Smoothness, Topology,
};
use glam::{DVec2, DVec3};

/// Images whose weight is below `exp(-REFERENCE_SLACK)` of the heaviest image (of any line)
/// are left out: `exp(-120)` is about 1e-52, far below what float64 can resolve in a sum. The
/// bound is relative to a term that is kept, as SPEC.md asks.
pub const REFERENCE_SLACK: f64 = 120.0;

/// Which periodic images the reference sums.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Images {
    /// Every image that matters: the exact surface.
    All,
    /// Only each line's nearest image: wrong where images matter, kept to show that they do.
    NearestOnly,
}

/// The exact surface and its derivatives at parameter point `q`.
pub fn evaluate(lines: &LineSet, smoothness: Smoothness, q: DVec2) -> Sample {
    evaluate_with(lines, smoothness, q, Images::All)
}

/// [`evaluate`] with a choice of images (the sphere has none).
pub fn evaluate_with(lines: &LineSet, smoothness: Smoothness, q: DVec2, images: Images) -> Sample {
    let topology = lines.topology();
    if topology == Topology::Sphere {
        let (s, frame) = (sphere_point(q), sphere_tangents(q));
        let terms: Vec<Term> = (0..lines.len())
            .map(|i| sphere::PreparedLine::new(lines, i, smoothness).term(s, &frame))
            .collect();
        return two_pass(&terms);
    }
    // Each line's form, nearest offset and least image exponent, found once.
    let found: Vec<(Exponent, DVec2, f64)> = lines
        .geometry()
        .iter()
        .map(|line| {
            let form = Exponent::new(line, smoothness);
            let r0 = nearest_offset(topology, q, line.mid);
            (form, r0, least_image_exponent(topology, &form, r0))
        })
        .collect();
    let weighted = |line: &LineGeometry, least: f64| least - line.weight.ln();
    let heaviest = lines
        .geometry()
        .iter()
        .zip(&found)
        .map(|(line, &(_, _, least))| weighted(line, least))
        .fold(f64::INFINITY, f64::min);
    let mut terms = Vec::new();
    for (line, &(form, r0, least)) in lines.geometry().iter().zip(&found) {
        // Images up to the line's least exponent plus what is left of the slack after the
        // heaviest image of any line.
        let slack = heaviest + REFERENCE_SLACK - weighted(line, least);
        let budget = least + slack.clamp(0.0, REFERENCE_SLACK);
        let slope = line.slope();
        let value_grad = [slope * line.dir.x, slope * line.dir.y];
        let ln_weight = line.weight.ln();
        let mut push = |r: DVec2| {
            terms.push(Term {
                exponent: form.at(r) - ln_weight,
                value: line.value(r.dot(line.dir)),
                value_grad,
                exponent_grad: form.gradient(r),
            })
        };
        match images {
            Images::All => for_each_image(topology, &form, r0, budget, push),
            Images::NearestOnly => push(r0),
        }
    }
    two_pass(&terms)
}

/// The weighted mean of the terms and its derivatives: find the smallest exponent, then sum.
fn two_pass(terms: &[Term]) -> Sample {
    // Shift by the smallest exponent so the largest weight is 1: never 0/0, for any sigma.
    let shift = terms
        .iter()
        .map(|t| t.exponent)
        .fold(f64::INFINITY, f64::min);
    let weights: Vec<f64> = terms.iter().map(|t| (shift - t.exponent).exp()).collect();
    let total: f64 = weights.iter().sum();
    let position = terms
        .iter()
        .zip(&weights)
        .map(|(t, w)| t.value * *w)
        .sum::<DVec3>()
        / total;
    // dF = sum w (dv_i - dE_i (v_i - F)) / sum w, centred on F so nothing large cancels.
    let derivative = |axis: usize| {
        terms
            .iter()
            .zip(&weights)
            .map(|(t, w)| (t.value_grad[axis] - (t.value - position) * t.exponent_grad[axis]) * *w)
            .sum::<DVec3>()
            / total
    };
    Sample {
        position,
        du: derivative(0),
        dv: derivative(1),
    }
}
