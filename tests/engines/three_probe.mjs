// three.js's own code on shgen's numbers: LightProbeGenerator.fromCubeTexture on the six faces
// (8-bit RGBA, handed over as three's canvas would), ObjectLoader on shgen's LightProbe JSON,
// and SphericalHarmonics3.getIrradianceAt at the given normals.
// stdin: {"faces": [{"size": N, "rgba": base64} x 6], "probe": {...}, "plain": [27], "normals": [[x, y, z], ...]}
import { ObjectLoader, SRGBColorSpace, SphericalHarmonics3, Vector3 } from 'three';
import { LightProbeGenerator } from 'three/examples/jsm/lights/LightProbeGenerator.js';

const input = JSON.parse(await new Promise((resolve) => {
  let text = '';
  process.stdin.on('data', (chunk) => { text += chunk; });
  process.stdin.on('end', () => resolve(text));
}));

// The canvas three draws an image into and reads back: here it hands back the image's own bytes.
globalThis.document = {
  createElement: () => {
    let drawn = null;
    return {
      getContext: () => ({
        drawImage: (image) => { drawn = image; },
        getImageData: () => ({ data: drawn.data, width: drawn.width, height: drawn.height }),
      }),
    };
  },
};
const images = input.faces.map((face) => ({
  width: face.size,
  height: face.size,
  data: Uint8ClampedArray.from(Buffer.from(face.rgba, 'base64')),
}));
const generated = LightProbeGenerator.fromCubeTexture({ image: images, colorSpace: SRGBColorSpace });
const loaded = new ObjectLoader().parse(input.probe);
const plain = new SphericalHarmonics3().fromArray(input.plain);

function irradiance(sh) {
  return input.normals.map((n) => {
    const target = new Vector3();
    sh.getIrradianceAt(new Vector3(n[0], n[1], n[2]), target);
    return [target.x, target.y, target.z];
  });
}

process.stdout.write(JSON.stringify({
  type: loaded.type,
  generated: generated.sh.toArray(),
  irradiance: { generated: irradiance(generated.sh), exported: irradiance(loaded.sh), plain: irradiance(plain) },
}));
