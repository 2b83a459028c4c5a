// The pieces the cell-grouped specular solve is built from: the mirror-cell grid and its
// neighbours across face edges, where a cell's light goes, the bilinear source-level light and its
// full-resolution picture, the kernel evaluated over many directions, and the Gram cache's
// row-by-row correction — each against an independent computation.

import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { CELL_FRACTION, cellFaceSize, cellLightDirection, cellNeighbours, coarseCellOf, fineCellsOf } from '../src/core/specular/mirrorCells.ts';
import { cubeTexelDirections, directionToTexel, faceSolidAngles, texelAngle } from '../src/core/specular/CubeMap.ts';
import { bilinearSourceFootprint, sourceLightPicture } from '../src/core/specular/lightFootprint.ts';
import { kernelAt, lobeHalfMaxAngle, lobeKernel } from '../src/core/specular/specularLobe.ts';
import { GramCache } from '../src/core/specular/GramCache.ts';
import { mulberry32 } from '../src/core/seededRandom.ts';

const angle = (a: ArrayLike<number>, b: ArrayLike<number>) => Math.acos(Math.max(-1, Math.min(1, a[0] * b[0] + a[1] * b[1] + a[2] * b[2])));
const randomUnit = (random: () => number) => {
  for (;;) {
    const x = 2 * random() - 1, y = 2 * random() - 1, z = 2 * random() - 1;
    const l = Math.hypot(x, y, z);
    if (l > 0.1 && l < 1) return [x / l, y / l, z / l];
  }
};

describe('mirror cells', () => {
  it('a face-centre cell spans at most CELL_FRACTION of the half-maximum angle, so points 0.7 h apart never share one', () => {
    for (const lobe of [{ model: 'phong', shininess: 10 }, { model: 'phong', shininess: 20 }, { model: 'phong', shininess: 200 }, { model: 'ggx', roughness: 0.3 }, { model: 'ggx', roughness: 0.8 }] as const) {
      const h = lobeHalfMaxAngle(lobe);
      const coarse = cellFaceSize(lobe, 2 * CELL_FRACTION), fine = 2 * coarse;
      expect(texelAngle(coarse)).toBeLessThanOrEqual(2 * CELL_FRACTION * h + 1e-12);
      // The design's fine grid: its largest cell's diagonal under 0.7 h.
      expect(Math.SQRT2 * texelAngle(fine)).toBeLessThan(0.7 * h);
    }
  });

  it('neighbours are the 8 cells around (7 at a cube corner), symmetric, across face edges (property, seed 9182)', () => {
    const M = 9;
    const dirs = cubeTexelDirections(M);
    const out = new Int32Array(8), back = new Int32Array(8);
    fc.assert(fc.property(fc.integer({ min: 0, max: 6 * M * M - 1 }), (cell) => {
      const count = cellNeighbours(M, cell, out);
      const face = Math.floor(cell / (M * M)), rest = cell % (M * M);
      const i = rest % M, j = Math.floor(rest / M);
      const corner = (i === 0 || i === M - 1) && (j === 0 || j === M - 1);
      expect(count).toBe(corner ? 7 : 8);
      expect(face).toBeGreaterThanOrEqual(0);
      const seen = new Set<number>();
      for (let k = 0; k < count; k++) {
        const nb = out[k];
        expect(seen.has(nb)).toBe(false);
        seen.add(nb);
        // Adjacent: within two cell angles of the centre, and it counts this cell back.
        expect(angle(dirs.subarray(3 * cell, 3 * cell + 3), dirs.subarray(3 * nb, 3 * nb + 3))).toBeLessThan(2.2 * texelAngle(M));
        const n2 = cellNeighbours(M, nb, back);
        expect(Array.from(back.subarray(0, n2))).toContain(cell);
      }
    }), { seed: 9182, numRuns: 300 });
  });

  it('coarse cells hold exactly their four fine cells', () => {
    const coarse = 5, fine = 10;
    const children = new Int32Array(4);
    const dirs = cubeTexelDirections(fine);
    for (let c = 0; c < 6 * coarse * coarse; c++) {
      fineCellsOf(coarse, c, children);
      for (const f of children) {
        expect(coarseCellOf(fine, f)).toBe(c);
        // And the fine cell's centre lies in that coarse cell.
        expect(directionToTexel(coarse, dirs[3 * f], dirs[3 * f + 1], dirs[3 * f + 2])).toBe(c);
      }
    }
  });

  it('a cell\'s light: the centroid inside the paint, the member furthest towards empty neighbours at its edge', () => {
    const M = 9;
    const dirs = cubeTexelDirections(M);
    const cell = directionToTexel(M, 0.05, 0.02, 1); // near the +Z face centre
    // Three members spread across the cell; weights 1.
    const c = dirs.subarray(3 * cell, 3 * cell + 3);
    const d = texelAngle(M) / 3;
    const members = [[c[0] - d, c[1], c[2]], [c[0], c[1], c[2]], [c[0] + d, c[1], c[2]]].map((p) => { const l = Math.hypot(...p); return p.map((x) => x / l); });
    const rho = Float64Array.from(members.flat()), weights = Float64Array.from([1, 1, 1]);
    const out = new Float64Array(3), scratch = new Int32Array(8);
    const nb = new Int32Array(8);
    const count = cellNeighbours(M, cell, nb);
    const neighbours = Array.from(nb.subarray(0, count));
    // Paint all round: the normalised mean.
    cellLightDirection(M, cell, [0, 1, 2], rho, weights, () => true, scratch, out);
    const mean = [0, 1, 2].map((k) => members.reduce((s, p) => s + p[k], 0));
    const ml = Math.hypot(...mean);
    expect(angle(out, mean.map((x) => x / ml))).toBeLessThan(1e-12);
    // Empty towards +x: the member with the largest x.
    const towardX = neighbours.filter((t) => dirs[3 * t] > c[0] + 1e-9);
    cellLightDirection(M, cell, [0, 1, 2], rho, weights, (t) => !towardX.includes(t), scratch, out);
    expect(Array.from(out, (x) => x + 0)).toEqual(members[2].map((x) => x + 0));
    // Empty towards −x: the member with the smallest x.
    const towardMinusX = neighbours.filter((t) => dirs[3 * t] < c[0] - 1e-9);
    cellLightDirection(M, cell, [0, 1, 2], rho, weights, (t) => !towardMinusX.includes(t), scratch, out);
    expect(Array.from(out, (x) => x + 0)).toEqual(members[0].map((x) => x + 0));
    // One member: exactly its direction, whatever the neighbours.
    cellLightDirection(M, cell, [2], rho, weights, () => false, scratch, out);
    expect(Array.from(out, (x) => x + 0)).toEqual(members[2].map((x) => x + 0));
  });
});

describe('the bilinear source-level light', () => {
  it('shares sum to 1 on at most four texels around ℓ, whose share-weighted centre points along ℓ (property, seed 3311)', () => {
    const L = 16;
    const dirs = cubeTexelDirections(L);
    fc.assert(fc.property(fc.integer({ min: 0, max: 2 ** 31 - 1 }), (seed) => {
      const l = randomUnit(mulberry32(seed));
      const { texels, fractions } = bilinearSourceFootprint(L, l[0], l[1], l[2]);
      expect(texels.length).toBeGreaterThanOrEqual(1);
      expect(texels.length).toBeLessThanOrEqual(4);
      expect(fractions.reduce((s, x) => s + x, 0)).toBeCloseTo(1, 12);
      const centre = [0, 0, 0];
      for (let q = 0; q < texels.length; q++) {
        expect(fractions[q]).toBeGreaterThan(0);
        expect(angle(dirs.subarray(3 * texels[q], 3 * texels[q] + 3), l)).toBeLessThan(1.5 * texelAngle(L));
        for (let k = 0; k < 3; k++) centre[k] += fractions[q] * dirs[3 * texels[q] + k];
      }
      // Bilinear weights on the face plane: the weighted centre is ℓ to well within a texel.
      expect(angle(centre.map((x) => x / Math.hypot(...centre)), l)).toBeLessThan(0.25 * texelAngle(L));
    }), { seed: 3311, numRuns: 300 });
  });

  it('its full-resolution picture keeps each source texel\'s share in that texel\'s children (power preserved)', () => {
    const N = 64, L = 16, factor = N / L;
    const omega = faceSolidAngles(N);
    const random = mulberry32(77);
    for (let trial = 0; trial < 50; trial++) {
      const l = randomUnit(random);
      const source = bilinearSourceFootprint(L, l[0], l[1], l[2]);
      const picture = sourceLightPicture(source, N, L, l[0], l[1], l[2], 0.05);
      const shares = new Map<number, number>();
      for (let q = 0; q < picture.texels.length; q++) {
        const t = picture.texels[q];
        const f = Math.floor(t / (N * N)), rest = t % (N * N), j = Math.floor(rest / N), i = rest % N;
        const parent = (f * L + Math.floor(j / factor)) * L + Math.floor(i / factor);
        shares.set(parent, (shares.get(parent) ?? 0) + omega[rest] * picture.radiance[q]);
      }
      expect(shares.size).toBe(source.texels.length);
      for (let q = 0; q < source.texels.length; q++) expect(shares.get(source.texels[q])).toBeCloseTo(source.fractions[q], 12);
    }
  });
});

describe('kernelAt', () => {
  it('equals the kernel closure exactly, for the closed forms and for Math.pow', () => {
    const random = mulberry32(5);
    const dirs = Float64Array.from({ length: 3 * 500 }, () => 0);
    for (let u = 0; u < 500; u++) dirs.set(randomUnit(random), 3 * u);
    const list = Int32Array.from({ length: 200 }, (_, k) => (k * 7) % 500);
    for (const lobe of [{ model: 'phong', shininess: 20 }, { model: 'phong', shininess: 7.5 }, { model: 'ggx', roughness: 0.45 }] as const) {
      const kernel = lobeKernel(lobe);
      const r = randomUnit(random);
      const byList = new Float64Array(200), byRange = new Float64Array(100);
      kernelAt(kernel, r[0], r[1], r[2], dirs, list, 0, 200, byList);
      kernelAt(kernel, r[0], r[1], r[2], dirs, null, 300, 100, byRange);
      for (let k = 0; k < 200; k++) {
        const t = 3 * list[k];
        expect(byList[k]).toBe(kernel(r[0] * dirs[t] + r[1] * dirs[t + 1] + r[2] * dirs[t + 2]));
      }
      for (let k = 0; k < 100; k++) {
        const t = 3 * (300 + k);
        expect(byRange[k]).toBe(kernel(r[0] * dirs[t] + r[1] * dirs[t + 1] + r[2] * dirs[t + 2]));
      }
      expect(byList.some((x) => x > 0) && byList.some((x) => x === 0)).toBe(true);
    }
    // Repeated squaring for whole exponents agrees with Math.pow to a few ulps.
    const phong = lobeKernel({ model: 'phong', shininess: 20 });
    for (let k = 1; k <= 1000; k++) {
      const c = k / 1000;
      expect(Math.abs(phong(c) / ((21 / (2 * Math.PI)) * Math.pow(c, 20)) - 1)).toBeLessThan(1e-14);
    }
  });
});

describe('GramCache', () => {
  it('row corrections, several rows at once, keep every cached entry equal to the dot products recomputed from the changed matrix (property, seed 6080)', () => {
    fc.assert(fc.property(fc.integer({ min: 0, max: 2 ** 31 - 1 }), (seed) => {
      const random = mulberry32(seed);
      const rows = 12, columns = 9;
      const A = Float64Array.from({ length: rows * columns }, () => random() - 0.3); // A[c·rows + r]
      const dot = (i: number, j: number) => { let s = 0; for (let r = 0; r < rows; r++) s += A[i * rows + r] * A[j * rows + r]; return s; };
      const cache = new GramCache();
      const keys = [0, 2, 3, 5, 8]; // columns with cached entries (keys are column ids here)
      for (const i of keys) for (const j of keys) if (j <= i) cache.set(i, j, dot(i, j));
      for (let step = 0; step < 6; step++) {
        // One to four distinct rows change at once.
        const changed = [...new Set(Array.from({ length: 1 + Math.floor(random() * 4) }, () => Math.floor(random() * rows)))];
        const { keys: members, indices } = cache.members();
        const before = changed.map((r) => Float64Array.from(members, (c) => A[c * rows + r]));
        for (const r of changed) for (let c = 0; c < columns; c++) A[c * rows + r] = random() < 0.3 ? 0 : random() - 0.5;
        const after = changed.map((r) => Float64Array.from(members, (c) => A[c * rows + r]));
        cache.rowsUpdate(indices, before, after);
      }
      // A changed column loses its entries; others stay right.
      cache.invalidate(3);
      for (const i of keys) {
        for (const j of keys) {
          const got = cache.get(i, j);
          if (i === 3 || j === 3) expect(got).toBeUndefined();
          else expect(Math.abs(got! - dot(i, j))).toBeLessThan(1e-12);
        }
      }
      cache.release(5);
      expect(cache.get(5, 0)).toBeUndefined();
      expect(cache.get(0, 8)).toBeCloseTo(dot(0, 8), 12);
      expect(cache.size).toBe(4);
    }), { seed: 6080, numRuns: 100 });
  });
});
