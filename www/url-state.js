// The state in the URL's hash, so that a link reproduces the view: written as the state
// changes, read when the page opens and when the hash is edited.
import { RES_MAX, RES_MIN } from "./state.js";
import { fmt } from "./ui.js";

/** Writes `state` into the hash; a camera moving writes it at most every 250 ms. */
export function createUrlState(state) {
  const own = { timer: 0, hash: null }; // the delayed write, and the hash last written here
  function write() {
    clearTimeout(own.timer);
    const c = state.camera;
    const params = new URLSearchParams({
      preset: state.preset,
      mode: state.mode,
      topology: state.topology,
      sigma: fmt(state.sigma),
      stretch: fmt(state.stretch, 3),
      res: String(state.resolution),
      colour: state.colourBy,
      view: [c.yaw, c.pitch, c.distance, ...c.target].map((x) => fmt(x, 5)).join(","),
    });
    if (state.wireframe) params.set("wire", "1");
    if (!state.lines) params.set("lines", "0");
    if (state.through) params.set("through", "1");
    if (!state.trim) params.set("trim", "0");
    if (state.input?.summary.kind === "mesh") {
      if (state.input.parametrization !== "auto") params.set("param", state.input.parametrization);
      if (state.input.edges !== "all") params.set("edges", `${state.input.edges}:${state.input.edges === "creases" ? state.input.angle : state.input.fraction}`);
    }
    const hash = "#" + params.toString().replace(/%2C/g, ",").replace(/%3A/g, ":");
    if (location.hash !== hash) {
      own.hash = hash;
      history.replaceState(null, "", hash);
    }
  }
  return {
    write,
    writeSoon() {
      clearTimeout(own.timer);
      own.timer = setTimeout(write, 250);
    },
    /** Calls `apply` when the hash changes, unless to what this page wrote. */
    watch(apply) {
      window.addEventListener("hashchange", () => {
        if (location.hash !== own.hash) apply();
      });
    },
  };
}

/** The state a link asks for: each valid field, the others undefined. */
export function readHash() {
  const params = new URLSearchParams(location.hash.slice(1));
  const number = (key, ok = () => true) => {
    const x = Number(params.get(key));
    return params.has(key) && Number.isFinite(x) && ok(x) ? x : undefined;
  };
  const view = params.get("view")?.split(",").map(Number);
  return {
    preset: params.get("preset") ?? undefined,
    mode: ["parametric", "height"].includes(params.get("mode")) ? params.get("mode") : undefined,
    topology: ["plane", "cylinder", "torus", "sphere"].includes(params.get("topology")) ? params.get("topology") : undefined,
    parametrization: ["planar", "best-fit", "cylindrical", "spherical", "toroidal", "texcoords", "disk", "sphere-map", "cylinder-map"].includes(params.get("param")) ? params.get("param") : undefined,
    ...edgesParam(params.get("edges")),
    sigma: number("sigma", (x) => x > 0),
    stretch: number("stretch", (x) => x >= 0),
    resolution: number("res", (x) => Number.isInteger(x) && x >= RES_MIN && x <= RES_MAX),
    colourBy: ["material", "height", "distance"].includes(params.get("colour")) ? params.get("colour") : undefined,
    wireframe: params.has("wire") ? params.get("wire") === "1" : undefined,
    lines: params.has("lines") ? params.get("lines") !== "0" : undefined,
    through: params.has("through") ? params.get("through") === "1" : undefined,
    trim: params.has("trim") ? params.get("trim") !== "0" : undefined,
    camera: view?.length === 6 && view.every(Number.isFinite) && view[2] > 0
      ? { yaw: view[0], pitch: Math.max(-89.9, Math.min(89.9, view[1])), distance: view[2], target: view.slice(3) }
      : undefined,
  };
}

/** `edges=creases:30` or `edges=fraction:0.5` from a link. */
function edgesParam(text) {
  const [edges, value] = (text ?? "").split(":"), x = Number(value);
  if (edges === "creases" && x >= 0 && x <= 180) return { edges, angle: x };
  if (edges === "fraction" && x > 0 && x <= 1) return { edges, fraction: x };
  return {};
}
