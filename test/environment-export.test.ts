// The environment's exports (src/core/export): every part in every layout, read back by an
// independent reader (OpenImageIO), and the lat-long map sampled the way Blender's Environment
// Texture samples it (Cycles' direction_to_equirectangular, after the glTF importer's axes).

import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { deflateSync } from 'node:zlib';
import { describe, expect, test } from 'vitest';
import { environmentImages, shToCube, type EnvironmentParts } from '../src/core/export/environmentImages.ts';
import { encodeImage, halfOverflowCount, HALF_MAX, imageFileName, IMAGE_FORMATS } from '../src/core/export/imageFiles.ts';
import { createCubeMap, cubeTexelDirections } from '../src/core/specular/CubeMap.ts';
import { cubeFaceImages, cubeToVerticalCross, verticalCrossDirection } from '../src/core/specular/cubeLayouts.ts';
import { evalSH } from '../src/core/sh/basis.ts';
import { latLongDirection } from '../src/core/sh/latlong.ts';
import { mulberry32 } from '../src/core/seededRandom.ts';
import type { Quaternion } from '../src/core/math/geometry.ts';
import { readImageWithOiio } from './environmentRenderer.ts';

const deflate = (d: Uint8Array) => deflateSync(d);

/** A dim sky-ish SH part and one bright light (a 3 × 3 texel patch) at `light`, in the design frame. */
function design(light: [number, number, number], rotation: Quaternion = [0, 0, 0, 1]): EnvironmentParts {
  const coefficients = new Float64Array(27);
  coefficients.set([0.8, 0.9, 1.0], 0); // L00
  coefficients.set([0.2, 0.25, 0.3], 3 * 2); // L10 (z)
  coefficients.set([0.1, 0.05, 0.0], 3 * 3); // L11 (x)
  const size = 16;
  const cube = createCubeMap(size);
  const l = Math.hypot(...light);
  const dirs = cubeTexelDirections(size);
  for (let t = 0; t < 6 * size * size; t++) {
    const c = (dirs[3 * t] * light[0] + dirs[3 * t + 1] * light[1] + dirs[3 * t + 2] * light[2]) / l;
    if (c > Math.cos(0.12)) cube.data.set([400, 300, 200], 3 * t);
  }
  return { sh: { bands: 3, coefficients }, specular: { cube, rotation } };
}

function shAt(parts: EnvironmentParts, d: ArrayLike<number>): number[] {
  const basis = new Float64Array(9);
  evalSH(3, d[0], d[1], d[2], basis);
  return [0, 1, 2].map((c) => basis.reduce((s, y, i) => s + y * parts.sh.coefficients[3 * i + c], 0));
}

describe('environment exports', () => {
  const parts = design([0.3, 0.5, -0.8]);

  test('one part alone (the panorama, the cross and the traced environment) is that part of the full set, pixel for pixel', () => {
    for (const layout of ['latlong', 'cross', 'faces'] as const) {
      const all = environmentImages(parts, layout, { width: 64, faceSize: 16 });
      for (const part of ['environment', 'diffuse', 'specular'] as const) {
        const alone = environmentImages(parts, layout, { width: 64, faceSize: 16 }, part);
        const expected = all.filter((i) => i.part === part);
        expect(alone.map((i) => i.name)).toEqual(expected.map((i) => i.name));
        alone.forEach((image, k) => expect(image.image.data).toEqual(expected[k].image.data));
      }
    }
  });

  test('every layout: environment = diffuse + specular; the SH part at each pixel\'s direction; the cube part as the cube layouts lay it out', () => {
    for (const layout of ['latlong', 'cross', 'faces'] as const) {
      const images = environmentImages(parts, layout, { width: 64, faceSize: 16 });
      const names = images.map((i) => i.name);
      if (layout === 'latlong') expect(names).toEqual(['environment', 'diffuse', 'specular']);
      if (layout === 'cross') expect(names).toEqual(['environment-cross', 'diffuse-cross', 'specular-cross']);
      if (layout === 'faces') expect(names).toEqual(['environment', 'diffuse', 'specular'].flatMap((p) => ['px', 'nx', 'py', 'ny', 'pz', 'nz'].map((f) => `${p}-${f}`)));
      const per = images.length / 3;
      for (let k = 0; k < per; k++) {
        const [env, dif, spec] = [images[k], images[per + k], images[2 * per + k]];
        for (let p = 0; p < env.image.data.length; p++) expect(env.image.data[p]).toBeCloseTo(dif.image.data[p] + spec.image.data[p], 3);
      }
    }
    const [, diffuse] = environmentImages(parts, 'latlong', { width: 64, faceSize: 16 });
    const d = new Float64Array(3);
    for (const [i, j] of [[0, 0], [17, 9], [40, 20], [63, 31]]) {
      latLongDirection(i, j, 64, 32, d);
      const want = shAt(parts, d);
      for (let c = 0; c < 3; c++) expect(diffuse.image.data[3 * (j * 64 + i) + c]).toBeCloseTo(want[c], 5);
    }
    const cross = environmentImages(parts, 'cross', { width: 64, faceSize: 16 });
    expect(cross[2].image.data).toEqual(cubeToVerticalCross(parts.specular!.cube).data);
    for (const [px, py] of [[20, 5], [3, 20], [40, 28], [20, 60]]) {
      expect(verticalCrossDirection(16, px, py, d)).toBe(true);
      const want = shAt(parts, d);
      for (let c = 0; c < 3; c++) expect(cross[1].image.data[3 * (py * 48 + px) + c]).toBeCloseTo(want[c], 5);
    }
    const faces = environmentImages(parts, 'faces', { width: 64, faceSize: 16 });
    const three = cubeFaceImages(parts.specular!.cube, 'three');
    for (let f = 0; f < 6; f++) expect(faces[12 + f].image.data).toEqual(three[f].image.data);
    // No cube lights: black specular images of the requested face size.
    const bare = environmentImages({ sh: parts.sh, specular: null }, 'cross', { width: 64, faceSize: 8 });
    expect([bare[2].image.width, bare[2].image.height]).toEqual([24, 32]);
    expect(bare[2].image.data.every((x) => x === 0)).toBe(true);
    expect(bare[1].image.data).toEqual(cubeToVerticalCross(shToCube(parts.sh.coefficients, 3, 8)).data);
  });

  test('the session rotation turns the cube lights in every layout the same way', () => {
    const turn: Quaternion = [0, Math.sin(Math.PI / 4), 0, Math.cos(Math.PI / 4)]; // 90° about +Y
    const turned = design([0.3, 0.5, -0.8], turn);
    const peakOf = (image: { width: number; data: Float32Array }) => {
      let best = 0, at = 0;
      for (let p = 0; p < image.data.length; p += 3) if (image.data[p] > best) { best = image.data[p]; at = p / 3; }
      return at;
    };
    // Where each layout puts the light, as a direction.
    const latlong = environmentImages(turned, 'latlong', { width: 256, faceSize: 16 })[2].image;
    const d = new Float64Array(3);
    const at = peakOf(latlong);
    latLongDirection(at % 256, Math.floor(at / 256), 256, 128, d);
    const cross = environmentImages(turned, 'cross', { width: 256, faceSize: 16 })[2].image;
    const atCross = peakOf(cross);
    const e = new Float64Array(3);
    expect(verticalCrossDirection(16, atCross % 48, Math.floor(atCross / 48), e)).toBe(true);
    // R(90° about +Y) takes (0.3, 0.5, −0.8) to (−0.8, 0.5, −0.3).
    const want = [-0.8, 0.5, -0.3].map((x) => x / Math.hypot(0.3, 0.5, 0.8));
    const angle = (a: ArrayLike<number>) => Math.acos(Math.min(1, a[0] * want[0] + a[1] * want[1] + a[2] * want[2])) * 180 / Math.PI;
    expect(angle(d)).toBeLessThan(8);
    expect(angle(e)).toBeLessThan(8);
  });

  test('hdr, float and half EXR files read back by OpenImageIO as the images; half clamps at 65504 and says how many', () => {
    const dir = mkdtempSync(join(tmpdir(), 'ib-export-'));
    const images = environmentImages(parts, 'cross', { width: 64, faceSize: 16 });
    const bright = { ...images[0].image, data: images[0].image.data.map((x, k) => (k === 3 * (5 * 48 + 20) ? 1e5 : x)) };
    expect(halfOverflowCount(bright)).toBe(1);
    expect(halfOverflowCount(images[0].image)).toBe(0);
    for (const format of IMAGE_FORMATS) {
      const name = imageFileName('environment-cross', format);
      expect(name).toBe({ hdr: 'environment-cross.hdr', exr: 'environment-cross.exr', 'exr-half': 'environment-cross-half.exr' }[format]);
      const file = join(dir, name);
      writeFileSync(file, encodeImage(bright, format, deflate));
      const read = readImageWithOiio(file);
      expect([read.width, read.height]).toEqual([48, 64]);
      for (let p = 0; p < bright.data.length; p += 3) {
        const max = Math.max(bright.data[p], bright.data[p + 1], bright.data[p + 2]);
        for (let c = 0; c < 3; c++) {
          const want = bright.data[p + c], got = read.data[p + c];
          if (format === 'hdr') expect(Math.abs(got - want)).toBeLessThanOrEqual(max / 255.5 + 1e-7); // RGBE: 8 bits on the brightest channel
          else if (format === 'exr') expect(Math.fround(got)).toBe(want); // (oiiotool prints 9 digits: a float32 exactly)
          else expect(Math.abs(got - Math.min(want, HALF_MAX))).toBeLessThanOrEqual(Math.min(want, HALF_MAX) / 2048 + 6e-8); // half: 11 significant bits
        }
      }
    }
  });

  test('seed 9: Blender\'s Environment Texture (Cycles\' equirectangular mapping, glTF importer axes) reads the lat-long map the right way round', () => {
    // Cycles (kernel/camera/projection.h): u = (atan2(y, x) − π)/(−2π), v = (acos(z) − π)/(−π), with
    // v = 1 at the image's top row, in Blender's Z-up world; the glTF importer puts a three.js/glTF
    // direction (x, y, z) at Blender (x, −z, y). Written here from those two facts alone.
    const blenderPixel = (d: ArrayLike<number>, width: number, height: number) => {
      const [bx, by, bz] = [d[0], -d[2], d[1]];
      const u = (Math.atan2(by, bx) - Math.PI) / (-2 * Math.PI);
      const v = (Math.acos(bz / Math.hypot(bx, by, bz)) - Math.PI) / -Math.PI;
      const i = Math.min(width - 1, Math.floor(u * width));
      const row = Math.min(height - 1, Math.floor((1 - v) * height)); // row 0 is the file's top
      return row * width + i;
    };
    const dir = mkdtempSync(join(tmpdir(), 'ib-blender-'));
    const [environment] = environmentImages(parts, 'latlong', { width: 512, faceSize: 16 });
    const file = join(dir, 'environment.hdr');
    writeFileSync(file, encodeImage(environment.image, 'hdr', deflate));
    const read = readImageWithOiio(file);
    // The bright light lies where Blender looks for it, and nowhere near the opposite direction.
    const light = [0.3, 0.5, -0.8].map((x) => x / Math.hypot(0.3, 0.5, 0.8));
    expect(read.data[3 * blenderPixel(light, 512, 256)]).toBeGreaterThan(300);
    expect(read.data[3 * blenderPixel(light.map((x) => -x), 512, 256)]).toBeLessThan(5);
    // Every direction: the pixel Blender reads is the pixel docs/conventions.md puts it in.
    const random = mulberry32(9);
    const d = new Float64Array(3);
    let same = 0;
    for (let k = 0; k < 2000; k++) {
      const z = 2 * random() - 1, phi = 2 * Math.PI * random(), s = Math.sqrt(1 - z * z);
      const w = [s * Math.cos(phi), z, s * Math.sin(phi)];
      const p = blenderPixel(w, 512, 256);
      latLongDirection(p % 512, Math.floor(p / 512), 512, 256, d);
      // The pixel's centre is within half a pixel's diagonal of w.
      if (Math.acos(Math.min(1, d[0] * w[0] + d[1] * w[1] + d[2] * w[2])) < (Math.SQRT2 * Math.PI) / 256) same++;
    }
    expect(same).toBe(2000);
  });
});
