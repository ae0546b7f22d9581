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
//! cylinder, sphere ([`mod@sphere`]), torus, texture coordinates).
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
#![warn(missing_docs)]

mod bounds;
pub mod culling;
mod depth;
mod distance;
mod edges;
mod error;
mod gray_image;
pub mod grid;
mod height_field;
pub mod images;
pub mod kernel;
mod lines;
mod mesh;
mod mesh_io;
mod mesh_lines;
mod parametrization;
mod parametrize;
mod points;
pub mod reference;
mod sample;
pub mod simd;
mod smoothness;
pub mod sphere;
mod sphere_tile;
mod sums;
mod surface;
mod terrain;
pub mod tile_kernel;
pub mod tiles;
mod topology;
pub mod visit;

#[cfg(target_arch = "wasm32")]
pub mod bindings;

pub use depth::{detect_depth_lines, DepthLineOptions, DepthMap};
pub use distance::DistanceReport;
pub use edges::{mesh_edges, EdgeSelection};
pub use error::Error;
pub use gray_image::{GrayImage, MAX_PIXELS};
pub use grid::{GridRows, Mesh};
pub use height_field::HeightField;
pub use lines::{Line, LineArrays, LineGeometry, LineSet};
pub use mesh::PolygonMesh;
pub use mesh_io::{read_mesh, read_obj, read_off, read_ply, read_stl, MeshFormat};
pub use mesh_lines::MeshLines;
pub use parametrization::{cylinder_axis, Axis, Parametrization, VertexParameters};
pub use parametrize::PlanarDomain;
pub use sample::Sample;
pub use smoothness::{Smoothness, DEFAULT_STRETCH};
pub use surface::{Surface, DEFAULT_TOLERANCE};
pub use terrain::{HeightGrid, MAX_GRID_VERTICES};
pub use topology::Topology;
