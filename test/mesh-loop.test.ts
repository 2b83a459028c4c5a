// Loop subdivision (src/core/mesh/loopSubdivide.ts) on meshes with known answers, and the
// bundled bunny built from it.

import { describe, expect, it } from 'vitest';
import { loopSubdivide } from '../src/core/mesh/loopSubdivide.ts';
import { builtinMesh, BUILTIN_MESHES } from '../src/core/mesh/builtinMeshes.ts';
import { MeshError } from '../src/core/mesh/MeshError.ts';
import { icosphere, planeGrid } from '../src/core/mesh/primitives.ts';
import { computeVertexNormals, type TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';

function meshOf(positions: number[], indices: number[]): TriangleMesh {
  const p = new Float32Array(positions), i = new Uint32Array(indices);
  return { positions: p, indices: i, normals: computeVertexNormals(p, i) };
}

const at = (m: TriangleMesh, v: number) => Array.from(m.positions.subarray(3 * v, 3 * v + 3));

function edgeFaceCounts(m: TriangleMesh): Map<string, number> {
  const counts = new Map<string, number>();
  for (let f = 0; f < m.indices.length; f += 3) {
    for (let k = 0; k < 3; k++) {
      const a = m.indices[f + k], b = m.indices[f + ((k + 1) % 3)];
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      counts.set(key, (counts.get(key) ?? 0) + 1);
    }
  }
  return counts;
}

describe('loopSubdivide', () => {
  it('one triangle: boundary rules and the documented vertex and face order', () => {
    const out = loopSubdivide(meshOf([0, 0, 0, 4, 0, 0, 0, 8, 0], [0, 1, 2]));
    // Corners: ¾ v + ⅛ (two neighbours); edges (01, 12, 20 in first-appearance order): midpoints.
    expect(at(out, 0)).toEqual([0.5, 1, 0]);
    expect(at(out, 1)).toEqual([3, 1, 0]);
    expect(at(out, 2)).toEqual([0.5, 6, 0]);
    expect(at(out, 3)).toEqual([2, 0, 0]);
    expect(at(out, 4)).toEqual([2, 4, 0]);
    expect(at(out, 5)).toEqual([0, 4, 0]);
    expect(Array.from(out.indices)).toEqual([0, 3, 5, 3, 1, 4, 5, 4, 2, 3, 4, 5]);
  });

  it('icosahedron: interior rules with valence 5, V + E vertices, 4F faces', () => {
    const ico = icosphere(0);
    const out = loopSubdivide(ico);
    expect(out.positions.length / 3).toBe(12 + 30);
    expect(out.indices.length / 3).toBe(80);
    // Vertex 0: (1 − 5β) v + β Σ neighbours, β = (1/5)(5/8 − (3/8 + ¼ cos 72°)²).
    const t = 3 / 8 + Math.cos((2 * Math.PI) / 5) / 4;
    const beta = (5 / 8 - t * t) / 5;
    const neighbours = new Set<number>();
    for (let f = 0; f < ico.indices.length; f += 3) {
      const tri = Array.from(ico.indices.subarray(f, f + 3));
      if (tri.includes(0)) tri.forEach((v) => v !== 0 && neighbours.add(v));
    }
    expect(neighbours.size).toBe(5);
    for (let c = 0; c < 3; c++) {
      let sum = 0;
      for (const n of neighbours) sum += ico.positions[3 * n + c];
      expect(out.positions[c]).toBeCloseTo((1 - 5 * beta) * ico.positions[c] + beta * sum, 6);
    }
    // Edge (0, 11) of the first face: ⅜ (a + b) + ⅛ (c + d), c and d opposite in its two faces.
    const e = 12; // the first new vertex belongs to the first face's first edge
    const [a, b] = [ico.indices[0], ico.indices[1]];
    const opposite: number[] = [];
    for (let f = 0; f < ico.indices.length; f += 3) {
      const tri = Array.from(ico.indices.subarray(f, f + 3));
      if (tri.includes(a) && tri.includes(b)) opposite.push(tri.find((v) => v !== a && v !== b)!);
    }
    for (let c = 0; c < 3; c++) {
      const p = (v: number) => ico.positions[3 * v + c];
      expect(out.positions[3 * e + c]).toBeCloseTo(0.375 * (p(a) + p(b)) + 0.125 * (p(opposite[0]) + p(opposite[1])), 6);
    }
    // Still closed: every edge in exactly two faces.
    expect([...edgeFaceCounts(out).values()].every((n) => n === 2)).toBe(true);
  });

  it('a plane grid stays planar and its boundary stays on the boundary (boundary rules)', () => {
    const out = loopSubdivide(planeGrid(2, 4));
    const V = out.positions.length / 3;
    for (let v = 0; v < V; v++) expect(out.positions[3 * v + 1]).toBe(0);
    // A boundary vertex moves along the boundary only (its boundary neighbours lie on the same
    // side); corners are rounded inwards: ¾·(−1, −1) + ⅛·((−½, −1) + (−1, −½)) = (−15/16, −15/16).
    const grid = planeGrid(2, 4);
    for (let v = 0; v < 25; v++) {
      const x = grid.positions[3 * v], z = grid.positions[3 * v + 2];
      const corner = Math.abs(x) === 1 && Math.abs(z) === 1;
      if (corner) {
        expect([Math.abs(out.positions[3 * v]), Math.abs(out.positions[3 * v + 2])]).toEqual([0.9375, 0.9375]);
      } else {
        if (Math.abs(x) === 1) expect(Math.abs(out.positions[3 * v])).toBe(1);
        if (Math.abs(z) === 1) expect(Math.abs(out.positions[3 * v + 2])).toBe(1);
      }
    }
    // The interior rule would pull boundary edge points inwards; boundary midpoints stay on the square.
    let onBoundary = 0;
    for (let v = 25; v < V; v++) if (Math.abs(out.positions[3 * v]) === 1 || Math.abs(out.positions[3 * v + 2]) === 1) onBoundary++;
    expect(onBoundary).toBe(16); // 4 sides × 4 boundary edges
  });

  it('is affine invariant (translation commutes with subdivision)', () => {
    const base = icosphere(1);
    const shifted = meshOf(Array.from(base.positions, (x, k) => x + [0.25, -0.5, 2][k % 3]), Array.from(base.indices));
    const a = loopSubdivide(base), b = loopSubdivide(shifted);
    for (let k = 0; k < a.positions.length; k++) expect(b.positions[k] - [0.25, -0.5, 2][k % 3]).toBeCloseTo(a.positions[k], 5);
  });
});

describe('builtin meshes', () => {
  it('bunny: the bunny package subdivided once, closed, built once and cached', () => {
    expect(BUILTIN_MESHES).toContain('bunny');
    const bunny = builtinMesh('bunny');
    expect(bunny.positions.length / 3).toBe(1839 + 5511); // V + E of the closed package mesh
    expect(bunny.indices.length / 3).toBe(4 * 3674);
    expect(builtinMesh('bunny')).toBe(bunny);
    expect([...edgeFaceCounts(bunny).values()].every((n) => n === 2)).toBe(true);
    // +Y up, about 9.7 units tall, outward normals: most vertices' normals point away from the centroid.
    let ymin = Infinity, ymax = -Infinity;
    const c = [0, 0, 0];
    const V = bunny.positions.length / 3;
    for (let v = 0; v < V; v++) {
      ymin = Math.min(ymin, bunny.positions[3 * v + 1]);
      ymax = Math.max(ymax, bunny.positions[3 * v + 1]);
      for (let k = 0; k < 3; k++) c[k] += bunny.positions[3 * v + k] / V;
    }
    expect(ymax - ymin).toBeGreaterThan(9);
    expect(ymax - ymin).toBeLessThan(10);
    let outward = 0;
    for (let v = 0; v < V; v++) {
      let d = 0;
      for (let k = 0; k < 3; k++) d += (bunny.positions[3 * v + k] - c[k]) * bunny.normals[3 * v + k];
      if (d > 0) outward++;
    }
    expect(outward / V).toBeGreaterThan(0.8);
  });

  it('an unknown name is a MeshError that lists the built-ins', () => {
    expect(() => builtinMesh('teapot')).toThrow(MeshError);
    expect(() => builtinMesh('teapot')).toThrow(/builtin:teapot: .*available: bunny/);
  });
});
