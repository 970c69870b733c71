// shgen preview: draws a sphere with each variant's GLSL ES snippet in WebGL2. The normals, the
// reference values and the snippets come from SHGEN (written into the page by shgen).
'use strict';
const bytes = (text) => Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
const floats = (text) => new Float32Array(bytes(text).buffer);
const width = 2 * SHGEN.size, height = SHGEN.size;

const DISPLAY = `
uniform highp sampler2D shgen_normals;
uniform highp float shgen_exposure;
layout(location = 0) out highp vec4 shgen_colour;
highp vec3 shgen_display(highp vec3 v) {
    highp vec3 c = clamp(v * shgen_exposure, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
`;
const BODIES = {
  lit: `
void main() {
    highp vec4 n = texelFetch(shgen_normals, ivec2(gl_FragCoord.xy), 0);
    shgen_colour = n.w > 0.5 ? vec4(shgen_display(${SHGEN.function}(n.xyz)), 1.0) : vec4(0.125, 0.129, 0.141, 1.0);
}`,
  error: `
uniform highp sampler2D shgen_reference;
uniform highp float shgen_peak;
uniform highp float shgen_scale;
void main() {
    highp vec4 n = texelFetch(shgen_normals, ivec2(gl_FragCoord.xy), 0);
    highp vec3 difference = abs(${SHGEN.function}(n.xyz) - texelFetch(shgen_reference, ivec2(gl_FragCoord.xy), 0).rgb);
    highp float t = clamp(max(difference.r, max(difference.g, difference.b)) / (shgen_peak * shgen_scale), 0.0, 1.0);
    highp vec3 heat = clamp(vec3(3.0 * t, 3.0 * t - 1.0, 3.0 * t - 2.0), 0.0, 1.0);
    shgen_colour = n.w > 0.5 ? vec4(heat, 1.0) : vec4(0.125, 0.129, 0.141, 1.0);
}`,
  reference: `
uniform highp sampler2D shgen_reference;
void main() {
    highp vec4 r = texelFetch(shgen_reference, ivec2(gl_FragCoord.xy), 0);
    shgen_colour = r.w > 0.5 ? vec4(shgen_display(r.rgb), 1.0) : vec4(0.125, 0.129, 0.141, 1.0);
}`,
};
const VERTEX = '#version 300 es\nvoid main() { vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));'
  + ' gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }\n';

function texture(gl, unit, data) {
  const t = gl.createTexture();
  gl.activeTexture(gl.TEXTURE0 + unit);
  gl.bindTexture(gl.TEXTURE_2D, t);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, width, height, 0, gl.RGBA, gl.FLOAT, data);
  return t;
}

function view(id) {
  const gl = document.getElementById(id).getContext('webgl2', { preserveDrawingBuffer: true, antialias: false });
  if (!gl) throw new Error('this browser has no WebGL2');
  texture(gl, 0, floats(SHGEN.normals));
  texture(gl, 1, floats(SHGEN.reference));
  return gl;
}

function draw(gl, fragment, uniforms) {
  const compile = (type, source) => {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(shader));
    return shader;
  };
  const program = gl.createProgram();
  gl.attachShader(program, compile(gl.VERTEX_SHADER, VERTEX));
  gl.attachShader(program, compile(gl.FRAGMENT_SHADER, fragment));
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(program));
  gl.useProgram(program);
  const set = (name, f) => { const at = gl.getUniformLocation(program, name); if (at !== null) f(at); };
  set('shgen_normals', (at) => gl.uniform1i(at, 0));
  set('shgen_reference', (at) => gl.uniform1i(at, 1));
  set('shgen_exposure', (at) => gl.uniform1f(at, SHGEN.exposure));
  set('shgen_peak', (at) => gl.uniform1f(at, SHGEN.peak));
  set('shgen_scale', (at) => gl.uniform1f(at, SHGEN.error_scale));
  if (uniforms) set(SHGEN.function + '_packed', (at) => gl.uniform4fv(at, floats(uniforms)));
  gl.viewport(0, 0, width, height);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  gl.deleteProgram(program);
}

const views = { lit: view('lit'), error: view('error'), reference: view('reference') };
draw(views.reference, '#version 300 es\n' + DISPLAY + BODIES.reference, null);

function show(index) {
  const variant = SHGEN.variants[index];
  for (const kind of ['lit', 'error']) {
    draw(views[kind], '#version 300 es\n' + variant.snippet + DISPLAY + BODIES[kind], variant.uniforms);
  }
  const rows = [['order', variant.order], ['lights', variant.lights], ['form', variant.form],
    ['precision', variant.precision], ...variant.costs,
    ['max error', (100 * variant.max_error).toFixed(3) + '% of the peak'],
    ['rms error', (100 * variant.rms_error).toFixed(3) + '%']];
  document.getElementById('facts').innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join('');
  window.shgenPreview.shown = index;
}

window.shgenPreview = {
  ready: false,
  shown: -1,
  // The lit sphere's pixels as drawn (RGBA8, bottom row first), base64.
  litPixels() {
    const gl = views.lit;
    const pixels = new Uint8Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    let text = '';
    for (let i = 0; i < pixels.length; i += 0x8000) text += String.fromCharCode.apply(null, pixels.subarray(i, i + 0x8000));
    return btoa(text);
  },
  show,
};
const picker = document.getElementById('variant');
picker.addEventListener('change', () => show(Number(picker.value)));
try {
  show(SHGEN.initial);
  window.shgenPreview.ready = true;
} catch (error) {
  document.getElementById('status').textContent = String(error);
  throw error;
}
