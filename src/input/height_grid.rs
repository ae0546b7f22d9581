//! Terrain as a regular grid of heights, from numbers or a grayscale image, and its triangle mesh.

use crate::input::gray_image::GrayImage;
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Error;
use glam::{DVec2, DVec3};

/// The most samples a [`HeightGrid`] takes: 2^20 (1024 x 1024), about three million lines.
pub const MAX_GRID_VERTICES: usize = 1 << 20;

/// Heights on a regular grid: sample `(i, j)` sits at `(x0 + i dx, y0 + j dy)` with height
/// `heights[j * nx + i]` (row-major, y outer, x inner).
#[derive(Clone, Debug, PartialEq)]
pub struct HeightGrid {
    nx: usize,
    ny: usize,
    heights: Vec<f64>,
    spacing: DVec2,
    origin: DVec2,
}

impl HeightGrid {
    /// A grid of `nx x ny` heights (y outer: `heights[j * nx + i]` is at x index `i`, y index
    /// `j`) with spacings `dx`, `dy` and its origin at `(0, 0)` (see [`HeightGrid::with_origin`]).
    ///
    /// Errors name the argument: `nx` or `ny` below 2 (a grid needs at least one cell),
    /// `heights` whose length is not `nx * ny` or that holds a NaN or infinite value, `dx` or
    /// `dy` not a finite number > 0.
    pub fn new(heights: Vec<f64>, nx: usize, ny: usize, dx: f64, dy: f64) -> Result<Self, Error> {
        for (argument, n) in [("nx", nx), ("ny", ny)] {
            if n < 2 {
                return Err(Error::InvalidArgument {
                    argument,
                    message: format!("{n} samples; a height grid needs at least 2 per axis"),
                });
            }
        }
        // Every vertex makes three lines of a few hundred bytes each once prepared: past
        // MAX_GRID_VERTICES a grid fits neither memory nor a frame.
        let expected = nx
            .checked_mul(ny)
            .filter(|&n| n <= MAX_GRID_VERTICES)
            .ok_or(Error::InvalidArgument {
                argument: "nx",
                message: format!(
                    "{nx} x {ny} samples; at most {MAX_GRID_VERTICES} (1024 x 1024) are \
                     supported: downsample the grid first"
                ),
            })?;
        if heights.len() != expected {
            return Err(Error::InvalidArgument {
                argument: "heights",
                message: format!(
                    "{} values for a {nx} x {ny} grid (expected nx * ny = {expected})",
                    heights.len()
                ),
            });
        }
        crate::model::lines::check_finite_at("heights", &heights, 0)?;
        for (name, value) in [("dx", dx), ("dy", dy)] {
            crate::model::error::check_positive(name, value)?;
        }
        Ok(HeightGrid {
            nx,
            ny,
            heights,
            spacing: DVec2::new(dx, dy),
            origin: DVec2::ZERO,
        })
    }

    /// A grid from a grayscale image: height = sample value `* z_scale`.
    ///
    /// Convention: image row 0 is the top of the picture, so it becomes the grid's last row
    /// (largest y, `j = ny - 1`), and image row `r` becomes `j = height - 1 - r`; column `c` is
    /// `i = c`. Seen from +z with x to the right, the terrain then looks like the picture.
    ///
    /// Errors: an image narrower or lower than 2 pixels, pixels without data (NaN: a terrain
    /// has a height everywhere; fill holes first), `dx`, `dy` not finite and > 0, `z_scale`
    /// not finite (0 and negative scales are allowed: flat or inverted terrain).
    pub fn from_image(image: &GrayImage, dx: f64, dy: f64, z_scale: f64) -> Result<Self, Error> {
        if !z_scale.is_finite() {
            return Err(Error::InvalidParameter {
                name: "z_scale",
                value: z_scale,
                requirement: "a finite number",
            });
        }
        let (width, height) = (image.width, image.height);
        if image.values.len() != width.saturating_mul(height) {
            return Err(Error::InvalidArgument {
                argument: "image",
                message: format!(
                    "{} values for {width} x {height} pixels",
                    image.values.len()
                ),
            });
        }
        if let Some(k) = image.values.iter().position(|v| !v.is_finite()) {
            return Err(Error::InvalidArgument {
                argument: "image",
                message: format!(
                    "pixel (column {}, row {}) has no data; a terrain needs a height at every pixel",
                    k % width,
                    k / width
                ),
            });
        }
        let heights = (0..height)
            .rev()
            .flat_map(|row| image.values[row * width..(row + 1) * width].iter())
            .map(|&v| v * z_scale)
            .collect();
        HeightGrid::new(heights, width, height, dx, dy)
    }

    /// The same grid with its first sample at `origin` instead of `(0, 0)`. Errors if the
    /// origin is not finite.
    pub fn with_origin(mut self, origin: DVec2) -> Result<Self, Error> {
        crate::model::lines::check_finite_at("origin", &origin.to_array(), 0)?;
        self.origin = origin;
        Ok(self)
    }

    /// Samples along x.
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Samples along y.
    pub fn ny(&self) -> usize {
        self.ny
    }

    /// The heights, `heights[j * nx + i]`.
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// The spacings `(dx, dy)`.
    pub fn spacing(&self) -> DVec2 {
        self.spacing
    }

    /// The position of sample `(0, 0)` in x, y.
    pub fn origin(&self) -> DVec2 {
        self.origin
    }

    /// The 3-D point of sample `(i, j)`: `(x0 + i dx, y0 + j dy, h)`.
    pub fn point(&self, i: usize, j: usize) -> DVec3 {
        let xy = self.origin + self.spacing * DVec2::new(i as f64, j as f64);
        xy.extend(self.heights[j * self.nx + i])
    }

    /// The terrain as a triangle mesh: vertex `j * nx + i` at [`HeightGrid::point`]`(i, j)`,
    /// no texture coordinates (an open height field over xy, to which
    /// [`Parametrization::auto`](crate::Parametrization::auto) gives the planar
    /// parametrization: `(i / (nx - 1), j / (ny - 1))`), and two triangles per cell, split along the diagonal from
    /// `(i, j)` to `(i + 1, j + 1)`: `[(i, j), (i + 1, j), (i + 1, j + 1)]` and
    /// `[(i, j), (i + 1, j + 1), (i, j + 1)]`, counter-clockwise seen from +z (the same layout
    /// as the surface grids). `nx * ny` vertices, `2 (nx - 1) (ny - 1)` triangles.
    pub fn to_mesh(&self) -> PolygonMesh {
        let (nx, ny) = (self.nx, self.ny);
        let mut positions = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                positions.push(self.point(i, j));
            }
        }
        let indices = crate::model::grid_layout::triangles(nx, ny, crate::model::Topology::Plane);
        let face_offsets = (0..=indices.len() as u32).step_by(3).collect();
        PolygonMesh {
            positions,
            face_offsets,
            face_vertices: indices,
            texcoords: None,
        }
    }
}
