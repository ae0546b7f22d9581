// Grids on the GPU where the browser has a hardware WebGPU adapter: the parametric surface's
// grids go to a GpuSurface (its float32 tiles summed by WebGPU compute, the rest in wasm in
// the worker pool, a band of rows each), everything else to the pool, which holds the same
// lines (height fields, distances, and the grids whenever the GPU cannot serve). The readout
// says which, and why. A software adapter (SwiftShader) is slower than the workers: it is
// used only when the page's address asks for it (`?gpu=software`).
import { GpuSurface } from "/pkg/gpu.js";

/** A WebGPU device for the viewer, or why there is none: `{ device, name }` or `{ reason }`. */
export async function openGpu({ software = false } = {}) {
  if (!GpuSurface.supported()) return { reason: "no WebGPU in this browser" };
  try {
    const adapter = await navigator.gpu.requestAdapter();
    if (!adapter) return { reason: "no WebGPU adapter" };
    if (adapter.info?.isFallbackAdapter && !software) return { reason: "the WebGPU adapter is a software one" };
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
      if (gpu.device) {
        let next;
        try {
          // It sets the pool to its surface, and leaves the wasm part of each grid to it.
          next = await GpuSurface.create(lines, options, { device: gpu.device, workers: pool });
        } catch (error) {
          // Refused lines or options: the old surface stays (the caller restores it).
          if (!/^GpuSurface\.create: /.test(error.message)) throw error;
          reason = error.message; // no GPU for these lines: the workers serve instead
        }
        surface?.free();
        surface = next ?? null;
        if (surface) return surface.lineCount;
      }
      return pool.setSurface(lines, options);
    },
    async setHeightField(lines, options) {
      surface?.free();
      surface = null;
      return pool.setHeightField(lines, options);
    },
    async setSmoothness(smoothness) {
      // The GpuSurface passes it on to the pool; resolved once the pool holds it.
      if (surface) await surface.setSmoothness(smoothness);
      else await pool.setSmoothness(smoothness);
    },
    evaluateGrid(nu, nv, reuse) {
      // A GpuSurface whose device was lost evaluates on the pool itself, keeping it in step.
      return surface ? surface.evaluateGrid(nu, nv, reuse) : pool.evaluateGrid(nu, nv, reuse);
    },
    evaluateMesh(...args) { return pool.evaluateMesh(...args); },
    distanceToPoints(...args) { return pool.distanceToPoints(...args); },
    terminate() {
      surface?.free();
      pool.terminate();
    },
  };
}
