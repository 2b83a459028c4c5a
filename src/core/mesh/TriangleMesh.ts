// The project's one mesh type: indexed triangles on plain typed arrays, vertices in file order
// (docs/conventions.md). Nothing here depends on three.js.

export interface TriangleMesh {
  /** xyz per vertex, in the coordinates the file gave. */
  positions: Float32Array;
  /** Unit normal per vertex; (0, 0, 0) for a vertex no face uses. */
  normals: Float32Array;
  /** Three vertex indices per triangle, in the file's face order. */
  indices: Uint32Array;
}

export function vertexCount(mesh: TriangleMesh): number {
  return mesh.positions.length / 3;
}

export function triangleCount(mesh: TriangleMesh): number {
  return mesh.indices.length / 3;
}

/**
 * Area-weighted vertex normals (the cross product of two edges is twice the area times the
 * face normal, so summing raw cross products weights by area). Unreferenced vertices get zero.
 * The sums are kept in doubles: cross products of float32 coordinates reach 1e77, which would
 * overflow a float32 sum to ∞ (and ∞/∞ to NaN) for the large but finite coordinates a file holds.
 */
export function computeVertexNormals(positions: Float32Array, indices: Uint32Array): Float32Array {
  const sums = new Float64Array(positions.length);
  for (let f = 0; f < indices.length; f += 3) {
    const a = 3 * indices[f], b = 3 * indices[f + 1], c = 3 * indices[f + 2];
    const e1x = positions[b] - positions[a], e1y = positions[b + 1] - positions[a + 1], e1z = positions[b + 2] - positions[a + 2];
    const e2x = positions[c] - positions[a], e2y = positions[c + 1] - positions[a + 1], e2z = positions[c + 2] - positions[a + 2];
    const nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
    for (const v of [a, b, c]) {
      sums[v] += nx;
      sums[v + 1] += ny;
      sums[v + 2] += nz;
    }
  }
  const normals = new Float32Array(positions.length);
  for (let v = 0; v < normals.length; v += 3) {
    const len = Math.hypot(sums[v], sums[v + 1], sums[v + 2]);
    if (len > 0 && len < Infinity) {
      normals[v] = sums[v] / len;
      normals[v + 1] = sums[v + 1] / len;
      normals[v + 2] = sums[v + 2] / len;
    }
  }
  return normals;
}
