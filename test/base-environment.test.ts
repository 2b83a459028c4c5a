// The base environment (BaseEnvironment.ts): its SH projection against a direct quadrature of the
// full map, the area-preserving downscale it projects from, and the darkening bounds' guarantee:
// no constraint direction may be darkened by more than the least map pixel in its cell.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { fixturePath } from './fixtures/fixturePath.ts';
import { areaDownscale, baseEnvironment } from '../src/core/environment/BaseEnvironment.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { latLongDirection, latLongPixelSolidAngle, projectLatLong } from '../src/core/sh/latlong.ts';
import { constraintDirections, NON_NEGATIVITY_DIRECTION_COUNT } from '../src/core/solve/constraintDirections.ts';
import { mulberry32 } from '../src/core/seededRandom.ts';
import type { RGBImage } from '../src/core/specular/cubeLayouts.ts';

const studio = decodeRGBE(new Uint8Array(readFileSync(fixturePath('hdri/studio_small_03_1k.hdr'))), 'studio_small_03_1k.hdr');

function integral(image: RGBImage): number[] {
  const total = [0, 0, 0];
  for (let j = 0; j < image.height; j++) {
    const omega = latLongPixelSolidAngle(j, image.width, image.height);
    for (let i = 0; i < image.width; i++) for (let c = 0; c < 3; c++) total[c] += omega * image.data[3 * (j * image.width + i) + c];
  }
  return total;
}

describe('base environment', () => {
  it('the area-weighted downscale keeps the map\'s integral, and its SH projection is the full map\'s to 1e-3 of the mean', () => {
    const small = areaDownscale(studio, 2);
    expect([small.width, small.height]).toEqual([512, 256]);
    const [full, shrunk] = [integral(studio), integral(small)];
    for (let c = 0; c < 3; c++) expect(Math.abs(shrunk[c] - full[c]) / full[c]).toBeLessThan(1e-6);
    const exact = projectLatLong(studio.data, studio.width, studio.height, 8);
    const coarse = projectLatLong(small.data, small.width, small.height, 8);
    let worst = 0;
    for (let k = 0; k < exact.length; k++) worst = Math.max(worst, Math.abs(coarse[k] - exact[k]));
    console.log(`8-band projection of the studio map from 512 × 256 vs 1024 × 512: worst coefficient off by ${(worst / exact[0]).toExponential(2)} of c₀`);
    expect(worst).toBeLessThan(1e-3 * exact[0]);
    // The base itself projects the map as read (1k: no downscale) and scales it by strength.
    const base = baseEnvironment(studio, 1, 'studio');
    expect(base.image.data).toBe(studio.data);
    expect(Array.from(base.sh)).toEqual(Array.from(exact));
    const half = baseEnvironment(studio, 0.5, 'studio');
    for (let k = 0; k < 30; k++) expect(half.sh[k]).toBeCloseTo(0.5 * exact[k], 10);
  });

  it('never lets a direction darken by more than any map pixel within its cell holds (random maps, seed 5)', () => {
    const random = mulberry32(5);
    const width = 96, height = 48;
    const data = Float32Array.from({ length: 3 * width * height }, () => (random() < 0.1 ? 0.01 * random() : 1 + 5 * random()));
    const base = baseEnvironment({ width, height, data }, 1, 'random');
    const dirs = constraintDirections(), m = NON_NEGATIVITY_DIRECTION_COUNT;
    const radius = Math.sqrt((4 * Math.PI) / m), cosRadius = Math.cos(radius);
    const d = [0, 0, 0];
    let checks = 0, tight = 0;
    for (let j = 0; j < height; j++) {
      for (let i = 0; i < width; i++) {
        latLongDirection(i, j, width, height, d);
        for (let k = 0; k < m; k++) {
          if (d[0] * dirs[3 * k] + d[1] * dirs[3 * k + 1] + d[2] * dirs[3 * k + 2] < cosRadius) continue;
          for (let c = 0; c < 3; c++) {
            const value = data[3 * (j * width + i) + c];
            expect(base.darkening[c * m + k]).toBeLessThanOrEqual(value);
            if (base.darkening[c * m + k] === value) tight++;
          }
          checks++;
        }
      }
    }
    expect(checks).toBeGreaterThan(width * height); // every pixel is in some direction's cell
    expect(tight).toBeGreaterThan(100); // and the bound is the pixel's own value where it is the cell's least
    expect(Math.min(...base.darkening)).toBeGreaterThanOrEqual(0);
  });

  it('refuses a map that is not twice as wide as high, or holds a non-finite value, naming it', () => {
    expect(() => baseEnvironment({ width: 90, height: 30, data: new Float32Array(3 * 90 * 30) }, 1, 'pano.exr')).toThrow('pano.exr: is 90 × 30: a lat-long environment is twice as wide as it is high');
    const data = new Float32Array(3 * 8 * 4);
    data[3 * (2 * 8 + 5) + 1] = NaN;
    expect(() => baseEnvironment({ width: 8, height: 4, data }, 1, 'nan.exr')).toThrow('nan.exr: has a non-finite value at pixel (5, 2)');
  });
});
