// window.raglinesViewer: what the browser tests (tests/js/viewer.test.mjs) and make-picture.mjs
// read of the viewer and the calls they make. Built here and nowhere else, as getters over the
// state objects (state.js), so it always says what the viewer holds.
export function installTestHook({ state, surface, jobs, drawing, loading, message, services, scheduler, datasets }) {
  window.raglinesViewer = {
    /** The package started and the link's data set is open. */
    get ready() { return document.body.dataset.ready === "true"; },
    get evaluations() { return surface.evaluations; }, // meshes shown
    get requested() { return jobs.requested; },
    get dropped() { return jobs.dropped; }, // stale results not shown
    get frames() { return drawing.frames; },
    get drawnEvaluations() { return drawing.drawnEvaluations; }, // the evaluation count when the last frame was drawn
    get vertexCount() { return surface.mesh ? surface.mesh.nu * surface.mesh.nv : 0; },
    get lineCount() { return surface.mesh?.data.count ?? 0; }, // of the mesh on screen
    get grid() { return surface.mesh ? [surface.mesh.nu, surface.mesh.nv] : null; },
    get coarse() { return surface.mesh?.coarse ?? false; },
    get lastMs() { return surface.mesh?.ms ?? null; },
    get error() { return message.text; },
    get simd() { return services.pool?.simd ?? false; },
    get relaxedSimd() { return services.pool?.relaxedSimd ?? false; },
    get fullShownAt() { return surface.fullShownAt; }, // performance.now() when the last full grid was shown
    get progress() { return loading.progress; }, // every load stage shown: { name, stage, ms }
    get loads() { return loading.loads; }, // per mesh or image load: { name, lineCount, readMs, parseMs, linesMs, firstSurfaceMs, fullMs, distanceMs }
    get distance() { return surface.distance; }, // the vertex distance on screen
    get parametrization() { return state.data?.parametrization ?? null; }, // what the lines on screen use ("auto" resolved)
    get quality() { return state.data?.quality ?? null; }, // a mesh's map: { foldedFaces, faces, areaRatio: [p5, p95] }
    get trianglesDrawn() { return services.renderer?.triangleCount ?? 0; }, // fewer than the grid's when trimmed to the data
    get gridTriangles() { return surface.mesh ? surface.mesh.indices.length / 3 : 0; },
    /** A copy of the state, with the input's description instead of its bytes. */
    get state() {
      const { data, camera, input, ...rest } = state;
      const source = input && {
        name: input.name, kind: input.kind, parametrization: input.parametrization, edges: input.edges,
        angle: input.angle, fraction: input.fraction, scale: input.scale, summary: input.summary,
      };
      return { ...rest, camera: { ...camera, target: [...camera.target] }, lineCount: data?.count ?? 0, input: source };
    },
    /** Resolves when no file, sample or mesh option is being opened or re-derived, and the evaluations are idle. */
    idle: () => scheduler.quiet(),
    loadPreset: (id) => datasets.loadPreset(id),
    loadSample: (id) => scheduler.track(datasets.loadSample(id)),
  };
}
