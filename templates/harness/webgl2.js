// Runs one GLSL ES 3.00 fragment shader (the harness around a snippet, verbatim) in WebGL2
// over a grid of normals, exactly as shgen's GL path does: normals in an RGBA32F texture
// (NEAREST, or WebGL reads it as zero), one fragment per normal, results in an RGBA32F target
// (EXT_color_buffer_float) read back as floats. Called by Selenium with one argument:
// {fragment, width, rows, functions, normals: base64 float32 RGBA, uniforms: [[name, base64]]}.
const args = arguments[0];
const bytes = (text) => Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
const canvas = document.createElement('canvas');
const gl = canvas.getContext('webgl2');
if (!gl) return { error: 'no WebGL2 context' };
if (!gl.getExtension('EXT_color_buffer_float')) return { error: 'no EXT_color_buffer_float' };
const compile = (type, source) => {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  return gl.getShaderParameter(shader, gl.COMPILE_STATUS) ? { shader } : { error: gl.getShaderInfoLog(shader) };
};
const vertex = compile(gl.VERTEX_SHADER, '#version 300 es\n'
  + 'void main() { vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));'
  + ' gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }\n');
const fragment = compile(gl.FRAGMENT_SHADER, args.fragment);
if (fragment.error) return { error: 'WebGL2 rejected the shader: ' + fragment.error };
const program = gl.createProgram();
gl.attachShader(program, vertex.shader);
gl.attachShader(program, fragment.shader);
gl.linkProgram(program);
if (!gl.getProgramParameter(program, gl.LINK_STATUS)) return { error: 'WebGL2 did not link: ' + gl.getProgramInfoLog(program) };
gl.useProgram(program);
const width = args.width, height = args.rows * args.functions;
const normals = gl.createTexture();
gl.activeTexture(gl.TEXTURE0);
gl.bindTexture(gl.TEXTURE_2D, normals);
gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, width, args.rows, 0, gl.RGBA, gl.FLOAT, new Float32Array(bytes(args.normals).buffer));
gl.uniform1i(gl.getUniformLocation(program, 'shgen_normals'), 0);
for (const [name, values] of args.uniforms) {
  gl.uniform4fv(gl.getUniformLocation(program, name + '_packed'), new Float32Array(bytes(values).buffer));
}
const target = gl.createTexture();
gl.bindTexture(gl.TEXTURE_2D, target);
gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, width, height, 0, gl.RGBA, gl.FLOAT, null);
const framebuffer = gl.createFramebuffer();
gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
gl.viewport(0, 0, width, height);
gl.activeTexture(gl.TEXTURE0);
gl.bindTexture(gl.TEXTURE_2D, normals);
gl.drawArrays(gl.TRIANGLES, 0, 3);
const pixels = new Float32Array(width * height * 4);
gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, pixels);
const out = new Uint8Array(pixels.buffer);
let text = '';
for (let i = 0; i < out.length; i += 0x8000) text += String.fromCharCode.apply(null, out.subarray(i, i + 0x8000));
return { pixels: btoa(text), renderer: gl.getParameter(gl.VERSION) };
