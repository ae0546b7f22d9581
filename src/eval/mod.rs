//! How a surface is evaluated: the exact float64 reference, and the fast path that sums only
//! the lines that can matter on each tile of samples, in float32 lanes where that is exact
//! enough. `flat/` serves the plane, the cylinder and the torus; `sphere/` the sphere; both
//! go the same way: prepared lines (`line.rs`), float32 tile terms (`tile.rs`), the tile walk
//! (`walk.rs`). Depends on `model/` only.

pub(crate) mod cells;
pub(crate) mod culling;
pub(crate) mod flat;
pub(crate) mod gaussian;
pub(crate) mod lanes;
pub(crate) mod normal_writer;
pub(crate) mod online_sums;
pub mod reference;
pub(crate) mod sphere;
pub(crate) mod tile_export;
pub(crate) mod tile_sums;
pub(crate) mod tiling;

#[cfg(test)]
mod tests;
