// The data sets: the paper's presets (fixture line files), line files and meshes or images
// opened or dropped, the samples (opened like dropped files), and what a link asks for. A mesh
// or image is read in the input worker (meshes.js), in stages with a progress indication: parse,
// lines, a coarse first surface, then the full grid.
import { boundingBox, LineData, parseLineFile } from "/pkg/io.js";
import { fileKind, lineOptions, suggestedSigma } from "./meshes.js";
import { DEFAULT_PRESET, presetOf } from "./presets.js";
import { sampleOf } from "./samples.js";
import { $, fmt } from "./ui.js";
import { readHash } from "./url-state.js";

const STAGES = ["reading", "parsing", "lines", "first surface", "refining"];
const LINES_SHOWN_UP_TO = 20000; // more edges than this hide the surface: they open hidden (L shows them)

/**
 * Opens data sets into `state`, then asks `scheduler` for their surface; `sync` puts the
 * controls to `state`. On failure the previous surface stays and a message says why.
 */
export function createDatasets(deps) {
  const { state, surface, loading, message, services, messages, scheduler, camera, invalidate, writeHash, sync } = deps;

  /** Shows a preset; `overrides` (from a link) replace its defaults. */
  async function loadPreset(id, overrides = {}) {
    const preset = presetOf(id);
    if (!preset) throw new Error(`no preset ${id}`);
    let data;
    try {
      data = withId(await fixture(preset.file));
    } catch (error) {
      messages.show(`Could not load ${preset.file}: ${error.message}`);
      return;
    }
    const mode = overrides.mode ?? preset.mode;
    const list = data.sigmas[mode === "height" ? "height_field" : "parametric"] ?? [];
    if (state.input) services.meshes.release(state.input.id);
    Object.assign(state, {
      preset: id,
      data,
      input: null,
      mode,
      topology: mode === "height" ? "plane" : overrides.topology ?? data.topology,
      sigma: overrides.sigma ?? list[0] ?? (mode === "height" ? 0.05 * data.size : 0.05),
      stretch: overrides.stretch ?? data.stretch ?? 0.5,
      resolution: overrides.resolution ?? state.resolution,
      lines: overrides.lines ?? true,
      through: overrides.through ?? preset.through ?? false,
    });
    for (const key of ["colourBy", "wireframe", "trim"]) if (overrides[key] !== undefined) state[key] = overrides[key];
    state.camera = overrides.camera ?? camera.defaultCamera();
    surface.autoFrame = !overrides.camera;
    if (!overrides.preset) messages.clear();
    await showState();
  }

  async function fixture(file) {
    if (!loading.fixtures.has(file)) {
      const response = await fetch(`/fixtures/${file}`);
      if (!response.ok) throw new Error(`/fixtures/${file}: ${response.status} ${response.statusText}`);
      loading.fixtures.set(file, parseLineFile(await response.text(), file));
    }
    return loading.fixtures.get(file);
  }

  /** After `state` took a new data set: the controls, the link, and (once drawn) its surface. */
  async function showState(request) {
    sync();
    writeHash();
    scheduler.request(request);
    await scheduler.idle();
  }

  /** A copy of `data` with a new data set id (the surface's key). */
  function withId(data) {
    const copy = Object.create(Object.getPrototypeOf(data));
    return Object.assign(copy, data, { id: ++loading.datasets });
  }

  /** Opens a file chosen or dropped: lines, a mesh or an image. */
  async function importFile(file) {
    messages.clear("import"); // the last file's complaint is about that file, not this one
    const kind = fileKind(file.name);
    if (kind === "mesh" || kind === "image") {
      const started = performance.now();
      progress(file.name, "reading", started);
      let bytes;
      try {
        bytes = await file.arrayBuffer();
      } catch (error) {
        endProgress();
        messages.show(`${file.name}: could not be read (${error.message}). The surface was not changed.`, "import");
        return;
      }
      // a PNG is a height grid (a terrain) unless its name says it is a depth map
      const as = kind === "mesh" ? "mesh" : /depth/i.test(file.name) ? "depth" : "height";
      await openInput({ name: file.name, bytes, kind: as, started, readMs: performance.now() - started });
      return;
    }
    if (kind === null) {
      messages.show(`${file.name}: not a file the viewer reads (lines: .json, .csv; meshes: .obj, .ply, .off, .stl; images: .png). The surface was not changed.`, "import");
      return;
    }
    let data;
    try {
      const text = await file.text();
      data = withId(parseLineFile(text, file.name));
    } catch (error) {
      messages.show(`${error.message}. The surface was not changed.`, "import");
      return;
    }
    messages.clear();
    const previousCamera = state.camera;
    const hasHeight = !data.hasUV && data.topology === "plane";
    Object.assign(state, {
      preset: "import",
      data,
      input: null,
      mode: "parametric",
      topology: data.topology,
      sigma: data.sigmas.parametric?.[0] ?? 0.05,
      stretch: data.stretch ?? state.stretch,
    });
    if (!hasHeight && state.mode === "height") state.mode = "parametric";
    state.camera = camera.framing(-58, 30, 0.95);
    surface.autoFrame = true;
    await showState();
    if (state.data !== data) {
      refused(previousCamera);
      messages.show(`${file.name}: ${refusal()}. The surface was not changed.`, "import");
    }
  }

  /** After the package refused new lines: the scheduler restored the previous surface and said why. */
  function refused(previousCamera) {
    state.camera = previousCamera;
    surface.autoFrame = false;
    invalidate();
    writeHash();
  }

  /** Why the package refused the lines, from the scheduler's message. */
  const refusal = () => message.text?.replace(/^Could not build the surface: /, "") ?? "not accepted";

  function progress(name, stage, started) {
    if (started !== undefined) loading.progressStart = started;
    $("progress-text").textContent = `${name}: ${stage}…`;
    $("progress-bar").value = STAGES.indexOf(stage);
    $("progress").hidden = false;
    loading.progress.push({ name, stage, ms: performance.now() - loading.progressStart });
  }

  function endProgress() {
    $("progress").hidden = true;
  }

  /** LineData for lines from the input worker, with the mesh's vertices for the distance. */
  function lineDataOf(lines, input) {
    const data = new LineData({
      p0: lines.p0, p1: lines.p1, uv0: lines.uv0, uv1: lines.uv1, topology: lines.topology,
      name: input.name.replace(/\.[^.]*$/, ""), description: describeInput(input, lines),
    });
    data.id = ++loading.datasets;
    data.parametrization = lines.parametrization;
    data.quality = lines.quality; // a mesh's map: { foldedFaces, faces, areaRatio }, or null
    // the mesh and lines the input worker measures the grid's coverage of the data for (a
    // depth map's lines come from no mesh)
    data.meshLines = lines.id ? { mesh: input.id, lines: lines.id } : null;
    data.points = lines.vertexPositions && lines.vertexUv
      ? { positions: lines.vertexPositions, uv: lines.vertexUv, diagonal: boxDiagonal(lines.vertexPositions) }
      : null;
    return data;
  }

  /**
   * Opens a mesh or image: parse (in the input worker), lines, a coarse first surface, then the
   * full grid. `spec`: { name, bytes, kind: "mesh" | "height" | "depth", scale?, sample?, sigma?,
   * parametrization?, edges?, started?, readMs?, overrides? }. Resolves to whether it is on screen;
   * on failure the previous surface stays and a message says why.
   */
  async function openInput(spec) {
    const load = ++loading.latest;
    const meshes = services.meshes;
    const started = spec.started ?? performance.now();
    const times = { name: spec.name, readMs: spec.readMs ?? 0 };
    const failed = (error) => {
      if (load === loading.latest) endProgress();
      messages.show(`${spec.name}: ${error.message}. The surface was not changed.`, "import");
      return false;
    };
    progress(spec.name, "parsing", started);
    const keep = spec.kind === "mesh" ? null : spec.bytes.slice(0); // a PNG can be re-read as the other kind
    let opened;
    try {
      opened = await meshes.open(spec.bytes, spec.name, { kind: spec.kind, scale: spec.scale });
    } catch (error) {
      return failed(error);
    }
    times.parseMs = opened.parseMs;
    const input = {
      id: opened.mesh, name: spec.name, kind: spec.kind, bytes: keep, summary: opened.summary,
      scale: spec.scale ?? null, sample: spec.sample ?? null,
      parametrization: spec.parametrization ?? "auto", edges: spec.edges ?? "all", angle: spec.angle ?? 15, fraction: spec.fraction ?? 0.5,
    };
    let lines = opened.lines;
    if (!lines) {
      if (load !== loading.latest) return meshes.release(input.id), false;
      progress(spec.name, "lines");
      try {
        const result = await meshes.lines(input.id, lineOptions(input));
        lines = result.lines;
        times.linesMs = result.linesMs;
      } catch (error) {
        meshes.release(input.id);
        return failed(error);
      }
    } else {
      times.linesMs = opened.linesMs;
    }
    if (load !== loading.latest) return meshes.release(input.id), false;
    const data = lineDataOf(lines, input);
    progress(spec.name, "first surface");
    const previous = { input: state.input, camera: state.camera };
    const o = spec.overrides ?? {};
    Object.assign(state, {
      preset: spec.sample ?? "import",
      data,
      input,
      mode: o.mode === "height" && data.topology === "plane" ? "height" : "parametric",
      topology: data.topology,
      sigma: o.sigma ?? spec.sigma ?? (spec.kind === "depth" ? depthSigma(opened.summary) : suggestedSigma(lines)),
      stretch: o.stretch ?? spec.stretch ?? (spec.kind === "depth" ? 0.1 : state.stretch),
      resolution: o.resolution ?? state.resolution,
      lines: o.lines ?? data.count <= LINES_SHOWN_UP_TO,
      through: o.through ?? false,
    });
    for (const key of ["colourBy", "wireframe", "trim"]) if (o[key] !== undefined) state[key] = o[key];
    surface.distance = null;
    surface.costPerVertex = null; // a new data set: its first grid is the coarse default
    state.camera = o.camera ?? camera.defaultCamera();
    surface.autoFrame = !o.camera;
    messages.clear();
    await showState({ coarse: true });
    if (state.data !== data) {
      if (state.input !== input) meshes.release(input.id);
      if (state.input === previous.input) {
        refused(previous.camera);
        return failed(new Error(refusal()));
      }
      return false; // something newer is on screen
    }
    if (previous.input && previous.input.id !== input.id) meshes.release(previous.input.id);
    times.firstSurfaceMs = performance.now() - started;
    times.lineCount = data.count;
    progress(spec.name, "refining");
    scheduler.request();
    await scheduler.idle();
    times.fullMs = surface.fullShownAt - started;
    times.distanceMs = surface.distance?.ms ?? null;
    loading.loads.push(times);
    if (load === loading.latest) endProgress();
    return true;
  }

  /** New lines from the open mesh after a parametrization or edge-subset change. */
  async function rederive(previous) {
    const input = state.input;
    progress(input.name, "lines", performance.now());
    let lines;
    try {
      lines = (await services.meshes.lines(input.id, lineOptions(input))).lines;
    } catch (error) {
      Object.assign(input, previous);
      endProgress();
      sync();
      messages.show(`${input.name}: ${error.message}. The lines were not changed.`, "input");
      return;
    }
    messages.clear("input");
    const data = lineDataOf(lines, input);
    state.data = data;
    state.topology = data.topology;
    if (state.topology !== "plane") state.mode = "parametric";
    sync();
    writeHash();
    progress(input.name, "first surface");
    scheduler.request();
    await scheduler.idle();
    endProgress();
  }

  /** Re-reads the open PNG (as the other kind, or with another z scale). */
  async function reopenImage(changes) {
    const input = state.input, sample = sampleOf(input.sample);
    const sameKind = (changes.kind ?? input.kind) === input.kind;
    // the other kind is another data set: its own sigma and view; a new z scale keeps them
    await openInput({
      name: input.name, bytes: input.bytes.slice(0), kind: input.kind, scale: input.scale,
      sample: sample?.kind === (changes.kind ?? input.kind) ? input.sample : null,
      ...changes,
      overrides: sameKind ? { sigma: state.sigma, stretch: state.stretch, camera: state.camera, resolution: state.resolution } : { resolution: state.resolution },
    });
  }

  /** Opens a sample like a dropped file; `overrides` (from a link) replace its defaults. */
  async function loadSample(id, overrides = {}) {
    const sample = sampleOf(id);
    const started = performance.now();
    progress(sample.file, "reading", started);
    try {
      if (!loading.samples.has(id)) {
        const response = await fetch(`samples/${sample.file}`);
        if (!response.ok) throw new Error(`${response.status} ${response.statusText}`);
        loading.samples.set(id, await response.arrayBuffer());
      }
    } catch (error) {
      endProgress();
      messages.show(`Could not load samples/${sample.file}: ${error.message}`);
      return false;
    }
    return openInput({
      name: sample.file, bytes: loading.samples.get(id).slice(0), kind: sample.kind, scale: sample.scale ?? undefined,
      sample: id, sigma: sample.sigma, stretch: sample.stretch, parametrization: overrides.parametrization, edges: overrides.edges,
      angle: overrides.angle, fraction: overrides.fraction, started, readMs: performance.now() - started, overrides,
    });
  }

  /** Opens what the link asks for: a sample, a preset, or Table 1 with a message. */
  async function applyHash() {
    const h = readHash();
    if (sampleOf(h.preset) && (await loadSample(h.preset, h))) return;
    const id = presetOf(h.preset) ? h.preset : DEFAULT_PRESET;
    if (h.preset && h.preset !== id) {
      messages.show(h.preset === "import" ? "The link was to an imported file, which links cannot carry: showing Table 1." : `No preset "${h.preset}": showing Table 1.`, "info");
    }
    await loadPreset(id, h);
  }

  return { loadPreset, loadSample, importFile, rederive, reopenImage, applyHash };
}

/** What an input mesh or image is, and how many lines it gave. */
export function describeInput(input, lines) {
  const s = input.summary;
  if (s.kind === "depth") return `${input.name}: a ${s.width} × ${s.height} depth map, ${lines.lineCount} lines along its edges and creases, u, v from the pixels.`;
  const what = s.format === "heights" ? `a ${s.width} × ${s.height} height grid (z ${fmt(s.zScale, 3)} per sample value)` : `${s.format}, ${s.vertexCount} vertices, ${s.faceCount} faces`;
  return `${input.name}: ${what}, ${s.edgeCount} edges${s.closed ? ", closed" : ""}${s.hasTexcoords ? ", with texture coordinates" : ""}.`;
}

/** About half a pixel keeps a depth map's jumps sharp (and a stretch of 0.1 its lines short). */
const depthSigma = ({ width }) => Number((0.5 / (width - 1)).toPrecision(2));

/** The diagonal of the bounding box of x, y, z triples. */
function boxDiagonal(positions) {
  const [lo, hi] = boundingBox(positions);
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}
