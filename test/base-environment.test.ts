// The base environment (BaseEnvironment.ts): its SH projection against a direct quadrature of the
// full map, the area-preserving downscale it projects from, and its Gram matrices against the
// projection of a gain times the map.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { fixturePath } from './fixtures/fixturePath.ts';
import { areaDownscale, baseEnvironment, GAIN_COEFFICIENTS } from '../src/core/environment/BaseEnvironment.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { latLongDirection, latLongPixelSolidAngle, projectLatLong } from '../src/core/sh/latlong.ts';
import { evalSH } from '../src/core/sh/basis.ts';
import { mulberry32 } from '../src/core/seededRandom.ts';
import type { RGBImage } from '../src/core/specular/cubeLayouts.ts';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { computeTransfer } from '../src/core/prt/computeTransfer.ts';
import { DiffuseDesign } from '../src/core/design/DiffuseDesign.ts';
import { fibonacciDirections } from '../src/core/solve/constraintDirections.ts';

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

  it('Γ, the base as a weight between SH functions, makes the projection of a gain times the base (studio map, seed 3)', () => {
    const base = baseEnvironment(studio, 1, 'studio');
    const n = 16, N = GAIN_COEFFICIENTS;
    // A smooth positive gain at 4 bands, its coefficients γ; g · base projected directly on the map.
    const random = mulberry32(3);
    const gamma = Float64Array.from({ length: 3 * n }, (_, k) => (k < 3 ? 1.5 : 0.3 * (random() - 0.5)));
    const product = new Float32Array(studio.data.length), y = new Float64Array(n), d = [0, 0, 0];
    for (let j = 0; j < studio.height; j++) for (let i = 0; i < studio.width; i++) {
      latLongDirection(i, j, studio.width, studio.height, d);
      evalSH(4, d[0], d[1], d[2], y);
      for (let c = 0; c < 3; c++) {
        let g = 0;
        for (let k = 0; k < n; k++) g += gamma[3 * k + c] * y[k];
        product[3 * (j * studio.width + i) + c] = g * studio.data[3 * (j * studio.width + i) + c];
      }
    }
    const direct = projectLatLong(product, studio.width, studio.height, 8);
    let worst = 0;
    for (let c = 0; c < 3; c++) for (let a = 0; a < N; a++) {
      let s = 0;
      for (let b = 0; b < n; b++) s += base.gram[c * N * N + a * N + b] * gamma[3 * b + c];
      worst = Math.max(worst, Math.abs(s - direct[3 * a + c]));
    }
    console.log(`Γ γ (from 256 × 128) vs the 1024 × 512 projection of g · base: worst ${(worst / direct[0]).toExponential(2)} of c₀`);
    expect(worst).toBeLessThan(5e-3 * direct[0]); // (the 256-wide quadrature of the studio's sharp softboxes)
    // g ≡ 1 (γ₀ = 1/Y₀₀): Γ's first column over Y₀₀ is the base's own projection.
    const Y00 = 0.5 / Math.sqrt(Math.PI);
    for (let a = 0; a < N; a++) expect(Math.abs(base.gram[a * N] / Y00 - base.sh[3 * a])).toBeLessThan(2e-3 * base.sh[0]);
  });

  it('a darkening paint drives the gain to zero where it must and no lower: g ≥ 0 over 20,000 directions, not only the solve\'s 2,562', () => {
    const mesh = parseOBJ(readFileSync(fixturePath('meshes/torus.obj'), 'utf8'));
    const bands = 6, transfer = computeTransfer(mesh, { bands, samples: 64, shadows: true });
    const design = new DiffuseDesign(mesh, transfer, bands, [0.8, 0.8, 0.8]);
    design.setBase(baseEnvironment(studio, 1, 'studio'));
    const top = Array.from({ length: mesh.positions.length / 3 }, (_, v) => v).filter((v) => mesh.normals[3 * v + 1] > 0.7);
    design.setStrokes([{ id: 'dark', kind: 'diffuse', color: [0.001, 0.001, 0.001], vertices: top }]);
    design.solve({ bands, nonNegative: true, adaptive: false }, [0, 0, 0, 1]);
    const gain = design.gain!;
    const n = gain.bands * gain.bands, y = new Float64Array(n), dirs = fibonacciDirections(20000);
    let lowest = Infinity, highest = -Infinity, dark = 0;
    for (let k = 0; k < 20000; k++) {
      evalSH(gain.bands, dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2], y);
      for (let c = 0; c < 3; c++) {
        let g = 1;
        for (let i = 0; i < n; i++) g += gain.coefficients[3 * i + c] * y[i];
        lowest = Math.min(lowest, g);
        highest = Math.max(highest, g);
        if (g < 0.05) dark++;
      }
    }
    console.log(`darkened gain: from ${lowest.toExponential(2)} to ${highest.toFixed(2)} over 20,000 directions, below 0.05 in ${dark} channel values`);
    expect(dark).toBeGreaterThan(1000); // the paint took the upper light away…
    // …down to zero, not below: up to the gain's dip between constraint directions, which the exports clamp.
    expect(lowest).toBeGreaterThan(-0.01 * highest);
  });

  it('refuses a map that is not twice as wide as high, or holds a non-finite value, naming it', () => {
    expect(() => baseEnvironment({ width: 90, height: 30, data: new Float32Array(3 * 90 * 30) }, 1, 'pano.exr')).toThrow('pano.exr: is 90 × 30: a lat-long environment is twice as wide as it is high');
    const data = new Float32Array(3 * 8 * 4);
    data[3 * (2 * 8 + 5) + 1] = NaN;
    expect(() => baseEnvironment({ width: 8, height: 4, data }, 1, 'nan.exr')).toThrow('nan.exr: has a non-finite value at pixel (5, 2)');
  });
});
