// The faces around each vertex: vertex v's are face[start[v]] … face[start[v + 1] − 1], in face
// order, each once (a degenerate face with a repeated vertex lists it once). Built once per mesh
// (meshes are immutable).

import type { TriangleMesh } from './TriangleMesh.ts';

export interface VertexFaces {
  start: Int32Array;
  face: Int32Array;
}

const cache = new WeakMap<TriangleMesh, VertexFaces>();

export function vertexFaces(mesh: TriangleMesh): VertexFaces {
  let faces = cache.get(mesh);
  if (!faces) cache.set(mesh, (faces = build(mesh)));
  return faces;
}

function build(mesh: TriangleMesh): VertexFaces {
  const V = mesh.positions.length / 3, { indices } = mesh, F = indices.length / 3;
  const corners = (f: number): number[] => [...new Set([indices[3 * f], indices[3 * f + 1], indices[3 * f + 2]])];
  const start = new Int32Array(V + 1);
  for (let f = 0; f < F; f++) for (const v of corners(f)) start[v + 1]++;
  for (let v = 0; v < V; v++) start[v + 1] += start[v];
  const fill = start.slice(0, V), face = new Int32Array(start[V]);
  for (let f = 0; f < F; f++) for (const v of corners(f)) face[fill[v]++] = f;
  return { start, face };
}
