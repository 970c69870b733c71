// Babylon.js's own glTF loader (@babylonjs/loaders, EXT_lights_image_based) on a .gltf, in a
// NullEngine scene, left- or right-handed: the loader reads the light, sets it as the scene's
// environment texture and hands its specular images to RawCubeTexture.updateRGBDAsync. Only the
// GPU is stubbed: createRawCubeTexture makes the InternalTexture without a GL context,
// createImageBitmap keeps the PNG bytes, and _uploadImageToTexture records each upload (face,
// level, bytes and the texture's invertY, which the real upload passes to UNPACK_FLIP_Y_WEBGL).
// The material's own defines (PBRMaterial.isReadyForSubMesh) decide the shader's branches; the
// vertex shader's irradiance (pbr.vertex.fx, USESPHERICALINVERTEX) and the cube coordinates of
// pbrBlockReflection.fx are written out below as those files spell them.
// stdin: {"cases": [{"gltf": document, "files": {uri: base64}, "rightHanded": bool}, ...]}
// stdout: {"cases": [{"normals": world normals, "lookups": cube coordinates, "irradiance": per
//          normal, "uploads": [{"face", "level", "invertY", "png": base64}], "defines": {...}}, ...]}
import { NullEngine } from '@babylonjs/core/Engines/nullEngine.js';
import { Scene } from '@babylonjs/core/scene.js';
import { AppendSceneAsync } from '@babylonjs/core/Loading/sceneLoader.js';
import { InternalTexture } from '@babylonjs/core/Materials/Textures/internalTexture.js';
import { Vector3 } from '@babylonjs/core/Maths/math.vector.js';
import { Logger } from '@babylonjs/core/Misc/logger.js';
import '@babylonjs/core/Materials/PBR/pbrMaterial.js';
import '@babylonjs/core/Materials/Textures/baseTexture.polynomial.js';
import '@babylonjs/loaders/glTF/2.0/index.js';

// Babylon's messages (its banner) are silenced, its warnings and errors go to stderr: stdout
// is the answer alone.
Logger.LogLevels = Logger.WarningLogLevel | Logger.ErrorLogLevel;

const input = JSON.parse(await new Promise((resolve) => {
  let text = '';
  process.stdin.on('data', (chunk) => { text += chunk; });
  process.stdin.on('end', () => resolve(text));
}));

async function lightOf(given) {
  const engine = new NullEngine();
  engine.createRawCubeTexture = function (data, size, format, type, generateMipMaps, invertY, samplingMode) {
    const texture = new InternalTexture(this, 8 /* InternalTextureSource.CubeRaw */);
    texture.isCube = true;
    texture.format = format;
    texture.type = type;
    texture.width = texture.height = texture.baseWidth = texture.baseHeight = size;
    texture.invertY = invertY;
    texture.generateMipMaps = generateMipMaps;
    texture.samplingMode = samplingMode;
    return texture;
  };
  engine._features.forceBitmapOverHTMLImageElement = true;
  engine.createImageBitmap = async (blob) => ({ bytes: Buffer.from(await blob.arrayBuffer()) });
  const uploads = [];
  engine._uploadImageToTexture = (texture, image, face, level) => {
    uploads.push({ texture, face, level, invertY: texture.invertY, png: image.bytes.toString('base64') });
  };

  const scene = new Scene(engine);
  scene.useRightHandedSystem = Boolean(given.rightHanded);
  const files = given.files || {};
  await AppendSceneAsync('data:' + JSON.stringify(given.gltf), scene, {
    pluginExtension: '.gltf',
    pluginOptions: {
      gltf: {
        // Files beside the .gltf, handed over as a browser would fetch them.
        preprocessUrlAsync: async (url) => (url in files ? 'data:image/png;base64,' + files[url] : url),
      },
    },
  });

  const environment = scene.environmentTexture;
  const mesh = scene.meshes.find((m) => m.getTotalVertices() > 0);
  mesh.computeWorldMatrix(true);
  const material = mesh.material;
  material.isReadyForSubMesh(mesh, mesh.subMeshes[0], false);
  const defines = mesh.subMeshes[0].materialDefines;

  // mat4 * vec4(v, 0) in GLSL on Babylon's matrix array (column j is m[4j .. 4j + 3]).
  const times = (m, v) => [0, 1, 2].map((i) => v[0] * m[i] + v[1] * m[4 + i] + v[2] * m[8 + i]);
  const world = mesh.getWorldMatrix().m;
  const reflection = environment.getReflectionTextureMatrix().m;
  const localNormals = mesh.getVerticesData('normal');
  const normals = [];
  const lookups = [];
  const irradiance = [];
  const sh = environment.sphericalPolynomial.preScaledHarmonics;
  const FIELDS = ['l00', 'l1_1', 'l10', 'l11', 'l2_2', 'l2_1', 'l20', 'l21', 'l22'];
  for (let k = 0; k < localNormals.length; k += 3) {
    // pbr.vertex.fx: vNormalW = normalize(normalWorld * normal), normalWorld = mat3(finalWorld).
    const n = Vector3.FromArray(times(world, [localNormals[k], localNormals[k + 1], localNormals[k + 2]])).normalize();
    normals.push([n.x, n.y, n.z]);
    // reflectionVector = vec3(reflectionMatrix * vec4(vNormalW, 0)); REFLECTIONMAP_OPPOSITEZ negates z;
    // the fragment's cube coordinates for a view along -n are the same vector (reflect(-n, n) = n).
    const s = times(reflection, [n.x, n.y, n.z]);
    if (defines.REFLECTIONMAP_OPPOSITEZ) s[2] *= -1;
    if (defines.INVERTCUBICMAP) throw new Error('INVERTCUBICMAP is not modelled here');
    lookups.push(s);
    // harmonicsFunctions.fx, SPHERICAL_HARMONICS: the pre-scaled harmonics times the terms; then
    // environmentIrradiance *= vReflectionColor * vReflectionInfos.x (level * scene.iblIntensity).
    const [x, y, z] = s;
    const terms = [1, y, z, x, y * x, y * z, 3 * z * z - 1, z * x, x * x - y * y];
    irradiance.push([0, 1, 2].map((c) => environment.level * scene.iblIntensity * FIELDS.reduce(
      (sum, f, i) => sum + [sh[f].x, sh[f].y, sh[f].z][c] * terms[i], 0)));
  }

  // pbrBlockReflection.fx's level of detail for a roughness, by its two formulas
  // (pbrIBLFunctions.fx): getLodFromAlphaG(size, roughness^2) by default, getLinearLodFromRoughness
  // where the texture's linearSpecularLOD is set; then * lodGenerationScale + lodGenerationOffset.
  const size = environment.getSize().width;
  const scaled = (lod) => lod * environment.lodGenerationScale + environment.lodGenerationOffset;
  const mips = new Set(uploads.filter((u) => u.texture === environment._texture).map((u) => u.level)).size;
  const roughness = Array.from({ length: mips }, (_, k) => (mips > 1 ? k / (mips - 1) : 0));
  const lods = {
    byAlpha: roughness.map((r) => scaled(Math.log2(size * r * r))),
    linear: roughness.map((r) => scaled(Math.log2(size) * r)),
    linearSpecularLOD: Boolean(environment.linearSpecularLOD),
  };

  return {
    lods,
    normals,
    lookups,
    irradiance,
    uploads: uploads.filter((u) => u.texture === environment._texture).map(({ texture, ...rest }) => rest),
    size,
    level: environment.level,
    lodGenerationScale: environment.lodGenerationScale,
    reflectionMatrix: Array.from(reflection),
    defines: {
      REFLECTIONMAP_OPPOSITEZ: Boolean(defines.REFLECTIONMAP_OPPOSITEZ),
      RGBDREFLECTION: Boolean(defines.RGBDREFLECTION),
      USESPHERICALFROMREFLECTIONMAP: Boolean(defines.USESPHERICALFROMREFLECTIONMAP),
      USESPHERICALINVERTEX: Boolean(defines.USESPHERICALINVERTEX),
      SPHERICAL_HARMONICS: Boolean(defines.SPHERICAL_HARMONICS),
      USE_EXACT_SRGB_CONVERSIONS: Boolean(engine.useExactSrgbConversions),
    },
  };
}

const cases = [];
for (const given of input.cases) cases.push(await lightOf(given));
process.stdout.write(JSON.stringify({ cases }));
