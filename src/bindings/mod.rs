//! The JavaScript API of SPEC.md: thin wasm-bindgen newtypes over the core, converting
//! typed arrays and options objects in, and the core's [`Error`] into a JS `Error` out.

mod data;

pub use data::{depth_lines, read_depth_image, JsInputMesh};

use crate::lines::{points2, points3};
use crate::{
    grid, Error, GridRows, HeightField, LineArrays, LineSet, PlanarDomain, Smoothness, Surface,
    Topology,
};
use core::cell::RefCell;
use core::ops::Range;
use js_sys::{Array, Float32Array, Float64Array, Object, Reflect, Uint32Array};
use serde::de::DeserializeOwned;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = r#"
/** Numbers in: a Float32Array, a Float64Array, another typed array (a Uint16Array of sensor
 * depths, say) or a plain array of numbers. */
export type Coordinates = Float32Array | Float64Array | Uint8Array | Uint16Array | Int16Array | Uint32Array | Int32Array | number[];

/** A line set: `p0`, `p1` hold x, y, z per line (3N numbers); `uv0`, `uv1` hold u, v per line
 * (2N numbers). Without `uv0`/`uv1`, u and v come from x and y through `options.bounds` or the
 * lines' bounding box (the planar parametrization). */
export interface LineArrays {
  p0: Coordinates;
  p1: Coordinates;
  uv0?: Coordinates;
  uv1?: Coordinates;
}

export interface SurfaceOptions {
  /** Parameter domain: "plane" (default), "cylinder" (u periodic), "torus" (u and v periodic)
   * or "sphere" (u the longitude, periodic; v from the south pole, 0, to the north pole, 1;
   * closed, with no seam and no pole). */
  topology?: "plane" | "cylinder" | "torus" | "sphere";
  /** Smoothness, in parameter units; required, > 0. */
  sigma: number;
  /** Elongation along each line: sigma_along = sigma + stretch * length. Default 0.5, >= 0. */
  stretch?: number;
  /** Relative weight grid evaluation may drop by culling lines that cannot matter on a tile.
   * Default 1e-9; 0 sums every line at every sample (the exact global sum). */
  tolerance?: number;
  /** [xmin, xmax, ymin, ymax] for the planar parametrization when uv0/uv1 are not given. */
  bounds?: [number, number, number, number];
}

export interface HeightFieldOptions {
  /** Smoothness, in data units; required, > 0. */
  sigma: number;
  /** Elongation along each line. Default 0.5, >= 0. */
  stretch?: number;
  /** Culling tolerance of grids, as in SurfaceOptions. */
  tolerance?: number;
}

/** A triangulated grid. Vertex (i, j) is at index j * nu + i (v outer). positions and normals
 * hold x, y, z per vertex; indices three vertices per triangle, counter-clockwise seen from the
 * side the normal points to. Periodic axes wrap with no duplicated seam vertices. A normal is
 * (0, 0, 0) where the surface has none. positions and normals are new arrays on every call,
 * unless the call is given an earlier result to reuse (see Surface.evaluateGrid); indices
 * depend only on the grid, so one object returns the same Uint32Array again for the same
 * resolutions: treat it as read-only (transferring it is fine: the next call makes a new
 * one). */
export interface Mesh {
  positions: Float32Array;
  normals: Float32Array;
  indices: Uint32Array;
  nu: number;
  nv: number;
  /** How many (sample, line) pairs the evaluation summed: the work culling left. */
  pairs: number;
}

/** Some rows of a Mesh: positions and normals of rows rowStart..rowEnd, no indices. */
export interface GridRows {
  positions: Float32Array;
  normals: Float32Array;
  nu: number;
  nv: number;
  pairs: number;
}
"#;

pub(crate) fn js_error(error: Error) -> JsError {
    JsError::new(&error.to_string())
}

/// Reads a coordinate array: `Float32Array`, `Float64Array` or an array of numbers.
pub(crate) fn numbers(argument: &str, value: &JsValue) -> Result<Vec<f64>, JsError> {
    if let Some(a) = value.dyn_ref::<Float64Array>() {
        return Ok(a.to_vec());
    }
    if let Some(a) = value.dyn_ref::<Float32Array>() {
        return Ok(a.to_vec().into_iter().map(f64::from).collect());
    }
    // Any other typed array (Uint16Array depth from a sensor, Int32Array heights): converted
    // element by element, as `new Float64Array(typed)` does. Not a DataView.
    if js_sys::ArrayBuffer::is_view(value) && !value.is_instance_of::<js_sys::DataView>() {
        return Ok(Float64Array::new(value).to_vec());
    }
    if Array::is_array(value) {
        let array = Array::from(value);
        return array
            .iter()
            .enumerate()
            .map(|(i, x)| {
                x.as_f64()
                    .ok_or_else(|| JsError::new(&format!("{argument}[{i}]: not a number")))
            })
            .collect();
    }
    let what = if value.is_undefined() {
        "missing"
    } else {
        "of the wrong type"
    };
    Err(JsError::new(&format!(
        "{argument}: {what}; expected a Float32Array, a Float64Array, another typed array or an array of numbers"
    )))
}

/// Reads an optional coordinate array property of the lines object.
fn property(object: &JsValue, name: &str) -> Result<Option<Vec<f64>>, JsError> {
    let value = Reflect::get(object, &JsValue::from_str(name)).unwrap_or(JsValue::UNDEFINED);
    if value.is_undefined() || value.is_null() {
        Ok(None)
    } else {
        numbers(name, &value).map(Some)
    }
}

fn required(object: &JsValue, name: &str) -> Result<Vec<f64>, JsError> {
    property(object, name)?.ok_or_else(|| {
        JsError::new(&format!(
            "{name}: missing; expected a Float32Array, a Float64Array or an array of numbers"
        ))
    })
}

fn lines_object(lines: &JsValue) -> Result<(), JsError> {
    if lines.is_object() {
        Ok(())
    } else {
        Err(JsError::new(
            "lines: expected an object { p0, p1, uv0, uv1 } of coordinate arrays",
        ))
    }
}

struct Options {
    topology: Option<String>,
    sigma: Option<f64>,
    stretch: Option<f64>,
    tolerance: Option<f64>,
    bounds: Option<[f64; 4]>,
}

/// Reads one option, naming it in the error: `options.sigma: invalid type: string "0.1", ...`.
fn option<T: DeserializeOwned>(object: &JsValue, key: &str) -> Result<Option<T>, JsError> {
    named_option(object, "options", key)
}

/// [`option`] of an object called `name` in messages.
pub(crate) fn named_option<T: DeserializeOwned>(
    object: &JsValue,
    name: &str,
    key: &str,
) -> Result<Option<T>, JsError> {
    let value = Reflect::get(object, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED);
    if value.is_undefined() {
        return Ok(None);
    }
    serde_wasm_bindgen::from_value(value)
        .map(Some)
        .map_err(|e| {
            let text = e.to_string();
            JsError::new(&format!(
                "{name}.{key}: {}",
                text.trim_start_matches("Error: ")
            ))
        })
}

/// Checks that `value` is an object whose keys are all in `known` (a misspelt key would
/// otherwise be ignored silently); `name` and `example` go into the error messages.
pub(crate) fn check_keys(
    value: &JsValue,
    name: &str,
    known: &[&str],
    example: &str,
) -> Result<(), JsError> {
    if !value.is_object() {
        return Err(JsError::new(&format!(
            "{name}: expected an object such as {example}"
        )));
    }
    for key in Object::keys(value.unchecked_ref::<Object>()).iter() {
        let key = key.as_string().unwrap_or_default();
        if !known.contains(&key.as_str()) {
            return Err(JsError::new(&format!(
                "{name}.{key}: unknown option; expected one of {}",
                known.join(", ")
            )));
        }
    }
    Ok(())
}

/// Reads an options object, refusing keys outside `known` (a misspelt `sigam` would otherwise
/// be ignored silently).
fn options(value: JsValue, known: &[&str]) -> Result<Options, JsError> {
    if value.is_undefined() || value.is_null() {
        return Err(JsError::new(
            "options.sigma: missing; sigma is required (a number > 0)",
        ));
    }
    check_keys(&value, "options", known, "{ sigma: 0.05 }")?;
    Ok(Options {
        topology: option(&value, "topology")?,
        sigma: option(&value, "sigma")?,
        stretch: option(&value, "stretch")?,
        tolerance: option(&value, "tolerance")?,
        bounds: option(&value, "bounds")?,
    })
}

fn smoothness(options: &Options) -> Result<Smoothness, JsError> {
    let sigma = options
        .sigma
        .ok_or_else(|| JsError::new("options.sigma: missing; sigma is required (a number > 0)"))?;
    Smoothness {
        sigma,
        stretch: options.stretch.unwrap_or(crate::DEFAULT_STRETCH),
    }
    .validated()
    .map_err(js_error)
}

pub(crate) fn f32_array(values: &[f32]) -> Float32Array {
    Float32Array::from(values)
}

/// A parametric surface F(u, v) fitted to 3-D lines. Free it with `.free()` when done: that
/// also frees the buffer in wasm memory its grids are evaluated into, which keeps the size of
/// the largest grid it evaluated (24 bytes a vertex).
#[wasm_bindgen(js_name = Surface)]
pub struct JsSurface {
    inner: Surface,
    indices: SharedIndices,
    /// Where grids are evaluated before they are copied out, kept for the next grid.
    output: RefCell<GridRows>,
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
        let options = self::options(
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
        Ok(data::distance_object(&report))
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

impl JsSurface {
    fn resolutions(&self, nu: f64, nv: f64) -> Result<(usize, usize), JsError> {
        let topology = self.inner.lines().topology();
        Ok((
            grid::resolution("nu", nu, topology.periodic_u()).map_err(js_error)?,
            grid::resolution("nv", nv, topology.periodic_v()).map_err(js_error)?,
        ))
    }
}

/// Reads a row range from JS numbers: whole numbers, start <= end (the grid checks the end).
fn row_range(start: f64, end: f64) -> Result<Range<usize>, JsError> {
    let whole = |x: f64| x.fract() == 0.0 && x >= 0.0 && x <= u32::MAX as f64;
    if whole(start) && whole(end) && start <= end {
        Ok(start as usize..end as usize)
    } else {
        Err(JsError::new(&format!(
            "rows: {start}..{end} is not a range of whole row numbers"
        )))
    }
}

/// The triangle indices of the last grid an object evaluated, kept as the JavaScript array it
/// returned: evaluating the same resolutions again returns that array, with no rebuilding and
/// no 6 * nu * nv copy (1.5 MB at 256 x 256).
#[derive(Default)]
struct SharedIndices(RefCell<Option<(usize, usize, Uint32Array)>>);

impl SharedIndices {
    fn get(&self, nu: usize, nv: usize, topology: Topology) -> Uint32Array {
        let mut cached = self.0.borrow_mut();
        if let Some((n_u, n_v, indices)) = cached.as_ref() {
            // A transferred array is detached (length 0; a grid has at least one triangle).
            if (*n_u, *n_v) == (nu, nv) && indices.length() > 0 {
                return indices.clone();
            }
        }
        let indices = Uint32Array::from(&grid::triangles(nu, nv, topology)[..]);
        *cached = Some((nu, nv, indices.clone()));
        indices
    }
}

#[wasm_bindgen]
extern "C" {
    /// An earlier `Mesh` or `GridRows` handed back to be filled again (optional in
    /// TypeScript, as an `Option` of this type is).
    #[wasm_bindgen(typescript_type = "Pick<Mesh, \"positions\" | \"normals\">")]
    pub type Reused;
}

/// The positions and normals arrays of `reuse`, an earlier `Mesh` or `GridRows` handed back to
/// be filled again; none without it.
fn reused_arrays(reuse: Option<Reused>) -> Result<[Option<Float32Array>; 2], JsError> {
    let Some(reuse) = reuse else {
        return Ok([None, None]);
    };
    let array = |key: &str| {
        Reflect::get(&reuse, &JsValue::from_str(key))
            .ok()
            .and_then(|value| value.dyn_into::<Float32Array>().ok())
            .map(Some)
            .ok_or_else(|| {
                JsError::new(&format!(
                    "reuse.{key}: not a Float32Array; expected a mesh an evaluation returned"
                ))
            })
    };
    Ok([array("positions")?, array("normals")?])
}

/// Evaluates rows of a grid with `evaluate` into `output`, the buffer an object keeps for its
/// grids, and copies them out into the `reused` arrays where they fit (see [`mesh_object`]).
fn rows_object(
    output: &RefCell<GridRows>,
    reused: [Option<Float32Array>; 2],
    indices: Option<&Uint32Array>,
    grid: (usize, usize),
    evaluate: impl FnOnce(&mut GridRows) -> Result<(), Error>,
) -> Result<JsValue, JsError> {
    // Taken rather than borrowed, so that no borrow can fail.
    let mut out = output.take();
    let mesh = evaluate(&mut out)
        .map_err(js_error)
        .and_then(|()| mesh_object(&out, reused, indices, grid));
    output.replace(out);
    mesh
}

/// A `Mesh` (or, without indices, `GridRows`) object of typed arrays: `rows` copied into the
/// `reused` arrays whose length fits, else into new ones.
fn mesh_object(
    rows: &GridRows,
    reused: [Option<Float32Array>; 2],
    indices: Option<&Uint32Array>,
    (nu, nv): (usize, usize),
) -> Result<JsValue, JsError> {
    let [positions, normals] = reused;
    // Not into an empty array: a transferred one is empty, and copying into it would throw.
    let fill = |values: &[f32], reused: Option<Float32Array>| match reused {
        Some(array) if !values.is_empty() && array.length() as usize == values.len() => {
            array.copy_from(values);
            array
        }
        _ => f32_array(values),
    };
    let object = Object::new();
    let set = |key: &str, value: JsValue| Reflect::set(&object, &JsValue::from_str(key), &value);
    set("positions", fill(&rows.positions, positions).into())
        .and(set("normals", fill(&rows.normals, normals).into()))
        .and(match indices {
            Some(indices) => set("indices", indices.into()),
            None => Ok(true),
        })
        .and(set("pairs", JsValue::from(rows.pairs as f64)))
        .and(set("nu", JsValue::from(nu as u32)))
        .and(set("nv", JsValue::from(nv as u32)))
        .map_err(|_| JsError::new("could not build the mesh object"))?;
    Ok(object.into())
}

/// Whether this module is a simd128 build (the package ships three and picks at `init()`).
#[wasm_bindgen(js_name = simdBuild)]
pub fn simd_build() -> bool {
    crate::simd::SIMD
}

/// Whether this module is the relaxed-SIMD build (simd128 with fused multiply-adds).
#[wasm_bindgen(js_name = relaxedSimdBuild)]
pub fn relaxed_simd_build() -> bool {
    crate::simd::RELAXED_SIMD
}

/// Rows per culling tile. Grids split by rows at multiples of this give exactly the values of
/// the whole grid (the tiles, and so the lines each one sums, are the same).
#[wasm_bindgen(js_name = gridTileRows)]
pub fn grid_tile_rows() -> u32 {
    crate::tiles::TILE as u32
}

/// The triangle indices of an nu x nv grid on a topology, as in `evaluateGrid`'s mesh: for
/// assembling a grid whose rows were evaluated elsewhere.
#[wasm_bindgen(js_name = gridIndices)]
pub fn grid_indices(nu: f64, nv: f64, topology: &str) -> Result<Uint32Array, JsError> {
    let topology: Topology = topology.parse().map_err(js_error)?;
    let nu = grid::resolution("nu", nu, topology.periodic_u()).map_err(js_error)?;
    let nv = grid::resolution("nv", nv, topology.periodic_v()).map_err(js_error)?;
    Ok(Uint32Array::from(&grid::triangles(nu, nv, topology)[..]))
}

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
        let options = self::options(options, &["sigma", "stretch", "tolerance"])?;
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

/// The accessors Surface and HeightField share (sigma, stretch, tolerance, lineCount), all on
/// the core Surface each one holds.
macro_rules! shared_accessors {
    ($class:ident, $js:ident, $units:literal) => {
        #[wasm_bindgen(js_class = $js)]
        impl $class {
            #[doc = concat!("Smoothness in ", $units, ". Setting it is cheap: the lines are not re-sent.")]
            #[wasm_bindgen(getter)]
            pub fn sigma(&self) -> f64 {
                self.core().smoothness().sigma
            }

            /// Sets sigma (> 0); on error the old sigma stays.
            #[wasm_bindgen(setter)]
            pub fn set_sigma(&mut self, sigma: f64) -> Result<(), JsError> {
                let s = Smoothness { sigma, ..self.core().smoothness() };
                self.core_mut().set_smoothness(s).map_err(js_error)
            }

            /// Elongation along each line (>= 0): sigma_along = sigma + stretch * length.
            #[wasm_bindgen(getter)]
            pub fn stretch(&self) -> f64 {
                self.core().smoothness().stretch
            }

            /// Sets stretch (>= 0); on error the old stretch stays.
            #[wasm_bindgen(setter)]
            pub fn set_stretch(&mut self, stretch: f64) -> Result<(), JsError> {
                let s = Smoothness { stretch, ..self.core().smoothness() };
                self.core_mut().set_smoothness(s).map_err(js_error)
            }

            /// The relative weight grid evaluation may drop by culling (default 1e-9); 0 sums
            /// every line at every sample.
            #[wasm_bindgen(getter)]
            pub fn tolerance(&self) -> f64 {
                self.core().tolerance()
            }

            /// Sets the culling tolerance (0 to below 1).
            #[wasm_bindgen(setter)]
            pub fn set_tolerance(&mut self, tolerance: f64) -> Result<(), JsError> {
                self.core_mut().set_tolerance(tolerance).map_err(js_error)
            }

            /// The number of lines, N.
            #[wasm_bindgen(getter, js_name = lineCount)]
            pub fn line_count(&self) -> usize {
                self.core().lines().len()
            }
        }
    };
}

shared_accessors!(JsSurface, Surface, "parameter units");
shared_accessors!(JsHeightField, HeightField, "data units");

impl JsSurface {
    fn core(&self) -> &Surface {
        &self.inner
    }

    fn core_mut(&mut self) -> &mut Surface {
        &mut self.inner
    }
}

impl JsHeightField {
    fn core(&self) -> &Surface {
        self.inner.surface()
    }

    fn core_mut(&mut self) -> &mut Surface {
        self.inner.surface_mut()
    }
}

/// Reads a height field's grid arguments.
fn height_grid(
    xmin: f64,
    xmax: f64,
    ymin: f64,
    ymax: f64,
    nx: f64,
    ny: f64,
) -> Result<(PlanarDomain, usize, usize), JsError> {
    let domain = PlanarDomain::new(xmin, xmax, ymin, ymax).map_err(js_error)?;
    let nx = grid::resolution("nx", nx, false).map_err(js_error)?;
    let ny = grid::resolution("ny", ny, false).map_err(js_error)?;
    Ok((domain, nx, ny))
}
