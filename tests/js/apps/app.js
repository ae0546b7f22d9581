// The app every bundler test builds (tests/js/bundlers.test.mjs): the package as a web
// developer uses it, with three.js. It draws Table 1's surface, changes sigma, evaluates the
// same grid on SurfaceWorkers, and leaves what it saw in `window.result` for the test.
import init, { Surface, simd, relaxedSimd } from "raglines";
import { SurfaceWorkers } from "raglines/workers.js";
import { surfaceGeometry } from "raglines/three.js";
import * as THREE from "three";

// The paper's Table 1: seven lines, x, y, z per endpoint.
const lines = {
  p0: [-50, -50, 0, 50, -50, 0, 50, 50, 0, -50, 50, 0, 1, 1, 50, -1, 1, 50, 0, -10, 40],
  p1: [50, -50, 0, 50, 50, 0, -50, 50, 0, -50, -50, 0, 50, 50, 0, -50, 50, 0, 0, -20, 20],
};
const N = 48;

/** Pixels of the canvas that are not the background. */
function drawn(renderer) {
  const gl = renderer.getContext();
  const pixels = new Uint8Array(gl.drawingBufferWidth * gl.drawingBufferHeight * 4);
  gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  let count = 0;
  for (let k = 0; k < pixels.length; k += 4) if (pixels[k] + pixels[k + 1] + pixels[k + 2] > 30) count++;
  return count;
}

const same = (a, b) => a.length === b.length && a.every((x, k) => x === b[k]);

async function run() {
  await init();
  const surface = new Surface(lines, { sigma: 0.05 });
  const geometry = surfaceGeometry(surface, N, N);
  const reference = surface.evaluateGrid(N, N);
  const attributesEqual = same(geometry.getAttribute("position").array, reference.positions) &&
    same(geometry.getAttribute("normal").array, reference.normals) && same(geometry.getIndex().array, reference.indices);

  const canvas = document.querySelector("canvas");
  const renderer = new THREE.WebGLRenderer({ canvas, preserveDrawingBuffer: true });
  renderer.setSize(160, 120, false);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, 160 / 120, 1, 1000);
  camera.position.set(0, -220, 160);
  camera.lookAt(0, 0, 10);
  scene.add(new THREE.Mesh(geometry, new THREE.MeshNormalMaterial({ side: THREE.DoubleSide })));
  renderer.render(scene, camera);
  const before = drawn(renderer);

  const centre = [...surface.evaluateAt([0.5], [0.5])];
  surface.sigma = 0.02;
  const positions = geometry.getAttribute("position").array;
  surfaceGeometry(surface, N, N, geometry);
  renderer.render(scene, camera);
  const sharper = [...surface.evaluateAt([0.5], [0.5])];

  const pool = await SurfaceWorkers.create({ workers: 2 });
  await pool.setSurface(lines, { sigma: 0.02 });
  const pooled = await pool.evaluateGrid(N, N);
  const workersEqual = same(pooled.positions, geometry.getAttribute("position").array) && same(pooled.normals, geometry.getAttribute("normal").array);
  pool.terminate();
  return {
    simd, relaxedSimd, attributesEqual, before, after: drawn(renderer), centre, sharper, workersEqual,
    refilled: geometry.getAttribute("position").array === positions,
  };
}

run().then(
  (result) => (window.result = result),
  (error) => (window.result = { error: String(error?.stack ?? error) }),
);
