// The last step every loader shares: check what the file gave and build the TriangleMesh.
// Vertices stay in file order (docs/conventions.md) — nothing here drops, merges or reorders them.

import { computeVertexNormals, type TriangleMesh } from './TriangleMesh.ts';
import { MeshError } from './MeshError.ts';

/**
 * Validates positions and indices and fills in normals.
 * `fileNormals`, when given, are normalised and used for every referenced vertex whose normal is
 * finite and non-zero; other referenced vertices get the area-weighted normal of their faces.
 * Vertices no face uses get (0, 0, 0) either way (TriangleMesh's contract).
 */
export function finishMesh(
  fileName: string,
  positions: Float32Array,
  indices: Uint32Array,
  fileNormals?: Float32Array,
): TriangleMesh {
  const vertexTotal = positions.length / 3;
  if (vertexTotal === 0) throw new MeshError(fileName, 'no vertices');
  if (indices.length === 0) throw new MeshError(fileName, 'no faces (the file has vertices but no triangles)');
  for (let k = 0; k < positions.length; k++) {
    if (!Number.isFinite(positions[k])) {
      throw new MeshError(fileName, `vertex ${Math.floor(k / 3)} has a non-finite coordinate (${positions[k]})`);
    }
  }
  for (let k = 0; k < indices.length; k++) {
    if (indices[k] >= vertexTotal) {
      throw new MeshError(fileName, `triangle ${Math.floor(k / 3)} refers to vertex ${indices[k]}, but there are only ${vertexTotal} vertices`);
    }
  }
  const normals = computeVertexNormals(positions, indices);
  if (fileNormals) {
    const referenced = new Uint8Array(vertexTotal);
    for (let k = 0; k < indices.length; k++) referenced[indices[k]] = 1;
    for (let v = 0; v < normals.length; v += 3) {
      if (!referenced[v / 3]) continue;
      const x = fileNormals[v], y = fileNormals[v + 1], z = fileNormals[v + 2];
      const len = Math.hypot(x, y, z);
      if (!(len > 0) || !Number.isFinite(len)) continue;
      normals[v] = x / len;
      normals[v + 1] = y / len;
      normals[v + 2] = z / len;
    }
  }
  return { positions, normals, indices };
}
