// The pieces under the estimator: the batched SH projection against evalSH, the point set's
// stratification, the cosine-weighted mapping and the per-vertex rotation.
import { describe, expect, test } from 'vitest';
import { evalSH } from '../src/core/sh/basis.ts';
import { SHAccumulator } from '../src/core/prt/shAccumulate.ts';
import { cosineHemisphereDirections, hammersleySet, hash32, radicalInverse2, vertexRotation } from '../src/core/prt/hemisphereSampling.ts';

describe('SHAccumulator', () => {
  test('equals Σ evalSH for bands 1…8 on random unit directions (seed 77)', () => {
    let state = 77;
    const random = (): number => (state = hash32(state + 1)) / 4294967296;
    const count = 301;
    const x = new Float64Array(count), y = new Float64Array(count), z = new Float64Array(count);
    for (let k = 0; k < count; k++) {
      const zz = 2 * random() - 1, phi = 2 * Math.PI * random(), s = Math.sqrt(1 - zz * zz);
      x[k] = s * Math.cos(phi); y[k] = s * Math.sin(phi); z[k] = zz;
    }
    // Include the poles and the equator, where the recurrences meet their special cases.
    x[0] = 0; y[0] = 0; z[0] = 1;
    x[1] = 0; y[1] = 0; z[1] = -1;
    x[2] = 1; y[2] = 0; z[2] = 0;
    const acc = new SHAccumulator();
    for (let bands = 1; bands <= 8; bands++) {
      const n = bands * bands;
      const expected = new Float64Array(n), basis = new Float64Array(n);
      for (let k = 0; k < count; k++) {
        evalSH(bands, x[k], y[k], z[k], basis);
        for (let i = 0; i < n; i++) expected[i] += basis[i];
      }
      const got = new Float64Array(n).fill(0.5); // it adds to what is there
      acc.accumulate(bands, x, y, z, count, got);
      for (let i = 0; i < n; i++) expect(Math.abs(got[i] - 0.5 - expected[i])).toBeLessThan(1e-11 * count);
    }
  });

  test('no directions add nothing; bad bands are refused', () => {
    const sum = new Float64Array(9);
    new SHAccumulator().accumulate(3, new Float64Array(0), new Float64Array(0), new Float64Array(0), 0, sum);
    expect(Array.from(sum)).toEqual(new Array(9).fill(0));
    expect(() => new SHAccumulator().accumulate(9, new Float64Array(1), new Float64Array(1), new Float64Array(1), 1, new Float64Array(81))).toThrow(/prt: bands/);
  });
});

describe('hemisphere sampling', () => {
  test('radical inverse: known values', () => {
    expect([0, 1, 2, 3, 4, 5, 6, 7].map(radicalInverse2)).toEqual([0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875]);
  });

  test('the 1024-point Hammersley set is a (0, 10, 2)-net: one point in every elementary interval', () => {
    const set = hammersleySet(1024);
    for (let a = 0; a <= 10; a++) {
      const cols = 1 << a, rows = 1 << (10 - a);
      const cells = new Uint16Array(1024);
      for (let k = 0; k < 1024; k++) {
        const v = (Math.atan2(set.sinPhi[k], set.cosPhi[k]) / (2 * Math.PI) + 1) % 1;
        // Nudge off exact cell borders that cos/sin/atan2 round-tripping may move by an ulp.
        const i = Math.floor(set.u[k] * cols), j = Math.floor((v + 1e-9) * rows) % rows;
        cells[i * rows + j]++;
      }
      expect(Array.from(cells).every((c) => c === 1), `${cols}×${rows}`).toBe(true);
    }
  });

  test('directions are unit, in the upper hemisphere, cosine-distributed (E[cos θ] = 2/3, E[cos² θ] = 1/2)', () => {
    const N = 4096;
    const set = hammersleySet(N);
    const dx = new Float64Array(N), dy = new Float64Array(N), dz = new Float64Array(N);
    const rho = new Float64Array(2);
    for (const [nx, ny, nz] of [[0, 0, 1], [0, 0, -1], [1, 0, 0], [0.48, -0.6, 0.64]]) {
      vertexRotation(123, 0, rho);
      cosineHemisphereDirections(set, nx, ny, nz, rho[0], rho[1], dx, dy, dz);
      let m1 = 0, m2 = 0, mx = 0;
      for (let k = 0; k < N; k++) {
        expect(Math.abs(Math.hypot(dx[k], dy[k], dz[k]) - 1)).toBeLessThan(1e-12);
        const c = dx[k] * nx + dy[k] * ny + dz[k] * nz;
        expect(c).toBeGreaterThan(0);
        m1 += c / N; m2 += (c * c) / N;
        mx += (dx[k] - c * nx) / N; // tangential mean is 0 by symmetry
      }
      expect(m1).toBeCloseTo(2 / 3, 3);
      expect(m2).toBeCloseTo(1 / 2, 3);
      expect(Math.abs(mx)).toBeLessThan(2e-3);
    }
  });

  test('per-vertex rotation: deterministic, in [0, 1), different per vertex and per seed', () => {
    const a = new Float64Array(2), b = new Float64Array(2);
    vertexRotation(5, 0, a); vertexRotation(5, 0, b);
    expect(Array.from(a)).toEqual(Array.from(b));
    const seen = new Set<string>();
    for (let v = 0; v < 1000; v++) {
      vertexRotation(v, 9, a);
      expect(a[0]).toBeGreaterThanOrEqual(0); expect(a[0]).toBeLessThan(1);
      expect(a[1]).toBeGreaterThanOrEqual(0); expect(a[1]).toBeLessThan(1);
      seen.add(`${a[0]},${a[1]}`);
    }
    expect(seen.size).toBe(1000);
    vertexRotation(5, 1, b);
    vertexRotation(5, 0, a);
    expect(a[0]).not.toBe(b[0]);
    vertexRotation(5, 2 ** 32, b); // seeds above 32 bits count too
    expect(a[0]).not.toBe(b[0]);
  });
});
