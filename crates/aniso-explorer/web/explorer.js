// The explorer's page: the scenes of data.js rasterized by WebGL2 and shaded by aniso.glsl
// (eq. 7 with eq. 9 or eq. 5, or each model's BSDF), a lobe view, a polar plot and the
// highlight centres measured on the rendered image. Every model value comes from the shader;
// this script holds none (the BSDF's normalizations come from data.js's tables).
'use strict';

(function () {
  const DATA = window.ANISO_DATA;
  const $ = (id) => document.getElementById(id);

  // ---- State ----------------------------------------------------------------------------
  // The two shadings: eq. 7's local shading (the paper's models) and the BSDF form (every
  // model with one), each with its own exposure.
  const SHADINGS = {
    local: { models: DATA.models.filter((m) => m.local_shading), exposure: DATA.scenes[0].exposure },
    bsdf: { models: DATA.models.filter((m) => m.bsdf), exposure: 1 },
  };
  const allModels = DATA.models.filter((m) => m.local_shading || m.bsdf);
  const unit = (v) => { const l = Math.hypot(v[0], v[1], v[2]); return [v[0] / l, v[1] / l, v[2] / l]; };
  const state = {
    params: Object.fromEntries(allModels.map((m) => [m.name, m.parameters.map((p) => p.default)])),
    light: unit(DATA.light),
    eye: unit(DATA.eye),
    shading: 'local',
    exposure: Object.fromEntries(Object.entries(SHADINGS).map(([name, s]) => [name, s.exposure])),
    metal: DATA.metals.some((m) => m.name === 'aluminium') ? 'aluminium' : DATA.metals[0].name,
    lobeModel: SHADINGS.local.models[0].name,
    lobeYaw: -0.6,
  };
  const shownModels = () => SHADINGS[state.shading].models;

  // The BSDF form's constants for a model's parameters: its table (data.js; `bsdf_constants`
  // of the explorer crate) over the logarithms of the two ratios to the scale parameter,
  // interpolated bilinearly; 1 where the model needs none (GGX).
  function bsdfConstants(model, params) {
    const table = model.bsdf_constants;
    if (!table) return { normalization: 1, lambdaAlpha: [1, 1] };
    const n = table.size, scale = params[table.scale];
    const position = (axis) => {
      const [lo, hi] = table.log_ratio_ranges[axis];
      return Math.min(Math.max(((Math.log(scale / params[axis]) - lo) / (hi - lo)) * (n - 1), 0), n - 1);
    };
    const x = position(0), y = position(1);
    const i = Math.min(Math.floor(x), n - 2), j = Math.min(Math.floor(y), n - 2);
    const fx = x - i, fy = y - j;
    const bilinear = (values, stride, k) => {
      const at = (a, b) => values[(a * n + b) * stride + k];
      return (1 - fx) * ((1 - fy) * at(i, j) + fy * at(i, j + 1)) + fx * ((1 - fy) * at(i + 1, j) + fy * at(i + 1, j + 1));
    };
    return {
      normalization: scale * Math.exp(bilinear(table.log_normalization, 1, 0)),
      lambdaAlpha: table.log_lambda_alpha ? [0, 1].map((k) => Math.exp(bilinear(table.log_lambda_alpha, 2, k))) : [1, 1],
    };
  }

  // ---- WebGL ----------------------------------------------------------------------------
  const canvas = $('renders');
  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
  if (!gl) throw new Error('aniso explorer: this browser has no WebGL2');
  const floatTargets = gl.getExtension('EXT_color_buffer_float') !== null;

  function compile(context, type, source) {
    const shader = context.createShader(type);
    context.shaderSource(shader, source);
    context.compileShader(shader);
    if (!context.getShaderParameter(shader, context.COMPILE_STATUS))
      throw new Error('aniso explorer: shader does not compile: ' + context.getShaderInfoLog(shader));
    return shader;
  }
  function program(context, vertex, fragment) {
    const p = context.createProgram();
    context.attachShader(p, compile(context, context.VERTEX_SHADER, vertex));
    context.attachShader(p, compile(context, context.FRAGMENT_SHADER, fragment));
    context.linkProgram(p);
    if (!context.getProgramParameter(p, context.LINK_STATUS))
      throw new Error('aniso explorer: program does not link: ' + context.getProgramInfoLog(p));
    // Locations by name, looked up once; null (a no-op to set) for a uniform the compiler dropped.
    const uniforms = new Proxy({}, {
      get: (cache, name) => (name in cache ? cache[name] : (cache[name] = context.getUniformLocation(p, name))),
    });
    return { program: p, uniforms };
  }
  const HEADER = '#version 300 es\nprecision highp float;\nprecision highp int;\n' + DATA.shader + `
uniform int u_model;
uniform vec3 u_params;
uniform bool u_bsdf;
uniform float u_normalization;
uniform vec2 u_lambda_alpha;
uniform int u_fresnel_kind;
uniform vec3 u_fresnel_first, u_fresnel_second;
// The BSDF f(L, E) of the current model and conductor, RGB: aniso_bsdf_eval (Takagi's Lambda
// approximated by GGX's at lambda_alpha; docs/realtime.md states the error).
vec3 model_bsdf(vec3 n, vec3 t, vec3 l, vec3 e) {
  AnisoBsdf b = AnisoBsdf(u_model, u_params, u_normalization, u_lambda_alpha, 1.0, false,
    AnisoFresnel(u_fresnel_kind, u_fresnel_first, u_fresnel_second));
  return aniso_bsdf_eval(b, n, t, l, e);
}
// What the lobe and the highlight measurement use: eq. 7's specular factor (eq. 9 or eq. 5),
// or the BSDF's mean over the channels.
float model_value(vec3 n, vec3 t, vec3 l, vec3 e) {
  return u_bsdf ? dot(model_bsdf(n, t, l, e), vec3(1.0 / 3.0)) : aniso_eval(u_model, u_params, n, t, l, e);
}
`;
  // The uniforms of HEADER for `model` with the current parameters, shading and conductor.
  function setModel(context, u, model) {
    const params = state.params[model.name];
    const constants = bsdfConstants(model, params);
    const metal = DATA.metals.find((m) => m.name === state.metal);
    context.uniform1i(u.u_model, model.glslNumber);
    context.uniform3fv(u.u_params, [0, 1, 2].map((k) => (k < params.length ? params[k] : 0)));
    context.uniform1i(u.u_bsdf, state.shading === 'bsdf' ? 1 : 0);
    context.uniform1f(u.u_normalization, constants.normalization);
    context.uniform2fv(u.u_lambda_alpha, constants.lambdaAlpha);
    context.uniform1i(u.u_fresnel_kind, metal.glslNumber);
    context.uniform3fv(u.u_fresnel_first, metal.first);
    context.uniform3fv(u.u_fresnel_second, metal.second);
  }

  // The scenes: an orthographic view along the eye direction (the paper's distant eye), the
  // analytic normal of each revolved surface rebuilt from the position (as the renderer's
  // Surface::normal), the brush spun about its axis (aniso::Spun: T = (P - centre) x axis).
  const sceneVertex = `#version 300 es
layout(location = 0) in vec3 a_position;
uniform vec3 u_centre, u_right, u_up, u_back, u_extent;
out vec3 v_position;
void main() {
  vec3 d = a_position - u_centre;
  gl_Position = vec4(dot(d, u_right) / u_extent.x, dot(d, u_up) / u_extent.y, -dot(d, u_back) / u_extent.z, 1.0);
  v_position = a_position;
}`;
  const sceneFragment = HEADER + `
uniform vec2 u_surface;      // (radial, up) of the surface's outward normal
uniform float u_face;        // 1 top, 2 side, 0 other
uniform vec3 u_brush_centre, u_brush_axis, u_light, u_eye, u_colour, u_specular_colour;
uniform float u_ambient, u_diffuse, u_specular_per_peak, u_exposure;
uniform bool u_measure;
in vec3 v_position;
out vec4 o_colour;
vec3 surface_normal(vec3 p) {
  float r = sqrt(p.x * p.x + p.z * p.z);
  return r > 0.0 ? vec3(u_surface.x * p.x / r, u_surface.y, u_surface.x * p.z / r) : vec3(0.0, sign(u_surface.y), 0.0);
}
float srgb(float v) {
  v = clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}
void main() {
  vec3 n = surface_normal(v_position);
  vec3 t = cross(v_position - u_brush_centre, u_brush_axis);
  if (u_measure) {
    // The specular factor where the light and the eye are both above the surface, as the
    // renderer's highlight measurement counts it, with theta and the face.
    bool above = dot(n, u_light) > 0.0 && dot(n, u_eye) > 0.0;
    float s = above ? model_value(n, t, u_light, u_eye) : 0.0;
    o_colour = vec4(s, atan(v_position.z, v_position.x), u_face, 1.0);
    return;
  }
  if (u_bsdf) {
    // Reflected radiance under a distant light of unit irradiance normal to it: f cos(theta_L).
    vec3 c = model_bsdf(n, t, u_light, u_eye) * max(dot(n, u_light), 0.0) * u_exposure;
    o_colour = vec4(srgb(c.r), srgb(c.g), srgb(c.b), 1.0);
    return;
  }
  // Eq. 7's presets: k = specular_per_peak / peak, the peak the factor at L = E = N.
  float peak = aniso_eval(u_model, u_params, vec3(0.0, 0.0, 1.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0));
  AnisoMaterial m = AnisoMaterial(u_model, u_params, u_ambient, u_diffuse, u_specular_per_peak / peak, u_colour, u_specular_colour);
  vec3 c = aniso_shade(m, n, t, u_light, u_eye) * u_exposure;
  o_colour = vec4(srgb(c.r), srgb(c.g), srgb(c.b), 1.0);
}`;
  const scene = program(gl, sceneVertex, sceneFragment);

  function upload(context, data, target) {
    const buffer = context.createBuffer();
    context.bindBuffer(target, buffer);
    context.bufferData(target, data, context.STATIC_DRAW);
    return buffer;
  }
  const FACES = { top: 1, side: 2, other: 0 };
  const meshes = DATA.scenes.map((s) => ({
    scene: s,
    surfaces: s.surfaces.map((surface) => {
      const vao = gl.createVertexArray();
      gl.bindVertexArray(vao);
      upload(gl, new Float32Array(surface.positions), gl.ARRAY_BUFFER);
      gl.enableVertexAttribArray(0);
      gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
      upload(gl, new Uint32Array(surface.indices), gl.ELEMENT_ARRAY_BUFFER);
      gl.bindVertexArray(null);
      return { vao, count: surface.indices.length, normal: surface.normal, face: FACES[surface.face] };
    }),
  }));

  // One viewport per (model, scene): rows are models, columns scenes, in GL's bottom-up pixels.
  function viewports(width, height) {
    const models = shownModels(), rows = models.length, columns = DATA.scenes.length;
    const w = Math.floor(width / columns), h = Math.floor(height / rows);
    const out = [];
    models.forEach((model, row) => DATA.scenes.forEach((s, column) => {
      out.push({ model, modelIndex: row, sceneIndex: column, x: column * w, y: (rows - 1 - row) * h, w, h });
    }));
    return out;
  }

  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

  function camera(s, aspect) {
    const back = state.eye;
    const worldUp = Math.abs(back[1]) > 0.999 ? [0, 0, -1] : [0, 1, 0];
    const right = unit(cross(worldUp, back));
    const up = cross(back, right);
    const half = s.fit * s.radius;
    return { right, up, back, extent: [half * Math.max(aspect, 1), half / Math.min(aspect, 1), 4 * s.radius] };
  }

  function drawScenes(measure) {
    const u = scene.uniforms;
    gl.useProgram(scene.program);
    gl.enable(gl.DEPTH_TEST);
    gl.uniform3fv(u.u_light, state.light);
    gl.uniform3fv(u.u_eye, state.eye);
    gl.uniform1f(u.u_ambient, DATA.material.ambient);
    gl.uniform1f(u.u_diffuse, DATA.material.diffuse);
    gl.uniform1f(u.u_specular_per_peak, DATA.material.specular_per_peak);
    gl.uniform1f(u.u_exposure, state.exposure[state.shading]);
    gl.uniform1i(u.u_measure, measure ? 1 : 0);
    const size = measure ? measureSize : [canvas.width, canvas.height];
    for (const view of viewports(size[0], size[1])) {
      const { scene: s, surfaces } = meshes[view.sceneIndex];
      gl.viewport(view.x, view.y, view.w, view.h);
      gl.scissor(view.x, view.y, view.w, view.h);
      gl.enable(gl.SCISSOR_TEST);
      const b = measure ? [0, 0, 0, 0] : [s.background, s.background, s.background].map(srgb).concat([1]);
      gl.clearColor(b[0], b[1], b[2], b[3]);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      const c = camera(s, view.w / view.h);
      gl.uniform3fv(u.u_centre, s.centre);
      gl.uniform3fv(u.u_right, c.right);
      gl.uniform3fv(u.u_up, c.up);
      gl.uniform3fv(u.u_back, c.back);
      gl.uniform3fv(u.u_extent, c.extent);
      setModel(gl, u, view.model);
      gl.uniform3fv(u.u_brush_centre, s.brush.centre);
      gl.uniform3fv(u.u_brush_axis, s.brush.axis);
      const metal = s.finish === 'metal';
      gl.uniform3fv(u.u_colour, metal ? [0, 0, 0] : s.colour);
      gl.uniform3fv(u.u_specular_colour, metal ? s.colour : [1, 1, 1]);
      for (const surface of surfaces) {
        gl.uniform2fv(u.u_surface, surface.normal);
        gl.uniform1f(u.u_face, surface.face);
        gl.bindVertexArray(surface.vao);
        gl.drawElements(gl.TRIANGLES, surface.count, gl.UNSIGNED_INT, 0);
      }
    }
    gl.bindVertexArray(null);
    gl.disable(gl.SCISSOR_TEST);
  }
  function srgb(v) {
    v = Math.min(Math.max(v, 0), 1);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
  }

  // The C ABI's model and Fresnel numbers, read from the shader itself.
  allModels.concat(DATA.metals).forEach((m) => {
    const match = DATA.shader.match(new RegExp('const int ' + m.glsl + ' = (\\d+);'));
    if (!match) throw new Error('aniso explorer: aniso.glsl has no ' + m.glsl);
    m.glslNumber = Number(match[1]);
  });

  // ---- Highlight centres ------------------------------------------------------------------
  // The measurement pass renders (factor, theta, face) into a float target of the canvas's
  // size; per viewport and face the largest factor's theta is the centre (aniso render's
  // rule), folded as aniso::cylinder::fold_half_turn.
  const measureSize = [canvas.width, canvas.height];
  let measureTarget = null;
  if (floatTargets) {
    const texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, measureSize[0], measureSize[1]);
    const depth = gl.createRenderbuffer();
    gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, measureSize[0], measureSize[1]);
    measureTarget = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, measureTarget);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
    if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) measureTarget = null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }
  const TAU = 2 * Math.PI;
  const angleDifference = (a, b) => ((a - b + 3 * Math.PI) % TAU + TAU) % TAU - Math.PI;
  const wrap = (t) => ((t % TAU) + TAU) % TAU;
  function foldHalfTurn(theta, reference) {
    const other = theta + Math.PI;
    return Math.abs(angleDifference(theta, reference)) <= Math.abs(angleDifference(other, reference)) ? wrap(theta) : wrap(other);
  }
  function alpha() {
    const h = unit([state.light[0] + state.eye[0], state.light[1] + state.eye[1], state.light[2] + state.eye[2]]);
    return Math.atan2(h[2], h[0]);
  }
  function measureHighlights() {
    if (!measureTarget) return null;
    gl.bindFramebuffer(gl.FRAMEBUFFER, measureTarget);
    drawScenes(true);
    const [w, h] = measureSize;
    const pixels = new Float32Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.FLOAT, pixels);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    const a = alpha();
    return viewports(w, h).map((view) => {
      const best = { 1: [0, null], 2: [0, null] };
      for (let y = view.y; y < view.y + view.h; y++) {
        for (let x = view.x; x < view.x + view.w; x++) {
          const i = 4 * (y * w + x), face = pixels[i + 2];
          const slot = best[face];
          if (slot && pixels[i] > slot[0]) { slot[0] = pixels[i]; slot[1] = pixels[i + 1]; }
        }
      }
      const side = best[2][1] === null ? null : foldHalfTurn(best[2][1], best[2][1]);
      const top = best[1][1] === null ? null : foldHalfTurn(best[1][1], side === null ? a : side);
      const degrees = (t) => (t === null ? null : (t * 180) / Math.PI);
      return { model: view.model.name, scene: DATA.scenes[view.sceneIndex].name, top: degrees(top), side: degrees(side), alpha: degrees(wrap(a)) };
    });
  }
  function showHighlights(rows) {
    const body = $('highlights').tBodies[0];
    body.textContent = '';
    if (!rows) {
      body.insertRow().insertCell().textContent = 'needs EXT_color_buffer_float';
      return;
    }
    const text = (d) => (d === null ? 'none' : d.toFixed(1) + '°');
    for (const row of rows) {
      const tr = body.insertRow();
      [`${row.model}, ${row.scene}`, text(row.top), text(row.side), text(row.alpha)].forEach((t) => { tr.insertCell().textContent = t; });
    }
  }

  // ---- The lobe and the polar plot --------------------------------------------------------
  const lobeCanvas = $('lobe');
  const lgl = lobeCanvas.getContext('webgl2', { antialias: true });
  if (!lgl) throw new Error('aniso explorer: this browser has no WebGL2');
  // A patch at the origin, normal +y, brushed along x, lit by the current light. Mode 0: the
  // lobe over the hemisphere of eyes, radius f / peak, turned by yaw and pitch; mode 1: the
  // plane of incidence as a polar curve; mode 2: guide lines given as points.
  const lobeVertex = HEADER + `
layout(location = 0) in vec2 a_angles; // mode 0: (theta, phi) of the eye about +y; mode 1: (t, 0) in the plane of incidence
layout(location = 1) in vec3 a_point;  // mode 2: a guide point (3D when u_3d, else 2D in x, y)
uniform int u_mode;
uniform bool u_3d;
uniform vec3 u_light, u_in_plane;
uniform float u_yaw, u_pitch;
out float v_value;
float lobe(vec3 e) {
  vec3 n = vec3(0.0, 1.0, 0.0);
  float peak = model_value(n, vec3(1.0, 0.0, 0.0), n, n);
  bool above = u_light.y > 0.0 && e.y > 0.0;
  return above ? model_value(n, vec3(1.0, 0.0, 0.0), u_light, e) / peak : 0.0;
}
vec2 project(vec3 p) {
  float cy = cos(u_yaw), sy = sin(u_yaw), cp = cos(u_pitch), sp = sin(u_pitch);
  vec3 q = vec3(cy * p.x + sy * p.z, p.y, -sy * p.x + cy * p.z);
  return vec2(q.x, cp * q.y - sp * q.z) * 0.8 + vec2(0.0, -0.45);
}
void main() {
  vec2 screen;
  if (u_mode == 0) {
    vec3 e = vec3(sin(a_angles.x) * cos(a_angles.y), cos(a_angles.x), sin(a_angles.x) * sin(a_angles.y));
    v_value = lobe(e);
    screen = project(e * v_value);
  } else if (u_mode == 1) {
    vec3 e = cos(a_angles.x) * vec3(0.0, 1.0, 0.0) + sin(a_angles.x) * u_in_plane;
    screen = vec2(sin(a_angles.x), cos(a_angles.x)) * lobe(e) * 0.9 + vec2(0.0, -0.9);
    v_value = -1.0; // the model's flat colour
  } else {
    v_value = -1.0;
    screen = u_3d ? project(a_point) : a_point.xy * 0.9 + vec2(0.0, -0.9);
  }
  gl_Position = vec4(screen, 0.0, 1.0);
}`;
  const lobeFragment = `#version 300 es
precision highp float;
in float v_value;
uniform vec3 u_colour;
out vec4 o;
// Negative values: flat u_colour (guides, the polar curves); else a ramp by f / peak.
void main() {
  o = v_value < 0.0 ? vec4(u_colour, 1.0) : vec4(mix(vec3(0.2, 0.3, 0.8), vec3(0.95, 0.35, 0.1), clamp(v_value, 0.0, 1.0)) * u_colour, 1.0);
}`;
  const lobeProgram = program(lgl, lobeVertex, lobeFragment);

  const THETAS = 24, PHIS = 48, CURVE = 361;
  const grid = [], gridLines = [];
  for (let i = 0; i <= THETAS; i++)
    for (let j = 0; j <= PHIS; j++) grid.push((i / THETAS) * (Math.PI / 2) * 0.999, (j / PHIS) * TAU);
  const at = (i, j) => i * (PHIS + 1) + j;
  for (let i = 0; i <= THETAS; i++) for (let j = 0; j < PHIS; j++) gridLines.push(at(i, j), at(i, j + 1));
  for (let j = 0; j < PHIS; j += 2) for (let i = 0; i < THETAS; i++) gridLines.push(at(i, j), at(i + 1, j));
  const curve = [];
  for (let k = 0; k < CURVE; k++) curve.push(-Math.PI / 2 + (Math.PI * k) / (CURVE - 1), 0);
  // Vertex arrays: angles in attribute 0 (the lobe, the curve) or points in attribute 1 (the
  // guides); the other attribute is left disabled.
  function vertexArray(angles, indices) {
    const vao = lgl.createVertexArray();
    lgl.bindVertexArray(vao);
    upload(lgl, new Float32Array(angles), lgl.ARRAY_BUFFER);
    lgl.enableVertexAttribArray(0);
    lgl.vertexAttribPointer(0, 2, lgl.FLOAT, false, 0, 0);
    if (indices) upload(lgl, new Uint16Array(indices), lgl.ELEMENT_ARRAY_BUFFER);
    lgl.bindVertexArray(null);
    return vao;
  }
  const gridVao = vertexArray(grid, gridLines);
  const curveVao = vertexArray(curve, null);
  const guides = lgl.createBuffer();
  const guideVao = lgl.createVertexArray();
  lgl.bindVertexArray(guideVao);
  lgl.bindBuffer(lgl.ARRAY_BUFFER, guides);
  lgl.enableVertexAttribArray(1);
  lgl.vertexAttribPointer(1, 3, lgl.FLOAT, false, 0, 0);
  lgl.bindVertexArray(null);
  function drawGuides(points, is3d, colour) {
    const u = lobeProgram.uniforms;
    lgl.uniform1i(u.u_mode, 2);
    lgl.uniform1i(u.u_3d, is3d ? 1 : 0);
    lgl.uniform3fv(u.u_colour, colour);
    lgl.bindBuffer(lgl.ARRAY_BUFFER, guides);
    lgl.bufferData(lgl.ARRAY_BUFFER, new Float32Array(points), lgl.DYNAMIC_DRAW);
    lgl.bindVertexArray(guideVao);
    lgl.drawArrays(lgl.LINES, 0, points.length / 3);
  }
  const MODEL_COLOURS = [[0.9, 0.45, 0.1], [0.15, 0.35, 0.85], [0.2, 0.6, 0.2]];
  const modelColour = (m) => MODEL_COLOURS[allModels.indexOf(m) % MODEL_COLOURS.length];

  function drawLobe() {
    const u = lobeProgram.uniforms;
    const [w, h] = [lobeCanvas.width, lobeCanvas.height];
    lgl.useProgram(lobeProgram.program);
    lgl.clearColor(1, 1, 1, 1);
    lgl.clear(lgl.COLOR_BUFFER_BIT);
    lgl.uniform3fv(u.u_light, state.light);
    lgl.uniform1f(u.u_yaw, state.lobeYaw);
    lgl.uniform1f(u.u_pitch, 0.45);
    const horizontal = Math.hypot(state.light[0], state.light[2]);
    // In the plane of incidence, t > 0 on the mirror side: -L's part along the surface.
    const inPlane = horizontal > 1e-6 ? [-state.light[0] / horizontal, 0, -state.light[2] / horizontal] : [1, 0, 0];
    lgl.uniform3fv(u.u_in_plane, inPlane);
    // Left: the lobe of the chosen model.
    lgl.viewport(0, 0, w / 2, h);
    const models = shownModels();
    const model = models.find((m) => m.name === state.lobeModel) || models[0];
    lgl.uniform1i(u.u_mode, 0);
    setModel(lgl, u, model);
    lgl.uniform3fv(u.u_colour, [1, 1, 1]);
    lgl.bindVertexArray(gridVao);
    lgl.drawElements(lgl.LINES, gridLines.length, lgl.UNSIGNED_SHORT, 0);
    const l = state.light;
    drawGuides([0, 0, 0, 0, 1.1, 0, 0, 0, 0, l[0] * 1.1, l[1] * 1.1, l[2] * 1.1, -1, 0, 0, 1, 0, 0], true, [0.5, 0.5, 0.5]);
    // Right: the plane of incidence, every model, with circles at 0.25 .. 1 and the mirror ray.
    lgl.viewport(w / 2, 0, w / 2, h);
    const circles = [];
    for (const r of [0.25, 0.5, 0.75, 1]) {
      for (let k = 0; k < 48; k++) {
        const a0 = -Math.PI / 2 + (Math.PI * k) / 48, a1 = -Math.PI / 2 + (Math.PI * (k + 1)) / 48;
        circles.push(r * Math.sin(a0), r * Math.cos(a0), 0, r * Math.sin(a1), r * Math.cos(a1), 0);
      }
    }
    circles.push(-1, 0, 0, 1, 0, 0);
    drawGuides(circles, false, [0.85, 0.85, 0.85]);
    const mirror = Math.acos(Math.min(1, Math.max(-1, state.light[1])));
    drawGuides([0, 0, 0, Math.sin(mirror), Math.cos(mirror), 0], false, [0.55, 0.55, 0.55]);
    // The first model drawn last, on top.
    models.slice().reverse().forEach((m) => {
      lgl.uniform1i(u.u_mode, 1);
      setModel(lgl, u, m);
      lgl.uniform3fv(u.u_colour, modelColour(m));
      lgl.bindVertexArray(curveVao);
      lgl.drawArrays(lgl.LINE_STRIP, 0, CURVE);
    });
    lgl.bindVertexArray(null);
  }

  // ---- Controls -----------------------------------------------------------------------------
  const SLIDER_STEPS = 1000;
  const logSlider = (lo, hi) => ({
    value: (s) => lo * Math.pow(hi / lo, s / SLIDER_STEPS),
    position: (v) => Math.round((SLIDER_STEPS * Math.log(v / lo)) / Math.log(hi / lo)),
  });
  const format = (v) => (v >= 100 ? v.toFixed(0) : v >= 10 ? v.toFixed(1) : v >= 1 ? v.toFixed(2) : v.toPrecision(2));
  function addSlider(parent, text, title, lo, hi, initial, onValue) {
    const label = document.createElement('label');
    label.className = 'slider';
    label.title = title;
    const input = document.createElement('input');
    const output = document.createElement('output');
    input.type = 'range';
    input.min = 0;
    input.max = SLIDER_STEPS;
    const scale = logSlider(lo, hi);
    input.value = scale.position(initial);
    output.textContent = format(initial);
    input.addEventListener('input', () => {
      const v = scale.value(Number(input.value));
      output.textContent = format(v);
      onValue(v);
      redraw();
    });
    label.append(text + ' ', input, output);
    parent.append(label);
    return input;
  }
  const parameterSet = $('parameters');
  allModels.forEach((m) => {
    const heading = document.createElement('div');
    heading.textContent = `${m.name} (${m.equation}): ${m.title}` + (m.local_shading ? '' : ' (BSDF only)');
    heading.style.color = `rgb(${modelColour(m).map((c) => Math.round(c * 255)).join(',')})`;
    parameterSet.append(heading);
    m.parameters.forEach((p, k) => {
      const lo = Math.min(p.typical[0], p.default), hi = Math.max(p.typical[1], p.default);
      const input = addSlider(parameterSet, p.name, p.meaning, lo, hi, p.default, (v) => { state.params[m.name][k] = v; });
      input.id = `${m.name}-${p.name}`;
    });
  });
  // A select's options: one per named item, `value` chosen.
  function fillOptions(select, items, value) {
    select.textContent = '';
    for (const item of items) {
      const option = document.createElement('option');
      option.value = item.name;
      option.textContent = item.name;
      select.append(option);
    }
    select.value = value;
  }
  // The lobe's model: one of the shown models.
  function fillLobeModels() {
    const models = shownModels();
    if (!models.some((m) => m.name === state.lobeModel)) state.lobeModel = models[0].name;
    fillOptions($('lobe-model'), models, state.lobeModel);
  }
  $('lobe-model').addEventListener('change', (e) => { state.lobeModel = e.target.value; redraw(); });
  const exposure = $('exposure'), exposureScale = logSlider(1 / 64, 256);
  function showExposure() {
    exposure.value = exposureScale.position(state.exposure[state.shading]);
    $('exposure-value').textContent = format(state.exposure[state.shading]);
  }
  exposure.addEventListener('input', () => {
    state.exposure[state.shading] = exposureScale.value(Number(exposure.value));
    $('exposure-value').textContent = format(state.exposure[state.shading]);
    redraw();
  });
  fillOptions($('metal'), DATA.metals, state.metal);
  $('metal').addEventListener('change', (e) => { state.metal = e.target.value; redraw(); });
  // The controls and captions that follow the shading.
  function showShading() {
    $('shading').value = state.shading;
    $('metal').disabled = state.shading !== 'bsdf';
    fillLobeModels();
    showExposure();
    showCaptions();
  }
  function setShading(shading) {
    state.shading = shading;
    showShading();
    redraw();
  }
  $('shading').addEventListener('change', (e) => setShading(e.target.value));

  // A direction on the upper hemisphere (y up) as a point of the disk seen from above: x to
  // the right, z down the page.
  function hemisphereControl(id, key) {
    const c = $(id), context = c.getContext('2d'), r = c.width / 2 - 6;
    const text = $(id + '-text');
    function paint() {
      const d = state[key];
      context.clearRect(0, 0, c.width, c.height);
      context.strokeStyle = '#999';
      context.beginPath();
      context.arc(c.width / 2, c.height / 2, r, 0, TAU);
      context.moveTo(6, c.height / 2);
      context.lineTo(c.width - 6, c.height / 2);
      context.moveTo(c.width / 2, 6);
      context.lineTo(c.width / 2, c.height - 6);
      context.stroke();
      context.fillStyle = key === 'light' ? '#e0a000' : '#2050c0';
      context.beginPath();
      context.arc(c.width / 2 + d[0] * r, c.height / 2 + d[2] * r, 6, 0, TAU);
      context.fill();
      const elevation = (Math.asin(Math.min(1, d[1])) * 180) / Math.PI;
      text.textContent = `${key} (${d.map((v) => v.toFixed(2)).join(', ')}), ${elevation.toFixed(0)}° up`;
    }
    function set(event) {
      const box = c.getBoundingClientRect();
      let x = (event.clientX - box.left - c.width / 2) / r, z = (event.clientY - box.top - c.height / 2) / r;
      const length = Math.hypot(x, z);
      if (length > 0.999) { x *= 0.999 / length; z *= 0.999 / length; }
      state[key] = [x, Math.sqrt(Math.max(0, 1 - x * x - z * z)), z];
      paint();
      redraw();
    }
    c.addEventListener('pointerdown', (e) => { c.setPointerCapture(e.pointerId); set(e); });
    c.addEventListener('pointermove', (e) => { if (c.hasPointerCapture(e.pointerId)) set(e); });
    paint();
  }
  hemisphereControl('light', 'light');
  hemisphereControl('eye', 'eye');
  {
    let dragging = null;
    lobeCanvas.addEventListener('pointerdown', (e) => { dragging = e.clientX; lobeCanvas.setPointerCapture(e.pointerId); });
    lobeCanvas.addEventListener('pointermove', (e) => {
      if (dragging === null) return;
      state.lobeYaw += (e.clientX - dragging) * 0.01;
      dragging = e.clientX;
      redraw();
    });
    lobeCanvas.addEventListener('pointerup', () => { dragging = null; });
  }
  function showCaptions() {
    const layout = 'Rows: ' + shownModels().map((m) => m.name).join(', ') + '; columns: ' + DATA.scenes.map((s) => s.name).join(', ') + '. ';
    $('captions').textContent = layout + (state.shading === 'local'
      ? 'Eq. 7 with the renderer\'s metal preset (k = ' + DATA.material.specular_per_peak +
        ' / peak), a distant light and a distant eye, as aniso render draws them.'
      : 'The BSDF as a conductor of ' + state.metal + ' (its measured complex index), single scattering: f cos(theta_L) ' +
        'under a distant light of unit irradiance, no ambient term; Takagi with the approximate Lambda of aniso_bsdf_eval.');
  }

  // ---- Frames -------------------------------------------------------------------------------
  let pending = false, measureTimer = null;
  function frame() {
    drawScenes(false);
    drawLobe();
  }
  function redraw() {
    if (!pending) {
      pending = true;
      requestAnimationFrame(() => { pending = false; frame(); });
    }
    clearTimeout(measureTimer);
    measureTimer = setTimeout(() => { explorer.highlights = measureHighlights(); showHighlights(explorer.highlights); }, 150);
  }
  // Milliseconds per frame of the scenes at the canvas's size, each frame waited for (a
  // one-pixel read-back) so that the time is the GPU's, not the queue's.
  function benchmark(frames) {
    const probe = new Uint8Array(4);
    drawScenes(false);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, probe);
    const start = performance.now();
    for (let i = 0; i < frames; i++) {
      drawScenes(false);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, probe);
    }
    return (performance.now() - start) / frames;
  }
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const renderer = info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);

  const explorer = { state, highlights: null, frameMilliseconds: {}, renderer, redraw, setShading, bsdfConstants: (name, params) => bsdfConstants(allModels.find((m) => m.name === name), params) };
  window.anisoExplorer = explorer;
  showShading();
  for (const shading of ['bsdf', 'local']) {
    state.shading = shading;
    explorer.frameMilliseconds[shading] = benchmark(5);
  }
  frame();
  explorer.highlights = measureHighlights();
  showHighlights(explorer.highlights);
  for (const [context, name] of [[gl, 'renders'], [lgl, 'lobe']]) {
    const error = context.getError();
    if (error !== context.NO_ERROR) throw new Error(`aniso explorer: WebGL error 0x${error.toString(16)} in the ${name} canvas`);
  }
  const triangles = meshes.reduce((n, m) => n + m.surfaces.reduce((k, s) => k + s.count / 3, 0), 0);
  $('speed').textContent = Object.entries(explorer.frameMilliseconds).map(([shading, ms]) =>
    `${shading === 'local' ? 'eq. 7' : 'BSDF'}: ${ms.toFixed(1)} ms per frame (${(1000 / ms).toFixed(1)} frames/s), ` +
    `${SHADINGS[shading].models.length * DATA.scenes.length} views`).join('; ') +
    `; at ${canvas.width} x ${canvas.height}, ${triangles} triangles per model; ${renderer}.`;
  document.body.dataset.ready = '1';
})();
