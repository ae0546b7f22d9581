// Evaluations in the surface workers, one job at a time: a request made while a job runs waits,
// and of the requests waiting only the newest is kept. While a slider moves, each request is
// for a coarse grid sized to come back within COARSE_BUDGET_MS; the full grid follows once the
// hand has stopped. An open mesh's grid comes with its coverage of the data (trim.js). After a
// full grid, the vertex distance (distance.js).
import { measureDistance } from "./distance.js";
import { RES_MIN, surfaceKey } from "./state.js";
import { gridCoverage } from "./trim.js";

const COARSE_BUDGET_MS = 30; // a coarse grid while a slider moves should come back this fast
const REFINE_AFTER_MS = 250; // the hand has stopped when no input came for this long

/**
 * Runs jobs for `state` in `services.pool`, with `jobs` as the queue; `show` puts a grid on
 * screen, `restored` follows a failed change, after which `state` is what the pool holds again.
 */
export function createScheduler(deps) {
  const { state, surface, jobs, services, messages, show, restored, writeHash } = deps;

  /** Asks for the surface of `state` as it is when the request is taken up. */
  function request({ coarse = false } = {}) {
    jobs.requested++;
    jobs.pending = { coarse };
    if (!jobs.running) pump();
  }

  function coarseResolution(full) {
    const cost = surface.costPerVertex;
    if (cost === null) return Math.min(full, 48);
    return Math.max(RES_MIN, Math.min(full, Math.floor(Math.sqrt(COARSE_BUDGET_MS / cost))));
  }

  async function pump() {
    jobs.running = true;
    while (jobs.pending) {
      const { coarse } = jobs.pending;
      jobs.pending = null;
      const job = {
        key: surfaceKey(state), data: state.data, input: state.input, preset: state.preset, mode: state.mode, topology: state.topology,
        sigma: state.sigma, stretch: state.stretch,
      };
      job.resolution = coarse ? coarseResolution(state.resolution) : state.resolution;
      job.coarse = job.resolution < state.resolution;
      const mesh = surface.mesh;
      if (mesh && mesh.key === job.key && mesh.sigma === job.sigma && mesh.stretch === job.stretch && mesh.nu === job.resolution) continue;
      // 1. the lines, if the data, form or topology changed
      if (!surface.lastGood || surface.lastGood.key !== job.key) {
        try {
          const options = { sigma: job.sigma, stretch: job.stretch };
          if (job.mode === "height") await services.pool.setHeightField({ p0: job.data.p0, p1: job.data.p1 }, options);
          else await services.pool.setSurface(job.data.arrays(), { ...options, topology: job.topology });
          surface.lastGood = job;
          surface.poolSmoothness = { sigma: job.sigma, stretch: job.stretch };
        } catch (error) {
          messages.show(`Could not build the surface: ${error.message}`, "surface");
          if (surface.lastGood) restore(surface.lastGood);
          continue;
        }
      }
      let reuse = null;
      try {
        // 2. the smoothness, if it changed
        if (surface.poolSmoothness.sigma !== job.sigma || surface.poolSmoothness.stretch !== job.stretch) {
          await services.pool.setSmoothness({ sigma: job.sigma, stretch: job.stretch });
          surface.poolSmoothness = { sigma: job.sigma, stretch: job.stretch };
        }
        // 3. the grid
        const [n, nv] = gridSize(job);
        const t0 = performance.now();
        reuse = surface.spare;
        surface.spare = null;
        // which of the grid's samples lie on an open mesh's data: in the input worker, meanwhile
        const coverage = gridCoverage(job, n, nv, services.meshes);
        const result = job.mode === "height"
          ? await services.pool.evaluateMesh(...job.data.bounds, n, nv, reuse)
          : await services.pool.evaluateGrid(n, nv, reuse);
        const ms = performance.now() - t0, cost = surface.costPerVertex;
        surface.costPerVertex = cost === null ? ms / (n * nv) : 0.5 * cost + 0.5 * (ms / (n * nv));
        const covered = await coverage;
        if (surfaceKey(state) !== job.key) {
          jobs.dropped++; // a newer request changed the surface itself: this result is stale
          surface.spare = result;
          continue;
        }
        show(result, job, ms, covered);
        messages.clear("surface");
      } catch (error) {
        surface.spare ??= reuse; // a failed grid leaves the arrays it was given as they were
        messages.show(`Evaluation failed: ${error.message}`, "surface");
        continue;
      }
      // 4. how close the surface comes to the input vertices, once the hand has stopped
      if (!job.coarse && !jobs.pending) await measureDistance(job, deps);
    }
    jobs.running = false;
    settleIdle();
  }

  /** Puts the controls back to what the pool holds (after a failed change). */
  function restore(good) {
    Object.assign(state, { data: good.data, input: good.input, preset: good.preset, mode: good.mode, topology: good.topology, sigma: good.sigma, stretch: good.stretch });
    restored();
  }

  function settleIdle() {
    if (jobs.running || jobs.pending) return;
    const waiters = jobs.idleWaiters;
    jobs.idleWaiters = [];
    requestAnimationFrame(() => requestAnimationFrame(() => waiters.forEach((w) => w())));
  }

  /** Resolves when no evaluation is queued or running and the last mesh has been drawn. */
  function idle() {
    return new Promise((resolve) => {
      jobs.idleWaiters.push(resolve);
      settleIdle();
    });
  }

  /** Input work (opening a file or sample, re-deriving a mesh's lines), which quiet() waits for. */
  function track(promise) {
    jobs.inputWork = Promise.allSettled([jobs.inputWork, promise]);
    return promise;
  }

  /** Resolves when no input work runs and the evaluations are idle. */
  async function quiet() {
    for (;;) {
      const work = jobs.inputWork;
      await work;
      await idle();
      if (work === jobs.inputWork && !jobs.running && !jobs.pending) return;
    }
  }

  /** A slider moved: a coarse grid now, the full one when the hand stops. */
  function moving() {
    request({ coarse: true });
    clearTimeout(jobs.refineTimer);
    jobs.refineTimer = setTimeout(() => request(), REFINE_AFTER_MS);
  }

  /** A change is done: the full grid, and the link. */
  function settled() {
    clearTimeout(jobs.refineTimer);
    writeHash();
    request();
  }

  return { request, moving, settled, idle, track, quiet };
}

/**
 * The grid of a job: `resolution` samples along u, and as many along v; a depth map keeps its
 * image's aspect, so that at its own width the samples sit on its pixels (between them the
 * surface jumps at every discontinuity, which shows as a comb).
 */
function gridSize(job) {
  const n = job.resolution, s = job.input?.summary;
  if (s?.kind !== "depth" || !(s.width > 1 && s.height > 1)) return [n, n];
  return [n, Math.max(RES_MIN, Math.round(((n - 1) * (s.height - 1)) / (s.width - 1)) + 1)];
}
