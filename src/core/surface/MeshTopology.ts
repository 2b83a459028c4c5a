// Triangle adjacency for walking over a mesh: for each face, the face across each of its three
// edges. Edge k of a face is the edge opposite its corner k (between corners k+1 and k+2), so a
// point leaves a face across edge k exactly when its barycentric weight k falls to zero.
//
// Built once per TriangleMesh. What counts as an open boundary (neighbour −1):
// - an edge used by one face (holes, the rim of an open surface);
// - a non-manifold edge, used by three or more faces: which sheet to continue on is undefined,
//   so every face on it sees a boundary there;
// - an edge of a degenerate face (a repeated vertex index, or zero area): such a face has no
//   plane to walk in, so it is left out and its neighbours see a boundary.
// Unreferenced vertices (the Stanford bunny has 1,113) appear in no face and so play no part.
// Faces whose shared edge runs the same way in both (inconsistent orientation) are still joined;
// `flipped` marks them so that a walk can keep track of which side is "up".

import type { TriangleMesh } from '../mesh/TriangleMesh.ts';

export class MeshTopology {
  readonly faceCount: number;
  /** neighbour[3f + k]: the face across edge k of face f, or −1 at an open boundary. */
  readonly neighbour: Int32Array;
  /** neighbourEdge[3f + k]: which edge of that neighbour is the shared one (0, 1, 2). */
  readonly neighbourEdge: Uint8Array;
  /** flipped[3f + k] = 1 where the two faces list the shared edge in the same direction. */
  readonly flipped: Uint8Array;
  /** 1 for faces left out as degenerate (repeated vertex or zero area). */
  readonly degenerate: Uint8Array;
  readonly boundaryEdgeCount: number;
  readonly nonManifoldEdgeCount: number;
  readonly degenerateFaceCount: number;
  readonly inconsistentEdgeCount: number;
  /** Diagonal of the bounding box of the referenced vertices: the scale for tolerances. */
  readonly scale: number;

  constructor(readonly mesh: TriangleMesh) {
    const { positions, indices } = mesh;
    if (indices.length % 3 !== 0) throw new Error(`MeshTopology: ${indices.length} indices is not a whole number of triangles`);
    const vertexTotal = positions.length / 3;
    const faceCount = indices.length / 3;
    this.faceCount = faceCount;
    this.neighbour = new Int32Array(3 * faceCount).fill(-1);
    this.neighbourEdge = new Uint8Array(3 * faceCount);
    this.flipped = new Uint8Array(3 * faceCount);
    this.degenerate = new Uint8Array(faceCount);

    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    let degenerateFaces = 0;
    for (let f = 0; f < faceCount; f++) {
      const a = indices[3 * f], b = indices[3 * f + 1], c = indices[3 * f + 2];
      if (a >= vertexTotal || b >= vertexTotal || c >= vertexTotal) {
        throw new Error(`MeshTopology: face ${f} refers to vertex ${Math.max(a, b, c)}, but the mesh has ${vertexTotal}`);
      }
      for (const v of [a, b, c]) {
        for (let k = 0; k < 3; k++) {
          lo[k] = Math.min(lo[k], positions[3 * v + k]);
          hi[k] = Math.max(hi[k], positions[3 * v + k]);
        }
      }
      if (a === b || b === c || a === c || twiceArea(positions, a, b, c) === 0) {
        this.degenerate[f] = 1;
        degenerateFaces++;
      }
    }
    this.degenerateFaceCount = degenerateFaces;
    this.scale = faceCount > 0 ? Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) : 0;

    // Half-edges bucketed by their lower vertex (CSR), then matched by their upper vertex.
    const start = new Uint32Array(vertexTotal + 1);
    for (let f = 0; f < faceCount; f++) {
      if (this.degenerate[f]) continue;
      for (let k = 0; k < 3; k++) start[Math.min(edgeFrom(indices, f, k), edgeTo(indices, f, k)) + 1]++;
    }
    for (let v = 0; v < vertexTotal; v++) start[v + 1] += start[v];
    const fill = start.slice(0, vertexTotal);
    const halfEdges = new Uint32Array(start[vertexTotal]);
    for (let f = 0; f < faceCount; f++) {
      if (this.degenerate[f]) continue;
      for (let k = 0; k < 3; k++) halfEdges[fill[Math.min(edgeFrom(indices, f, k), edgeTo(indices, f, k))]++] = 3 * f + k;
    }

    let boundary = 0, nonManifold = 0, inconsistent = 0;
    const upper = (h: number) => Math.max(edgeFrom(indices, (h / 3) | 0, h % 3), edgeTo(indices, (h / 3) | 0, h % 3));
    const group: number[] = [];
    const done = new Uint8Array(halfEdges.length);
    for (let v = 0; v < vertexTotal; v++) {
      for (let i = start[v]; i < start[v + 1]; i++) {
        if (done[i]) continue;
        const w = upper(halfEdges[i]);
        group.length = 0;
        for (let j = i; j < start[v + 1]; j++) {
          if (!done[j] && upper(halfEdges[j]) === w) {
            group.push(halfEdges[j]);
            done[j] = 1;
          }
        }
        if (group.length === 1) {
          boundary++;
        } else if (group.length > 2) {
          nonManifold++;
        } else {
          const [h0, h1] = group;
          const f0 = (h0 / 3) | 0, f1 = (h1 / 3) | 0;
          this.neighbour[h0] = f1;
          this.neighbour[h1] = f0;
          this.neighbourEdge[h0] = h1 % 3;
          this.neighbourEdge[h1] = h0 % 3;
          const same = edgeFrom(indices, f0, h0 % 3) === edgeFrom(indices, f1, h1 % 3) ? 1 : 0;
          this.flipped[h0] = this.flipped[h1] = same;
          inconsistent += same;
        }
      }
    }
    this.boundaryEdgeCount = boundary;
    this.nonManifoldEdgeCount = nonManifold;
    this.inconsistentEdgeCount = inconsistent;
  }

  /** The corner (0, 1, 2) of face f at vertex v, or −1 when f does not use v. */
  cornerOf(f: number, v: number): number {
    const i = this.mesh.indices;
    return i[3 * f] === v ? 0 : i[3 * f + 1] === v ? 1 : i[3 * f + 2] === v ? 2 : -1;
  }
}

/** Edge k of face f runs from corner k+1 to corner k+2 (in the face's own vertex order). */
function edgeFrom(indices: Uint32Array, f: number, k: number): number {
  return indices[3 * f + ((k + 1) % 3)];
}
function edgeTo(indices: Uint32Array, f: number, k: number): number {
  return indices[3 * f + ((k + 2) % 3)];
}

function twiceArea(p: Float32Array, a: number, b: number, c: number): number {
  const ux = p[3 * b] - p[3 * a], uy = p[3 * b + 1] - p[3 * a + 1], uz = p[3 * b + 2] - p[3 * a + 2];
  const vx = p[3 * c] - p[3 * a], vy = p[3 * c + 1] - p[3 * a + 1], vz = p[3 * c + 2] - p[3 * a + 2];
  return Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

const cache = new WeakMap<TriangleMesh, MeshTopology>();

/** The topology of `mesh`, built on first use and kept while the mesh lives (meshes are not mutated). */
export function meshTopology(mesh: TriangleMesh): MeshTopology {
  let topology = cache.get(mesh);
  if (!topology) {
    topology = new MeshTopology(mesh);
    cache.set(mesh, topology);
  }
  return topology;
}
