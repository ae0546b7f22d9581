// The panel's controls and their events: the data set, the input's options, the surface's form
// and smoothness, the display, the view buttons, opening or dropping a file, and the keyboard.
import { describeInput } from "./datasets.js";
import { PRESETS, presetOf } from "./presets.js";
import { SAMPLES, sampleOf } from "./samples.js";
import { RES_MAX, RES_MIN } from "./state.js";
import { trimApplies } from "./trim.js";
import { $, fmt } from "./ui.js";

/**
 * The controls of `state`: `sync` shows it, `install` binds the events, which change `state`
 * and ask `scheduler` for the surface (through `datasets` for a new data set or new lines).
 */
export function createControls({ state, messages, scheduler, datasets, camera, display, writeHash, writeHashSoon }) {
  const { track } = scheduler;

  function sigmaRange() {
    // log10 of sigma: uv units from 1e-3 to 2; data units the same relative to the domain
    const shift = state.mode === "height" ? Math.log10(state.data?.size ?? 1) : 0;
    return [-3 + shift, Math.log10(2) + shift];
  }

  /** Puts every control, and the readout, to `state`. */
  function sync() {
    const preset = presetOf(state.preset);
    const sample = sampleOf(state.preset);
    $("preset").value = state.preset;
    $("preset-import").hidden = state.preset !== "import";
    $("preset-import").textContent = state.preset === "import" ? `Imported: ${state.data?.name ?? ""}` : "";
    $("note").textContent = preset ? preset.note : sample ? sample.note : state.data?.description || `${state.data?.count} lines from ${state.data?.name}${state.data?.hasUV ? ", with u, v" : ", u, v from x, y"}.`;
    syncInput();
    // figure chips
    const chips = $("figures");
    chips.replaceChildren();
    if (preset) {
      const list = state.data.sigmas[preset.sigmas] ?? [];
      for (const f of preset.figures) {
        const sigma = list[f.sigma];
        if (sigma === undefined) continue;
        const b = document.createElement("button");
        b.type = "button";
        b.className = "chip";
        b.innerHTML = `Fig. ${f.label} <span>σ ${fmt(sigma, 3)}</span>`;
        b.title = f.title ? `Fig. ${f.label}: ${f.title}` : `Fig. ${f.label}`;
        b.addEventListener("click", () => {
          state.sigma = sigma;
          state.lines = f.lines ?? true;
          if (f.through !== undefined) state.through = f.through;
          sync();
          camera.setView(f.view ?? "front");
          scheduler.settled();
        });
        chips.append(b);
      }
    }
    // form and topology
    const canHeight = state.topology === "plane";
    for (const input of document.querySelectorAll("input[name=mode]")) {
      input.checked = input.value === state.mode;
      input.disabled = input.value === "height" && !canHeight;
    }
    $("mode-height-label").classList.toggle("disabled", !canHeight);
    $("topology").value = state.topology;
    // a mesh's topology follows its parametrization
    $("topology").disabled = state.mode === "height" || Boolean(state.input);
    // sigma
    const [lo, hi] = sigmaRange();
    const slider = $("sigma");
    slider.min = lo;
    slider.max = hi;
    slider.step = (hi - lo) / 1000;
    slider.value = Math.log10(state.sigma);
    $("sigma-value").value = fmt(state.sigma, 3);
    $("sigma-unit").textContent = state.mode === "height" ? "data units" : "uv units";
    $("stretch").value = state.stretch;
    $("stretch-value").value = fmt(state.stretch, 3);
    $("resolution").value = state.resolution;
    $("resolution-value").value = state.resolution;
    $("colour").value = state.colourBy;
    $("wireframe").checked = state.wireframe;
    $("lines").checked = state.lines;
    $("through").checked = state.through;
    $("through").disabled = !state.lines;
    $("trim").checked = state.trim;
    $("trim").disabled = !trimApplies(state); // only an open mesh's surface has data to trim to
    display.readout();
  }

  /** The Input section: what the mesh or image is, and how its lines are made. */
  function syncInput() {
    const input = state.input;
    $("input-section").hidden = !input;
    if (!input) return;
    const s = input.summary;
    $("input-summary").textContent = sampleOf(state.preset) ? describeInput(input, { lineCount: state.data.count }) : "";
    const isImage = input.kind !== "mesh";
    $("png-row").hidden = !isImage;
    for (const radio of document.querySelectorAll("input[name=png-as]")) radio.checked = radio.value === input.kind;
    if (isImage && document.activeElement !== $("zscale")) {
      const used = input.kind === "height" ? s.zScale : s.scale;
      $("zscale").value = input.scale === null ? "" : fmt(input.scale, 4);
      $("zscale").placeholder = used ? `auto (${fmt(used, 3)})` : "auto";
    }
    $("mesh-row").hidden = s.kind !== "mesh";
    if (s.kind !== "mesh") {
      $("param-used").textContent = ""; // no parametrization to report for an image's lines
      return;
    }
    $("parametrization").value = input.parametrization;
    $("parametrization").querySelector("option[value=texcoords]").disabled = !s.hasTexcoords;
    const used = state.data.parametrization;
    $("param-used").textContent = input.parametrization === "auto" ? `auto: ${used} (${topologyName(state.data.topology)})` : topologyName(state.data.topology);
    $("edges").value = input.edges;
    const box = $("edges-value");
    box.hidden = input.edges === "all";
    if (input.edges === "creases") Object.assign(box.dataset, { rule: "an angle from 0 to 180 degrees" });
    if (input.edges === "fraction") Object.assign(box.dataset, { rule: "a fraction above 0, at most 1" });
    // Not while the box is being typed in, unless it still shows the other subset's value.
    if (document.activeElement !== box || box.dataset.edges !== input.edges) {
      box.value = input.edges === "creases" ? fmt(input.angle, 4) : input.edges === "fraction" ? fmt(input.fraction, 4) : "";
      box.dataset.edges = input.edges;
    }
  }

  function bindNumber(slider, box, { parse, apply, live }) {
    // the slider: live while dragging; the box: typed values, applied on Enter or leaving it
    slider.addEventListener("input", () => {
      apply(parse(Number(slider.value), "slider"));
      live ? scheduler.moving() : scheduler.request();
    });
    slider.addEventListener("change", () => scheduler.settled());
    box.addEventListener("change", () => {
      const x = Number(box.value.trim());
      const value = box.value.trim() === "" || !Number.isFinite(x) ? null : parse(x, "box");
      if (value === null) {
        messages.show(`${box.dataset.name}: "${box.value}" is not a valid value (${box.dataset.rule}).`, "input");
        sync();
        return;
      }
      messages.clear("input");
      apply(value);
      scheduler.settled();
    });
  }

  /** A display option changed: the link and a frame. */
  function redraw() {
    writeHash();
    display.invalidate();
  }

  function install() {
    const select = $("preset");
    const figures = Object.assign(document.createElement("optgroup"), { label: "The paper's figures" });
    for (const p of PRESETS) figures.append(new Option(`${p.label} (${p.figure})`, p.id));
    const samples = Object.assign(document.createElement("optgroup"), { label: "Samples" });
    for (const p of SAMPLES) samples.append(new Option(p.label, p.id));
    select.append(figures, samples);
    select.append(Object.assign(new Option("Imported file", "import"), { disabled: true, id: "preset-import" }));
    select.addEventListener("change", () => (sampleOf(select.value) ? track(datasets.loadSample(select.value)) : datasets.loadPreset(select.value)));

    // the input: how a PNG is read, and how a mesh's lines are made
    for (const radio of document.querySelectorAll("input[name=png-as]")) {
      radio.addEventListener("change", () => {
        if (radio.checked && state.input && radio.value !== state.input.kind) track(datasets.reopenImage({ kind: radio.value, scale: undefined }));
      });
    }
    $("zscale").addEventListener("change", () => {
      const text = $("zscale").value.trim(), x = Number(text);
      if (text !== "" && !(Number.isFinite(x) && x > 0)) {
        messages.show(`z scale: "${text}" is not a valid value (${$("zscale").dataset.rule}).`, "input");
        $("zscale").value = state.input.scale === null ? "" : fmt(state.input.scale, 4);
        return;
      }
      messages.clear("input");
      track(datasets.reopenImage({ scale: text === "" ? undefined : x }));
    });
    // a new way to make the mesh's lines: `previous` is put back if the worker refuses it
    const rederive = (key, value) => {
      const input = state.input, previous = { [key]: input[key] };
      input[key] = value;
      sync();
      track(datasets.rederive(previous));
    };
    $("parametrization").addEventListener("change", () => rederive("parametrization", $("parametrization").value));
    $("edges").addEventListener("change", () => rederive("edges", $("edges").value));
    $("edges-value").addEventListener("change", () => {
      const input = state.input, box = $("edges-value"), x = Number(box.value.trim());
      const key = input.edges === "creases" ? "angle" : "fraction";
      const ok = box.value.trim() !== "" && Number.isFinite(x) && (key === "angle" ? x >= 0 && x <= 180 : x > 0 && x <= 1);
      if (!ok) {
        messages.show(`${key === "angle" ? "crease angle" : "edge fraction"}: "${box.value}" is not a valid value (${box.dataset.rule}).`, "input");
        box.value = fmt(input[key], 4); // the value in use, even while the box keeps the focus
        return;
      }
      messages.clear("input");
      rederive(key, x);
    });

    // the surface
    const set = (key) => (x) => {
      state[key] = x;
      sync();
      writeHashSoon();
    };
    bindNumber($("sigma"), $("sigma-value"), {
      parse: (x, from) => (from === "slider" ? Number((10 ** x).toPrecision(4)) : x > 0 ? x : null),
      apply: set("sigma"),
      live: true,
    });
    bindNumber($("stretch"), $("stretch-value"), { parse: (x) => (x >= 0 ? x : null), apply: set("stretch"), live: true });
    bindNumber($("resolution"), $("resolution-value"), {
      parse: (x) => (Number.isInteger(x) && x >= RES_MIN && x <= RES_MAX ? x : null),
      apply: set("resolution"),
      live: false,
    });
    for (const input of document.querySelectorAll("input[name=mode]")) {
      input.addEventListener("change", () => {
        if (!input.checked || input.value === state.mode) return;
        // keep the same smoothness: uv units are data units over the domain's larger side
        const size = state.data.size;
        state.sigma = Number((input.value === "height" ? state.sigma * size : state.sigma / size).toPrecision(4));
        state.mode = input.value;
        if (state.mode === "height") state.topology = "plane";
        sync();
        writeHash();
        scheduler.settled();
      });
    }
    $("topology").addEventListener("change", () => {
      state.topology = $("topology").value;
      sync();
      writeHash();
      scheduler.settled();
    });

    // the display
    $("colour").addEventListener("change", () => {
      state.colourBy = $("colour").value;
      display.recolour();
      redraw();
    });
    for (const id of ["wireframe", "lines", "through"]) {
      $(id).addEventListener("change", () => {
        state[id] = $(id).checked;
        sync();
        redraw();
      });
    }
    $("trim").addEventListener("change", () => {
      state.trim = $("trim").checked;
      display.retrim();
      redraw();
    });
    $("view-reset").addEventListener("click", () => camera.setView("reset"));
    $("view-front").addEventListener("click", () => camera.setView("front"));
    $("view-back").addEventListener("click", () => camera.setView("back"));
    $("view-top").addEventListener("click", () => camera.setView("top"));
    $("message-close").addEventListener("click", () => messages.clear());

    // a file, chosen or dropped on the view
    $("open").addEventListener("click", () => $("file").click());
    $("file").addEventListener("change", async () => {
      const file = $("file").files[0];
      $("file").value = "";
      if (file) await track(datasets.importFile(file));
    });
    const stage = $("stage");
    let depth = 0;
    stage.addEventListener("dragenter", (e) => { e.preventDefault(); depth++; stage.classList.add("dropping"); });
    stage.addEventListener("dragover", (e) => { e.preventDefault(); e.dataTransfer.dropEffect = "copy"; });
    stage.addEventListener("dragleave", () => { if (--depth <= 0) { depth = 0; stage.classList.remove("dropping"); } });
    stage.addEventListener("drop", (e) => {
      e.preventDefault();
      depth = 0;
      stage.classList.remove("dropping");
      const file = e.dataTransfer.files[0];
      if (file) track(datasets.importFile(file));
      else messages.show("Drop a line file (.json, .csv), a mesh (.obj, .ply, .off, .stl) or a grayscale .png.", "import");
    });

    // the keys shown next to the checkboxes and in the view buttons' titles
    window.addEventListener("keydown", (e) => {
      if (e.target.closest?.("input, select, textarea") || e.ctrlKey || e.metaKey || e.altKey) return;
      const actions = {
        r: () => camera.setView("reset"), f: () => camera.setView("front"), b: () => camera.setView("back"), t: () => camera.setView("top"),
        w: () => $("wireframe").click(), l: () => $("lines").click(), s: () => $("through").click(), d: () => $("trim").click(),
      };
      actions[e.key]?.();
    });
  }

  return { sync, install };
}

const topologyName = (t) => ({ plane: "plane", cylinder: "cylinder: u wraps", torus: "torus: u and v wrap", sphere: "sphere: closed" })[t] ?? t;
