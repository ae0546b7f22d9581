//! The float64 kernel: per-line coefficients prepared once per sigma, one pass per sample with
//! a running exponent shift (online softmax). It serves `evaluate_at`, the exact global sum
//! (tolerance 0), and the grid tiles the float32 kernel ([`crate::eval::tile_sums`]) refuses.
//!
//! Precision: the exponent of each term is formed in float64. Far from the lines at small
//! sigma the exponents are huge (1e8 at sigma = 1e-4) while the differences between them that
//! decide the weights are of order 1, so a float32 exponent would misweight the lines where
//! two of them compete; SPEC.md's 1e-5 position tolerance rules that out. Results are stored
//! as float32.

use crate::eval::culling::CullLine;
use crate::eval::gaussian::{for_each_image, least_image_exponent, nearest_offset, Exponent};
use crate::eval::online_sums::{OnlineSums, Term};
use crate::eval::tile_export::FLAT_LINE_WORDS;
use crate::model::error::reserve;
use crate::model::smoothness::inverse_square;
use crate::model::{Error, LineSet, Sample, Smoothness, Topology};
use core::f64::consts::LOG2_E;
use glam::{DVec2, DVec3};

/// Images weighing less than `exp(-KERNEL_SLACK)` (about 4e-18) of their line's heaviest image
/// are skipped; their total stays far below SPEC.md's tolerance for any N this crate serves.
pub const KERNEL_SLACK: f64 = 40.0;

/// One line's coefficients at one smoothness.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PreparedLine {
    pub(crate) mid: DVec2,
    pub(crate) dir: DVec2,
    pub(crate) form: Exponent,
    pub(crate) ln_weight: f64,
    pub(crate) mid_point: DVec3,
    pub(crate) slope: DVec3,
}

/// All lines' coefficients at one smoothness: rebuilt in O(N) when sigma or stretch change,
/// without touching the validated lines. `cull` holds the few numbers culling reads, packed
/// apart from the rest so its bound loops touch less memory.
#[derive(Clone, Debug)]
pub struct Prepared {
    topology: Topology,
    lines: Vec<PreparedLine>,
    line_terms: Vec<LineTerm>,
    cull: Vec<CullLine>,
    max_sigma_along: f64,
    sigma: f64,
}

impl Prepared {
    /// Prepares the lines for evaluation at `smoothness`; [`Error::OutOfMemory`] if the
    /// memory for them cannot be had.
    pub fn new(lines: &LineSet, smoothness: Smoothness) -> Result<Self, Error> {
        let n = lines.len();
        let (mut cull, mut lines_prepared, mut line_terms) = (Vec::new(), Vec::new(), Vec::new());
        reserve(&mut cull, n, "the culling bounds of the lines")?;
        reserve(&mut lines_prepared, n, "the prepared lines")?;
        reserve(&mut line_terms, n, "the prepared lines")?;
        let mut max_sigma_along = 0.0;
        for g in lines.geometry() {
            let sigma_along = g.sigma_along(smoothness);
            max_sigma_along = f64::max(max_sigma_along, sigma_along);
            let ln_weight = g.weight.ln();
            cull.push(CullLine::new(
                g.mid,
                g.dir,
                sigma_along,
                smoothness.sigma,
                ln_weight,
            ));
            lines_prepared.push(PreparedLine {
                mid: g.mid,
                dir: g.dir,
                form: Exponent::with_scales(g.dir, sigma_along, smoothness.sigma),
                ln_weight,
                mid_point: g.mid_point,
                slope: g.slope(),
            });
        }
        line_terms.extend(lines_prepared.iter().map(LineTerm::new));
        Ok(Prepared {
            topology: lines.topology(),
            line_terms,
            lines: lines_prepared,
            cull,
            max_sigma_along,
            sigma: smoothness.sigma,
        })
    }

    /// The topology of the lines.
    pub fn topology(&self) -> Topology {
        self.topology
    }

    /// The smoothness's sigma.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// `1 / sigma^2`.
    pub(crate) fn lambda(&self) -> f64 {
        inverse_square(self.sigma)
    }

    pub(crate) fn line(&self, i: usize) -> &PreparedLine {
        &self.lines[i]
    }

    pub(crate) fn lines(&self) -> &[PreparedLine] {
        &self.lines
    }

    /// The GPU's table of lines ([`crate::eval::tile_export::TileExport`]): per line
    /// `[quu, quv, qvv, dir.uv, slope.xyz, value_u.xyz, value_v.xyz, 0, 0]`, as the float32
    /// kernel's [`LineTerm`]s hold them.
    pub(crate) fn line_table(&self, out: &mut Vec<u32>) {
        out.clear();
        out.extend(self.line_terms.iter().flat_map(|l| {
            let [s, vu, vv] = [l.slope, l.value_u, l.value_v];
            let words: [u32; FLAT_LINE_WORDS] = [
                l.quu, l.quv, l.qvv, l.dir[0], l.dir[1], s[0], s[1], s[2], vu[0], vu[1], vu[2],
                vv[0], vv[1], vv[2], 0.0, 0.0,
            ]
            .map(f32::to_bits);
            words
        }));
    }

    /// The float32 kernel's per-line coefficients of line `i`.
    pub(crate) fn line_term(&self, i: usize) -> LineTerm {
        self.line_terms[i]
    }

    /// The number of lines.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// The lines' data for [`crate::eval::culling`].
    pub fn cull_lines(&self) -> &[CullLine] {
        &self.cull
    }

    /// The largest `sigma_along` of all lines.
    pub fn max_sigma_along(&self) -> f64 {
        self.max_sigma_along
    }

    /// The surface and its analytic derivatives at parameter point `q`: the exact global sum
    /// over every line.
    pub fn evaluate(&self, q: DVec2) -> Sample {
        let mut sums = OnlineSums::default();
        for line in &self.lines {
            self.add_line(&mut sums, line, q);
        }
        sums.finish()
    }

    /// [`Prepared::evaluate`] over the lines `subset` only (indices into the line set), as
    /// culling leaves them.
    pub fn evaluate_subset(&self, q: DVec2, subset: &[u32]) -> Sample {
        let mut sums = OnlineSums::default();
        for &i in subset {
            self.add_line(&mut sums, &self.lines[i as usize], q);
        }
        sums.finish()
    }

    fn add_line(&self, sums: &mut OnlineSums, line: &PreparedLine, q: DVec2) {
        let r0 = nearest_offset(self.topology, q, line.mid);
        if self.topology == Topology::Plane {
            sums.add(&line.term(r0));
        } else {
            // Within the slack of the line's heaviest image, which may lie periods away.
            let least = least_image_exponent(self.topology, &line.form, r0);
            let budget = least + KERNEL_SLACK;
            for_each_image(self.topology, &line.form, r0, budget, |r| {
                sums.add(&line.term(r))
            });
        }
    }
}

impl PreparedLine {
    /// The line's term at offset `r` from its midpoint (one periodic image).
    #[inline(always)]
    fn term(&self, r: DVec2) -> Term {
        let value = self.mid_point + self.slope * r.dot(self.dir);
        Term {
            exponent: self.form.at(r) - self.ln_weight,
            value,
            value_grad: [self.slope * self.dir.x, self.slope * self.dir.y],
            exponent_grad: self.form.gradient(r),
        }
    }
}

/// The float32 coefficients of a line that do not depend on the tile, in units of ln 2 where
/// they multiply the exponent (see [`Term`]): prepared once per sigma.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct LineTerm {
    /// The quadratic form.
    pub(super) quu: f32,
    pub(super) quv: f32,
    pub(super) qvv: f32,
    /// The line's unit direction: the offset along the line is `dir . d`.
    pub(super) dir: [f32; 2],
    /// Value per unit of offset along the line.
    pub(super) slope: [f32; 3],
    /// `slope * d_u` and `slope * d_v`, times `log2(e)` as the exponent's gradient is.
    pub(super) value_u: [f32; 3],
    pub(super) value_v: [f32; 3],
}

impl LineTerm {
    pub(crate) fn new(line: &PreparedLine) -> Self {
        let form = line.form;
        LineTerm {
            quu: (form.quu * LOG2_E) as f32,
            quv: (form.quv * LOG2_E) as f32,
            qvv: (form.qvv * LOG2_E) as f32,
            dir: line.dir.as_vec2().to_array(),
            slope: line.slope.as_vec3().to_array(),
            value_u: (line.slope * (line.dir.x * LOG2_E)).as_vec3().to_array(),
            value_v: (line.slope * (line.dir.y * LOG2_E)).as_vec3().to_array(),
        }
    }
}
