// The big mesh of the app memory benchmark: the Stanford bunny midpoint-subdivided until it has at
// least a given number of vertices, written as a binary little-endian PLY (what
// src/core/mesh/ply.ts reads: `vertex` x y z float, `face` list uchar int vertex_indices).

import { readFileSync } from 'node:fs';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { computeVertexNormals, type TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';

export const BUNNY_OBJ = fixturePath('meshes/stanford-bunny.obj');

export function loadBunny(): TriangleMesh {
  return parseOBJ(readFileSync(BUNNY_OBJ, 'utf8'), 'stanford-bunny.obj');
}

/**
 * One midpoint subdivision (each triangle a,b,c → four, with one shared new vertex per edge at
 * its midpoint; winding kept). Edges are found in an open-addressing table keyed by the sorted
 * vertex pair. Existing vertices keep their indices (unreferenced ones are kept, as loaders keep
 * them); new vertices follow in order of first use.
 */
export function subdivideMidpoint(mesh: TriangleMesh): TriangleMesh {
  const { positions, indices } = mesh;
  const vertexTotal = positions.length / 3, triangleTotal = indices.length / 3;
  let tableSize = 1;
  while (tableSize < 4 * triangleTotal) tableSize <<= 1; // ≤ 3T edges: load factor under 3/4
  const tableLo = new Int32Array(tableSize).fill(-1);
  const tableHi = new Int32Array(tableSize);
  const tableVertex = new Int32Array(tableSize);
  // Euler: a closed surface has 3T/2 edges; open or non-manifold ones have at most 3T.
  const newPositions = new Float32Array(3 * (vertexTotal + 3 * triangleTotal));
  newPositions.set(positions);
  let next = vertexTotal;
  const midpoint = (a: number, b: number): number => {
    const lo = a < b ? a : b, hi = a < b ? b : a;
    let slot = (Math.imul(lo, 0x9e3779b1) ^ Math.imul(hi, 0x85ebca77)) & (tableSize - 1);
    while (tableLo[slot] !== -1) {
      if (tableLo[slot] === lo && tableHi[slot] === hi) return tableVertex[slot];
      slot = (slot + 1) & (tableSize - 1);
    }
    tableLo[slot] = lo; tableHi[slot] = hi; tableVertex[slot] = next;
    for (let axis = 0; axis < 3; axis++) newPositions[3 * next + axis] = 0.5 * (positions[3 * lo + axis] + positions[3 * hi + axis]);
    return next++;
  };
  const newIndices = new Uint32Array(12 * triangleTotal);
  for (let t = 0; t < triangleTotal; t++) {
    const a = indices[3 * t], b = indices[3 * t + 1], c = indices[3 * t + 2];
    const ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    newIndices.set([a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca], 12 * t);
  }
  const finalPositions = newPositions.slice(0, 3 * next);
  return { positions: finalPositions, indices: newIndices, normals: computeVertexNormals(finalPositions, newIndices) };
}

/** Subdivides until the mesh has at least `minVertices` vertices; returns it and the levels used. */
export function subdivideUntil(mesh: TriangleMesh, minVertices: number): { mesh: TriangleMesh; levels: number } {
  let levels = 0;
  while (mesh.positions.length / 3 < minVertices) {
    mesh = subdivideMidpoint(mesh);
    levels++;
  }
  return { mesh, levels };
}

/** Binary little-endian PLY of positions and triangles (no normals: the app computes them). */
export function encodeBinaryPLY(mesh: TriangleMesh, comment = 'illumination-brush bench'): Buffer {
  const vertexTotal = mesh.positions.length / 3, triangleTotal = mesh.indices.length / 3;
  const header = Buffer.from(
    `ply\nformat binary_little_endian 1.0\ncomment ${comment}\n` +
    `element vertex ${vertexTotal}\nproperty float x\nproperty float y\nproperty float z\n` +
    `element face ${triangleTotal}\nproperty list uchar int vertex_indices\nend_header\n`, 'latin1');
  const out = Buffer.alloc(header.length + 12 * vertexTotal + 13 * triangleTotal);
  header.copy(out, 0);
  const view = new DataView(out.buffer, out.byteOffset, out.byteLength);
  let at = header.length;
  for (let k = 0; k < mesh.positions.length; k++, at += 4) view.setFloat32(at, mesh.positions[k], true);
  for (let t = 0; t < triangleTotal; t++) {
    view.setUint8(at, 3);
    view.setInt32(at + 1, mesh.indices[3 * t], true);
    view.setInt32(at + 5, mesh.indices[3 * t + 1], true);
    view.setInt32(at + 9, mesh.indices[3 * t + 2], true);
    at += 13;
  }
  return out;
}
