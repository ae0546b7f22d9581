// One evaluation worker of SurfaceWorkers (workers.js): holds a Surface or HeightField built
// from the lines sent once, and evaluates rows of grids on request. Messages are handled in
// order, one at a time.
import { serve } from "./messages.js";
import init, { gridIndices, gridTileRows, HeightField, relaxedSimdBuild, simdBuild, Surface } from "./raglines.js";

let model = null;

const handlers = {
  async init({ module }) {
    await init({ module_or_path: module });
    return { tileRows: gridTileRows(), simd: simdBuild(), relaxedSimd: relaxedSimdBuild() };
  },
  lines({ kind, lines, options }) {
    const next = kind === "heightField" ? new HeightField(lines, options) : new Surface(lines, options);
    model?.free();
    model = next;
    return { lineCount: model.lineCount };
  },
  smoothness({ smoothness }) {
    // One rebuild, and a refused pair leaves the model as it was.
    model.setSmoothness(smoothness);
    return {};
  },
  rows({ grid, start, end, reuse }) {
    // `reuse`: this worker's last rows, sent back to be filled again where they fit.
    const part = grid.bounds
      ? model.evaluateMeshRows(...grid.bounds, grid.nu, grid.nv, start, end, reuse)
      : model.evaluateGridRows(grid.nu, grid.nv, start, end, reuse);
    return { positions: part.positions, normals: part.normals, pairs: part.pairs };
  },
  tiles({ grid, start, end, limit }) {
    // For GpuSurface: this band's float32 tiles as records, the rest evaluated here. The
    // arrays are views of wasm memory: copied (and the copies transferred) before anything
    // else runs here.
    if (!model.exportGridTiles) throw new Error("exportGridTiles: the workers hold a HeightField, not a Surface");
    const t = model.exportGridTiles(grid.nu, grid.nv, start, end, limit);
    const { kind, tilesExported, tilesF32, tilesF64, pairs, pairsExported } = t;
    const [positions, normals, patches, slots, terms] = [t.positions, t.normals, t.patches, t.slots, t.terms].map((a) => a.slice());
    return { kind, positions, normals, patches, slots, terms, tilesExported, tilesF32, tilesF64, pairs, pairsExported };
  },
  distance({ positions, uv }) {
    if (!model.distanceToPoints) throw new Error("distanceToPoints: the workers hold a HeightField, not a Surface");
    return model.distanceToPoints(positions, uv);
  },
  indices({ nu, nv, topology }) {
    return { indices: gridIndices(nu, nv, topology) };
  },
};

serve(handlers, ({ type }) => {
  if (!model && type !== "init" && type !== "lines" && type !== "indices") {
    throw new Error("no lines yet: call setSurface or setHeightField first");
  }
});
