// WebGL2 drawing for the viewer and for <raglines-surface> (element.js): a background gradient, the surface (analytic normals,
// two-sided lighting, colour by material, height or distance), an optional grid wireframe,
// and the input lines as screen-space ribbons coloured by their data value.

// ---- small column-major 4x4 matrix helpers ---------------------------------------------

export function perspective(fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
  return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0]);
}

export function lookAt(eye, target, up) {
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const l = Math.hypot(...a) || 1; return a.map((x) => x / l); };
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const z = norm(sub(eye, target)), x = norm(cross(up, z)), y = cross(z, x);
  return new Float32Array([x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0, -dot(x, eye), -dot(y, eye), -dot(z, eye), 1]);
}

export function multiply(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
  }
  return out;
}

// ---- the orbit camera the viewer and the element share ---------------------------------

export const FOVY = (32 * Math.PI) / 180;

/**
 * The renderer's view of `camera` (yaw around z from +x and pitch above the xy plane, in
 * degrees, at `distance` from `target`), its clip planes around `data` (its `diagonal`).
 */
export function cameraView(camera, data) {
  const c = camera;
  const yaw = (c.yaw * Math.PI) / 180, pitch = (c.pitch * Math.PI) / 180;
  const eye = [
    c.target[0] + c.distance * Math.cos(pitch) * Math.cos(yaw),
    c.target[1] + c.distance * Math.cos(pitch) * Math.sin(yaw),
    c.target[2] + c.distance * Math.sin(pitch),
  ];
  const radius = data ? data.diagonal / 2 : 1;
  const near = Math.max(c.distance - 3 * radius, c.distance * 0.02, 1e-6);
  return { eye, target: c.target, up: [0, 0, 1], fovy: FOVY, near, far: c.distance + 4 * radius };
}

// ---- colour maps -----------------------------------------------------------------------

const hex = (h) => [1, 3, 5].map((k) => parseInt(h.slice(k, k + 2), 16));
/** Rows of the colour-map texture: 0 surface height, 1 distance, 2 the lines' data values. */
const MAPS = [
  // viridis from its blue onwards
  ["#3e4a89", "#31688e", "#26828e", "#1f9e89", "#35b779", "#6ece58", "#b5de2b", "#fde725"],
  // distance to the nearest line: pale where the surface meets the lines, deepening with distance
  ["#fff5e0", "#fde0a6", "#f9b572", "#ee8350", "#d4553f", "#a8343f", "#6d1f3f"],
  // the lines (higher is brighter, as in the paper's Fig. 2a): plasma from 0.25 (dark enough on the surface, light enough on the background)
  ["#7e03a8", "#a92395", "#cc4778", "#e56b5d", "#f89441", "#fdc328", "#f0f921"],
];
export const MAP_HEIGHT = 0, MAP_DISTANCE = 1, MAP_LINES = 2;
const mapRow = (row) => ((row + 0.5) / MAPS.length).toFixed(4);

export const colourMaps = MAPS.map((stops) => stops.map(hex));

/** The colour at t in [0, 1] of map `row`, as an [r, g, b] in 0..255 (for the legend). */
export function mapColour(row, t) {
  const stops = colourMaps[row];
  const x = Math.min(1, Math.max(0, t)) * (stops.length - 1), k = Math.min(stops.length - 2, Math.floor(x)), f = x - k;
  return stops[k].map((c, i) => Math.round(c + f * (stops[k + 1][i] - c)));
}

// ---- shaders ---------------------------------------------------------------------------

const BACKGROUND_VS = `#version 300 es
out vec2 v_uv;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  v_uv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}`;

const BACKGROUND_FS = `#version 300 es
precision highp float;
in vec2 v_uv;
uniform vec3 u_top, u_bottom;
out vec4 colour;
void main() {
  float t = smoothstep(0.0, 1.0, v_uv.y);
  vec3 c = mix(u_bottom, u_top, t);
  float r = length((v_uv - vec2(0.5, 0.55)) * vec2(1.2, 1.0));
  c *= 1.0 - 0.22 * smoothstep(0.35, 1.0, r);   // a soft vignette
  colour = vec4(c, 1.0);
}`;

// Shared lighting: linear-space colours, a key light over the viewer's left shoulder, a weak
// fill from below right, sky/ground ambient, a little specular. n faces the viewer.
const LIGHTING = `
vec3 toLinear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 toSrgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }
vec3 shade(vec3 base, vec3 n, vec3 V, vec3 key, vec3 fill, vec3 up) {
  vec3 albedo = toLinear(base);
  float d1 = max(dot(n, key), 0.0);
  float d2 = max(dot(n, fill), 0.0);
  float hemi = 0.5 + 0.5 * dot(n, up);
  vec3 ambient = mix(vec3(0.09, 0.09, 0.105), vec3(0.22, 0.23, 0.26), hemi);
  vec3 h = normalize(key + V);
  float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.16;
  float rim = pow(1.0 - max(dot(n, V), 0.0), 4.0) * 0.06;
  vec3 c = albedo * (ambient + 1.05 * d1 * vec3(1.0, 0.96, 0.90) + 0.22 * d2 * vec3(0.75, 0.85, 1.0)) + spec + rim;
  return toSrgb(c);
}`;

const SURFACE_VS = `#version 300 es
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_value;
uniform mat4 u_mvp;
out vec3 v_position;
out vec3 v_normal;
out float v_value;
void main() {
  v_position = a_position;
  v_normal = a_normal;
  v_value = a_value;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}`;

const SURFACE_FS = `#version 300 es
precision highp float;
in vec3 v_position;
in vec3 v_normal;
in float v_value;
uniform vec3 u_eye, u_key, u_fill, u_up;
uniform vec3 u_front, u_back;
uniform bool u_swap;           // the mesh's normals point inwards: colour its outside as the front
uniform int u_colourBy;        // 0 material, 1 height (map row 0), 2 distance (map row 1)
uniform vec2 u_range;
uniform sampler2D u_maps;
out vec4 colour;
${LIGHTING}
void main() {
  vec3 V = normalize(u_eye - v_position);
  vec3 n;
  if (dot(v_normal, v_normal) < 1e-12) {
    // No analytic normal here (a locally ruled strip): the facet's, turned to the viewer.
    n = normalize(cross(dFdx(v_position), dFdy(v_position)));
    if (dot(n, V) < 0.0) n = -n;
  } else {
    n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
  }
  bool outside = gl_FrontFacing != u_swap;
  vec3 base = outside ? u_front : u_back;
  if (u_colourBy > 0) {
    float t = clamp((v_value - u_range.x) / max(u_range.y - u_range.x, 1e-30), 0.0, 1.0);
    base = texture(u_maps, vec2(t, u_colourBy == 1 ? ${mapRow(0)} : ${mapRow(1)})).rgb;
    if (!outside) base = mix(base, u_back, 0.35);
  }
  colour = vec4(shade(base, n, V, u_key, u_fill, u_up), 1.0);
}`;

const WIRE_VS = `#version 300 es
layout(location = 0) in vec3 a_position;
uniform mat4 u_mvp;
void main() {
  gl_Position = u_mvp * vec4(a_position, 1.0);
  gl_Position.z -= 2e-4 * gl_Position.w;
}`;

const WIRE_FS = `#version 300 es
precision highp float;
uniform vec4 u_colour;
out vec4 colour;
void main() { colour = u_colour; }`;

// One instance per line: a quad from p0 to p1, widened in screen space, with square caps.
const LINE_VS = `#version 300 es
layout(location = 0) in vec2 a_corner;     // x: 0 at p0, 1 at p1; y: -1 or 1 across
layout(location = 1) in vec3 a_p0;
layout(location = 2) in vec3 a_p1;
layout(location = 3) in vec2 a_values;
uniform mat4 u_mvp;
uniform vec2 u_viewport;                    // pixels
uniform float u_halfWidth;                  // pixels
uniform vec3 u_eye;
uniform float u_bias;                       // world units toward the eye: lines on the surface win the depth test
out float v_across;
out float v_value;
void main() {
  vec3 p0 = a_p0 + normalize(u_eye - a_p0) * u_bias, p1 = a_p1 + normalize(u_eye - a_p1) * u_bias;
  vec4 c0 = u_mvp * vec4(p0, 1.0), c1 = u_mvp * vec4(p1, 1.0);
  c0.w = max(c0.w, 1e-6); c1.w = max(c1.w, 1e-6);
  vec2 s0 = c0.xy / c0.w * u_viewport * 0.5, s1 = c1.xy / c1.w * u_viewport * 0.5;
  vec2 d = s1 - s0;
  d = length(d) > 1e-4 ? normalize(d) : vec2(1.0, 0.0);
  vec2 across = vec2(-d.y, d.x);
  vec4 c = mix(c0, c1, a_corner.x);
  vec2 offset = (across * a_corner.y + d * (a_corner.x * 2.0 - 1.0)) * u_halfWidth;
  c.xy += offset / (u_viewport * 0.5) * c.w;
  gl_Position = c;
  v_across = a_corner.y;
  v_value = mix(a_values.x, a_values.y, a_corner.x);
}`;

const LINE_FS = `#version 300 es
precision highp float;
in float v_across;
in float v_value;
uniform sampler2D u_maps;
uniform vec2 u_range;
uniform float u_alpha;
uniform float u_halfWidth;
out vec4 colour;
void main() {
  float t = clamp((v_value - u_range.x) / max(u_range.y - u_range.x, 1e-30), 0.0, 1.0);
  vec3 c = texture(u_maps, vec2(t, ${mapRow(2)})).rgb;
  float a = abs(v_across);
  float px = 1.0 / u_halfWidth;             // one pixel, in units of the half-width
  // a dark rim reads on any background; hairlines (a mesh's many edges) have no room for one
  if (u_halfWidth >= 1.6) c = mix(c, c * 0.28, smoothstep(1.0 - 2.4 * px, 1.0 - 1.2 * px, a));
  float coverage = 1.0 - smoothstep(1.0 - px, 1.0, a);
  colour = vec4(c, coverage * u_alpha);
}`;

function compile(gl, vs, fs) {
  const program = gl.createProgram();
  for (const [type, source] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(`shader: ${gl.getShaderInfoLog(shader)}`);
    gl.attachShader(program, shader);
  }
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`shader link: ${gl.getProgramInfoLog(program)}`);
  const uniforms = {};
  const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS);
  for (let k = 0; k < count; k++) {
    const { name } = gl.getActiveUniform(program, k);
    uniforms[name] = gl.getUniformLocation(program, name);
  }
  return { program, uniforms };
}

/**
 * The wireframe: an nu x nv grid's u and v edges as index pairs, wrapping on periodic axes;
 * with `covered` (a flag per vertex), only the edges whose two ends it marks.
 */
function gridEdges({ nu, nv, topology }, covered) {
  const wrapU = topology !== "plane", wrapV = topology === "torus";
  const edges = new Uint32Array(2 * ((wrapU ? nu : nu - 1) * nv + (wrapV ? nv : nv - 1) * nu));
  const shown = (a, b) => !covered || (covered[a] && covered[b]);
  let k = 0;
  for (let j = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) {
      const v = j * nu + i, right = j * nu + ((i + 1) % nu), up = ((j + 1) % nv) * nu + i;
      if ((i + 1 < nu || wrapU) && shown(v, right)) { edges[k++] = v; edges[k++] = right; }
      if ((j + 1 < nv || wrapV) && shown(v, up)) { edges[k++] = v; edges[k++] = up; }
    }
  }
  return edges.subarray(0, k);
}

export class Renderer {
  constructor(canvas) {
    const gl = canvas.getContext("webgl2", { antialias: true, preserveDrawingBuffer: true, alpha: false, premultipliedAlpha: false });
    if (!gl) throw new Error("WebGL2 is not available in this browser");
    this.gl = gl;
    this.canvas = canvas;
    this.background = compile(gl, BACKGROUND_VS, BACKGROUND_FS);
    this.surface = compile(gl, SURFACE_VS, SURFACE_FS);
    this.wire = compile(gl, WIRE_VS, WIRE_FS);
    this.line = compile(gl, LINE_VS, LINE_FS);
    this.emptyVao = gl.createVertexArray();

    // colour maps: one 256-wide row each
    const width = 256, rows = colourMaps.length, texels = new Uint8Array(width * rows * 4);
    for (let r = 0; r < rows; r++) {
      for (let i = 0; i < width; i++) texels.set([...mapColour(r, i / (width - 1)), 255], 4 * (r * width + i));
    }
    this.maps = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, this.maps);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, width, rows, 0, gl.RGBA, gl.UNSIGNED_BYTE, texels);
    for (const [k, v] of [[gl.TEXTURE_MIN_FILTER, gl.LINEAR], [gl.TEXTURE_MAG_FILTER, gl.LINEAR], [gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE], [gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE]]) {
      gl.texParameteri(gl.TEXTURE_2D, k, v);
    }

    // surface
    this.surfaceVao = gl.createVertexArray();
    this.positionBuffer = gl.createBuffer();
    this.normalBuffer = gl.createBuffer();
    this.valueBuffer = gl.createBuffer();
    this.indexBuffer = gl.createBuffer();
    gl.bindVertexArray(this.surfaceVao);
    for (const [loc, buffer, size] of [[0, this.positionBuffer, 3], [1, this.normalBuffer, 3], [2, this.valueBuffer, 1]]) {
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
    }
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.indexBuffer);
    this.wireVao = gl.createVertexArray();
    this.wireBuffer = gl.createBuffer();
    gl.bindVertexArray(this.wireVao);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.positionBuffer);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.wireBuffer);

    // lines
    this.lineVao = gl.createVertexArray();
    this.cornerBuffer = gl.createBuffer();
    this.instanceBuffer = gl.createBuffer();
    gl.bindVertexArray(this.lineVao);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.cornerBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([0, -1, 1, -1, 0, 1, 0, 1, 1, -1, 1, 1]), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.instanceBuffer);
    for (const [loc, size, offset] of [[1, 3, 0], [2, 3, 12], [3, 2, 24]]) {
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 32, offset);
      gl.vertexAttribDivisor(loc, 1);
    }
    gl.bindVertexArray(null);

    this.grid = null; // the uploaded mesh's { nu, nv, topology }, for its wireframe
    this.triangleCount = 0;
    this.wireCount = 0;
    this.lineCount = 0;
  }

  /**
   * Uploads a mesh and its per-vertex colour values (heights or distances). `drawn`: which of
   * its triangles to draw and which vertices the wireframe covers (see setTriangles); by
   * default all of them.
   */
  setMesh(mesh, values, topology, drawn = { indices: mesh.indices, covered: null }) {
    const gl = this.gl;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.positionBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, mesh.positions, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.normalBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, mesh.normals, gl.DYNAMIC_DRAW);
    this.setValues(values);
    this.grid = { nu: mesh.nu, nv: mesh.nv, topology };
    this.setTriangles(drawn);
  }

  /**
   * Draws only the triangles `indices` of the mesh uploaded last (a surface trimmed to its
   * data), and the wireframe's grid edges between vertices that `covered` (a flag per vertex)
   * marks; `covered` null: every edge.
   */
  setTriangles({ indices, covered }) {
    const gl = this.gl;
    gl.bindVertexArray(this.surfaceVao);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.DYNAMIC_DRAW);
    this.triangleCount = indices.length / 3;
    const edges = gridEdges(this.grid, covered);
    gl.bindVertexArray(this.wireVao);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, edges, gl.DYNAMIC_DRAW);
    this.wireCount = edges.length;
    gl.bindVertexArray(null);
  }

  /** Whether the mesh's normals point inwards (closed and tube-like surfaces): swaps the colours. */
  setInward(inward) {
    this.inward = inward;
  }

  setValues(values) {
    const gl = this.gl;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.valueBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, values, gl.DYNAMIC_DRAW);
  }

  /** Uploads the lines: p0, p1 (3N each) and their data values at both ends. */
  setLines(p0, p1, value0, value1) {
    const n = p0.length / 3, data = new Float32Array(8 * n);
    for (let i = 0; i < n; i++) {
      data.set([p0[3 * i], p0[3 * i + 1], p0[3 * i + 2], p1[3 * i], p1[3 * i + 1], p1[3 * i + 2], value0[i], value1[i]], 8 * i);
    }
    const gl = this.gl;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.instanceBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
    this.lineCount = n;
  }

  /**
   * Draws a frame. `view`: { eye, target, up, fovy, near, far }; `options`: { colourBy,
   * range: [lo, hi] for the surface, lineRange, lineHalfWidth (CSS pixels, default 2.1), wireframe,
   * lines, through, dpr, front: the surface's colour as linear [r, g, b] (default a warm sand) }.
   */
  draw(view, options) {
    const gl = this.gl, canvas = this.canvas;
    const width = canvas.width, height = canvas.height;
    gl.viewport(0, 0, width, height);
    gl.disable(gl.DEPTH_TEST);
    gl.disable(gl.BLEND);
    gl.depthMask(true);
    gl.clearColor(0, 0, 0, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);

    const bg = this.background;
    gl.useProgram(bg.program);
    gl.uniform3f(bg.uniforms.u_top, 0.265, 0.295, 0.34);
    gl.uniform3f(bg.uniforms.u_bottom, 0.085, 0.097, 0.115);
    gl.bindVertexArray(this.emptyVao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);

    const proj = perspective(view.fovy, width / height, view.near, view.far);
    const camera = lookAt(view.eye, view.target, view.up);
    const mvp = multiply(proj, camera);
    // light directions in world space, fixed relative to the camera
    const right = [camera[0], camera[4], camera[8]], up = [camera[1], camera[5], camera[9]], back = [camera[2], camera[6], camera[10]];
    const dir = (x, y, z) => {
      const v = [0, 1, 2].map((c) => x * right[c] + y * up[c] + z * back[c]);
      const l = Math.hypot(...v);
      return v.map((c) => c / l);
    };
    const key = dir(-0.55, 0.75, 0.45), fill = dir(0.7, -0.4, 0.35);

    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, this.maps);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);

    if (this.triangleCount > 0) {
      const s = this.surface;
      gl.useProgram(s.program);
      gl.uniformMatrix4fv(s.uniforms.u_mvp, false, mvp);
      gl.uniform3fv(s.uniforms.u_eye, view.eye);
      gl.uniform3fv(s.uniforms.u_key, key);
      gl.uniform3fv(s.uniforms.u_fill, fill);
      gl.uniform3fv(s.uniforms.u_up, view.up);
      gl.uniform3fv(s.uniforms.u_front, options.front ?? [0.86, 0.76, 0.60]);
      gl.uniform3f(s.uniforms.u_back, 0.52, 0.63, 0.78);
      gl.uniform1i(s.uniforms.u_swap, this.inward ? 1 : 0);
      gl.uniform1i(s.uniforms.u_colourBy, options.colourBy);
      gl.uniform2fv(s.uniforms.u_range, options.range);
      gl.uniform1i(s.uniforms.u_maps, 0);
      gl.enable(gl.POLYGON_OFFSET_FILL);
      gl.polygonOffset(1, 1);
      gl.bindVertexArray(this.surfaceVao);
      gl.drawElements(gl.TRIANGLES, 3 * this.triangleCount, gl.UNSIGNED_INT, 0);
      gl.disable(gl.POLYGON_OFFSET_FILL);

      if (options.wireframe && this.wireCount > 0) {
        const w = this.wire;
        gl.useProgram(w.program);
        gl.uniformMatrix4fv(w.uniforms.u_mvp, false, mvp);
        gl.uniform4f(w.uniforms.u_colour, 0.10, 0.11, 0.13, 0.45);
        gl.enable(gl.BLEND);
        gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
        gl.depthMask(false);
        gl.bindVertexArray(this.wireVao);
        gl.drawElements(gl.LINES, this.wireCount, gl.UNSIGNED_INT, 0);
        gl.depthMask(true);
        gl.disable(gl.BLEND);
      }
    }

    if (options.lines && this.lineCount > 0) {
      const l = this.line;
      gl.useProgram(l.program);
      gl.uniformMatrix4fv(l.uniforms.u_mvp, false, mvp);
      gl.uniform2f(l.uniforms.u_viewport, width, height);
      const halfWidth = (options.lineHalfWidth ?? 2.1) * (options.dpr ?? 1);
      gl.uniform3fv(l.uniforms.u_eye, view.eye);
      gl.uniform1f(l.uniforms.u_bias, options.lineBias ?? 0);
      gl.uniform1f(l.uniforms.u_halfWidth, halfWidth);
      gl.uniform2fv(l.uniforms.u_range, options.lineRange);
      gl.uniform1i(l.uniforms.u_maps, 0);
      gl.enable(gl.BLEND);
      gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
      gl.depthMask(false);
      gl.bindVertexArray(this.lineVao);
      if (options.through) {
        // the parts behind the surface, faint (the paper's rear views show them in full)
        gl.depthFunc(gl.GREATER);
        gl.uniform1f(l.uniforms.u_alpha, 0.42);
        gl.drawArraysInstanced(gl.TRIANGLES, 0, 6, this.lineCount);
      }
      gl.depthFunc(gl.LEQUAL);
      gl.uniform1f(l.uniforms.u_alpha, 1);
      gl.drawArraysInstanced(gl.TRIANGLES, 0, 6, this.lineCount);
      gl.depthMask(true);
      gl.disable(gl.BLEND);
    }
    gl.bindVertexArray(null);
  }

  /** Deletes every GL object and lets the context go: the renderer cannot draw again. */
  dispose() {
    const gl = this.gl;
    for (const program of [this.background, this.surface, this.wire, this.line]) gl.deleteProgram(program.program);
    for (const buffer of [this.positionBuffer, this.normalBuffer, this.valueBuffer, this.indexBuffer, this.wireBuffer, this.cornerBuffer, this.instanceBuffer]) {
      gl.deleteBuffer(buffer);
    }
    for (const vao of [this.emptyVao, this.surfaceVao, this.wireVao, this.lineVao]) gl.deleteVertexArray(vao);
    gl.deleteTexture(this.maps);
    gl.getExtension("WEBGL_lose_context")?.loseContext();
    this.triangleCount = this.wireCount = this.lineCount = 0;
  }
}
