//! What a surface is made of, independent of how it is evaluated: lines, smoothness, the
//! parameter domains (topologies, the sphere chart, the planar domain), grid layout, samples,
//! bounding boxes and errors. Depends on nothing else in the crate.

pub(crate) mod bounding_box;
pub(crate) mod error;
pub(crate) mod grid_layout;
pub(crate) mod lines;
pub(crate) mod planar_domain;
pub(crate) mod sample;
pub(crate) mod smoothness;
pub(crate) mod sphere_chart;
pub(crate) mod topology;

pub use error::Error;
pub use lines::{Line, LineArrays, LineGeometry, LineSet, MAX_COORDINATE, MAX_LINES};
pub use planar_domain::PlanarDomain;
pub use sample::Sample;
pub use smoothness::{Smoothness, DEFAULT_STRETCH, MAX_PERIODIC_SIGMA};
pub use sphere_chart::{sphere_point, sphere_tangents, sphere_uv, SPHERE_RADIUS};
pub use topology::Topology;
