//! `Surface` for JavaScript: a parametric surface over lines, its grids and distances.

use super::convert::{
    self, f32_array, js_error, lines_object, numbers, property, required, row_range, smoothness,
    smoothness_change,
};
use super::input::distance_object;
use super::output::{reused_arrays, rows_object, Reused, SharedIndices};
use crate::api::grid_mesh::GridRows;
use crate::api::surface::Surface;
use crate::eval::tile_export::TileExport;
use crate::model::lines::{points2, points3};
use crate::model::{grid_layout, LineArrays, LineSet, PlanarDomain, Smoothness};
use core::cell::RefCell;
use js_sys::{Float32Array, Object, Reflect, Uint32Array};
use wasm_bindgen::prelude::*;

/// A parametric surface F(u, v) fitted to 3-D lines. Free it with `.free()` when done: that
/// also frees the buffer in wasm memory its grids are evaluated into, which keeps the size of
/// the largest grid it evaluated (24 bytes a vertex).
#[wasm_bindgen(js_name = Surface)]
pub struct JsSurface {
    inner: Surface,
    indices: SharedIndices,
    /// Where grids are evaluated before they are copied out, kept for the next grid.
    output: RefCell<GridRows>,
    /// The tiles the last `exportGridTiles` wrote out, kept for the next grid.
    export: RefCell<TileExport>,
    /// The table of lines of the last `exportLineTable`.
    line_table: RefCell<Vec<u32>>,
}

#[wasm_bindgen(js_class = Surface)]
impl JsSurface {
    /// Validates the lines once and prepares the surface.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "LineArrays")] lines: JsValue,
        #[wasm_bindgen(unchecked_param_type = "SurfaceOptions")] options: JsValue,
    ) -> Result<JsSurface, JsError> {
        lines_object(&lines)?;
        let options = convert::options(
            options,
            &["topology", "sigma", "stretch", "tolerance", "bounds"],
        )?;
        let smoothness = smoothness(&options)?;
        let topology = options
            .topology
            .as_deref()
            .unwrap_or("plane")
            .parse()
            .map_err(js_error)?;
        let domain = match options.bounds {
            Some([x0, x1, y0, y1]) => Some(PlanarDomain::new(x0, x1, y0, y1).map_err(js_error)?),
            None => None,
        };
        let (p0, p1) = (required(&lines, "p0")?, required(&lines, "p1")?);
        let (uv0, uv1) = (property(&lines, "uv0")?, property(&lines, "uv1")?);
        let arrays = LineArrays {
            p0: &p0,
            p1: &p1,
            uv0: uv0.as_deref(),
            uv1: uv1.as_deref(),
        };
        let set = LineSet::from_arrays(&arrays, topology, domain).map_err(js_error)?;
        let mut inner = Surface::new(set, smoothness).map_err(js_error)?;
        if let Some(tolerance) = options.tolerance {
            inner.set_tolerance(tolerance).map_err(js_error)?;
        }
        Ok(JsSurface {
            inner,
            indices: SharedIndices::default(),
            output: RefCell::default(),
            export: RefCell::default(),
            line_table: RefCell::default(),
        })
    }

    /// "plane", "cylinder", "torus" or "sphere".
    #[wasm_bindgen(getter)]
    pub fn topology(&self) -> String {
        self.inner.lines().topology().name().to_string()
    }

    /// Positions at the parameter points (u[k], v[k]): a Float32Array of x, y, z per point.
    #[wasm_bindgen(js_name = evaluateAt)]
    pub fn evaluate_at(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Coordinates")] u: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Coordinates")] v: JsValue,
    ) -> Result<Float32Array, JsError> {
        let (u, v) = (numbers("u", &u)?, numbers("v", &v)?);
        Ok(f32_array(
            &self.inner.evaluate_at(&u, &v).map_err(js_error)?,
        ))
    }

    /// The surface on an nu x nv grid over the unit square, with analytic normals and
    /// triangles. Each resolution is an integer from 2 (3 on a periodic axis) to 4096.
    /// `reuse`, an earlier Mesh: its positions and normals are filled again and returned
    /// instead of new arrays, where their lengths fit (new ones where not, or once
    /// transferred). For a slider dragged over one grid: `mesh = s.evaluateGrid(nu, nv, mesh)`
    /// allocates nothing (new arrays of 256 x 256 cost Chromium about 1 ms).
    #[wasm_bindgen(js_name = evaluateGrid, unchecked_return_type = "Mesh")]
    pub fn evaluate_grid(
        &self,
        nu: f64,
        nv: f64,
        reuse: Option<Reused>,
    ) -> Result<JsValue, JsError> {
        let reuse = reused_arrays(reuse)?;
        let (nu, nv) = self.resolutions(nu, nv)?;
        let topology = self.inner.lines().topology();
        let indices = self.indices.get(nu, nv, topology);
        rows_object(&self.output, reuse, Some(&indices), (nu, nv), |out| {
            self.inner.evaluate_rows_into(nu, nv, 0..nv, out)
        })
    }

    /// How far the surface is from data points: RMS and largest |F(uv_k) - P_k| over the
    /// points `positions` (x, y, z each) with parameters `uv` (u, v each), as a mesh's
    /// vertexPositions and vertexUv give them.
    #[wasm_bindgen(js_name = distanceToPoints, unchecked_return_type = "DistanceReport")]
    pub fn distance_to_points(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Coordinates")] positions: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Coordinates")] uv: JsValue,
    ) -> Result<JsValue, JsError> {
        let points = points3("positions", &numbers("positions", &positions)?, None);
        let uv = points2("uv", &numbers("uv", &uv)?, None);
        let (points, uv) = (points.map_err(js_error)?, uv.map_err(js_error)?);
        if points.len() != uv.len() {
            return Err(JsError::new(&format!(
                "uv: {} points of u, v for {} positions (one per point)",
                uv.len(),
                points.len()
            )));
        }
        let report = self
            .inner
            .distance_to_points(&points, &uv)
            .map_err(js_error)?;
        Ok(distance_object(&report))
    }

    /// Rows rowStart..rowEnd (v indices) of evaluateGrid(nu, nv), without indices: the piece
    /// one worker computes. Row j starts at vertex (j - rowStart) * nu of the result.
    /// `reuse`, earlier GridRows, as in evaluateGrid.
    #[wasm_bindgen(js_name = evaluateGridRows, unchecked_return_type = "GridRows")]
    pub fn evaluate_grid_rows(
        &self,
        nu: f64,
        nv: f64,
        row_start: f64,
        row_end: f64,
        reuse: Option<Reused>,
    ) -> Result<JsValue, JsError> {
        let reuse = reused_arrays(reuse)?;
        let (nu, nv) = self.resolutions(nu, nv)?;
        let rows = row_range(row_start, row_end)?;
        rows_object(&self.output, reuse, None, (nu, nv), |out| {
            self.inner.evaluate_rows_into(nu, nv, rows, out)
        })
    }
}

#[wasm_bindgen(js_class = Surface)]
impl JsSurface {
    /// For the package's `gpu.js`: rows rowStart..rowEnd of the nu x nv grid of
    /// evaluateGridRows, with the tiles the float32 kernel takes written out as records for
    /// the GPU kernels (as far as each array stays within `limitBytes`; their vertices
    /// counted from rowStart) and the rest evaluated here. Returns `{ kind, positions,
    /// normals, patches, slots, terms, tilesExported, tilesF32, tilesF64, pairs,
    /// pairsExported }`, the arrays views of wasm memory, valid until the next call into
    /// the module: the caller copies them at once (to GPU buffers). The vertices of exported
    /// tiles in `positions` and `normals` hold whatever they held.
    #[wasm_bindgen(js_name = exportGridTiles, skip_typescript)]
    pub fn export_grid_tiles(
        &self,
        nu: f64,
        nv: f64,
        row_start: f64,
        row_end: f64,
        limit_bytes: f64,
    ) -> Result<JsValue, JsError> {
        let (nu, nv) = self.resolutions(nu, nv)?;
        let rows = row_range(row_start, row_end)?;
        if limit_bytes.is_nan() || limit_bytes < 0.0 {
            return Err(JsError::new(&format!(
                "limitBytes: {limit_bytes}; expected a number of bytes, 0 or more"
            )));
        }
        let limit = limit_bytes.min(u32::MAX as f64) as usize;
        let (mut out, mut export) = (self.output.take(), self.export.take());
        let done = self
            .inner
            .export_rows((nu, nv, rows), &mut out, &mut export, limit);
        let object = done.map_err(js_error).map(|stats| {
            let object = Object::new();
            let set = |key: &str, value: JsValue| {
                // A plain new object: setting a property cannot fail.
                let _ = Reflect::set(&object, &JsValue::from_str(key), &value);
            };
            let kind = if self.inner.lines().topology() == crate::model::Topology::Sphere {
                "sphere"
            } else {
                "flat"
            };
            set("kind", kind.into());
            // SAFETY: views of buffers this object keeps; the caller copies them before it
            // calls into the module again (which could move or grow its memory).
            unsafe {
                set("positions", Float32Array::view(&out.positions).into());
                set("normals", Float32Array::view(&out.normals).into());
                set("patches", Uint32Array::view(export.patches()).into());
                set("slots", Uint32Array::view(export.slots()).into());
                set("terms", Uint32Array::view(export.terms()).into());
            }
            set("tilesExported", (stats.tiles_exported as f64).into());
            set(
                "tilesF32",
                ((stats.tiles_f32 - stats.tiles_exported) as f64).into(),
            );
            set("tilesF64", (stats.tiles_f64 as f64).into());
            set("pairs", (stats.pairs as f64).into());
            set("pairsExported", (export.pairs as f64).into());
            JsValue::from(object)
        });
        self.output.replace(out);
        self.export.replace(export);
        object
    }
}

#[wasm_bindgen(js_class = Surface)]
impl JsSurface {
    /// For the package's `gpu.js`: the table of lines the terms of exportGridTiles refer to,
    /// at the current smoothness (a Uint32Array view of wasm memory, valid until the next
    /// call into the module).
    #[wasm_bindgen(js_name = exportLineTable, skip_typescript)]
    pub fn export_line_table(&self) -> Result<Uint32Array, JsError> {
        let mut table = self.line_table.take();
        let done = self.inner.export_line_table(&mut table).map_err(js_error);
        // SAFETY: a view of a buffer this object keeps; the caller copies it at once.
        let view = done.map(|()| unsafe { Uint32Array::view(&table) });
        self.line_table.replace(table);
        view
    }
}

impl JsSurface {
    fn resolutions(&self, nu: f64, nv: f64) -> Result<(usize, usize), JsError> {
        let topology = self.inner.lines().topology();
        Ok((
            grid_layout::resolution("nu", nu, topology.periodic_u()).map_err(js_error)?,
            grid_layout::resolution("nv", nv, topology.periodic_v()).map_err(js_error)?,
        ))
    }
}

#[wasm_bindgen(js_class = Surface)]
impl JsSurface {
    /// Smoothness in parameter units. Setting it is cheap: the lines are not re-sent.
    #[wasm_bindgen(getter)]
    pub fn sigma(&self) -> f64 {
        self.inner.smoothness().sigma
    }

    /// Sets sigma (> 0); on error the old sigma stays.
    #[wasm_bindgen(setter)]
    pub fn set_sigma(&mut self, sigma: f64) -> Result<(), JsError> {
        let smoothness = Smoothness {
            sigma,
            ..self.inner.smoothness()
        };
        self.inner.set_smoothness(smoothness).map_err(js_error)
    }

    /// Elongation along each line (>= 0): sigma_along = sigma + stretch * length.
    #[wasm_bindgen(getter)]
    pub fn stretch(&self) -> f64 {
        self.inner.smoothness().stretch
    }

    /// Sets stretch (>= 0); on error the old stretch stays.
    #[wasm_bindgen(setter)]
    pub fn set_stretch(&mut self, stretch: f64) -> Result<(), JsError> {
        let smoothness = Smoothness {
            stretch,
            ..self.inner.smoothness()
        };
        self.inner.set_smoothness(smoothness).map_err(js_error)
    }

    /// Sets sigma and stretch at once, with one rebuild: `{ sigma, stretch }`, either left out
    /// keeping its value. A refused pair changes nothing.
    #[wasm_bindgen(js_name = setSmoothness)]
    pub fn set_smoothness(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "{ sigma?: number; stretch?: number }")]
        smoothness: JsValue,
    ) -> Result<(), JsError> {
        let smoothness = smoothness_change(&smoothness, self.inner.smoothness())?;
        self.inner.set_smoothness(smoothness).map_err(js_error)
    }

    /// The relative weight grid evaluation may drop by culling (default 1e-9); 0 sums every
    /// line at every sample.
    #[wasm_bindgen(getter)]
    pub fn tolerance(&self) -> f64 {
        self.inner.tolerance()
    }

    /// Sets the culling tolerance (0 to below 1).
    #[wasm_bindgen(setter)]
    pub fn set_tolerance(&mut self, tolerance: f64) -> Result<(), JsError> {
        self.inner.set_tolerance(tolerance).map_err(js_error)
    }

    /// The number of lines, N.
    #[wasm_bindgen(getter, js_name = lineCount)]
    pub fn line_count(&self) -> usize {
        self.inner.lines().len()
    }
}
