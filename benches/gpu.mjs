// GpuSurface against the wasm kernel on every benchmark scenario, in headless Chromium on its
// WebGPU adapter (here SwiftShader: a CPU emulation of a GPU, so its numbers say how the
// kernels run on this machine's cores, not on a GPU). Runs benches/gpu.html, the page a person
// opens on a machine with a real GPU (`node benches/gpu.mjs --serve` serves it), and writes
// target/bench/gpu.json. Run by `make bench`; timings are measured, never asserted.
import { writeFileSync } from "node:fs";
import { join } from "node:path";
import { launchChromium, top } from "../tests/js/helpers.mjs";
import { serve } from "../www/serve.mjs";

const mounts = { "/pkg/": join(top, "pkg"), "/bench/": join(top, "target", "bench"), "/": join(top, "benches") };
if (process.argv.includes("--serve")) {
  const { url } = await serve(mounts, Number(process.env.PORT ?? 8001));
  console.log(`open ${url}gpu.html in a browser with WebGPU (Ctrl-C stops)`);
} else {
  const { server, url } = await serve(mounts);
  const browser = await launchChromium({ webgpu: true });
  const page = await browser.newPage();
  page.on("console", (m) => console.error(m.text()));
  // SwiftShader is slow: fewer runs than the page's default.
  await page.goto(`${url}gpu.html?runs=${process.env.BENCH_GPU_RUNS ?? 3}&warmup=500&only=${process.env.BENCH_ONLY ?? ""}`);
  await page.waitForFunction(() => window.benchResults || window.benchError, null, { timeout: 0, polling: 1000 });
  const { results, error } = await page.evaluate(() => ({ results: window.benchResults, error: window.benchError }));
  const version = browser.version();
  await browser.close();
  server.close();
  if (error) throw new Error(`benches/gpu.html: ${error}`);
  writeFileSync(join(top, "target", "bench", "gpu.json"), JSON.stringify({ browser: version, ...results }, null, 1));
  const workers = results.results[0]?.workers;
  console.log(`| scenario | sigma | GpuSurface ms | with ${workers} workers ms | wasm part ms | Surface, 1 core ms | GPU pairs | wasm pairs | GPU M pairs/s | wasm M pairs/s |`);
  console.log(`|---|---|---|---|---|---|---|---|---|---|`);
  for (const r of results.results) {
    console.log(`| ${r.scenario} | ${r.sigma.toPrecision(3)} | ${r.gpuMs.toFixed(1)} | ${r.pooledMs.toFixed(1)} | ${r.exportMs.toFixed(1)} | ${r.wasmMs.toFixed(1)} | ${r.pairsGpu.toExponential(2)} | ${r.pairsCpu.toExponential(2)} | ${(r.gpuPairsPerSecond / 1e6).toFixed(0)} | ${(r.wasmPairsPerSecond / 1e6).toFixed(0)} |`);
  }
  console.log(`adapter: ${results.adapter}`);
}
