// Babylon.js's own path for an equirect .hdr given to HDRCubeTexture: GetCubeMapTextureData
// (RGBE_ReadPixels, then PanoramaToCubeMapTools.ConvertPanoramaToCubemap into `size` faces) and
// CubeMapToSphericalPolynomialTools.ConvertCubeMapToSphericalPolynomial on those faces, as
// EnvCubeTexture does when it generates harmonics.
// stdin: {"hdr": base64 bytes of the .hdr file, "size": N}; stdout: {"harmonics": nine [r, g, b]}
import { GetCubeMapTextureData } from '@babylonjs/core/Misc/HighDynamicRange/hdr.js';
import { CubeMapToSphericalPolynomialTools } from '@babylonjs/core/Misc/HighDynamicRange/cubemapToSphericalPolynomial.js';

const input = JSON.parse(await new Promise((resolve) => {
  let text = '';
  process.stdin.on('data', (chunk) => { text += chunk; });
  process.stdin.on('end', () => resolve(text));
}));
const bytes = Buffer.from(input.hdr, 'base64');
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length);
const faces = GetCubeMapTextureData(buffer, input.size);
const polynomial = CubeMapToSphericalPolynomialTools.ConvertCubeMapToSphericalPolynomial(faces);
const FIELDS = ['l00', 'l1_1', 'l10', 'l11', 'l2_2', 'l2_1', 'l20', 'l21', 'l22'];
const sh = polynomial._harmonics;
process.stdout.write(JSON.stringify({ harmonics: FIELDS.map((f) => [sh[f].x, sh[f].y, sh[f].z]) }));
