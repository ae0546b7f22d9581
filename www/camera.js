// The camera: an orbit (yaw around z from +x and pitch above the xy plane, in degrees, at a
// distance from a target), the views that frame the data, and the pointer's rotate, pan and zoom.
import { FOVY } from "/pkg/render.js";
import { presetOf } from "./presets.js";
import { sampleOf } from "./samples.js";

/**
 * The camera of `state.camera`: views that frame `state.data` (and the surface on screen when
 * it belongs to it), and the pointer's input on `canvas`. `invalidate` asks for a frame.
 */
export function createCamera({ state, surface, canvas, invalidate, writeHash, writeHashSoon }) {
  /** The camera that frames the data from (yaw, pitch). */
  function framing(yaw, pitch, zoom = 1) {
    // the lines' bounding box, and the surface's when it belongs to them
    const data = state.data, mesh = surface.mesh, both = mesh?.data === data;
    const lo = data.min.map((x, c) => (both ? Math.min(x, mesh.min[c]) : x));
    const hi = data.max.map((x, c) => (both ? Math.max(x, mesh.max[c]) : x));
    const target = lo.map((x, c) => (x + hi[c]) / 2);
    const radius = Math.hypot(...hi.map((x, c) => x - lo[c])) / 2 || 1;
    const aspect = canvas.clientWidth / Math.max(1, canvas.clientHeight) || 1.5;
    const half = Math.min(FOVY / 2, Math.atan(Math.tan(FOVY / 2) * aspect));
    return { yaw, pitch, distance: (zoom * radius) / Math.sin(half), target };
  }

  /** The preset's or sample's view of the data. */
  function defaultCamera() {
    const c = presetOf(state.preset)?.camera ?? sampleOf(state.preset)?.camera ?? { yaw: -58, pitch: 30, zoom: 0.95 };
    return framing(c.yaw, c.pitch, c.zoom);
  }

  /** "reset" or "front" (the default view), "back" (the opposite side) or "top". */
  function setView(which) {
    const base = defaultCamera();
    if (which === "front") state.camera = base;
    else if (which === "back") state.camera = { ...base, yaw: base.yaw + 180, pitch: -base.pitch };
    else if (which === "top") state.camera = { ...base, yaw: -90, pitch: 89.9 };
    else state.camera = base;
    invalidate();
    writeHash();
  }

  /** Drag rotates, right-, middle- or shift-drag and two fingers pan, the wheel zooms. */
  function installOrbit() {
    const pointers = new Map();
    let mode = null;
    canvas.addEventListener("contextmenu", (e) => e.preventDefault());
    canvas.addEventListener("pointerdown", (e) => {
      canvas.setPointerCapture(e.pointerId);
      pointers.set(e.pointerId, [e.clientX, e.clientY]);
      surface.autoFrame = false;
      mode = e.button === 2 || e.button === 1 || e.shiftKey || pointers.size > 1 ? "pan" : "rotate";
      canvas.classList.add("dragging");
    });
    canvas.addEventListener("pointermove", (e) => {
      const last = pointers.get(e.pointerId);
      if (!last) return;
      const dx = e.clientX - last[0], dy = e.clientY - last[1];
      pointers.set(e.pointerId, [e.clientX, e.clientY]);
      const c = state.camera;
      if (mode === "rotate") {
        c.yaw -= dx * 0.35;
        c.pitch = Math.max(-89.9, Math.min(89.9, c.pitch + dy * 0.35));
      } else {
        // move the target in the view plane, one pixel per pixel at the target's depth
        const scale = (2 * c.distance * Math.tan(FOVY / 2)) / Math.max(1, canvas.clientHeight) / Math.max(1, pointers.size);
        const yaw = (c.yaw * Math.PI) / 180, pitch = (c.pitch * Math.PI) / 180;
        const right = [-Math.sin(yaw), Math.cos(yaw), 0];
        const up = [-Math.sin(pitch) * Math.cos(yaw), -Math.sin(pitch) * Math.sin(yaw), Math.cos(pitch)];
        for (let k = 0; k < 3; k++) c.target[k] += (-dx * right[k] + dy * up[k]) * scale;
      }
      invalidate();
      writeHashSoon();
    });
    const end = (e) => {
      pointers.delete(e.pointerId);
      if (pointers.size === 0) {
        mode = null;
        canvas.classList.remove("dragging");
      }
    };
    canvas.addEventListener("pointerup", end);
    canvas.addEventListener("pointercancel", end);
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      surface.autoFrame = false;
      const delta = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaMode === 2 ? e.deltaY * 400 : e.deltaY;
      state.camera.distance *= Math.exp(Math.max(-100, Math.min(100, delta)) * 0.0015);
      invalidate();
      writeHashSoon();
    }, { passive: false });
    canvas.addEventListener("dblclick", () => setView("reset"));
  }

  return { framing, defaultCamera, setView, installOrbit };
}
