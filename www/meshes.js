// The main thread's side of mesh-worker.js: open a mesh or image file, derive its lines, and
// the options the viewer's controls map to. Every call returns a promise; a failure rejects
// with the package's message (it names the file position) and leaves the last input open.
import { Requests } from "/pkg/messages.js";

/** Which reader a file name asks for: "lines" (JSON, CSV), "mesh", "image", or null. */
export function fileKind(name) {
  const ext = /\.([^.]*)$/.exec(name)?.[1]?.toLowerCase();
  if (["json", "csv", "txt"].includes(ext)) return "lines";
  if (["obj", "ply", "off", "stl"].includes(ext)) return "mesh";
  if (ext === "png") return "image";
  return null;
}

/** MeshLineOptions from the viewer's edge and parametrization controls. */
export function lineOptions({ parametrization = "auto", edges = "all", angle = 15, fraction = 0.5, seed = 1 }) {
  const options = { parametrization };
  if (edges === "creases") options.edges = { minDihedral: angle };
  else if (edges === "fraction") options.edges = { fraction, seed };
  else options.edges = "all";
  return options;
}

/**
 * A sigma (uv units) that smooths over a few mesh cells: twice the median parameter length of
 * the lines, between 0.002 and 0.5. A sphere's v runs pole to pole over half a circumference,
 * so its lengths count half in v.
 */
export function suggestedSigma({ uv0, uv1, topology }) {
  const n = uv0.length / 2, step = Math.max(1, Math.floor(n / 2000)), lengths = [];
  const vWeight = topology === "sphere" ? 0.5 : 1;
  for (let i = 0; i < n; i += step) {
    let du = Math.abs(uv1[2 * i] - uv0[2 * i]), dv = Math.abs(uv1[2 * i + 1] - uv0[2 * i + 1]);
    if (topology !== "plane") du = Math.min(du, 1 - du); // the short way round
    if (topology === "torus") dv = Math.min(dv, 1 - dv);
    lengths.push(Math.hypot(du, vWeight * dv));
  }
  lengths.sort((a, b) => a - b);
  const median = lengths[Math.floor(lengths.length / 2)] || 0.01;
  // Capped: a coarse mesh (a cube's 12 edges) at twice its long edges would be a blob.
  return Number(Math.min(0.08, Math.max(0.002, 2 * median)).toPrecision(2));
}

export class MeshInput {
  #worker;
  #requests = new Requests();

  /** Starts the worker with the page's compiled wasm module. */
  static async create(module) {
    const input = new MeshInput();
    input.#worker = new Worker(new URL("./mesh-worker.js", import.meta.url), { type: "module" });
    input.#worker.onmessage = ({ data }) => input.#requests.settle(data);
    input.#worker.onerror = (event) => input.#requests.fail(new Error(`input worker: ${event.message ?? "failed"}`));
    await input.#call({ type: "init", module });
    return input;
  }

  /**
   * Opens `bytes` (an ArrayBuffer, transferred) as `kind`: "mesh", "height" (a PNG height grid)
   * or "depth" (a PNG depth map). `scale`: z per sample value for images (default: the relief
   * is a quarter of the image's larger side). Resolves to { mesh (its id), summary, parseMs }, and for
   * a depth map (which is no mesh: mesh null) also { lines, linesMs }.
   */
  open(bytes, name, { kind, scale } = {}) {
    return this.#call({ type: "open", bytes, name, kind, scale: scale ?? undefined }, [bytes]);
  }

  /**
   * The lines of open mesh `id` for MeshLineOptions; resolves to { lines, linesMs }, where
   * lines.id names them for coverage().
   */
  lines(id, options) {
    return this.#call({ type: "lines", mesh: id, options });
  }

  /**
   * Which samples of an nu x nv grid lie on open mesh `id`'s data, for its lines `linesId`:
   * resolves to a Uint8Array of nu * nv, or null when the worker has newer lines of the mesh.
   */
  async coverage(id, linesId, nu, nv) {
    return (await this.#call({ type: "coverage", mesh: id, lines: linesId, nu, nv })).coverage;
  }

  /** Frees open mesh `id` in the worker. */
  release(id) {
    if (id !== null && id !== undefined) this.#call({ type: "release", mesh: id }).catch(() => {});
  }

  #call(message, transfer = []) {
    return this.#requests.send(this.#worker, message, transfer);
  }
}
