//! Turning real data into lines: polygon meshes and their readers, edge selection,
//! parametrizations, height grids and images, depth maps. Depends on `model/` only: it never
//! evaluates a surface.

pub(crate) mod depth_lines;
pub(crate) mod edges;
pub(crate) mod embedding;
pub(crate) mod gray_image;
pub(crate) mod height_grid;
pub(crate) mod mesh_lines;
pub(crate) mod parametrization;
pub(crate) mod polygon_mesh;
pub(crate) mod readers;
