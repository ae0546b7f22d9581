//! Smooth surfaces fitted to scattered 3-D line segments: Goshtasby's rational-Gaussian
//! weighted mean over lines.
//!
//! Each line gets a Gaussian stretched along it; the surface is the weighted mean of the
//! lines' linear values, and one smoothness parameter sigma moves it from following the lines
//! closely (sharp edges) to a smooth global shape. `../shared/SPEC.md` of the project is the
//! exact contract; [`mod@reference`] implements it in float64 and [`Surface`] is what the package
//! runs. Real data comes in through [`read_mesh`] (OBJ, PLY, OFF, STL), [`HeightGrid`] (terrain,
//! also from 16-bit PNG) and [`detect_depth_lines`] (depth maps); [`MeshLines`] turns a mesh's
//! edges into lines with every vertex parametrized ([`Parametrization`]: plane, best-fit plane,
//! cylinder, sphere ([`sphere_point`]), torus, texture coordinates).
//!
//! ```
//! use raglines::{LineArrays, LineSet, Smoothness, Surface, Topology};
//! // Two lines; u, v come from x, y through the lines' bounding box (the paper's eqs. 20-25).
//! let p0 = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0];
//! let p1 = [1.0, 0.0, 0.0, 1.0, 1.0, 1.0];
//! let arrays = LineArrays { p0: &p0, p1: &p1, uv0: None, uv1: None };
//! let lines = LineSet::from_arrays(&arrays, Topology::Plane, None).unwrap();
//! let surface = Surface::new(lines, Smoothness::new(0.05).unwrap()).unwrap();
//! let mesh = surface.evaluate_grid(32, 32).unwrap();
//! assert_eq!(mesh.indices.len(), 31 * 31 * 6);
//! ```
//!
//! The crate's layers, each a folder with dependencies pointing one way, are described in
//! `ARCHITECTURE.md`: `model` (what a surface is made of), `eval` (how it is evaluated),
//! `api` (what users call), `input` (real data into lines) and, in the wasm build, `bindings`.
#![warn(missing_docs)]

// The tests of internals sit beside the code and share the helpers of the tests under
// `tests/`, which name the crate `raglines`.
#[cfg(test)]
extern crate self as raglines;
#[cfg(test)]
#[macro_use]
#[path = "../tests/common/mod.rs"]
mod test_support;
// In a worker, a long test keeps no page busy: ChromeDriver stops waiting for a page whose
// main thread is blocked for 30 s.
#[cfg(all(test, target_arch = "wasm32"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_dedicated_worker);

mod api;
mod eval;
mod input;
mod model;

#[cfg(target_arch = "wasm32")]
mod bindings;

pub use api::distance::DistanceReport;
pub use api::grid_mesh::{GridRows, Mesh};
pub use api::height_field::HeightField;
pub use api::surface::{Surface, DEFAULT_TOLERANCE};
pub use eval::reference;
pub use input::depth_lines::{detect_depth_lines, DepthLineOptions, DepthMap};
pub use input::edges::{mesh_edges, EdgeSelection};
pub use input::embedding::{Component, MapQuality, MeshTopology};
pub use input::gray_image::{GrayImage, MAX_PIXELS};
pub use input::height_grid::{HeightGrid, MAX_GRID_VERTICES};
pub use input::mesh_lines::MeshLines;
pub use input::parametrization::{cylinder_axis, Axis, Parametrization, VertexParameters};
pub use input::polygon_mesh::PolygonMesh;
pub use input::readers::{read_mesh, read_obj, read_off, read_ply, read_stl, MeshFormat};
pub use model::{
    sphere_point, sphere_tangents, sphere_uv, Error, Line, LineArrays, LineGeometry, LineSet,
    PlanarDomain, Sample, Smoothness, Topology, DEFAULT_STRETCH, MAX_COORDINATE, MAX_LINES,
    MAX_PERIODIC_SIGMA, SPHERE_RADIUS,
};

/// Where the samples of a grid sit and how they are joined: the layout every grid of
/// [`Surface::evaluate_grid`] and [`HeightField::evaluate_mesh`] follows.
pub mod grid {
    pub use crate::model::grid_layout::{axis, axis_value, triangles, MAX_RESOLUTION};

    /// Grids evaluated in bands of rows cut at multiples of this many rows give exactly the
    /// values of the whole grid: every tile keeps the same lines whatever else is evaluated.
    pub const BAND_ROWS: usize = crate::eval::tiling::TILE;
}
