// The spread prior's Laplacian (lightSpread.ts) against the dense matrix written out from its
// pairs, and the faces around each vertex (vertexFaces.ts) against a scan of the face list.
import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { LightSpread } from '../src/core/specular/lightSpread.ts';
import { vertexFaces } from '../src/core/mesh/vertexFaces.ts';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { mulberry32 } from '../src/core/seededRandom.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

describe('LightSpread', () => {
  it('seed 7: entry, product and energy are those of the dense Laplacian Σ λ_pq (e_p − e_q)(e_p − e_q)ᵀ', () => {
    const random = mulberry32(7);
    const n = 40;
    const pairs = new Map<number, number>();
    const dense = new Float64Array(n * n);
    while (pairs.size < 90) {
      const p = Math.floor(random() * n), q = Math.floor(random() * n);
      if (p === q || pairs.has(Math.min(p, q) * n + Math.max(p, q))) continue;
      const lambda = 0.1 + random();
      pairs.set(Math.min(p, q) * n + Math.max(p, q), lambda);
      dense[p * n + p] += lambda; dense[q * n + q] += lambda;
      dense[p * n + q] -= lambda; dense[q * n + p] -= lambda;
    }
    const spread = LightSpread.fromPairs(n, pairs);
    expect(spread.empty).toBe(false);
    const x = Float64Array.from({ length: 3 * n }, () => random() * 2);
    for (let channel = 0; channel < 3; channel++) {
      let energy = 0;
      for (let p = 0; p < n; p++) {
        let row = 0;
        for (let q = 0; q < n; q++) {
          expect(spread.entry(p, q)).toBeCloseTo(dense[p * n + q], 12);
          row += dense[p * n + q] * x[3 * q + channel];
        }
        expect(spread.product(p, x, 3, channel)).toBeCloseTo(row, 10);
        energy += x[3 * p + channel] * row;
      }
      expect(spread.energy(x, 3, channel)).toBeCloseTo(energy, 9);
    }
    // A constant intensity costs nothing: the prior takes jumps, not light.
    expect(spread.energy(new Float64Array(n).fill(3))).toBeCloseTo(0, 12);
    expect(LightSpread.none.empty).toBe(true);
  });
});

describe('vertexFaces', () => {
  it('lists each face under each of its corners, once, in face order', () => {
    const mesh = parseOBJ(readFileSync(fixturePath('meshes/torus.obj'), 'utf8'), 'torus.obj');
    const { start, face } = vertexFaces(mesh);
    const V = mesh.positions.length / 3, F = mesh.indices.length / 3;
    const expected: number[][] = Array.from({ length: V }, () => []);
    for (let f = 0; f < F; f++) for (const v of new Set([mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]])) expected[v].push(f);
    for (let v = 0; v < V; v++) expect(Array.from(face.subarray(start[v], start[v + 1]))).toEqual(expected[v]);
    expect(start[V]).toBe(3 * F);
    expect(vertexFaces(mesh)).toBe(vertexFaces(mesh));
  });
});
