// Babylon.js's own code on shgen's numbers: CubeMapToSphericalPolynomialTools on the six faces
// (linear float RGBA, as a float cube texture hands them over), SphericalHarmonics.FromArray and
// SphericalPolynomial.FromArray on shgen's export, and the two irradiance formulas of Babylon's
// shader include harmonicsFunctions.fx (pre-scaled harmonics; the polynomial's Horner form),
// written out below as that include spells them. (The glTF loader: babylon_gltf.mjs.)
// stdin: {"faces": [{"size": N, "rgba": base64 float32} x 6], "export": {...},
//         "normals": [[x, y, z], ...]}
import { CubeMapToSphericalPolynomialTools } from '@babylonjs/core/Misc/HighDynamicRange/cubemapToSphericalPolynomial.js';
import { SphericalHarmonics, SphericalPolynomial } from '@babylonjs/core/Maths/sphericalPolynomial.js';

const input = JSON.parse(await new Promise((resolve) => {
  let text = '';
  process.stdin.on('data', (chunk) => { text += chunk; });
  process.stdin.on('end', () => resolve(text));
}));

const names = ['right', 'left', 'up', 'down', 'front', 'back']; // +X -X +Y -Y +Z -Z
const cubeInfo = { size: input.faces[0].size, format: 5, type: 1, gammaSpace: false };
input.faces.forEach((face, index) => {
  const bytes = Buffer.from(face.rgba, 'base64');
  cubeInfo[names[index]] = new Float32Array(bytes.buffer, bytes.byteOffset, bytes.length / 4);
});

const FIELDS = ['l00', 'l1_1', 'l10', 'l11', 'l2_2', 'l2_1', 'l20', 'l21', 'l22'];
const rows = (sh) => FIELDS.map((f) => [sh[f].x, sh[f].y, sh[f].z]);

// harmonicsFunctions.fx, SPHERICAL_HARMONICS: the pre-scaled harmonics times the trigonometric terms.
function fromHarmonics(sh, n) {
  const [x, y, z] = n;
  const terms = [1, y, z, x, y * x, y * z, 3 * z * z - 1, z * x, x * x - y * y];
  return [0, 1, 2].map((c) => FIELDS.reduce((sum, f, i) => sum + [sh[f].x, sh[f].y, sh[f].z][c] * terms[i], 0));
}

// harmonicsFunctions.fx, the polynomial branch: C1 = zz, Cxx_zz = xx - zz, Cyy_zz = yy - zz, in Horner form.
function fromPolynomial(p, n) {
  const [Nx, Ny, Nz] = n;
  return ['x', 'y', 'z'].map((k) => {
    const C1 = p.zz[k], Cx = p.x[k], Cy = p.y[k], Cz = p.z[k];
    const Cxx_zz = p.xx[k] - p.zz[k], Cyy_zz = p.yy[k] - p.zz[k];
    const Cxy = p.xy[k], Cyz = p.yz[k], Czx = p.zx[k];
    const a1 = Cyy_zz * Ny + Cy, a2 = Cyz * Nz + a1;
    const b1 = Czx * Nz + Cx, b2 = Cxy * Ny + b1, b3 = Cxx_zz * Nx + b2;
    const t1 = Cz * Nz + C1, t2 = a2 * Ny + t1;
    return b3 * Nx + t2;
  });
}

const generated = CubeMapToSphericalPolynomialTools.ConvertCubeMapToSphericalPolynomial(cubeInfo);
const generatedRows = rows(generated._harmonics);
const generatedScaled = generated.preScaledHarmonics;
const exported = SphericalHarmonics.FromArray(input.export.harmonics);
const exportedRows = rows(exported);
exported.preScaleForRendering();
const polynomial = SphericalPolynomial.FromArray(input.export.polynomial);

process.stdout.write(JSON.stringify({
  generatedHarmonics: generatedRows,
  exportedHarmonics: exportedRows,
  irradiance: {
    harmonicsGenerated: input.normals.map((n) => fromHarmonics(generatedScaled, n)),
    harmonicsExported: input.normals.map((n) => fromHarmonics(exported, n)),
    polynomialGenerated: input.normals.map((n) => fromPolynomial(generated, n)),
    polynomialExported: input.normals.map((n) => fromPolynomial(polynomial, n)),
  },
}));
