// One step of Loop subdivision (C. Loop, "Smooth Subdivision Surfaces Based on Triangles",
// MSc thesis, Utah 1987; boundary rules as in Hoppe et al., "Piecewise Smooth Surface
// Reconstruction", SIGGRAPH 1994).
//   interior vertex of valence n: (1 − nβ)·v + β·Σ neighbours, β = (1/n)(5/8 − (3/8 + ¼cos(2π/n))²)
//   boundary vertex:               ¾·v + ⅛·(its two boundary neighbours)
//   interior edge (a, b; opposite c, d): ⅜(a + b) + ⅛(c + d)
//   boundary edge:                 ½(a + b)
// Edges with more than two faces, and vertices on more than two boundary edges, are treated as
// creases/corners (midpoint, and the vertex kept) so that non-manifold input still subdivides.
// Order is deterministic: the original vertices first in their order, then one new vertex per
// edge in order of first appearance scanning faces in order and each face's edges (a,b),(b,c),(c,a).
// Face (a, b, c) becomes (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca), in face order.

import { computeVertexNormals, type TriangleMesh } from './TriangleMesh.ts';

export function loopSubdivide(mesh: TriangleMesh): TriangleMesh {
  const p = mesh.positions;
  const tri = mesh.indices;
  const vertexTotal = p.length / 3;
  const faceTotal = tri.length / 3;

  // Edge table in first-appearance order: endpoints, the opposite corners of its (first two) faces.
  const edgeOf = new Map<number, number>();
  const edgeA: number[] = [], edgeB: number[] = [], edgeFaces: number[] = [], opposite: number[] = [];
  const faceEdges = new Uint32Array(3 * faceTotal);
  for (let f = 0; f < faceTotal; f++) {
    for (let k = 0; k < 3; k++) {
      const a = tri[3 * f + k], b = tri[3 * f + ((k + 1) % 3)], c = tri[3 * f + ((k + 2) % 3)];
      const key = Math.min(a, b) * vertexTotal + Math.max(a, b);
      let e = edgeOf.get(key);
      if (e === undefined) {
        e = edgeA.length;
        edgeOf.set(key, e);
        edgeA.push(a);
        edgeB.push(b);
        edgeFaces.push(0);
        opposite.push(c, -1);
      } else if (edgeFaces[e] === 1) {
        opposite[2 * e + 1] = c;
      }
      edgeFaces[e]++;
      faceEdges[3 * f + k] = e;
    }
  }
  const edgeTotal = edgeA.length;
  const out = new Float64Array(3 * (vertexTotal + edgeTotal));

  // Per-vertex neighbour sums: all neighbours, and boundary (crease) neighbours separately.
  const valence = new Uint32Array(vertexTotal);
  const sum = new Float64Array(3 * vertexTotal);
  const boundaryCount = new Uint32Array(vertexTotal);
  const boundarySum = new Float64Array(3 * vertexTotal);
  for (let e = 0; e < edgeTotal; e++) {
    const a = edgeA[e], b = edgeB[e];
    const crease = edgeFaces[e] !== 2;
    for (const [v, w] of [[a, b], [b, a]]) {
      valence[v]++;
      for (let c = 0; c < 3; c++) sum[3 * v + c] += p[3 * w + c];
      if (crease) {
        boundaryCount[v]++;
        for (let c = 0; c < 3; c++) boundarySum[3 * v + c] += p[3 * w + c];
      }
    }
  }
  for (let v = 0; v < vertexTotal; v++) {
    const n = valence[v];
    for (let c = 0; c < 3; c++) {
      const x = p[3 * v + c];
      let value: number;
      if (n === 0 || boundaryCount[v] > 2 || boundaryCount[v] === 1) value = x; // unused vertex or corner
      else if (boundaryCount[v] === 2) value = 0.75 * x + 0.125 * boundarySum[3 * v + c];
      else {
        const t = 0.375 + 0.25 * Math.cos((2 * Math.PI) / n);
        const beta = (0.625 - t * t) / n;
        value = (1 - n * beta) * x + beta * sum[3 * v + c];
      }
      out[3 * v + c] = value;
    }
  }
  for (let e = 0; e < edgeTotal; e++) {
    const a = edgeA[e], b = edgeB[e], o = 3 * (vertexTotal + e);
    for (let c = 0; c < 3; c++) {
      out[o + c] = edgeFaces[e] === 2
        ? 0.375 * (p[3 * a + c] + p[3 * b + c]) + 0.125 * (p[3 * opposite[2 * e] + c] + p[3 * opposite[2 * e + 1] + c])
        : 0.5 * (p[3 * a + c] + p[3 * b + c]);
    }
  }

  const indices = new Uint32Array(12 * faceTotal);
  for (let f = 0; f < faceTotal; f++) {
    const a = tri[3 * f], b = tri[3 * f + 1], c = tri[3 * f + 2];
    const ab = vertexTotal + faceEdges[3 * f], bc = vertexTotal + faceEdges[3 * f + 1], ca = vertexTotal + faceEdges[3 * f + 2];
    indices.set([a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca], 12 * f);
  }
  const positions = new Float32Array(out);
  return { positions, indices, normals: computeVertexNormals(positions, indices) };
}
