// What is on screen: the newest mesh handed to the renderer with its colour values, frames
// drawn on demand at the canvas's device-pixel size, and the legend and readout over the view.
import { boundingBox, distanceToLines, fillMissingNormals } from "/pkg/io.js";
import { cameraView, MAP_DISTANCE, MAP_HEIGHT, MAP_LINES, mapColour } from "/pkg/render.js";
import { drawnTriangles } from "./trim.js";
import { $, fmt } from "./ui.js";

/**
 * Draws `surface.mesh` and `state.data`'s lines with `services.renderer` on `canvas`.
 * `defaultCamera` frames a new data set once its first full mesh is there.
 */
export function createDisplay({ state, surface, drawing, services, canvas, defaultCamera, writeHash }) {
  /**
   * Puts the evaluation `result` of `job` on screen; the mesh it replaces becomes the spare.
   * `coverage`: which grid samples lie on an open mesh's data (trim.js), or null.
   */
  function show(result, job, ms, coverage = null) {
    const renderer = services.renderer, coarse = job.coarse;
    fillMissingNormals(result);
    if (surface.lines !== job.data) {
      const d = job.data, z0 = new Float32Array(d.count), z1 = new Float32Array(d.count);
      for (let i = 0; i < d.count; i++) { z0[i] = d.p0[3 * i + 2]; z1[i] = d.p1[3 * i + 2]; }
      renderer.setLines(d.p0, d.p1, z0, z1);
      surface.lines = d;
    }
    surface.spare = surface.mesh;
    const mesh = Object.assign(result, { key: job.key, sigma: job.sigma, stretch: job.stretch, topology: job.mode === "height" ? "plane" : job.topology, data: job.data, coarse, ms, distance: null, coverage, trimmed: null });
    surface.mesh = mesh;
    const [lo, hi] = boundingBox(mesh.positions);
    Object.assign(mesh, { min: lo, max: hi });
    if (surface.autoFrame && !coarse) {
      surface.autoFrame = false;
      state.camera = defaultCamera();
      writeHash();
    }
    renderer.setMesh(mesh, colourValues(), mesh.topology, drawnTriangles(mesh, state.trim));
    renderer.setInward(mesh.topology !== "plane" && pointsInward(mesh));
    surface.evaluations++;
    if (!coarse) surface.fullShownAt = performance.now();
    readout();
    invalidate();
  }

  /** The surface's per-vertex colour values: heights, or distances to the nearest line. */
  function colourValues() {
    const mesh = surface.mesh, n = mesh.positions.length / 3;
    const values = new Float32Array(n);
    if (state.colourBy === "distance") {
      mesh.distance ??= distanceToLines(mesh.positions, mesh.data);
      values.set(mesh.distance.distance);
    } else {
      for (let v = 0; v < n; v++) values[v] = mesh.positions[3 * v + 2];
    }
    return values;
  }

  /** After "trim to data" changed: the surface's triangles on the data, or all of them. */
  function retrim() {
    if (surface.mesh) services.renderer.setTriangles(drawnTriangles(surface.mesh, state.trim));
    invalidate();
  }

  /** After the colouring changed. */
  function recolour() {
    if (surface.mesh) services.renderer.setValues(colourValues());
  }

  function valueRange() {
    const data = surface.mesh?.data ?? state.data;
    if (!data) return [0, 1];
    const lo = data.min[2], hi = data.max[2];
    return hi > lo ? [lo, hi] : [lo - 0.5, hi + 0.5];
  }

  /** The surface's height colours span the lines' values and the surface's own heights. */
  function heightRange() {
    const [lo, hi] = valueRange(), mesh = surface.mesh;
    return mesh?.min ? [Math.min(lo, mesh.min[2]), Math.max(hi, mesh.max[2])] : [lo, hi];
  }

  /** Asks for a frame. */
  function invalidate() {
    if (drawing.queued) return;
    drawing.queued = true;
    requestAnimationFrame(frame);
  }

  function frame() {
    drawing.queued = false;
    const renderer = services.renderer, mesh = surface.mesh;
    if (!renderer) return;
    resize();
    renderer.draw(cameraView(state.camera, state.data), {
      colourBy: { material: 0, height: 1, distance: 2 }[state.colourBy],
      range: state.colourBy === "distance" ? [0, mesh?.distance?.max || 1] : heightRange(),
      lineRange: valueRange(),
      lineBias: 0.006 * (mesh?.data ?? state.data ?? { diagonal: 1 }).diagonal,
      // a mesh's thousands of edges as hairlines, so the surface between them shows
      lineHalfWidth: (mesh?.data ?? state.data)?.count > 400 ? 1.0 : 2.1,
      wireframe: state.wireframe,
      lines: state.lines,
      through: state.through,
      dpr: window.devicePixelRatio || 1,
    });
    drawing.frames++;
    drawing.drawnEvaluations = surface.evaluations;
    legend();
  }

  function resize() {
    const dpr = window.devicePixelRatio || 1, deviceSize = drawing.deviceSize;
    let [w, h] = [Math.round(canvas.clientWidth * dpr), Math.round(canvas.clientHeight * dpr)];
    // the observer's exact device pixels, unless they disagree with devicePixelRatio (emulation)
    if (deviceSize && Math.abs(deviceSize[0] - w) <= 2 && Math.abs(deviceSize[1] - h) <= 2) [w, h] = deviceSize;
    if (w > 0 && h > 0 && (canvas.width !== w || canvas.height !== h)) {
      canvas.width = w;
      canvas.height = h;
    }
  }

  /**
   * Redraws when the canvas's size changes: exact device pixels where the browser reports them
   * (and then a zoom or a move to another screen resizes too); otherwise CSS pixels times
   * devicePixelRatio, re-read when it changes.
   */
  function watchSize() {
    const observer = new ResizeObserver(([entry]) => {
      const box = entry.devicePixelContentBoxSize?.[0];
      drawing.deviceSize = box ? [box.inlineSize, box.blockSize] : null;
      invalidate();
    });
    try {
      observer.observe(canvas, { box: "device-pixel-content-box" });
    } catch {
      observer.observe(canvas);
    }
    const watchRatio = () => {
      matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`).addEventListener("change", () => {
        invalidate();
        watchRatio();
      }, { once: true });
    };
    watchRatio();
  }

  /** The readout over the view: lines, grid, timing, workers, the vertex distance, a mesh's map. */
  function readout() {
    const d = state.data, mesh = surface.mesh, pool = services.pool;
    const cells = {
      "r-lines": d ? String(d.count) : "–",
      "r-grid": mesh ? `${mesh.nu} × ${mesh.nv}${mesh.coarse ? " (coarse)" : ""}` : "–",
      "r-ms": mesh ? `${mesh.ms < 10 ? mesh.ms.toFixed(1) : Math.round(mesh.ms)} ms` : "–",
      "r-simd": pool?.relaxedSimd ? "relaxed" : pool?.simd ? "yes" : "no",
      "r-workers": pool ? String(pool.size) : "–",
      "r-device": pool?.device ?? "–",
    };
    for (const [id, text] of Object.entries(cells)) $(id).textContent = text;
    // the vertex distance: RMS and max over the input mesh's vertices, relative to its diagonal
    const points = state.data?.points, dist = surface.distance, progress = surface.distanceProgress;
    $("r-distance-row").hidden = !points;
    $("r-distance-label").textContent = state.input?.kind === "depth" ? "pixel distance" : "vertex distance";
    if (points) {
      const current = dist && dist.sigma === state.sigma && dist.stretch === state.stretch && state.mode === "parametric";
      $("r-distance-row").classList.toggle("stale", !current);
      const pct = (x) => `${(100 * x).toPrecision(2)}%`;
      const measuring = progress ? ` · measuring ${Math.round(100 * progress.done)}%` : "";
      $("r-distance").textContent = state.mode !== "parametric" ? "parametric form only"
        : !dist ? `…${measuring}`
        : dist.sampled ? `RMS ≈ ${pct(dist.relativeRms)} · max ≥ ${pct(dist.relativeMax)} of diagonal (${dist.count} of ${dist.vertexCount} vertices)${measuring}`
        : `RMS ${pct(dist.relativeRms)} · max ${pct(dist.relativeMax)} of diagonal${measuring}`;
    }
    $("r-form").textContent = state.mode === "height" ? "z = f(x, y)" : `F(u, v) · ${state.topology}`;
    mapReadout();
  }

  /**
   * A mesh's parametrization and how good it is: "sphere-map · 0 folded · area ratio
   * 0.82-1.16". Folded triangles tear the surface, so a count above 0 is in the warning colour.
   */
  function mapReadout() {
    const quality = state.data?.quality;
    $("r-map-row").hidden = !quality;
    if (!quality) return;
    const [p5, p95] = quality.areaRatio;
    $("r-map-name").textContent = state.data.parametrization;
    $("r-map-folded").textContent = `${quality.foldedFaces} folded`;
    $("r-map-folded").classList.toggle("warn", quality.foldedFaces > 0);
    $("r-map-area").textContent = `area ratio ${ratio(p5)}-${ratio(p95)}`;
  }

  function legend() {
    const element = $("legend"), mesh = surface.mesh;
    const stops = (row) => Array.from({ length: 9 }, (_, k) => `rgb(${mapColour(row, k / 8).join(",")})`).join(",");
    const rows = [];
    const [lo, hi] = valueRange();
    if (state.lines) rows.push(["lines: data value z", stops(MAP_LINES), lo, hi]);
    if (state.colourBy === "height") rows.push(["surface: height z", stops(MAP_HEIGHT), ...heightRange()]);
    if (state.colourBy === "distance" && mesh?.distance) rows.push(["surface: distance to the nearest line", stops(MAP_DISTANCE), 0, mesh.distance.max]);
    const html = rows.map(([label, gradient, a, b]) =>
      `<div class="legend-row"><div class="legend-label">${label}</div><div class="legend-bar" style="background:linear-gradient(90deg,${gradient})"></div>` +
      `<div class="legend-ends"><span>${fmt(a, 3)}</span><span>${fmt(b, 3)}</span></div></div>`).join("");
    if (element.innerHTML !== html) element.innerHTML = html;
    element.hidden = rows.length === 0;
  }

  return { show, retrim, recolour, invalidate, frame, watchSize, readout };
}

/** An area ratio to two decimals, or two significant digits when it is that small. */
const ratio = (x) => (x >= 0.1 ? x.toFixed(2) : fmt(x, 2));

/** Whether most normals point towards the mesh's centroid (so its outside is the back side). */
function pointsInward({ positions: P, normals: N }) {
  const n = P.length / 3, c = [0, 0, 0];
  for (let v = 0; v < n; v++) for (let k = 0; k < 3; k++) c[k] += P[3 * v + k] / n;
  let sum = 0;
  for (let v = 0; v < n; v++) {
    for (let k = 0; k < 3; k++) sum += N[3 * v + k] * (P[3 * v + k] - c[k]);
  }
  return sum < 0;
}
