//! How close a surface comes to the vertices it was fitted to: RMS and largest distance.

/// Distances from data points (a mesh's vertices) to a fitted surface.
///
/// The distance of a vertex is `|F(u, v) - P|`, measured at the vertex's own parameters: the
/// fit's residual there. It bounds the distance to the nearest point of the surface from
/// above, and is what a person tunes sigma by: small where the surface follows the data
/// (sharp edges, noise too), larger where it smooths. Every point counts once, so the copies
/// a reader makes of a vertex on a texture seam count once each. A single point (or points
/// that all coincide) has a diagonal of 0, and relative values are then infinite or NaN.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceReport {
    /// Root mean square distance, in data units.
    pub rms: f64,
    /// Largest distance, in data units.
    pub max: f64,
    /// The vertex with the largest distance.
    pub max_vertex: usize,
    /// Diagonal of the vertices' bounding box: the scale to read the distances against.
    pub diagonal: f64,
    /// Number of vertices measured.
    pub count: usize,
}

impl DistanceReport {
    /// `rms / diagonal`.
    pub fn relative_rms(&self) -> f64 {
        self.rms / self.diagonal
    }

    /// `max / diagonal`.
    pub fn relative_max(&self) -> f64 {
        self.max / self.diagonal
    }
}
