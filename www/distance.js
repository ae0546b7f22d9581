// How close the surface comes to the input mesh's vertices (a depth map's pixels) at their own
// u, v: RMS and max, relative to the vertices' bounding-box diagonal. Measured on one worker in
// pieces, so that a newer request waits for at most one piece. The cost grows with vertices x
// lines; past DISTANCE_WORK it is measured on an even sample of the vertices (the readout says
// so), so that a huge mesh gets an estimate soon.
import { surfaceKey } from "./state.js";

const DISTANCE_WORK = 5e7, PIECE_WORK = 1e7;

/**
 * Measures the distance for `job` (a full grid just shown) into `surface.distance`, for a mesh
 * input in the parametric form; gives up when a newer request comes (it is measured after it).
 */
export async function measureDistance(job, { state, surface, jobs, services, messages, readout }) {
  const points = job.data.points;
  if (!points || job.mode !== "parametric") {
    if (surface.distance !== null) { surface.distance = null; readout(); }
    return;
  }
  const key = `${job.key}|${job.sigma}|${job.stretch}`;
  if (surface.distance?.key === key) return;
  const sample = distanceSample(points, job.data.count);
  const piece = Math.max(64, Math.floor(PIECE_WORK / job.data.count));
  const t0 = performance.now();
  let sumSquares = 0, count = 0, max = 0, maxVertex = -1;
  try {
    for (let a = 0; a < sample.count; a += piece) {
      if (jobs.pending || surfaceKey(state) !== job.key) return;
      surface.distanceProgress = { key, done: a / sample.count };
      readout();
      const b = Math.min(sample.count, a + piece);
      const r = await services.pool.distanceToPoints(sample.positions.subarray(3 * a, 3 * b), sample.uv.subarray(2 * a, 2 * b));
      sumSquares += r.rms * r.rms * r.count;
      count += r.count;
      if (r.max >= max) { max = r.max; maxVertex = sample.index(a + r.maxVertex); }
    }
  } catch (error) {
    messages.show(`Vertex distance failed: ${error.message}`, "surface");
    surface.distance = null;
    return;
  } finally {
    surface.distanceProgress = null;
    readout();
  }
  if (surfaceKey(state) !== job.key) return;
  const rms = Math.sqrt(sumSquares / count), diagonal = points.diagonal;
  surface.distance = {
    key, sigma: job.sigma, stretch: job.stretch, ms: performance.now() - t0,
    rms, max, maxVertex, diagonal, count, vertexCount: sample.total, sampled: count < sample.total,
    relativeRms: rms / diagonal, relativeMax: max / diagonal,
  };
  readout();
}

/** All the vertices, or an even sample of them when vertices x lines is past DISTANCE_WORK. */
function distanceSample(points, lineCount) {
  const total = points.positions.length / 3;
  const count = Math.min(total, Math.max(256, Math.floor(DISTANCE_WORK / lineCount)));
  if (count === total) return { positions: points.positions, uv: points.uv, count, total, index: (k) => k };
  const step = total / count, pick = (k) => Math.floor(k * step);
  const positions = new Float64Array(3 * count), uv = new Float64Array(2 * count);
  for (let k = 0; k < count; k++) {
    const v = pick(k);
    positions.set(points.positions.subarray(3 * v, 3 * v + 3), 3 * k);
    uv.set(points.uv.subarray(2 * v, 2 * v + 2), 2 * k);
  }
  return { positions, uv, count, total, index: pick };
}
