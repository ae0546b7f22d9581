// Real-data samples (files in samples/, made by samples/make-samples.mjs): each opens like a
// dropped file, as `kind` ("mesh", or a PNG read as "height" grid or "depth" map), at a sigma
// that smooths the noise while it keeps the shape's sharp features.
// `scale`: z per 16-bit sample value of an image (null: the automatic relief); `stretch`: the
// stretch to open with (default: the one on screen).

export const SAMPLES = [
  {
    id: "sample-knee",
    label: "Knee-like tube · noisy OBJ",
    file: "knee-tube.obj",
    kind: "mesh",
    sigma: 0.04,
    camera: { yaw: -60, pitch: 18, zoom: 0.9 },
    note: "A scan-like tube (48 × 32 vertices, radial noise 2% of the radius) with a bulge like a knee's condyles, as in Fig. 7: auto picks the cylindrical parametrization. Smaller sigma follows the noise; larger sigma smooths it.",
  },
  {
    id: "sample-ridge",
    label: "Terrain with a sharp ridge · 16-bit PNG",
    file: "ridge.png",
    kind: "height",
    scale: 16 / 65535,
    sigma: 0.02,
    camera: { yaw: -70, pitch: 38, zoom: 0.85 },
    note: "A 49 × 49 height grid (16-bit PNG) with a crease along a wandering ridge and a little noise, triangulated as in Fig. 4: planar parametrization. Small sigma keeps the ridge sharp.",
  },
  {
    id: "sample-sphere",
    label: "Closed bumpy sphere · binary STL",
    file: "bumpy-sphere.stl",
    kind: "mesh",
    sigma: 0.02,
    camera: { yaw: -50, pitch: 25, zoom: 0.9 },
    note: "A subdivided icosahedron with bumps (642 vertices, 1280 triangles, binary STL): a closed object, so auto picks the spherical parametrization, with no seam and no pole.",
  },
  {
    id: "sample-boxes",
    label: "Depth map of boxes · 16-bit PNG",
    file: "boxes-depth.png",
    kind: "depth",
    scale: 64 / 65535,
    sigma: 0.004,
    stretch: 0.1,
    camera: { yaw: 75, pitch: -40, zoom: 0.85 }, // from the sensor's side (depth grows away from it)
    note: "A synthetic 128 × 96 depth image of two boxes on a floor, as in Fig. 3: its depth discontinuities and creases become straight 3-D lines, u, v from the pixel coordinates; sigma about half a pixel keeps the jumps sharp. The distance is from every pixel to the surface.",
  },
];

export const sampleOf = (id) => SAMPLES.find((s) => s.id === id);
