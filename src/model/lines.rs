//! Line segments with their parameter coordinates, validated once, and their per-line quantities.

use crate::model::bounding_box::bounds3;
use crate::model::error::{reserve, Error, Number};
use crate::model::planar_domain::PlanarDomain;
use crate::model::smoothness::Smoothness;
use crate::model::sphere_chart::{sphere_point, SPHERE_RADIUS};
use crate::model::topology::Topology;
use glam::{DVec2, DVec3};

/// One data line: 3-D endpoints and the parameter coordinates of those endpoints.
///
/// These are SPEC.md's `P1, P2, q1, q2`; the names follow the JS API (`p0`, `p1`, `uv0`, `uv1`).
/// A line with `uv0 == uv1` is a point, which is valid input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// First 3-D endpoint.
    pub p0: DVec3,
    /// Second 3-D endpoint.
    pub p1: DVec3,
    /// Parameter coordinates `(u, v)` of `p0`.
    pub uv0: DVec2,
    /// Parameter coordinates `(u, v)` of `p1`.
    pub uv1: DVec2,
}

/// The sigma-independent per-line quantities of SPEC.md.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineGeometry {
    /// Parameter midpoint `m`, wrapped into [0, 1) on periodic axes.
    pub mid: DVec2,
    /// Unit direction `d` in parameter space; `(1, 0)` for a point (any unit vector would do).
    pub dir: DVec2,
    /// Parameter length `L = |dq|`, with `dq` taken the short way round on periodic axes.
    pub length: f64,
    /// 3-D midpoint `Pm = (P1 + P2) / 2`.
    pub mid_point: DVec3,
    /// Half the 3-D difference, `dP = (P2 - P1) / 2`.
    pub half_delta: DVec3,
    /// Weight `W = 1 + |P2 - P1|` (eq. 16 with the square restored).
    pub weight: f64,
}

impl LineGeometry {
    /// Computes the per-line quantities of one line on a topology.
    pub fn new(line: &Line, topology: Topology) -> Self {
        let dq = topology.wrap_delta(line.uv1 - line.uv0);
        let length = dq.length();
        let dir = if length > 0.0 { dq / length } else { DVec2::X };
        let half_delta = (line.p1 - line.p0) * 0.5;
        LineGeometry {
            mid: topology.wrap_point(line.uv0 + dq * 0.5),
            dir,
            length,
            mid_point: (line.p0 + line.p1) * 0.5,
            half_delta,
            weight: 1.0 + 2.0 * half_delta.length(),
        }
    }

    /// Half the parameter length, `D = L / 2`.
    pub fn half_length(&self) -> f64 {
        0.5 * self.length
    }

    /// The standard deviation along the line, `sigma + stretch * L`.
    pub fn sigma_along(&self, smoothness: Smoothness) -> f64 {
        smoothness.sigma_along(self.length)
    }

    /// Change of the line's value per unit of `a` (distance along the line): `dP / D`,
    /// or zero for a point, whose value is constant.
    pub fn slope(&self) -> DVec3 {
        let half = self.half_length();
        if half > 0.0 {
            self.half_delta / half
        } else {
            DVec3::ZERO
        }
    }

    /// The line's linear value at signed distance `a` from its midpoint (eq. 12, extended
    /// past the endpoints): `Pm + (a / D) dP`, and `Pm` for a point.
    pub fn value(&self, along: f64) -> DVec3 {
        self.mid_point + self.slope() * along
    }
}

/// How far from its midpoint, in parameter units, a line's linear extension is evaluated at
/// most: across the unit square from a midpoint `|mid - centre|` away on the plane; on a
/// periodic axis the images summed reach some hundred periods along a line stretched as far
/// as the bounds allow; on the sphere, the chord across it.
fn reach(g: &LineGeometry, topology: Topology) -> f64 {
    match topology {
        Topology::Plane => (g.mid - DVec2::splat(0.5)).length() + 1.0,
        Topology::Cylinder | Topology::Torus => 1e3,
        Topology::Sphere => 2.0 * SPHERE_RADIUS,
    }
}

/// Refuses a line whose linear extension would leave the coordinates' range somewhere the
/// surface is evaluated: a 3-D length over a parameter length so small that the slope, times
/// the distance it is evaluated at, passes [`MAX_COORDINATE`] (past it the float32 output
/// overflows and the surface comes out infinite or NaN).
fn check_extension(
    i: usize,
    line: &Line,
    g: &LineGeometry,
    topology: Topology,
) -> Result<(), Error> {
    // The parameter length the evaluator divides by: the chord on the sphere.
    let length = match topology {
        Topology::Sphere => (sphere_point(line.uv1) - sphere_point(line.uv0)).length(),
        _ => g.length,
    };
    let delta = 2.0 * g.half_delta.length();
    if length <= 0.0 || delta == 0.0 {
        return Ok(());
    }
    let extent = delta / length * reach(g, topology);
    if extent > MAX_COORDINATE {
        return Err(Error::InvalidArgument {
            argument: "uv1",
            message: format!(
                "line {i}: its endpoints are {} apart in 3-D but {} apart in parameters, so \
                 its linear extension reaches {} across the domain, past the {} coordinates \
                 may reach; give its endpoints parameters farther apart or leave it out",
                Number(delta),
                Number(length),
                Number(extent),
                Number(MAX_COORDINATE)
            ),
        });
    }
    Ok(())
}

/// Flat coordinate arrays as the JS API takes them: `p0`, `p1` with 3 numbers per line,
/// `uv0`, `uv1` with 2, or no parameters at all for the planar parametrization.
#[derive(Clone, Copy, Debug, Default)]
pub struct LineArrays<'a> {
    /// First endpoints, `x, y, z` per line.
    pub p0: &'a [f64],
    /// Second endpoints, `x, y, z` per line.
    pub p1: &'a [f64],
    /// Parameters of the first endpoints, `u, v` per line, or `None`.
    pub uv0: Option<&'a [f64]>,
    /// Parameters of the second endpoints, `u, v` per line, or `None`.
    pub uv1: Option<&'a [f64]>,
}

impl LineArrays<'_> {
    /// Validates the arrays and builds the lines. Without `uv0`/`uv1`, the parameters come from
    /// x and y through `domain`, or through the lines' bounding box when `domain` is `None`
    /// (SPEC.md's eqs. 20-25).
    pub fn to_lines(&self, domain: Option<PlanarDomain>) -> Result<Vec<Line>, Error> {
        check_line_count(self.p0.len() / 3)?;
        let p0 = points3("p0", self.p0, None)?;
        let p1 = points3("p1", self.p1, Some(("p0", p0.len())))?;
        if p0.is_empty() {
            return Err(Error::NoLines);
        }
        let (uv0, uv1) = match (self.uv0, self.uv1) {
            (Some(a), Some(b)) => (
                points2("uv0", a, Some(("p0", p0.len())))?,
                points2("uv1", b, Some(("p0", p0.len())))?,
            ),
            (None, None) => {
                let domain = match domain {
                    Some(d) => d,
                    None => PlanarDomain::bounding(p0.iter().chain(&p1))?,
                };
                (domain.map(&p0), domain.map(&p1))
            }
            (Some(_), None) => {
                return Err(Error::MissingPair {
                    present: "uv0",
                    missing: "uv1",
                })
            }
            (None, Some(_)) => {
                return Err(Error::MissingPair {
                    present: "uv1",
                    missing: "uv0",
                })
            }
        };
        let mut lines = Vec::new();
        reserve(&mut lines, p0.len(), "p0")?;
        lines.extend((0..p0.len()).map(|i| Line {
            p0: p0[i],
            p1: p1[i],
            uv0: uv0[i],
            uv1: uv1[i],
        }));
        Ok(lines)
    }
}

/// The most lines a surface takes: 2^22 (4,194,304). A surface keeps about 400 bytes a line
/// (the lines, their per-line quantities and what the evaluators prepare), so this many take
/// 1.7 GB of wasm32's 4 GiB and leave room for the arrays they came in and the grids.
pub const MAX_LINES: usize = 1 << 22;

fn check_line_count(n: usize) -> Result<(), Error> {
    if n > MAX_LINES {
        return Err(Error::InvalidArgument {
            argument: "p0",
            message: format!(
                "{n} lines; at most {MAX_LINES} are taken (about 400 bytes each in memory)"
            ),
        });
    }
    Ok(())
}

/// The largest coordinate magnitude (1e30) lines and meshes may have: the output is float32
/// (largest 3.4e38), and the sums and derivatives behind it need the headroom.
pub const MAX_COORDINATE: f64 = 1e30;

/// Checks that every value is finite and within [`MAX_COORDINATE`]; `offset` is the index of
/// `values[0]` in the flat array the error names.
pub(crate) fn check_finite_at(
    argument: &'static str,
    values: &[f64],
    offset: usize,
) -> Result<(), Error> {
    match values
        .iter()
        .position(|v| !v.is_finite() || v.abs() > MAX_COORDINATE)
    {
        Some(i) => Err(Error::NotFinite {
            argument,
            index: offset + i,
            value: values[i],
        }),
        None => Ok(()),
    }
}

fn check_length(
    argument: &'static str,
    values: &[f64],
    stride: usize,
    lines: Option<(&'static str, usize)>,
) -> Result<(), Error> {
    if values.len() % stride != 0 {
        return Err(Error::NotMultiple {
            argument,
            len: values.len(),
            stride,
        });
    }
    if let Some((reference, n)) = lines {
        if values.len() != n * stride {
            return Err(Error::LengthMismatch {
                argument,
                len: values.len(),
                expected: n * stride,
                reference,
            });
        }
    }
    check_finite_at(argument, values, 0)
}

/// Flat `x, y, z` numbers as points: a whole number of them (`lines` of them when given, the
/// count of the named argument), every number finite.
pub(crate) fn points3(
    argument: &'static str,
    values: &[f64],
    lines: Option<(&'static str, usize)>,
) -> Result<Vec<DVec3>, Error> {
    check_length(argument, values, 3, lines)?;
    let mut points = Vec::new();
    reserve(&mut points, values.len() / 3, argument)?;
    points.extend(values.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])));
    Ok(points)
}

/// Flat `u, v` numbers as points, checked as [`points3`] checks.
pub(crate) fn points2(
    argument: &'static str,
    values: &[f64],
    lines: Option<(&'static str, usize)>,
) -> Result<Vec<DVec2>, Error> {
    check_length(argument, values, 2, lines)?;
    let mut points = Vec::new();
    reserve(&mut points, values.len() / 2, argument)?;
    points.extend(values.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])));
    Ok(points)
}

/// A validated, non-empty set of lines on a topology, with their per-line quantities.
#[derive(Clone, Debug)]
pub struct LineSet {
    lines: Vec<Line>,
    geometry: Vec<LineGeometry>,
    topology: Topology,
}

impl LineSet {
    /// Validates the lines (at least one, every coordinate finite) and computes their
    /// per-line quantities.
    ///
    /// ```
    /// use raglines::{Line, LineSet, Topology};
    /// use glam::{DVec2, DVec3};
    /// let line = Line { p0: DVec3::ZERO, p1: DVec3::X, uv0: DVec2::ZERO, uv1: DVec2::X };
    /// let set = LineSet::new(vec![line], Topology::Plane).unwrap();
    /// assert_eq!(set.len(), 1);
    /// assert_eq!(set.geometry()[0].weight, 2.0);
    /// ```
    pub fn new(lines: Vec<Line>, topology: Topology) -> Result<Self, Error> {
        if lines.is_empty() {
            return Err(Error::NoLines);
        }
        check_line_count(lines.len())?;
        for (i, line) in lines.iter().enumerate() {
            check_finite_at("p0", &line.p0.to_array(), 3 * i)?;
            check_finite_at("p1", &line.p1.to_array(), 3 * i)?;
            check_finite_at("uv0", &line.uv0.to_array(), 2 * i)?;
            check_finite_at("uv1", &line.uv1.to_array(), 2 * i)?;
        }
        let mut geometry = Vec::new();
        reserve(&mut geometry, lines.len(), "p0")?;
        geometry.extend(lines.iter().map(|l| LineGeometry::new(l, topology)));
        for (i, (line, g)) in lines.iter().zip(&geometry).enumerate() {
            check_extension(i, line, g, topology)?;
        }
        Ok(LineSet {
            lines,
            geometry,
            topology,
        })
    }

    /// Builds a line set from flat arrays (see [`LineArrays::to_lines`]).
    pub fn from_arrays(
        arrays: &LineArrays<'_>,
        topology: Topology,
        domain: Option<PlanarDomain>,
    ) -> Result<Self, Error> {
        LineSet::new(arrays.to_lines(domain)?, topology)
    }

    /// The number of lines, N (never zero).
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Always false: a line set holds at least one line.
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// The lines as given.
    pub fn lines(&self) -> &[Line] {
        &self.lines
    }

    /// The per-line quantities, in the order of [`LineSet::lines`].
    pub fn geometry(&self) -> &[LineGeometry] {
        &self.geometry
    }

    /// The topology of the parameter domain.
    pub fn topology(&self) -> Topology {
        self.topology
    }

    /// Corners of the 3-D bounding box of all endpoints.
    pub fn bounding_box(&self) -> (DVec3, DVec3) {
        bounds3(self.lines.iter().flat_map(|l| [l.p0, l.p1]))
    }

    /// Length of the bounding box's diagonal: the scale of SPEC.md's position tolerance.
    pub fn diagonal(&self) -> f64 {
        let (lo, hi) = self.bounding_box();
        (hi - lo).length()
    }
}
