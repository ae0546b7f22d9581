// The Export buttons: the surface as OBJ or STL, the lines as JSON, the view as PNG.
import { linesToJson, meshToObj, meshToStl } from "/pkg/io.js";
import { $, fmt } from "./ui.js";

export function installExport({ state, surface, messages, idle, frame }) {
  const base = () => `raglines-${state.preset === "import" ? state.data.name : state.preset}-sigma${fmt(state.sigma, 3)}`;
  const describe = () => `raglines ${state.mode === "height" ? "height field" : `surface (${state.topology})`}, ${state.data.count} lines from ${state.data.name}, sigma ${state.sigma}, stretch ${state.stretch}, grid ${surface.mesh.nu} x ${surface.mesh.nv}`;
  const needMesh = () => {
    if (!surface.mesh) messages.show("Nothing to export yet.", "export");
    return Boolean(surface.mesh);
  };
  $("export-obj").addEventListener("click", async () => {
    await idle(); // the full grid, not a coarse one
    if (needMesh()) download(new Blob([meshToObj(surface.mesh, describe())], { type: "model/obj" }), `${base()}.obj`);
  });
  $("export-stl").addEventListener("click", async () => {
    await idle();
    if (needMesh()) download(new Blob([meshToStl(surface.mesh, describe())], { type: "model/stl" }), `${base()}.stl`);
  });
  $("export-json").addEventListener("click", () => {
    const sigmas = state.mode === "height" ? { height_field: [state.sigma] } : { parametric: [state.sigma] };
    const text = linesToJson(state.data, { topology: state.topology, sigmas, stretch: state.stretch });
    download(new Blob([text], { type: "application/json" }), `${base()}-lines.json`);
  });
  $("export-png").addEventListener("click", () => {
    frame();
    $("view").toBlob((blob) => download(blob, `${base()}.png`), "image/png");
  });
}

function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = Object.assign(document.createElement("a"), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}
