//! `HeightField` for JavaScript: a single-valued z = f(x, y) over lines, its grids and meshes.

use super::convert::{
    self, f32_array, height_grid, js_error, lines_object, numbers, required, row_range, smoothness,
    smoothness_change,
};
use super::output::{reused_arrays, rows_object, Reused, SharedIndices};
use crate::api::grid_mesh::GridRows;
use crate::api::height_field::HeightField;
use crate::model::{Smoothness, Topology};
use core::cell::RefCell;
use js_sys::Float32Array;
use wasm_bindgen::prelude::*;

/// A single-valued height field z = f(x, y) over 3-D lines. Free it with `.free()` when done
/// (that also frees its meshes' buffer, as on Surface).
#[wasm_bindgen(js_name = HeightField)]
pub struct JsHeightField {
    inner: HeightField,
    indices: SharedIndices,
    /// Where meshes are evaluated before they are copied out, kept for the next one.
    output: RefCell<GridRows>,
}

#[wasm_bindgen(js_class = HeightField)]
impl JsHeightField {
    /// Validates the lines ({ p0, p1 }: x, y, z per endpoint) and prepares the field.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "{ p0: Coordinates; p1: Coordinates }")]
        lines: JsValue,
        #[wasm_bindgen(unchecked_param_type = "HeightFieldOptions")] options: JsValue,
    ) -> Result<JsHeightField, JsError> {
        lines_object(&lines)?;
        let options = convert::options(options, &["sigma", "stretch", "tolerance"])?;
        let smoothness = smoothness(&options)?;
        let (p0, p1) = (required(&lines, "p0")?, required(&lines, "p1")?);
        let mut inner = HeightField::from_arrays(&p0, &p1, smoothness).map_err(js_error)?;
        if let Some(tolerance) = options.tolerance {
            inner
                .surface_mut()
                .set_tolerance(tolerance)
                .map_err(js_error)?;
        }
        Ok(JsHeightField {
            inner,
            indices: SharedIndices::default(),
            output: RefCell::default(),
        })
    }

    /// Heights at the points (x[k], y[k]).
    #[wasm_bindgen(js_name = evaluateAt)]
    pub fn evaluate_at(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Coordinates")] x: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Coordinates")] y: JsValue,
    ) -> Result<Float32Array, JsError> {
        let (x, y) = (numbers("x", &x)?, numbers("y", &y)?);
        Ok(f32_array(
            &self.inner.evaluate_at(&x, &y).map_err(js_error)?,
        ))
    }

    /// Heights on an nx x ny grid over [xmin, xmax] x [ymin, ymax], ends included; y outer:
    /// sample (i, j) is at index j * nx + i. Resolutions from 2 to 4096.
    #[wasm_bindgen(js_name = evaluateGrid)]
    pub fn evaluate_grid(
        &self,
        xmin: f64,
        xmax: f64,
        ymin: f64,
        ymax: f64,
        nx: f64,
        ny: f64,
    ) -> Result<Float32Array, JsError> {
        let (domain, nx, ny) = height_grid(xmin, xmax, ymin, ymax, nx, ny)?;
        Ok(f32_array(
            &self.inner.evaluate_grid(domain, nx, ny).map_err(js_error)?,
        ))
    }

    /// The same grid as a Mesh for drawing: positions (x, y, f(x, y)), analytic normals
    /// (pointing up) and triangles. `reuse`, an earlier Mesh, as in Surface.evaluateGrid.
    #[wasm_bindgen(js_name = evaluateMesh, unchecked_return_type = "Mesh")]
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate_mesh(
        &self,
        xmin: f64,
        xmax: f64,
        ymin: f64,
        ymax: f64,
        nx: f64,
        ny: f64,
        reuse: Option<Reused>,
    ) -> Result<JsValue, JsError> {
        let reuse = reused_arrays(reuse)?;
        let (domain, nx, ny) = height_grid(xmin, xmax, ymin, ymax, nx, ny)?;
        let indices = self.indices.get(nx, ny, Topology::Plane);
        rows_object(&self.output, reuse, Some(&indices), (nx, ny), |out| {
            self.inner
                .evaluate_mesh_rows_into(domain, nx, ny, 0..ny, out)
        })
    }

    /// Rows rowStart..rowEnd (y indices) of evaluateMesh, without indices; `reuse`, earlier
    /// GridRows, as in Surface.evaluateGrid.
    #[wasm_bindgen(js_name = evaluateMeshRows, unchecked_return_type = "GridRows")]
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate_mesh_rows(
        &self,
        xmin: f64,
        xmax: f64,
        ymin: f64,
        ymax: f64,
        nx: f64,
        ny: f64,
        row_start: f64,
        row_end: f64,
        reuse: Option<Reused>,
    ) -> Result<JsValue, JsError> {
        let reuse = reused_arrays(reuse)?;
        let (domain, nx, ny) = height_grid(xmin, xmax, ymin, ymax, nx, ny)?;
        let rows = row_range(row_start, row_end)?;
        rows_object(&self.output, reuse, None, (nx, ny), |out| {
            self.inner
                .evaluate_mesh_rows_into(domain, nx, ny, rows, out)
        })
    }
}

#[wasm_bindgen(js_class = HeightField)]
impl JsHeightField {
    /// Smoothness in data units. Setting it is cheap: the lines are not re-sent.
    #[wasm_bindgen(getter)]
    pub fn sigma(&self) -> f64 {
        self.inner.surface().smoothness().sigma
    }

    /// Sets sigma (> 0); on error the old sigma stays.
    #[wasm_bindgen(setter)]
    pub fn set_sigma(&mut self, sigma: f64) -> Result<(), JsError> {
        let smoothness = Smoothness {
            sigma,
            ..self.inner.surface().smoothness()
        };
        self.inner
            .surface_mut()
            .set_smoothness(smoothness)
            .map_err(js_error)
    }

    /// Elongation along each line (>= 0): sigma_along = sigma + stretch * length.
    #[wasm_bindgen(getter)]
    pub fn stretch(&self) -> f64 {
        self.inner.surface().smoothness().stretch
    }

    /// Sets stretch (>= 0); on error the old stretch stays.
    #[wasm_bindgen(setter)]
    pub fn set_stretch(&mut self, stretch: f64) -> Result<(), JsError> {
        let smoothness = Smoothness {
            stretch,
            ..self.inner.surface().smoothness()
        };
        self.inner
            .surface_mut()
            .set_smoothness(smoothness)
            .map_err(js_error)
    }

    /// Sets sigma and stretch at once, with one rebuild: `{ sigma, stretch }`, either left out
    /// keeping its value. A refused pair changes nothing.
    #[wasm_bindgen(js_name = setSmoothness)]
    pub fn set_smoothness(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "{ sigma?: number; stretch?: number }")]
        smoothness: JsValue,
    ) -> Result<(), JsError> {
        let smoothness = smoothness_change(&smoothness, self.inner.surface().smoothness())?;
        self.inner
            .surface_mut()
            .set_smoothness(smoothness)
            .map_err(js_error)
    }

    /// The relative weight grid evaluation may drop by culling (default 1e-9); 0 sums every
    /// line at every sample.
    #[wasm_bindgen(getter)]
    pub fn tolerance(&self) -> f64 {
        self.inner.surface().tolerance()
    }

    /// Sets the culling tolerance (0 to below 1).
    #[wasm_bindgen(setter)]
    pub fn set_tolerance(&mut self, tolerance: f64) -> Result<(), JsError> {
        self.inner
            .surface_mut()
            .set_tolerance(tolerance)
            .map_err(js_error)
    }

    /// The number of lines, N.
    #[wasm_bindgen(getter, js_name = lineCount)]
    pub fn line_count(&self) -> usize {
        self.inner.surface().lines().len()
    }
}
