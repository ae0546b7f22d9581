// Grids on the GPU where the browser has WebGPU: the parametric surface's grids go to a
// GpuSurface (its float32 tiles summed by WebGPU compute, the rest in wasm on this thread),
// everything else to the worker pool, which holds the same lines (height fields, distances,
// and the grids whenever the GPU cannot serve). The readout says which, and why.
import { GpuSurface } from "/pkg/gpu.js";

/** A WebGPU device for the viewer, or why there is none: `{ device, name }` or `{ reason }`. */
export async function openGpu() {
  if (!GpuSurface.supported()) return { reason: "no WebGPU in this browser" };
  try {
    const adapter = await navigator.gpu.requestAdapter();
    if (!adapter) return { reason: "no WebGPU adapter" };
    const limits = adapter.limits;
    const device = await adapter.requestDevice({
      requiredLimits: { maxStorageBufferBindingSize: limits.maxStorageBufferBindingSize, maxBufferSize: limits.maxBufferSize },
    });
    const info = adapter.info ?? {};
    const name = info.description || [info.vendor, info.architecture].filter(Boolean).join(" ") || "GPU";
    return { device, name };
  } catch (error) {
    return { reason: `WebGPU failed: ${error.message}` };
  }
}

/** `pool` (a SurfaceWorkers) with its parametric grids on `gpu.device` where there is one. */
export function withGpu(pool, gpu) {
  let surface = null;
  let reason = gpu.reason ?? null;
  const serving = () => surface !== null && surface.backend === "gpu";
  return {
    get size() { return pool.size; },
    get simd() { return pool.simd; },
    get relaxedSimd() { return pool.relaxedSimd; },
    /** What evaluates the grids: "GPU · name", or "CPU workers" and why. */
    get device() {
      if (serving()) return `GPU · ${gpu.name}`;
      return `CPU workers · ${surface?.fallbackReason ?? reason ?? "height field"}`;
    },
    async setSurface(lines, options) {
      const count = await pool.setSurface(lines, options);
      surface?.free();
      surface = null;
      if (gpu.device) {
        try {
          surface = await GpuSurface.create(lines, options, { device: gpu.device });
        } catch (error) {
          reason = error.message; // the workers hold the lines: they serve instead
        }
      }
      return count;
    },
    async setHeightField(lines, options) {
      surface?.free();
      surface = null;
      return pool.setHeightField(lines, options);
    },
    async setSmoothness(smoothness) {
      await pool.setSmoothness(smoothness);
      surface?.setSmoothness(smoothness);
    },
    evaluateGrid(nu, nv, reuse) {
      return serving() ? surface.evaluateGrid(nu, nv, reuse) : pool.evaluateGrid(nu, nv, reuse);
    },
    evaluateMesh(...args) { return pool.evaluateMesh(...args); },
    distanceToPoints(...args) { return pool.distanceToPoints(...args); },
    terminate() {
      surface?.free();
      pool.terminate();
    },
  };
}
