// The paper's figures as presets. Each opens at the first sigma of its fixture file's
// `sigmas` list; `figures` names the figures the fixture's sigmas recreate, in its order
// (extra entries reuse a sigma and change the view or hide the lines, as the paper does).
// Cameras: yaw around z from +x, pitch above the xy plane, in degrees; zoom < 1 is closer.
// `through`: the lines' hidden parts show faintly through the surface.

export const PRESETS = [
  {
    id: "table1-height",
    label: "Table 1 · single-valued",
    figure: "Fig. 2b",
    file: "table1.json",
    mode: "height",
    sigmas: "height_field",
    figures: [{ label: "2b", sigma: 0 }],
    camera: { yaw: 116, pitch: 33, zoom: 1.0 },
    note: "Seven lines in the plane with data values z (Fig. 2a). The single-valued surface z = f(x, y) of eq. (11): it has flat spots along the lines, as the paper says weighted means do.",
  },
  {
    id: "table1",
    label: "Table 1 · parametric",
    figure: "Fig. 2c–f",
    file: "table1.json",
    mode: "parametric",
    sigmas: "parametric",
    figures: [
      { label: "2c", sigma: 0 },
      { label: "2d", sigma: 1, title: "larger sigma" },
      { label: "2e", sigma: 2, title: "smaller sigma" },
      { label: "2f", sigma: 2, view: "back", through: false, title: "2e from the opposite side" },
    ],
    camera: { yaw: 116, pitch: 33, zoom: 1.0 },
    note: "The same lines, parametric surface F(u, v) of eqs. (17)–(19) with u, v from x, y: no flat spots. Larger sigma is smoother (2d), smaller follows the lines (2e); the back view (2f) shows the lines the front hides.",
  },
  {
    id: "table2",
    label: "Table 2 · open cube",
    figure: "Fig. 5b–c",
    file: "table2.json",
    mode: "parametric",
    sigmas: "parametric",
    figures: [{ label: "5b", sigma: 0 }, { label: "5c", sigma: 1, title: "smaller sigma" }],
    camera: { yaw: -56, pitch: 24, zoom: 1.1 },
    note: "The side edges and the top and bottom squares of a unit cube; u runs around the cube (periodic), v from bottom to top. Smaller sigma pulls the tube onto the cube's edges.",
  },
  {
    id: "table3",
    label: "Table 3 · closed cube",
    figure: "Fig. 5e–f",
    file: "table3.json",
    mode: "parametric",
    sigmas: "parametric",
    figures: [{ label: "5e", sigma: 0 }, { label: "5f", sigma: 0, lines: false, title: "without the lines" }],
    camera: { yaw: -56, pitch: 28, zoom: 1.1 },
    note: "Table 2 plus eight lines from the face centres to the corners, so the cylinder closes over the top and bottom faces (two tiny holes remain at the poles).",
  },
  {
    id: "table4",
    label: "Table 4 · torus",
    figure: "Fig. 6b–c",
    file: "table4.json",
    mode: "parametric",
    sigmas: "parametric",
    figures: [{ label: "6b", sigma: 0 }, { label: "6c", sigma: 1, title: "smaller sigma" }],
    camera: { yaw: -62, pitch: 32, zoom: 0.7 },
    through: true, // the squares lie mostly inside the tube: show them faintly through it
    note: "Four unit squares standing around the z axis, each a cross-section of the tube: u runs around a square, v around the axis; both wrap, the surface is closed.",
  },
];

export const DEFAULT_PRESET = "table1";

export const presetOf = (id) => PRESETS.find((p) => p.id === id);
