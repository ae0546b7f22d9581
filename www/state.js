// The viewer's state: a few objects, each handed by viewer.js to the modules that read or write
// it; test-hook.js reads them all. Beyond these a module keeps only what no other module reads
// (the pointers of a drag, the hash it wrote last).
import { DEFAULT_PRESET } from "./presets.js";

export const RES_MIN = 16, RES_MAX = 512;

export function createState() {
  return {
    /** What the controls show and the link carries. */
    state: {
      preset: DEFAULT_PRESET, // a preset id, a sample id, or "import"
      data: null, // LineData
      input: null, // the mesh or image the lines come from (see openInput), or null for line files
      mode: "parametric", // "parametric" | "height"
      topology: "plane",
      sigma: 0.05, // uv units (parametric) or data units (height)
      stretch: 0.5,
      resolution: 128,
      colourBy: "material", // "material" | "height" | "distance"
      wireframe: false,
      trim: true, // an open mesh's surface only where its data is (trim.js)
      lines: true,
      through: false,
      camera: { yaw: -58, pitch: 30, distance: 200, target: [0, 0, 0] },
    },
    /** The surface: the mesh on screen, what the pool holds, how close it comes to the input. */
    surface: {
      mesh: null, // the mesh on screen, with { key, sigma, stretch, topology, data, coarse, ms, min, max, distance }
      spare: null, // the mesh shown before it (no longer drawn): the next grid refills its arrays
      lastGood: null, // the job whose lines the pool holds: { key, data, preset, mode, topology, sigma, stretch }
      poolSmoothness: null, // the pool's { sigma, stretch }
      lines: null, // the LineData whose lines the renderer holds
      costPerVertex: null, // ms per vertex of recent evaluations, for the coarse grid
      autoFrame: false, // frame the first full mesh of a new data set (it may rise above its lines)
      evaluations: 0, // meshes shown
      fullShownAt: 0, // performance.now() when the last full (not coarse) grid was shown
      distance: null, // the vertex distance on screen: { key, sigma, stretch, rms, max, relativeRms, relativeMax, ... }
      distanceProgress: null, // { key, done } while a measurement runs
    },
    /** Evaluations asked for and running, and the input work that comes before them. */
    jobs: {
      pending: null, // { coarse } of the newest request not yet started
      running: false,
      idleWaiters: [],
      refineTimer: 0,
      inputWork: Promise.resolve(), // opening a file or sample, re-deriving a mesh's lines
      requested: 0,
      dropped: 0, // stale results not shown
    },
    /** Frames: drawn on demand, at most one a display frame. */
    drawing: {
      queued: false,
      frames: 0,
      drawnEvaluations: 0, // the evaluation count when the last frame was drawn
      deviceSize: null, // [w, h] in device pixels from the ResizeObserver, when it knows them
    },
    /** Data sets being opened, and what their loads took. */
    loading: {
      datasets: 0, // the last data set's id
      latest: 0, // the newest mesh or image load: it wins over one still running
      progressStart: 0,
      progress: [], // every load stage shown: { name, stage, ms } since the load began
      loads: [], // per mesh or image load: { name, lineCount, readMs, parseMs, linesMs, firstSurfaceMs, fullMs, distanceMs }
      fixtures: new Map(), // file name -> LineData
      samples: new Map(), // sample id -> its file's bytes
    },
    /** The message on screen, and which part of the viewer it is about. */
    message: { text: null, source: null },
    /** What start() makes: the WebGL2 renderer, the surface workers, the input worker. */
    services: { renderer: null, pool: null, meshes: null },
  };
}

/** The surface's identity apart from its smoothness: what the pool's lines must be rebuilt for. */
export const surfaceKey = (state) => `${state.data?.id}|${state.mode}|${state.topology}`;
