//! What users call: the parametric [`Surface`](surface::Surface), the single-valued
//! [`HeightField`](height_field::HeightField), their output meshes and distance reports.
//! Depends on `model/` and `eval/`.

pub(crate) mod distance;
pub(crate) mod grid_mesh;
pub(crate) mod height_field;
pub(crate) mod surface;
