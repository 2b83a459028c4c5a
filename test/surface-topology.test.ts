// Triangle adjacency (src/core/surface/MeshTopology.ts) on closed, open and broken meshes, checked
// against an independent count of undirected edges.

import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { icosphere, planeGrid, torus } from '../src/core/mesh/primitives.ts';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { computeVertexNormals, type TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { MeshTopology, meshTopology } from '../src/core/surface/MeshTopology.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

const meshPath = (name: string) => fixturePath(`meshes/${name}`);

function meshOf(positions: number[], indices: number[]): TriangleMesh {
  const p = new Float32Array(positions), i = new Uint32Array(indices);
  return { positions: p, indices: i, normals: computeVertexNormals(p, i) };
}

/** Oracle: how many faces use each undirected edge, by a string-keyed map. */
function edgeUse(mesh: TriangleMesh): Map<string, number> {
  const use = new Map<string, number>();
  const I = mesh.indices;
  for (let f = 0; f < I.length / 3; f++) {
    for (let k = 0; k < 3; k++) {
      const a = I[3 * f + k], b = I[3 * f + ((k + 1) % 3)];
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      use.set(key, (use.get(key) ?? 0) + 1);
    }
  }
  return use;
}

/** Every link is mutual and the two faces really share the two vertices of that edge. */
function expectConsistentLinks(mesh: TriangleMesh, t: MeshTopology): void {
  const I = mesh.indices;
  let bad = 0;
  for (let f = 0; f < t.faceCount; f++) {
    for (let k = 0; k < 3; k++) {
      const g = t.neighbour[3 * f + k];
      if (g < 0) continue;
      const j = t.neighbourEdge[3 * f + k];
      const mine = [I[3 * f + ((k + 1) % 3)], I[3 * f + ((k + 2) % 3)]].sort();
      const theirs = [I[3 * g + ((j + 1) % 3)], I[3 * g + ((j + 2) % 3)]].sort();
      if (t.neighbour[3 * g + j] !== f || mine[0] !== theirs[0] || mine[1] !== theirs[1]) bad++;
    }
  }
  expect(bad).toBe(0);
}

describe('MeshTopology', () => {
  it('closes an icosphere and the torus: no boundary, every edge shared by two faces', () => {
    for (const mesh of [icosphere(3), torus(1, 0.3, 24, 12)]) {
      const t = new MeshTopology(mesh);
      expect(t.boundaryEdgeCount).toBe(0);
      expect(t.nonManifoldEdgeCount).toBe(0);
      expect(t.inconsistentEdgeCount).toBe(0);
      expect(Array.from(t.neighbour).every((g) => g >= 0)).toBe(true);
      expectConsistentLinks(mesh, t);
    }
    // Euler: V − E + F = 2 for the sphere, 0 for the torus, with E = 3F/2 on a closed mesh.
    const s = icosphere(3);
    expect(s.positions.length / 3 - (3 * s.indices.length) / 6 + s.indices.length / 3).toBe(2);
  });

  it('finds the rim of a plane grid', () => {
    const mesh = planeGrid(2, 5);
    const t = new MeshTopology(mesh);
    expect(t.boundaryEdgeCount).toBe(4 * 5);
    expect(Array.from(t.neighbour).filter((g) => g < 0).length).toBe(20);
    expectConsistentLinks(mesh, t);
  });

  it('reads the Stanford bunny: holes and unreferenced vertices, as an independent edge count says', () => {
    const mesh = parseOBJ(readFileSync(meshPath('stanford-bunny.obj'), 'utf8'));
    const t = meshTopology(mesh);
    expect(meshTopology(mesh)).toBe(t); // cached per mesh
    const use = [...edgeUse(mesh).values()];
    expect(t.boundaryEdgeCount).toBe(use.filter((n) => n === 1).length);
    expect(t.boundaryEdgeCount).toBe(223);
    expect(t.nonManifoldEdgeCount).toBe(use.filter((n) => n > 2).length);
    expect(Array.from(t.neighbour).filter((g) => g < 0).length).toBe(223);
    expect(t.degenerateFaceCount).toBe(0);
    expect(t.inconsistentEdgeCount).toBe(0);
    expectConsistentLinks(mesh, t);
  });

  it('treats a non-manifold edge, and the edges of a degenerate face, as open boundary', () => {
    // Three triangles on the edge (0, 1): a fin.
    const fin = meshOf([0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1], [0, 1, 2, 1, 0, 3, 0, 1, 4]);
    const t = new MeshTopology(fin);
    expect(t.nonManifoldEdgeCount).toBe(1);
    expect(Array.from(t.neighbour).every((g) => g === -1)).toBe(true);
    // A square of two triangles plus a sliver with a repeated vertex on the diagonal.
    const square = meshOf([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], [0, 1, 2, 0, 2, 3, 0, 2, 2]);
    const s = new MeshTopology(square);
    expect(s.degenerateFaceCount).toBe(1);
    expect(s.degenerate[2]).toBe(1);
    expect(Array.from(s.neighbour.subarray(6, 9))).toEqual([-1, -1, -1]);
    expect(s.neighbour[3 * 0 + 1]).toBe(1); // edge opposite corner 1 of face 0 is (2, 0), shared with face 1
    expect(s.neighbour[3 * 1 + 2]).toBe(0);
  });

  it('joins faces of opposite vertex order and marks them flipped', () => {
    const square = meshOf([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], [0, 1, 2, 0, 3, 2]);
    const t = new MeshTopology(square);
    expect(t.inconsistentEdgeCount).toBe(1);
    expect(t.neighbour[1]).toBe(1);
    expect(t.flipped[1]).toBe(1);
  });

  it('says which face refers to a missing vertex', () => {
    expect(() => new MeshTopology(meshOf([0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 1, 7]))).toThrow(/MeshTopology: face 0 refers to vertex 7, but the mesh has 3/);
  });
});
