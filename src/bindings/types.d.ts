// Types of the arguments and results the bindings read and build by hand; wasm-bindgen
// appends them to the generated declarations.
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
/** Which edges of a mesh become lines and how its vertices get their parameters. */
export interface MeshLineOptions {
  /** "all" (default); { minDihedral: degrees }: only edges whose two faces meet at least that
   * far from flat, plus boundary edges; { fraction, seed? }: a seeded random part of the edges. */
  edges?: "all" | { minDihedral: number } | { fraction: number; seed?: number };
  /** Default "auto": see InputMesh.autoParametrization. */
  parametrization?: "auto" | "planar" | "best-fit" | "cylindrical" | "spherical" | "toroidal" | "texcoords" | "disk" | "sphere-map" | "cylinder-map";
  /** cylindrical: the axis (default: found from the face normals). With "auto": the axis of
   * the cylindrical projection when auto picks it, and taken instead of "disk" or
   * "cylinder-map" when the projection about it folds nothing. */
  axis?: { origin: [number, number, number]; direction: [number, number, number] };
  /** spherical: the centre (default: the vertices' centroid). With "auto": the centre of the
   * spherical projection when auto picks it, and taken instead of "sphere-map" when the
   * projection from it folds nothing. */
  center?: [number, number, number];
  /** One part of a mesh of several: "largest" or an index into InputMesh.topology.components
   * (0 is the largest); vertexPositions and vertexUv are then that part's. */
  component?: "largest" | number;
}

/** A mesh's edges as lines: pass { p0, p1, uv0, uv1 } and { topology } to new Surface. */
export interface MeshLines {
  p0: Float64Array;
  p1: Float64Array;
  uv0: Float64Array;
  uv1: Float64Array;
  topology: "plane" | "cylinder" | "torus" | "sphere";
  /** The parametrization used ("auto" resolved). */
  parametrization: string;
  lineCount: number;
  /** x, y, z per mesh vertex. */
  vertexPositions: Float64Array;
  /** u, v per mesh vertex: with vertexPositions, what Surface.distanceToPoints takes. */
  vertexUv: Float64Array;
  /** How good the parametrization is: triangles folded (the surface is torn there), and the
   * 5th and 95th percentiles of each triangle's share of the domain over its share of the
   * mesh's area (1 and 1 keep areas; far apart, one sigma cannot fit every part). */
  quality: { foldedFaces: number; faces: number; areaRatio: [number, number] };
}

/** A mesh's topology: what decides how it can be parametrized. */
export interface MeshTopologyReport {
  /** Connected parts, largest first. genus is null where the counts fit no orientable surface. */
  components: { faces: number; vertices: number; edges: number; boundaries: number; euler: number; genus: number | null }[];
  /** Edges in more than two faces. */
  nonManifoldEdges: number;
  /** Edges between faces of opposite orientation. */
  misorientedEdges: number;
  /** In words: "a disk (one boundary loop)", "2 components: ...". */
  description: string;
}

/** Grid spacing of a height grid: vertex (i, j) sits at (i dx, j dy). */
export interface HeightGridOptions {
  /** Default 1, > 0. */
  dx?: number;
  /** Default 1, > 0. */
  dy?: number;
  /** Images only: height = sample value * zScale. Default 1. */
  zScale?: number;
}

/** The depth-map line detector's parameters (defaults in brackets). */
export interface DepthLineOptions {
  /** A jump beyond this fraction of the nearer depth is a discontinuity [0.02]. */
  jumpThreshold?: number;
  /** The least change of surface normal, in degrees, that makes a crease [20]. */
  creaseAngle?: number;
  /** Half the size of the windows normals are fitted on, pixels [3]. */
  creaseRadius?: number;
  /** How far a chain may stray from its straight segment, pixels [1]. */
  straightness?: number;
  /** How far a chain's depth may stray from the segment's, fraction of the depth [0.01]. */
  depthTolerance?: number;
  /** Shorter segments are dropped, pixels [3]. */
  minLength?: number;
  /** Longer segments are cut into parts no longer than this, pixels [8]. */
  maxLength?: number;
  /** Interior lines along rows and columns every this many pixels; 0 for none [8]. */
  fillSpacing?: number;
  /** Lines on the far side of discontinuities too [true]. */
  farSide?: boolean;
  /** Lines along the image border [true]. */
  border?: boolean;
}

/** Lines found in a depth map, for new Surface(lines, { topology: "plane", sigma }). */
export interface DepthLines {
  p0: Float64Array;
  p1: Float64Array;
  uv0: Float64Array;
  uv1: Float64Array;
  topology: "plane";
  lineCount: number;
}

/** Distances from data points to a surface, measured at each point's own parameters. */
export interface DistanceReport {
  rms: number;
  max: number;
  /** The point with the largest distance. */
  maxVertex: number;
  /** Diagonal of the points' bounding box. */
  diagonal: number;
  count: number;
  /** rms / diagonal. */
  relativeRms: number;
  /** max / diagonal. */
  relativeMax: number;
}
