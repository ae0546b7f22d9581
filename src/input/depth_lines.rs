//! Linear features of a depth image (discontinuities, creases, the border) as 3-D lines.
//!
//! [`detect_depth_lines`] turns a [`DepthMap`] into [`Line`]s whose surface recovers the
//! scene (the paper's Fig. 3). Its steps, with the [`DepthLineOptions`] that steer them:
//!
//! 1. **Discontinuities.** Between two 4-neighbouring pixels with data, a jump is the change of
//!    depth beyond what the neighbouring differences on either side predict (the smaller of
//!    the two excesses), so a steep but smooth surface gives none. It counts when it exceeds
//!    `jump_threshold` times the nearer depth: relative, because depth noise and quantisation
//!    grow with distance in real sensors and because the lines then do not depend on the unit
//!    of depth (scaling every depth scales the lines' z and changes nothing else).
//! 2. **Which side gives lines.** Both: the nearer pixel of a jump (the occluding edge) and the
//!    farther one (where the hidden surface disappears), one pixel apart. The surface fitted to
//!    the lines then jumps between them; with the near side alone, the far surface next to an
//!    object would borrow the object's depth (`far_side: false` shows it: tests/suite/depth.rs).
//!    A pixel with data next to one without data is an edge of its surface too.
//! 3. **Creases.** Where no jump or missing data lies within `crease_radius` pixels, a plane is
//!    fitted by least squares on each side of the pixel (left/right and above/below, windows of
//!    `(crease_radius + 1) x (2 crease_radius + 1)` pixels that share the pixel's column or
//!    row); a crease is a pixel where the two normals differ by more than `crease_angle` and by
//!    no less than at its neighbours along that axis (non-maximum suppression). Angles are
//!    measured in (column, row, depth) space as given: scale depth to pixel units for them to
//!    be the scene's angles. Creases stop `crease_radius` pixels short of discontinuities and
//!    of the image border, which the lines of steps 2 and 5 cover.
//! 4. **Chains.** Pixels are grouped into surfaces (4-neighbours with data and no jump between
//!    them); edge pixels are thinned to one-pixel chains (Zhang-Suen) and linked through
//!    8-neighbours of the same surface only, so the near and far chains of a jump, though
//!    adjacent, stay apart. A chain that ends next to another joins it (junctions).
//! 5. **Border.** With `border: true`, the pixels along the image border are chains too (cut
//!    where a jump or missing data crosses the border), so the surface does not extrapolate
//!    past the last interior line at the edges of the image.
//! 6. **Interior lines.** Every `fill_spacing` pixels, each row and column gives chains too,
//!    one per run of pixels on one surface. Edges alone do not recover a face: at small sigma
//!    each pixel takes the value of the line whose Gaussian is largest there, which far from
//!    every line is the one whose *extension* passes nearest (a line's Gaussian reaches along
//!    it in proportion to its length), often another surface's edge. Measured on the test
//!    scene: 90th-percentile depth error 10 % to 80 % of the depth range with edges alone,
//!    under 1 % with interior lines every 8 pixels.
//! 7. **Straight pieces.** Each chain is split recursively at its farthest pixel from the chord
//!    while that pixel is more than `straightness` pixels off in the image or more than
//!    `depth_tolerance` times its depth off the chord's linear depth (a straight image line
//!    across a crease bends in depth).
//! 8. **Segments.** Each piece is fitted by least squares: the image line by orthogonal
//!    regression of its pixels' (x, y), the depth as a linear function of the position along
//!    that line (the image positions are exact to a pixel, the depth is the measurement);
//!    the segment spans its pixels' projections. Pieces shorter than `min_length` pixels are
//!    dropped, and longer than `max_length` cut into equal parts (so that no line reaches far
//!    past its ends).
//!
//! Coordinates: a line's 3-D endpoints are `x = column`, `y = height - 1 - row` (y up) and
//! `z = depth` (orthographic, in pixel units with depth as given), and its parameters are
//! `uv = (x / (width - 1), y / (height - 1))`, proportional to the image coordinates as in the
//! paper's Fig. 3. Fitting [`Surface`](crate::Surface) on [`Topology::Plane`](crate::Topology)
//! to them and evaluating the grid `(width, height)` gives the surface at every pixel. Sigma
//! about half a pixel (`0.5 / (width - 1)`) keeps the jumps sharp; a stretch of about 0.1
//! rather than the default 0.5 keeps each line's reach past its ends short (tests/suite/depth.rs
//! uses both).

use crate::input::gray_image::{GrayImage, MAX_PIXELS};
use crate::model::error::check_positive;
use crate::model::{Error, Line};
use glam::{DVec2, DVec3};

/// A depth image: one depth per pixel, row-major, top row first.
///
/// No data: a depth that is NaN, zero or negative (sensors report 0 or NaN where they saw
/// nothing). Such pixels give no lines and bound the surfaces around them.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthMap {
    width: usize,
    height: usize,
    depth: Vec<f64>,
}

/// Whether a depth is data (finite and > 0) rather than a hole.
fn has_data(depth: f64) -> bool {
    depth.is_finite() && depth > 0.0
}

impl DepthMap {
    /// A depth map of `width x height` pixels, `depth[row * width + column]`, top row first.
    ///
    /// Errors name the argument: `width` or `height` below 2 (a pixel's uv divides by
    /// `width - 1`), `depth` whose length is not `width * height`, an infinite depth (use NaN
    /// or 0 for no data), or no pixel with data at all.
    pub fn new(depth: Vec<f64>, width: usize, height: usize) -> Result<Self, Error> {
        for (argument, n) in [("width", width), ("height", height)] {
            if n < 2 {
                return Err(Error::InvalidArgument {
                    argument,
                    message: format!(
                        "{n} pixels; a depth map needs at least 2 (uv = column / (width - 1))"
                    ),
                });
            }
        }
        let expected = width.checked_mul(height).ok_or(Error::InvalidArgument {
            argument: "width",
            message: format!("{width} x {height} pixels overflow the address space"),
        })?;
        if expected > MAX_PIXELS {
            return Err(Error::InvalidArgument {
                argument: "width",
                message: format!(
                    "{width} x {height} pixels; depth maps of at most {MAX_PIXELS} pixels \
                     (2048 x 2048) are read, so that their lines and surface fit in memory"
                ),
            });
        }
        if depth.len() != expected {
            return Err(Error::InvalidArgument {
                argument: "depth",
                message: format!(
                    "{} values for {width} x {height} pixels (expected width * height = {expected})",
                    depth.len()
                ),
            });
        }
        if let Some(k) = depth.iter().position(|v| v.is_infinite()) {
            return Err(Error::InvalidArgument {
                argument: "depth",
                message: format!(
                    "depth at column {}, row {} is {}; use NaN or 0 for no data",
                    k % width,
                    k / width,
                    depth[k]
                ),
            });
        }
        if !depth.iter().any(|&v| has_data(v)) {
            return Err(Error::InvalidArgument {
                argument: "depth",
                message: "no pixel has data (every depth is NaN, 0 or negative)".into(),
            });
        }
        Ok(DepthMap {
            width,
            height,
            depth,
        })
    }

    /// A depth map from a grayscale image: depth = sample value `* scale`, so a sample of 0
    /// (and a NaN, a transparent pixel) has no data. `scale` must be finite and > 0.
    pub fn from_image(image: &GrayImage, scale: f64) -> Result<Self, Error> {
        check_positive("scale", scale)?;
        if image.values.len() != image.width.saturating_mul(image.height) {
            return Err(Error::InvalidArgument {
                argument: "image",
                message: format!(
                    "{} values for {} x {} pixels",
                    image.values.len(),
                    image.width,
                    image.height
                ),
            });
        }
        let depth = image.values.iter().map(|&v| v * scale).collect();
        DepthMap::new(depth, image.width, image.height)
    }

    /// Pixels per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The depths, `depth[row * width + column]`.
    pub fn depth(&self) -> &[f64] {
        &self.depth
    }

    /// The depth at a pixel, or `None` where it has no data or lies outside the image.
    pub fn at(&self, column: usize, row: usize) -> Option<f64> {
        if column >= self.width || row >= self.height {
            return None;
        }
        Some(self.depth[row * self.width + column]).filter(|&d| has_data(d))
    }
}

/// The parameters of [`detect_depth_lines`]; the module documentation says what each steers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthLineOptions {
    /// A jump between neighbouring pixels is a discontinuity when it exceeds this fraction of
    /// the nearer depth. Default 0.02 (2 %): above the noise of common sensors at their range,
    /// below the gaps between objects. Finite, > 0.
    pub jump_threshold: f64,
    /// The least change of surface normal, in degrees, that makes a crease. Default 20.
    /// From 0 to 180; 180 finds no creases.
    pub crease_angle: f64,
    /// Half the size of the windows the normals are fitted on, in pixels. Default 3 (windows of
    /// 4 x 7 pixels): larger resists noise better and misses creases nearer than that to a
    /// discontinuity. From 1 to 64.
    pub crease_radius: usize,
    /// How far, in pixels, a chain may stray from the straight segment that replaces it.
    /// Default 1. Finite, > 0.
    pub straightness: f64,
    /// How far a chain's depth may stray from the segment's linear depth, as a fraction of the
    /// depth. Default 0.01. Finite, > 0.
    pub depth_tolerance: f64,
    /// Segments shorter than this, in pixels, are dropped. Default 3. Finite, >= 0.
    pub min_length: f64,
    /// Segments longer than this, in pixels, are cut into equal parts no longer than it.
    /// Default 8: a line's Gaussian reaches along it in proportion to its length
    /// (`sigma + stretch L`), and a long line's reach past its ends would carry its depth
    /// across neighbouring surfaces. At least 1; infinity cuts nothing.
    pub max_length: f64,
    /// Interior lines: every this many pixels, the rows and columns through each surface
    /// give lines too (cut at discontinuities and depth kinks like any chain). Default 8;
    /// 0 gives none (the features alone, to look at). Without them the surface inside a face
    /// is whatever line is nearest across, often the extension of another surface's edge.
    pub fill_spacing: usize,
    /// Lines on the far side of discontinuities too, not only on the occluding side.
    /// Default true (see the module documentation).
    pub far_side: bool,
    /// Lines along the image border. Default true.
    pub border: bool,
}

impl Default for DepthLineOptions {
    fn default() -> Self {
        DepthLineOptions {
            jump_threshold: 0.02,
            crease_angle: 20.0,
            crease_radius: 3,
            straightness: 1.0,
            depth_tolerance: 0.01,
            min_length: 3.0,
            max_length: 8.0,
            fill_spacing: 8,
            far_side: true,
            border: true,
        }
    }
}

impl DepthLineOptions {
    /// Returns `self` if every field is in its documented range, else the error naming it.
    pub fn validated(self) -> Result<Self, Error> {
        check_positive("jump_threshold", self.jump_threshold)?;
        check_positive("straightness", self.straightness)?;
        check_positive("depth_tolerance", self.depth_tolerance)?;
        let ranges = [
            (
                "crease_angle",
                self.crease_angle,
                0.0,
                180.0,
                "from 0 to 180",
            ),
            (
                "crease_radius",
                self.crease_radius as f64,
                1.0,
                64.0,
                "an integer from 1 to 64",
            ),
            (
                "min_length",
                self.min_length,
                0.0,
                f64::MAX,
                "a finite number >= 0",
            ),
            (
                "max_length",
                self.max_length,
                1.0,
                f64::INFINITY,
                "a number >= 1 (infinity cuts nothing)",
            ),
        ];
        for (name, value, min, max, requirement) in ranges {
            if !(value >= min && value <= max) {
                return Err(Error::InvalidParameter {
                    name,
                    value,
                    requirement,
                });
            }
        }
        Ok(self)
    }
}

/// Finds the linear features of a depth map and returns them as 3-D lines with uv from pixel
/// coordinates (the module documentation gives the method and the coordinates).
///
/// The result may be empty (a smooth image with `border: false`); the lines come in no
/// particular order. Errors only on invalid `options`.
pub fn detect_depth_lines(
    depth: &DepthMap,
    options: &DepthLineOptions,
) -> Result<Vec<Line>, Error> {
    let options = options.validated()?;
    let image = Pixels::new(depth);
    let jumps = image.jumps(options.jump_threshold);
    let surface = image.surfaces(&jumps);
    let (mut edge, rough) = image.discontinuity_pixels(&jumps, options.far_side);
    if options.crease_angle < 180.0 {
        image.mark_creases(&rough, &mut edge, options);
    }
    thin(&image, &mut edge, &surface);
    let mut chains = trace_chains(&image, &edge, &surface);
    if options.border {
        chains.extend(border_chains(&image, &surface));
    }
    if options.fill_spacing > 0 {
        chains.extend(fill_chains(&image, &surface, options.fill_spacing));
    }
    let mut lines = Vec::new();
    for chain in &chains {
        let points: Vec<DVec3> = chain.iter().map(|&k| image.point(k)).collect();
        for (start, end) in split_straight(&points, options.straightness, options.depth_tolerance) {
            let Some((p0, p1)) = fit_segment(&points[start..=end]) else {
                continue;
            };
            let length = (p1 - p0).truncate().length();
            if length < options.min_length {
                continue;
            }
            let parts = (length / options.max_length).ceil().max(1.0) as usize;
            for part in 0..parts {
                let at = |k: usize| p0 + (p1 - p0) * (k as f64 / parts as f64);
                lines.push(image.line(at(part), at(part + 1)));
            }
        }
    }
    Ok(lines)
}

/// The depth map with its data mask, and the geometry shared by the steps.
struct Pixels<'a> {
    width: usize,
    height: usize,
    depth: &'a [f64],
    valid: Vec<bool>,
}

/// Discontinuity flags between 4-neighbours: `right[k]` between pixel `k` and `k + 1`,
/// `down[k]` between `k` and `k + width`.
struct Jumps {
    right: Vec<bool>,
    down: Vec<bool>,
}

impl<'a> Pixels<'a> {
    fn new(map: &'a DepthMap) -> Self {
        Pixels {
            width: map.width,
            height: map.height,
            depth: &map.depth,
            valid: map.depth.iter().map(|&d| has_data(d)).collect(),
        }
    }

    fn len(&self) -> usize {
        self.width * self.height
    }

    /// The 3-D point of pixel `k`: `(column, height - 1 - row, depth)`.
    fn point(&self, k: usize) -> DVec3 {
        let (row, column) = (k / self.width, k % self.width);
        DVec3::new(column as f64, (self.height - 1 - row) as f64, self.depth[k])
    }

    /// A line between two fitted points, with uv from their image coordinates.
    fn line(&self, p0: DVec3, p1: DVec3) -> Line {
        let scale = DVec2::new(
            1.0 / (self.width - 1) as f64,
            1.0 / (self.height - 1) as f64,
        );
        Line {
            p0,
            p1,
            uv0: p0.truncate() * scale,
            uv1: p1.truncate() * scale,
        }
    }

    /// The depth at pixel `k` if it has data.
    fn data(&self, k: usize) -> Option<f64> {
        self.valid[k].then(|| self.depth[k])
    }

    /// Whether the step from `a` to `b` (neighbours along a row or column; `before` precedes
    /// `a`, `after` follows `b` on the same line, where they exist) is a discontinuity.
    fn is_jump(
        &self,
        before: Option<usize>,
        a: usize,
        b: usize,
        after: Option<usize>,
        threshold: f64,
    ) -> bool {
        let (za, zb) = (self.depth[a], self.depth[b]);
        let step = zb - za;
        let sides = [
            before.and_then(|p| self.data(p)).map(|z| za - z),
            after.and_then(|n| self.data(n)).map(|z| z - zb),
        ];
        // The excess over the nearest prediction: a constant slope has none.
        let excess = sides
            .iter()
            .flatten()
            .map(|side| (step - side).abs())
            .fold(None, |best: Option<f64>, e| {
                Some(best.map_or(e, |b| b.min(e)))
            })
            .unwrap_or(step.abs());
        excess > threshold * za.min(zb)
    }

    fn jumps(&self, threshold: f64) -> Jumps {
        let (w, h) = (self.width, self.height);
        let mut jumps = Jumps {
            right: vec![false; self.len()],
            down: vec![false; self.len()],
        };
        for row in 0..h {
            for column in 0..w {
                let k = row * w + column;
                if !self.valid[k] {
                    continue;
                }
                if column + 1 < w && self.valid[k + 1] {
                    let before = (column > 0).then(|| k - 1);
                    let after = (column + 2 < w).then_some(k + 2);
                    jumps.right[k] = self.is_jump(before, k, k + 1, after, threshold);
                }
                if row + 1 < h && self.valid[k + w] {
                    let before = (row > 0).then(|| k - w);
                    let after = (row + 2 < h).then_some(k + 2 * w);
                    jumps.down[k] = self.is_jump(before, k, k + w, after, threshold);
                }
            }
        }
        jumps
    }

    /// Labels the surfaces: pixels with data joined through 4-neighbours with no jump between
    /// them. Pixels without data get `usize::MAX`.
    fn surfaces(&self, jumps: &Jumps) -> Vec<usize> {
        let w = self.width;
        let mut parent: Vec<usize> = (0..self.len()).collect();
        fn root(parent: &mut [usize], mut k: usize) -> usize {
            while parent[k] != k {
                parent[k] = parent[parent[k]];
                k = parent[k];
            }
            k
        }
        let mut join = |a: usize, b: usize| {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            parent[ra.max(rb)] = ra.min(rb);
        };
        for k in 0..self.len() {
            if !self.valid[k] {
                continue;
            }
            if k % w + 1 < w && self.valid[k + 1] && !jumps.right[k] {
                join(k, k + 1);
            }
            if k + w < self.len() && self.valid[k + w] && !jumps.down[k] {
                join(k, k + w);
            }
        }
        (0..self.len())
            .map(|k| {
                if self.valid[k] {
                    root(&mut parent, k)
                } else {
                    usize::MAX
                }
            })
            .collect()
    }

    /// The edge pixels of discontinuities and holes, and the "rough" pixels where no crease
    /// is looked for: those without data or next to a jump or a hole.
    fn discontinuity_pixels(&self, jumps: &Jumps, far_side: bool) -> (Vec<bool>, Vec<bool>) {
        let w = self.width;
        let mut edge = vec![false; self.len()];
        let mut rough: Vec<bool> = self.valid.iter().map(|v| !v).collect();
        let mut pair = |a: usize, b: usize, jump: bool| match (self.valid[a], self.valid[b]) {
            (true, true) if jump => {
                rough[a] = true;
                rough[b] = true;
                let (near, far) = if self.depth[a] <= self.depth[b] {
                    (a, b)
                } else {
                    (b, a)
                };
                edge[near] = true;
                edge[far] |= far_side;
            }
            (true, false) => {
                edge[a] = true;
                rough[a] = true;
            }
            (false, true) => {
                edge[b] = true;
                rough[b] = true;
            }
            _ => {}
        };
        for k in 0..self.len() {
            if k % w + 1 < w {
                pair(k, k + 1, jumps.right[k]);
            }
            if k + w < self.len() {
                pair(k, k + w, jumps.down[k]);
            }
        }
        (edge, rough)
    }

    /// Adds the crease pixels to `edge` (step 3 of the module documentation).
    fn mark_creases(&self, rough: &[bool], edge: &mut [bool], options: DepthLineOptions) {
        let (w, h, r) = (self.width, self.height, options.crease_radius);
        if w < 2 * r + 1 || h < 2 * r + 1 {
            return;
        }
        let depth = |k: usize| if self.valid[k] { self.depth[k] } else { 0.0 };
        let sums = Integral::new(w, h, depth);
        let column_sums = Integral::new(w, h, |k| (k % w) as f64 * depth(k));
        let row_sums = Integral::new(w, h, |k| (k / w) as f64 * depth(k));
        let rough_count = Integral::new(w, h, |k| rough[k] as u8 as f64);
        // The least-squares slopes (d depth / d column, d depth / d row) over a rectangle of
        // rows r0..=r1, columns c0..=c1: on a full rectangle the two regressors are
        // orthogonal, so each slope is a one-variable regression.
        let slopes = |r0: usize, c0: usize, r1: usize, c1: usize| {
            let (rows, columns) = ((r1 - r0 + 1) as f64, (c1 - c0 + 1) as f64);
            let s = sums.sum(r0, c0, r1, c1);
            let mean_column = 0.5 * (c0 + c1) as f64;
            let mean_row = 0.5 * (r0 + r1) as f64;
            let along_columns = rows * columns * (columns * columns - 1.0) / 12.0;
            let along_rows = columns * rows * (rows * rows - 1.0) / 12.0;
            DVec3::new(
                -(column_sums.sum(r0, c0, r1, c1) - mean_column * s) / along_columns,
                -(row_sums.sum(r0, c0, r1, c1) - mean_row * s) / along_rows,
                1.0,
            )
            .normalize()
        };
        // 1 - cos of the angle between the normals: it orders like the angle, without acos.
        let angle = |a: DVec3, b: DVec3| 1.0 - a.dot(b);
        let mut across_columns = vec![0.0; self.len()];
        let mut across_rows = vec![0.0; self.len()];
        for row in r..h - r {
            for column in r..w - r {
                if rough_count.sum(row - r, column - r, row + r, column + r) > 0.0 {
                    continue;
                }
                let k = row * w + column;
                let (top, bottom) = (row - r, row + r);
                let (left, right) = (column - r, column + r);
                across_columns[k] = angle(
                    slopes(top, left, bottom, column),
                    slopes(top, column, bottom, right),
                );
                across_rows[k] = angle(
                    slopes(top, left, row, right),
                    slopes(row, left, bottom, right),
                );
            }
        }
        // Non-maximum suppression along each axis; ties go to the first pixel.
        let threshold = 1.0 - options.crease_angle.to_radians().cos();
        for row in r..h - r {
            for column in r..w - r {
                let k = row * w + column;
                let (a, b) = (across_columns[k], across_rows[k]);
                let peak_in_row =
                    a > threshold && a >= across_columns[k - 1] && a > across_columns[k + 1];
                let peak_in_column =
                    b > threshold && b >= across_rows[k - w] && b > across_rows[k + w];
                if peak_in_row || peak_in_column {
                    edge[k] = true;
                }
            }
        }
    }
}

/// A summed-area table: sums of a per-pixel value over rectangles in O(1).
struct Integral {
    stride: usize,
    table: Vec<f64>,
}

impl Integral {
    fn new(width: usize, height: usize, value: impl Fn(usize) -> f64) -> Self {
        let stride = width + 1;
        let mut table = vec![0.0; stride * (height + 1)];
        for row in 0..height {
            let mut running = 0.0;
            for column in 0..width {
                running += value(row * width + column);
                table[(row + 1) * stride + column + 1] = table[row * stride + column + 1] + running;
            }
        }
        Integral { stride, table }
    }

    /// The sum over rows `r0..=r1`, columns `c0..=c1`.
    fn sum(&self, r0: usize, c0: usize, r1: usize, c1: usize) -> f64 {
        let s = self.stride;
        let at = |r: usize, c: usize| self.table[r * s + c];
        at(r1 + 1, c1 + 1) - at(r0, c1 + 1) - at(r1 + 1, c0) + at(r0, c0)
    }
}

/// The 8 neighbours of a pixel, 4-neighbours first (north, east, south, west), then the
/// diagonals: the order in which chains are followed, so a corner is walked around, not cut.
const NEIGHBOURS: [(isize, isize); 8] = [
    (-1, 0),
    (0, 1),
    (1, 0),
    (0, -1),
    (-1, 1),
    (1, 1),
    (1, -1),
    (-1, -1),
];

/// The neighbours of pixel `k` that are edge pixels of the same surface, in [`NEIGHBOURS`]
/// order.
fn chain_neighbours<'a>(
    image: &'a Pixels<'_>,
    edge: &'a [bool],
    surface: &'a [usize],
    k: usize,
) -> impl Iterator<Item = usize> + 'a {
    let (w, h) = (image.width as isize, image.height as isize);
    let (row, column) = ((k / image.width) as isize, (k % image.width) as isize);
    NEIGHBOURS.iter().filter_map(move |&(dr, dc)| {
        let (r, c) = (row + dr, column + dc);
        if r < 0 || c < 0 || r >= h || c >= w {
            return None;
        }
        let n = (r * w + c) as usize;
        (edge[n] && surface[n] == surface[k]).then_some(n)
    })
}

/// Zhang-Suen thinning of the edge pixels, each surface on its own (pixels of other surfaces
/// count as background), down to chains one pixel wide.
fn thin(image: &Pixels<'_>, edge: &mut [bool], surface: &[usize]) {
    let (w, h) = (image.width as isize, image.height as isize);
    let mut candidates: Vec<usize> = (0..edge.len()).filter(|&k| edge[k]).collect();
    let mut removed = Vec::new();
    loop {
        let mut changed = false;
        for pass in 0..2 {
            removed.clear();
            for &k in &candidates {
                let (row, column) = ((k / image.width) as isize, (k % image.width) as isize);
                // P2..P9 clockwise from north.
                let on = |dr: isize, dc: isize| {
                    let (r, c) = (row + dr, column + dc);
                    if r < 0 || c < 0 || r >= h || c >= w {
                        return false;
                    }
                    let n = (r * w + c) as usize;
                    edge[n] && surface[n] == surface[k]
                };
                let p = [
                    on(-1, 0),
                    on(-1, 1),
                    on(0, 1),
                    on(1, 1),
                    on(1, 0),
                    on(1, -1),
                    on(0, -1),
                    on(-1, -1),
                ];
                let count = p.iter().filter(|&&x| x).count();
                let transitions = (0..8).filter(|&i| !p[i] && p[(i + 1) % 8]).count();
                let (n, e, s, west) = (p[0], p[2], p[4], p[6]);
                let clear = if pass == 0 {
                    !(e && s && (n || west))
                } else {
                    !(n && west && (e || s))
                };
                if (2..=6).contains(&count) && transitions == 1 && clear {
                    removed.push(k);
                }
            }
            for &k in &removed {
                edge[k] = false;
            }
            changed |= !removed.is_empty();
        }
        if !changed {
            break;
        }
        candidates.retain(|&k| edge[k]);
    }
}

/// Links the thinned edge pixels into chains (step 4): walks start at chain ends, then at
/// whatever is left (closed loops); each walk takes unvisited neighbours of the same surface,
/// and a walk that ends (or started) next to an already visited pixel joins it.
fn trace_chains(image: &Pixels<'_>, edge: &[bool], surface: &[usize]) -> Vec<Vec<usize>> {
    let neighbours = |k: usize| chain_neighbours(image, edge, surface, k);
    let mut visited = vec![false; edge.len()];
    let mut chains = Vec::new();
    for ends_only in [true, false] {
        for start in 0..edge.len() {
            if !edge[start] || visited[start] || (ends_only && neighbours(start).count() != 1) {
                continue;
            }
            // A junction the walk leaves from: a neighbour some earlier walk took.
            let joined_start = neighbours(start).find(|&n| visited[n]);
            visited[start] = true;
            let mut chain = vec![start];
            while let Some(next) = neighbours(*chain.last().unwrap()).find(|&n| !visited[n]) {
                visited[next] = true;
                chain.push(next);
            }
            // Join what the walk ends next to, unless it is the walk's own last few pixels
            // (a staircase touches the pixel two steps back diagonally).
            let recent = chain.len().saturating_sub(3);
            let end = *chain.last().unwrap();
            if let Some(joined) =
                neighbours(end).find(|&n| visited[n] && !chain[recent..].contains(&n))
            {
                chain.push(joined);
            }
            if let Some(joined) = joined_start {
                chain.insert(0, joined);
            }
            chains.push(chain);
        }
    }
    chains
}

/// The pixels along the image border (step 5), clockwise from the top left, cut into runs of
/// one surface each.
fn border_chains(image: &Pixels<'_>, surface: &[usize]) -> Vec<Vec<usize>> {
    let (w, h) = (image.width, image.height);
    let sides: [Vec<usize>; 4] = [
        (0..w).collect(),
        (0..h).map(|r| r * w + w - 1).collect(),
        (0..w).rev().map(|c| (h - 1) * w + c).collect(),
        (0..h).rev().map(|r| r * w).collect(),
    ];
    sides
        .into_iter()
        .flat_map(|side| runs(image, surface, side))
        .collect()
}

/// Interior chains (step 6): every `spacing`-th row and column (starting half a spacing in), cut into
/// runs of one surface each.
fn fill_chains(image: &Pixels<'_>, surface: &[usize], spacing: usize) -> Vec<Vec<usize>> {
    let (w, h) = (image.width, image.height);
    let rows = (spacing / 2..h)
        .step_by(spacing)
        .map(|r| (r * w..(r + 1) * w).collect::<Vec<_>>());
    let columns = (spacing / 2..w)
        .step_by(spacing)
        .map(|c| (0..h).map(|r| r * w + c).collect());
    rows.chain(columns)
        .flat_map(|pixels| runs(image, surface, pixels))
        .collect()
}

/// Cuts a line of pixels into runs of consecutive pixels with data on one surface.
fn runs(image: &Pixels<'_>, surface: &[usize], pixels: Vec<usize>) -> Vec<Vec<usize>> {
    let mut chains = Vec::new();
    let mut run: Vec<usize> = Vec::new();
    for k in pixels {
        let continues = run.last().is_some_and(|&last| surface[last] == surface[k]);
        if !continues && !run.is_empty() {
            chains.push(std::mem::take(&mut run));
        }
        if image.valid[k] {
            run.push(k);
        }
    }
    if !run.is_empty() {
        chains.push(run);
    }
    chains
}

/// Splits a chain into straight pieces (step 7): index ranges `start..=end` of `points`, in
/// order along the chain, consecutive pieces sharing their split point.
fn split_straight(
    points: &[DVec3],
    straightness: f64,
    depth_tolerance: f64,
) -> Vec<(usize, usize)> {
    let mut pieces = Vec::new();
    if points.len() < 2 {
        return pieces;
    }
    let mut pending = vec![(0, points.len() - 1)];
    while let Some((start, end)) = pending.pop() {
        let (a, b) = (points[start], points[end]);
        let chord = (b - a).truncate();
        let chord_squared = chord.length_squared();
        // The pixel that strays most, in units of its tolerance. On a closed chain (a == b)
        // the chord is a point and the farthest pixel from it splits the loop in two.
        let worst = (start + 1..end)
            .map(|m| {
                let p = points[m];
                let t = if chord_squared > 0.0 {
                    ((p - a).truncate().dot(chord) / chord_squared).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let off_line = ((p - a).truncate() - chord * t).length() / straightness;
                let off_depth = (p.z - (a.z + t * (b.z - a.z))).abs() / (depth_tolerance * p.z);
                (m, off_line.max(off_depth))
            })
            .fold((start, 0.0), |best, candidate| {
                if candidate.1 > best.1 {
                    candidate
                } else {
                    best
                }
            });
        if worst.1 > 1.0 {
            pending.push((worst.0, end));
            pending.push((start, worst.0));
        } else {
            pieces.push((start, end));
        }
    }
    pieces
}

/// The least-squares segment of a piece (step 8): orthogonal regression for the image line,
/// depth linear along it; `None` when the pixels do not span a line.
fn fit_segment(points: &[DVec3]) -> Option<(DVec3, DVec3)> {
    let n = points.len() as f64;
    let centre = points.iter().map(|p| p.truncate()).sum::<DVec2>() / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let d = p.truncate() - centre;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mut direction = DVec2::new(angle.cos(), angle.sin());
    let span = (points[points.len() - 1] - points[0]).truncate();
    if direction.dot(span) < 0.0 {
        direction = -direction;
    }
    let along: Vec<f64> = points
        .iter()
        .map(|p| (p.truncate() - centre).dot(direction))
        .collect();
    let mean_along = along.iter().sum::<f64>() / n;
    let mean_depth = points.iter().map(|p| p.z).sum::<f64>() / n;
    let (mut stt, mut stz) = (0.0, 0.0);
    for (t, p) in along.iter().zip(points) {
        stt += (t - mean_along) * (t - mean_along);
        stz += (t - mean_along) * (p.z - mean_depth);
    }
    if stt <= 0.0 {
        return None;
    }
    let slope = stz / stt;
    let (t0, t1) = along
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &t| {
            (lo.min(t), hi.max(t))
        });
    let at = |t: f64| (centre + direction * t).extend(mean_depth + slope * (t - mean_along));
    Some((at(t0), at(t1)))
}
