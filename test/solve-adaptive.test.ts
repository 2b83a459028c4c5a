import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { symmetricEigenvalues, symmetricEigenvaluesJacobi } from '../src/core/solve/symmetricEigenvalues.ts';
import { adaptiveBands, numericalRank, RANK_TOLERANCE } from '../src/core/solve/adaptiveBands.ts';
import { NormalEquations } from '../src/core/solve/NormalEquations.ts';
import { solveLighting } from '../src/core/solve/LightingSolver.ts';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';
import { evalSH } from '../src/core/sh/basis.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';

/** Q diag(λ) Qᵀ with Q a product of random plane rotations (so the eigenvalues are exactly λ). */
function withEigenvalues(lambda: number[], seed: number): Float64Array {
  const k = lambda.length;
  const random = rng(seed);
  const Q = new Float64Array(k * k);
  for (let i = 0; i < k; i++) Q[i * k + i] = 1;
  for (let r = 0; r < 4 * k * k; r++) {
    const p = Math.floor(random() * k), q = Math.floor(random() * k);
    if (p === q) continue;
    const t = 2 * Math.PI * random(), c = Math.cos(t), s = Math.sin(t);
    for (let i = 0; i < k; i++) {
      const a = Q[i * k + p], b = Q[i * k + q];
      Q[i * k + p] = c * a - s * b;
      Q[i * k + q] = s * a + c * b;
    }
  }
  const S = new Float64Array(k * k);
  for (let i = 0; i < k; i++) for (let j = 0; j < k; j++) for (let l = 0; l < k; l++) S[i * k + j] += Q[i * k + l] * lambda[l] * Q[j * k + l];
  return S;
}

function unitNormal(normals: Float32Array, v: number): [number, number, number] {
  const x = normals[3 * v], y = normals[3 * v + 1], z = normals[3 * v + 2];
  const l = Math.hypot(x, y, z);
  return [x / l, y / l, z / l];
}

describe('symmetric eigenvalues', () => {
  test('recover known spectra (tridiagonal QL and Jacobi) at 1, 9, 36 and 64', () => {
    for (const k of [1, 9, 36, 64]) {
      const lambda = Array.from({ length: k }, (_, i) => (i % 3 === 0 ? 0 : Math.exp(-i / 4) * (i % 2 ? 1 : -1)));
      const S = withEigenvalues(lambda, k);
      const expected = [...lambda].sort((a, b) => a - b);
      for (const method of [symmetricEigenvalues, symmetricEigenvaluesJacobi]) {
        const got = method(S, k);
        for (let i = 0; i < k; i++) expect(Math.abs(got[i] - expected[i])).toBeLessThan(1e-13);
      }
    }
  });

  test('QL agrees with Jacobi on random symmetric matrices (fast-check, seed 11)', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 40 }), fc.integer(), (k, seed) => {
        const random = rng(seed);
        const S = new Float64Array(k * k);
        for (let i = 0; i < k; i++) for (let j = 0; j <= i; j++) S[i * k + j] = S[j * k + i] = random() - 0.5;
        const a = symmetricEigenvalues(S, k), b = symmetricEigenvaluesJacobi(S, k);
        for (let i = 0; i < k; i++) expect(Math.abs(a[i] - b[i])).toBeLessThan(1e-12 * k);
      }),
      { seed: 11, numRuns: 60 },
    );
  });

  test('a leading block with a row stride is read correctly', () => {
    const S = withEigenvalues([3, 1, 0.5, 7], 5);
    const padded = new Float64Array(6 * 6).fill(99);
    for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) padded[i * 6 + j] = S[i * 4 + j];
    expect(Array.from(symmetricEigenvalues(padded, 4, 6)).map((v) => +v.toFixed(12))).toEqual([0.5, 1, 3, 7]);
  });
});

describe('numerical rank and adaptive bands', () => {
  test('rank counts singular values above RANK_TOLERANCE · σ_max (eigenvalues above its square)', () => {
    const t2 = RANK_TOLERANCE ** 2;
    const lambda = [4, 1, 1e-3, 4 * t2 * 10, 4 * t2 * 0.1, 1e-20, 0, 0, 0];
    expect(numericalRank(withEigenvalues(lambda, 3), 9)).toBe(4);
    expect(numericalRank(new Float64Array(16), 4)).toBe(0);
  });

  test('adaptiveBands is the largest complete band count L with L² ≤ rank, within 1 … maxBands', () => {
    const cases: [number, number, number][] = [
      [0, 3, 1], [1, 8, 1], [3, 8, 1], [4, 8, 2], [8, 8, 2], [9, 8, 3], [15, 8, 3], [16, 8, 4],
      [31, 8, 5], [63, 8, 7], [64, 8, 8], [100, 3, 3], [64, 1, 1],
    ];
    for (const [rank, maxBands, bands] of cases) expect(adaptiveBands(rank, maxBands)).toBe(bands);
    expect(() => adaptiveBands(4, 9)).toThrow(/solve: maxBands/);
    expect(() => adaptiveBands(-1, 3)).toThrow(/solve: rank/);
  });

  // Transfer is computed at 8 bands (stride 64) as in the app; the solve takes what it needs.
  function normalEquationsFromNormals(normals: [number, number, number][], repeat = 1): NormalEquations {
    const ne = new NormalEquations(64);
    const row = new Float32Array(64);
    for (let r = 0; r < repeat; r++) {
      for (const [x, y, z] of normals) {
        unshadowedTransfer(8, x, y, z, row);
        ne.add(row, 0, 0.5, 0.4, 0.3);
      }
    }
    return ne;
  }

  test('one painted vertex → rank 1 → 1 band', () => {
    const result = solveLighting(normalEquationsFromNormals([[0, 1, 0]]), { maxBands: 8, nonNegative: true, adaptive: true });
    expect(result.rank).toBe(1);
    expect(result.bands).toBe(1);
    expect(result.coefficients.length).toBe(3);
  });

  test('vertices whose normals take only a few directions: the directions limit the rank and the bands', () => {
    const dirs: [number, number, number][] = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [-0.6, 0.8, 0], [0, -0.6, -0.8], [0.48, 0.6, -0.64]];
    // 3 distinct normals painted 40 times each → rank 3 → 1 band; 4 → 2 bands; 6 → rank 6 → 2 bands.
    for (const [count, bands] of [[3, 1], [4, 2], [6, 2]]) {
      const result = solveLighting(normalEquationsFromNormals(dirs.slice(0, count), 40), { maxBands: 8, nonNegative: true, adaptive: true });
      expect(result.rank).toBe(count);
      expect(result.bands).toBe(bands);
    }
  });

  test('rich data: full rank up to maxBands; unshadowed transfer sees only bands 0, 1, 2, 4, 6 → rank 31 → 5 bands', () => {
    const mesh = icosphere(3); // 642 vertices
    const normals = Array.from({ length: mesh.normals.length / 3 }, (_, v) => unitNormal(mesh.normals, v));
    const ne = normalEquationsFromNormals(normals);
    const three = solveLighting(ne, { maxBands: 3, nonNegative: true, adaptive: true });
    expect([three.rank, three.bands]).toEqual([9, 3]);
    // Âₗ = 0 for odd l > 1 (Funk–Hecke), so P has rank 1 + 3 + 5 + 9 + 13 = 31 over 8 bands.
    const eight = solveLighting(ne, { maxBands: 8, nonNegative: true, adaptive: true });
    expect([eight.rank, eight.bands]).toEqual([31, 5]);
    // Rows with every band present (a sharp lobe per vertex, like shadowed transfer) reach 8 bands.
    const random = rng(5);
    const lobes = new NormalEquations(64);
    const row = new Float64Array(64);
    for (let v = 0; v < 300; v++) {
      const z = 2 * random() - 1, phi = 2 * Math.PI * random(), s = Math.sqrt(1 - z * z);
      evalSH(8, s * Math.cos(phi), s * Math.sin(phi), z, row);
      lobes.add(row, 0, random(), random(), random());
    }
    const full = solveLighting(lobes, { maxBands: 8, nonNegative: true, adaptive: true });
    expect([full.rank, full.bands]).toEqual([64, 8]);
    // adaptive: false keeps maxBands regardless.
    expect(solveLighting(normalEquationsFromNormals([[0, 1, 0]]), { maxBands: 4, nonNegative: true, adaptive: false }).bands).toBe(4);
  });
});
