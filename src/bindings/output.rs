//! Results out to JavaScript: meshes and grid rows as typed arrays (refilling a caller's
//! arrays where they fit), the triangle indices an object keeps, and facts about the build.

use super::convert::{f32_array, js_error};
use crate::api::grid_mesh::GridRows;
use crate::eval::lanes::{RELAXED_SIMD, SIMD};
use crate::eval::tiling::TILE;
use crate::model::{grid_layout, Error, Topology};
use core::cell::RefCell;
use js_sys::{Float32Array, Object, Reflect, Uint32Array};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// The triangle indices of the last grid an object evaluated, kept as the JavaScript array it
/// returned: evaluating the same resolutions again returns that array, with no rebuilding and
/// no 6 * nu * nv copy (1.5 MB at 256 x 256).
#[derive(Default)]
pub(crate) struct SharedIndices(RefCell<Option<(usize, usize, Uint32Array)>>);

impl SharedIndices {
    pub(crate) fn get(&self, nu: usize, nv: usize, topology: Topology) -> Uint32Array {
        let mut cached = self.0.borrow_mut();
        if let Some((n_u, n_v, indices)) = cached.as_ref() {
            // A transferred array is detached (length 0; a grid has at least one triangle).
            if (*n_u, *n_v) == (nu, nv) && indices.length() > 0 {
                return indices.clone();
            }
        }
        let indices = Uint32Array::from(&grid_layout::triangles(nu, nv, topology)[..]);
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
pub(crate) fn reused_arrays(reuse: Option<Reused>) -> Result<[Option<Float32Array>; 2], JsError> {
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
pub(crate) fn rows_object(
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
pub(crate) fn mesh_object(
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
    SIMD
}

/// Whether this module is the relaxed-SIMD build (simd128 with fused multiply-adds).
#[wasm_bindgen(js_name = relaxedSimdBuild)]
pub fn relaxed_simd_build() -> bool {
    RELAXED_SIMD
}

/// The address of a local of this call: the same on every call while the shadow stack is
/// intact. The package's guard compares it with the first one to tell an instance that a trap
/// or an exception unwound (leaving the stack pointer moved) from a working one.
#[wasm_bindgen(js_name = stackMark, skip_typescript)]
pub fn stack_mark() -> u32 {
    let mark = 0u8;
    core::hint::black_box(&mark) as *const u8 as u32
}

/// Rows per culling tile. Grids split by rows at multiples of this give exactly the values of
/// the whole grid (the tiles, and so the lines each one sums, are the same).
#[wasm_bindgen(js_name = gridTileRows)]
pub fn grid_tile_rows() -> u32 {
    TILE as u32
}

/// The triangle indices of an nu x nv grid on a topology, as in `evaluateGrid`'s mesh: for
/// assembling a grid whose rows were evaluated elsewhere.
#[wasm_bindgen(js_name = gridIndices)]
pub fn grid_indices(nu: f64, nv: f64, topology: &str) -> Result<Uint32Array, JsError> {
    let topology: Topology = topology.parse().map_err(js_error)?;
    let nu = grid_layout::resolution("nu", nu, topology.periodic_u()).map_err(js_error)?;
    let nv = grid_layout::resolution("nv", nv, topology.periodic_v()).map_err(js_error)?;
    Ok(Uint32Array::from(
        &grid_layout::triangles(nu, nv, topology)[..],
    ))
}
