// The viewer's input worker: reads meshes, height images and depth images with the package
// and turns them into lines, off the main thread, so a large file never freezes the page.
// It holds the open meshes by id until the viewer releases them; messages run one at a time.
import { serve } from "/pkg/messages.js";
import init, * as raglines from "/pkg/raglines.js";

const meshes = new Map(); // id -> InputMesh
let nextId = 1;
// Per open mesh, what mesh.coverage needs of the lines made from it: Map(lines id -> { vertexUv,
// topology }), a copy, since the reply transfers the lines' own arrays to the page. The last
// two: the lines on screen and newer ones, which the page may yet refuse and go back from.
const madeLines = new Map();
const LINES_KEPT = 2;
let nextLinesId = 1;

/** A function of the package, or an error saying this build does not have it. */
function need(name) {
  const f = name.split(".").reduce((o, k) => o?.[k], raglines);
  if (typeof f !== "function") throw new Error(`this build of the package has no ${name}`);
  return f;
}

/** The largest minus the smallest sample of an image (1 for a flat one). */
function sampleRange(depth) {
  let lo = Infinity, hi = -Infinity;
  for (const x of depth) {
    if (x < lo) lo = x;
    if (x > hi) hi = x;
  }
  return hi > lo ? hi - lo : 1;
}

/**
 * `relief`: when no scale is given, the height (or depth) range is this fraction of the image's
 * larger side, so an image of any bit depth opens with a sensible shape.
 */
function autoScale({ depth, width, height }, relief) {
  return (relief * (Math.max(width, height) - 1)) / sampleRange(depth);
}

function summary(mesh) {
  return {
    kind: "mesh",
    format: mesh.format,
    vertexCount: mesh.vertexCount,
    faceCount: mesh.faceCount,
    edgeCount: mesh.edgeCount,
    closed: mesh.closed,
    hasTexcoords: mesh.hasTexcoords,
    autoParametrization: mesh.autoParametrization,
  };
}

/**
 * The pixels with data as points, in depthLines' coordinates (x = column, y = height - 1 - row,
 * z = depth; u, v = x, y over width - 1, height - 1): the viewer measures how far the fitted
 * surface is from them as it does for a mesh's vertices.
 */
function depthPoints(depth, width, height) {
  const positions = [], uv = [];
  for (let row = 0; row < height; row++) {
    for (let column = 0; column < width; column++) {
      const d = depth[row * width + column];
      if (!(d > 0) || !Number.isFinite(d)) continue; // no data
      const y = height - 1 - row;
      positions.push(column, y, d);
      uv.push(column / (width - 1), y / (height - 1));
    }
  }
  return { vertexPositions: Float64Array.from(positions), vertexUv: Float64Array.from(uv) };
}

/** Keeps what coverage needs of lines `linesId` of mesh `id`, and forgets the oldest past LINES_KEPT. */
function keepLines(id, linesId, kept) {
  if (!madeLines.has(id)) madeLines.set(id, new Map());
  const made = madeLines.get(id);
  made.set(linesId, kept);
  if (made.size > LINES_KEPT) made.delete(made.keys().next().value);
}

/** The lines as a plain object of typed arrays, to be transferred. */
function plain(lines) {
  return {
    p0: lines.p0, p1: lines.p1, uv0: lines.uv0, uv1: lines.uv1,
    topology: lines.topology, parametrization: lines.parametrization ?? null, lineCount: lines.lineCount,
    vertexPositions: lines.vertexPositions ?? null, vertexUv: lines.vertexUv ?? null,
    quality: lines.quality ?? null, // a mesh's: { foldedFaces, faces, areaRatio: [p5, p95] }
  };
}

const handlers = {
  async init({ module }) {
    await init({ module_or_path: module });
    return {};
  },

  /** kind "mesh": a mesh file; "height": a PNG as a height grid; "depth": a PNG as a depth map. */
  open({ bytes, name, kind, scale, relief = 0.25 }) {
    const t0 = performance.now();
    const png = new Uint8Array(bytes);
    // the image's samples (scale 1): its size, and the range the automatic scale spans
    const image = kind === "mesh" ? null : need("readDepthImage")(png);
    if (kind === "depth") {
      const factor = scale ?? autoScale(image, relief);
      const { depth, width, height } = need("readDepthImage")(png, { scale: factor });
      const t1 = performance.now();
      const lines = need("depthLines")(depth, width, height);
      Object.assign(lines, depthPoints(depth, width, height));
      return {
        mesh: null,
        summary: { kind: "depth", format: "depth PNG", width, height, scale: factor, lineCount: lines.lineCount },
        lines: plain(lines),
        parseMs: t1 - t0, linesMs: performance.now() - t1,
      };
    }
    let mesh, zScale = null;
    if (kind === "height") {
      zScale = scale ?? autoScale(image, relief);
      need("InputMesh.fromHeightImage");
      mesh = raglines.InputMesh.fromHeightImage(png, { zScale });
    } else {
      mesh = raglines.InputMesh.read(png, name);
    }
    const id = nextId++;
    meshes.set(id, mesh);
    const size = image ? { width: image.width, height: image.height } : {};
    return { mesh: id, summary: { ...summary(mesh), zScale, ...size }, parseMs: performance.now() - t0 };
  },

  /** The lines of open mesh `mesh` (its id) for MeshLineOptions. */
  lines({ mesh: id, options }) {
    const mesh = meshes.get(id);
    if (!mesh) throw new Error(`mesh ${id} is not open`);
    const t0 = performance.now();
    const lines = mesh.lines(options);
    const linesId = nextLinesId++;
    keepLines(id, linesId, { vertexUv: lines.vertexUv.slice(), topology: lines.topology });
    return { lines: { ...plain(lines), id: linesId }, linesMs: performance.now() - t0 };
  },

  /**
   * Which samples of an nu x nv grid lie on open mesh `mesh`'s data, for its lines `lines`
   * (their id): a Uint8Array, or null when the mesh or those lines are no longer kept (the
   * grid asking is stale).
   */
  coverage({ mesh: id, lines, nu, nv }) {
    const mesh = meshes.get(id), kept = madeLines.get(id)?.get(lines);
    return { coverage: mesh && kept ? mesh.coverage(kept, nu, nv) : null };
  },

  /** Frees open mesh `mesh` (nothing when it is not open). */
  release({ mesh: id }) {
    meshes.get(id)?.free();
    meshes.delete(id);
    madeLines.delete(id);
    return {};
  },
};

serve(handlers);
