// The raglines viewer's entry point: it makes the state objects (state.js) and the modules that
// share them, then starts the package and opens what the link says.
//   controls.js   the panel's controls and their events, and the keyboard
//   datasets.js   presets, samples, and files opened or dropped (line files read by the
//                 package's io.js; meshes and images in meshes.js, read in mesh-worker.js; the
//                 figures in presets.js, the real-data samples in samples.js)
//   scheduler.js  evaluations in the workers: one at a time, the newest request wins
//   gpu-pool.js   the parametric grids on WebGPU where the browser has it
//   distance.js   how close the surface comes to an input mesh's vertices
//   display.js    what is on screen, the legend and the readout (WebGL2 drawing in the
//                 package's render.js, which <raglines-surface> draws with too)
//   camera.js     the orbit camera, its views, and the pointer
//   url-state.js  the state in the link
//   export.js     OBJ, STL, lines and PNG downloads
//   message.js    the message over the view
//   test-hook.js  window.raglinesViewer, for the browser tests
import init, * as raglines from "/pkg/raglines.js";
import { SurfaceWorkers } from "/pkg/workers.js";
import { openGpu, withGpu } from "./gpu-pool.js";
import { createCamera } from "./camera.js";
import { createControls } from "./controls.js";
import { createDatasets } from "./datasets.js";
import { createDisplay } from "./display.js";
import { installExport } from "./export.js";
import { createMessages } from "./message.js";
import { MeshInput } from "./meshes.js";
import { Renderer } from "/pkg/render.js";
import { createScheduler } from "./scheduler.js";
import { createState } from "./state.js";
import { installTestHook } from "./test-hook.js";
import { $ } from "./ui.js";
import { createUrlState } from "./url-state.js";

const canvas = $("view");
const { state, surface, jobs, drawing, loading, message, services } = createState();
const messages = createMessages(message);
const { write: writeHash, writeSoon: writeHashSoon, watch: watchHash } = createUrlState(state);
const display = createDisplay({ state, surface, drawing, services, canvas, writeHash, defaultCamera: () => camera.defaultCamera() });
const { invalidate } = display;
const camera = createCamera({ state, surface, canvas, invalidate, writeHash, writeHashSoon });
const scheduler = createScheduler({
  state, surface, jobs, services, messages, show: display.show, readout: display.readout, writeHash,
  restored: () => { controls.sync(); writeHash(); },
});
const datasets = createDatasets({
  state, surface, loading, message, services, messages, scheduler, camera, invalidate, writeHash, sync: () => controls.sync(),
});
const controls = createControls({ state, messages, scheduler, datasets, camera, display, writeHash, writeHashSoon });
installTestHook({ state, surface, jobs, drawing, loading, message, services, scheduler, datasets });

async function start() {
  try {
    services.renderer = new Renderer(canvas);
  } catch (error) {
    messages.show(`${error.message}: the viewer needs WebGL2.`);
    document.body.dataset.ready = "error";
    return;
  }
  display.watchSize();
  camera.installOrbit();
  controls.install();
  installExport({ state, surface, messages, idle: scheduler.idle, frame: display.frame });
  watchHash(datasets.applyHash);
  try {
    // The build init() picks (SIMD where the browser has it), compiled once for the page and
    // its workers.
    await init();
    const module = raglines.wasmModule();
    const workers = Math.max(1, Math.min(4, navigator.hardwareConcurrency || 2));
    // The parametric grids on the GPU where there is WebGPU; the workers hold the same lines.
    const software = new URLSearchParams(location.search).get("gpu") === "software";
    services.pool = withGpu(await SurfaceWorkers.create({ workers, wasm: module }), await openGpu({ software }));
    services.meshes = await MeshInput.create(module);
  } catch (error) {
    messages.show(`Could not start the package: ${error.message}`);
    document.body.dataset.ready = "error";
    return;
  }
  await datasets.applyHash();
  document.body.dataset.ready = "true";
}

start();
