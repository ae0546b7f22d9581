// Trimming the surface of an open mesh to its data. The grid covers the whole unit square of
// u, v, but an open mesh's parameter image (a disk's circle-like map, a scan's outline) does
// not: past its boundary the surface only extrapolates. The input worker says which grid
// samples lie on the data (InputMesh.coverage), and only the triangles among them are drawn.
import { coveredTriangles } from "/pkg/raglines.js";

const GRIDS_KEPT = 8; // coverages kept per data set: a few resolutions, the coarse and full grid

/** Per LineData, its coverages by grid size: Map("nu x nv" -> Promise<Uint8Array | null>). */
const coverages = new WeakMap();

/**
 * Whether the surface of `job` (or the state) can be trimmed: a mesh's lines on an open
 * topology, in the parametric form (the single-valued form's grid is over x, y, not u, v).
 */
export function trimApplies({ data, mode, topology }) {
  return Boolean(data?.meshLines) && mode === "parametric" && (topology === "plane" || topology === "cylinder");
}

/**
 * Which samples of `job`'s nu x nv grid lie on its mesh's data: resolves to a Uint8Array, or
 * to null when there is nothing to trim or the coverage could not be had (then the whole grid
 * is drawn). Never rejects; asked of the input worker once per data set and grid size.
 */
export function gridCoverage(job, nu, nv, meshes) {
  if (!trimApplies(job)) return Promise.resolve(null);
  if (!coverages.has(job.data)) coverages.set(job.data, new Map());
  const cache = coverages.get(job.data), key = `${nu} x ${nv}`;
  if (!cache.has(key)) {
    const { mesh, lines } = job.data.meshLines;
    const coverage = meshes.coverage(mesh, lines, nu, nv).catch((error) => {
      console.warn(`coverage of the ${key} grid: ${error.message}`);
      return null;
    });
    // null (stale lines, or a failure) is not kept: a later grid asks again
    coverage.then((c) => c === null && cache.delete(key));
    cache.set(key, coverage);
    if (cache.size > GRIDS_KEPT) cache.delete(cache.keys().next().value); // the oldest
  }
  return cache.get(key);
}

/**
 * What the renderer draws of `mesh` (a grid shown, with its `coverage` or null): with `trim`,
 * the covered triangles (computed once per mesh) and the coverage for the wireframe; else all.
 */
export function drawnTriangles(mesh, trim) {
  if (!trim || !mesh.coverage) return { indices: mesh.indices, covered: null };
  mesh.trimmed ??= coveredTriangles(mesh.indices, mesh.coverage);
  return { indices: mesh.trimmed, covered: mesh.coverage };
}
