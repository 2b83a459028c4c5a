// A 4-wide bounding volume hierarchy flattened into typed arrays, built for shadow rays.
//
// Why 4-wide: a node holds the boxes of its four children side by side, so one visit tests
// four boxes from one cache line group and the tree is half as deep as a binary one
// (Wald, Benthin & Boulos, "Getting rid of packets", IRT 2008; Dammertz et al., "Shallow
// bounding volume hierarchies for fast SIMD ray tracing of incoherent rays", EGSR 2008).
// Plain JS has no SIMD, but the halved depth and the shared bookkeeping per visit still pay.
//
// Layout of node k (all per-child arrays hold 4 slots):
//   boxes[24k + 4a + s]        min along axis a (0 x, 1 y, 2 z) of child slot s
//   boxes[24k + 12 + 4a + s]   max along axis a of child slot s
//   child[4k + s], count[4k + s]:
//     count = 0  → an inner child, child = its node index
//     count > 0  → a leaf of `count` triangles starting at triangle child (in leaf order)
//     count = −1 → an empty slot (its box is inverted so nothing can hit it)
// Node 0 is the root. Boxes are float32 and enclose their triangles conservatively (rounded
// outwards), so a slab test in float64 never rejects a triangle that the triangle test accepts.

export interface Bvh4 {
  nodeCount: number;
  /** Longest root-to-leaf path in nodes (sizes traversal stacks). */
  depth: number;
  boxes: Float32Array;
  child: Int32Array;
  count: Int32Array;
  /** The mesh's positions (shared, not copied: a copy per triangle would cost 36 B each). */
  positions: Float32Array;
  /** The mesh vertex index of each corner, 3 per triangle, in leaf order: where the leaf test
   * reads the corners, and what the one-ring exclusion compares with. */
  triangleVertices: Uint32Array;
  /** The mesh triangle index of each leaf-order triangle. */
  triangleIds: Uint32Array;
  /** Scene bounds: minX minY minZ maxX maxY maxZ (float64). */
  bounds: Float64Array;
}

/** Slot value of `count` that marks an empty child slot. */
export const EMPTY_SLOT = -1;

/** Bytes held by the hierarchy's own arrays (not the shared positions), for memory reports. */
export function bvhByteLength(bvh: Bvh4): number {
  return bvh.boxes.byteLength + bvh.child.byteLength + bvh.count.byteLength
    + bvh.triangleVertices.byteLength + bvh.triangleIds.byteLength + bvh.bounds.byteLength;
}
