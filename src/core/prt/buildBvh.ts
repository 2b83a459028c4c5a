// Top-down binned-SAH construction of a 4-wide BVH (layout in Bvh4.ts).
//
// Surface area heuristic (Goldsmith & Salmon 1987; MacDonald & Booth 1990): the chance that a
// ray crossing a parent box also crosses a child box is about area(child) / area(parent), so a
// split is good when Σ area(child)·triangles(child) is small. Binning (Wald, "On fast
// construction of SAH-based bounding volume hierarchies", IRT 2007) evaluates that cost only at
// BINS plane positions per axis, which is O(n) per split and nearly as good as a full sweep.
// A 4-wide node is made by splitting a range by SAH and then splitting each half again, the
// same tree one gets by collapsing every other level of a binary SAH tree.

import { EMPTY_SLOT, type Bvh4 } from './Bvh4.ts';

/** Triangles per leaf at most: the leaf test's per-triangle set-up is shared by all rays of a
 * packet, so small leaves cost little, and they keep boxes tight. */
export const LEAF_MAX = 4;
const BINS = 16;

const f32 = new Float32Array(1);
const u32 = new Uint32Array(f32.buffer);

/** The largest float32 that is ≤ x (outward rounding of a box's min). */
function float32AtMost(x: number): number {
  f32[0] = x;
  if (f32[0] <= x) return f32[0];
  // f32[0] > x: step one float32 towards −∞.
  if (f32[0] === 0) return -1.401298464324817e-45;
  if (f32[0] > 0) u32[0]--; else u32[0]++;
  return f32[0];
}

/** The smallest float32 that is ≥ x (outward rounding of a box's max). */
function float32AtLeast(x: number): number {
  return -float32AtMost(-x);
}

/**
 * Builds the hierarchy over `indices` (3 per triangle) into `positions` (xyz per vertex).
 * Deterministic: the same mesh always gives the same tree.
 */
export function buildBvh4(positions: Float32Array, indices: Uint32Array): Bvh4 {
  const triangleCount = indices.length / 3;
  if (!Number.isInteger(triangleCount)) throw new Error(`prt: the index count ${indices.length} is not a multiple of 3`);
  const vertexTotal = positions.length / 3;

  // Per-triangle bounds (exact: float32 corners) and centroids of those bounds.
  let triBounds = new Float32Array(6 * triangleCount);
  let centroids = new Float32Array(3 * triangleCount);
  const bounds = new Float64Array([Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity]);
  for (let t = 0; t < triangleCount; t++) {
    for (let a = 0; a < 3; a++) {
      let lo = Infinity, hi = -Infinity;
      for (let c = 0; c < 3; c++) {
        const v = indices[3 * t + c];
        if (v >= vertexTotal) throw new Error(`prt: triangle ${t} refers to vertex ${v}, but the mesh has ${vertexTotal}`);
        const x = positions[3 * v + a];
        if (x < lo) lo = x;
        if (x > hi) hi = x;
      }
      if (!(lo > -Infinity && hi < Infinity)) throw new Error(`prt: triangle ${t} has a non-finite corner`);
      triBounds[6 * t + a] = lo;
      triBounds[6 * t + 3 + a] = hi;
      centroids[3 * t + a] = 0.5 * (lo + hi);
      if (lo < bounds[a]) bounds[a] = lo;
      if (hi > bounds[3 + a]) bounds[3 + a] = hi;
    }
  }
  if (triangleCount === 0) bounds.fill(0);
  // Padding that makes the float64 slab test conservative (see float32AtMost/AtLeast use below).
  const pad = 1e-6 * Math.max(bounds[3] - bounds[0], bounds[4] - bounds[1], bounds[5] - bounds[2], 1e-30);

  const order = new Uint32Array(triangleCount);
  for (let t = 0; t < triangleCount; t++) order[t] = t;

  // Growable node storage.
  let capacity = Math.max(16, Math.ceil(triangleCount / 2));
  let boxes = new Float32Array(24 * capacity);
  let child = new Int32Array(4 * capacity);
  let count = new Int32Array(4 * capacity);
  let nodeCount = 0;
  const allocNode = (): number => {
    if (nodeCount === capacity) {
      capacity *= 2;
      const b = new Float32Array(24 * capacity); b.set(boxes); boxes = b;
      const c = new Int32Array(4 * capacity); c.set(child); child = c;
      const n = new Int32Array(4 * capacity); n.set(count); count = n;
    }
    const k = nodeCount++;
    for (let s = 0; s < 4; s++) {
      child[4 * k + s] = -1;
      count[4 * k + s] = EMPTY_SLOT;
      for (let a = 0; a < 3; a++) {
        boxes[24 * k + 4 * a + s] = Infinity;
        boxes[24 * k + 12 + 4 * a + s] = -Infinity;
      }
    }
    return k;
  };

  // Scratch for binning: per bin a count and bounds (min xyz, max xyz).
  const binCount = new Int32Array(BINS);
  const binBox = new Float64Array(BINS * 6);
  const rightArea = new Float64Array(BINS);
  const rightCount = new Int32Array(BINS);
  const rightBox = new Float64Array(BINS * 6);
  /** Bounds of the two parts of the last split: left min xyz max xyz, then right. */
  const splitBoxes = new Float64Array(12);

  /** Bounds of the triangles order[start, end) into out[offset … offset + 6). */
  const rangeBox = (start: number, end: number, out: Float64Array, offset: number): void => {
    let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
    for (let i = start; i < end; i++) {
      const o = 6 * order[i];
      if (triBounds[o] < x0) x0 = triBounds[o];
      if (triBounds[o + 1] < y0) y0 = triBounds[o + 1];
      if (triBounds[o + 2] < z0) z0 = triBounds[o + 2];
      if (triBounds[o + 3] > x1) x1 = triBounds[o + 3];
      if (triBounds[o + 4] > y1) y1 = triBounds[o + 4];
      if (triBounds[o + 5] > z1) z1 = triBounds[o + 5];
    }
    out[offset] = x0; out[offset + 1] = y0; out[offset + 2] = z0;
    out[offset + 3] = x1; out[offset + 4] = y1; out[offset + 5] = z1;
  };

  /** A split at the middle index (when SAH cannot separate), with its part bounds. */
  const medianSplit = (start: number, end: number): number => {
    const mid = (start + end) >> 1;
    rangeBox(start, mid, splitBoxes, 0);
    rangeBox(mid, end, splitBoxes, 6);
    return mid;
  };

  /**
   * Splits order[start, end) in two by binned SAH along the axis of largest centroid extent
   * (binning all three axes finds little better and costs three times as much); returns the
   * first index of the right part, and the parts' bounds in splitBoxes.
   */
  const split = (start: number, end: number): number => {
    let c0 = Infinity, c1 = Infinity, c2 = Infinity, d0 = -Infinity, d1 = -Infinity, d2 = -Infinity;
    for (let i = start; i < end; i++) {
      const t = 3 * order[i];
      const x = centroids[t], y = centroids[t + 1], z = centroids[t + 2];
      if (x < c0) c0 = x; if (x > d0) d0 = x;
      if (y < c1) c1 = y; if (y > d1) d1 = y;
      if (z < c2) c2 = z; if (z > d2) d2 = z;
    }
    const ex = d0 - c0, ey = d1 - c1, ez = d2 - c2;
    const axis = ex >= ey && ex >= ez ? 0 : ey >= ez ? 1 : 2;
    const lo = axis === 0 ? c0 : axis === 1 ? c1 : c2;
    const extent = axis === 0 ? ex : axis === 1 ? ey : ez;
    if (!(extent > 0)) return medianSplit(start, end); // all centroids equal
    const scale = (BINS * (1 - 1e-7)) / extent;
    binCount.fill(0);
    for (let j = 0; j < BINS; j++) {
      binBox[6 * j] = binBox[6 * j + 1] = binBox[6 * j + 2] = Infinity;
      binBox[6 * j + 3] = binBox[6 * j + 4] = binBox[6 * j + 5] = -Infinity;
    }
    for (let i = start; i < end; i++) {
      const t = order[i];
      const bin = Math.floor((centroids[3 * t + axis] - lo) * scale);
      const j = bin < BINS ? bin : BINS - 1;
      binCount[j]++;
      const o = 6 * j, q = 6 * t;
      const x0 = triBounds[q], y0 = triBounds[q + 1], z0 = triBounds[q + 2];
      const x1 = triBounds[q + 3], y1 = triBounds[q + 4], z1 = triBounds[q + 5];
      if (x0 < binBox[o]) binBox[o] = x0;
      if (y0 < binBox[o + 1]) binBox[o + 1] = y0;
      if (z0 < binBox[o + 2]) binBox[o + 2] = z0;
      if (x1 > binBox[o + 3]) binBox[o + 3] = x1;
      if (y1 > binBox[o + 4]) binBox[o + 4] = y1;
      if (z1 > binBox[o + 5]) binBox[o + 5] = z1;
    }
    // Sweep from the right, then from the left: cost(b) = area(left ≤ b)·n_left + area(right > b)·n_right.
    let ax0 = Infinity, ay0 = Infinity, az0 = Infinity, ax1 = -Infinity, ay1 = -Infinity, az1 = -Infinity;
    let n = 0;
    for (let j = BINS - 1; j > 0; j--) {
      const o = 6 * j;
      if (binBox[o] < ax0) ax0 = binBox[o];
      if (binBox[o + 1] < ay0) ay0 = binBox[o + 1];
      if (binBox[o + 2] < az0) az0 = binBox[o + 2];
      if (binBox[o + 3] > ax1) ax1 = binBox[o + 3];
      if (binBox[o + 4] > ay1) ay1 = binBox[o + 4];
      if (binBox[o + 5] > az1) az1 = binBox[o + 5];
      n += binCount[j];
      rightArea[j] = n > 0 ? (ax1 - ax0) * (ay1 - ay0) + (ay1 - ay0) * (az1 - az0) + (az1 - az0) * (ax1 - ax0) : 0;
      rightCount[j] = n;
      rightBox[o] = ax0; rightBox[o + 1] = ay0; rightBox[o + 2] = az0;
      rightBox[o + 3] = ax1; rightBox[o + 4] = ay1; rightBox[o + 5] = az1;
    }
    ax0 = ay0 = az0 = Infinity; ax1 = ay1 = az1 = -Infinity;
    n = 0;
    let bestCost = Infinity, bestBin = -1;
    for (let j = 0; j < BINS - 1; j++) {
      const o = 6 * j;
      if (binBox[o] < ax0) ax0 = binBox[o];
      if (binBox[o + 1] < ay0) ay0 = binBox[o + 1];
      if (binBox[o + 2] < az0) az0 = binBox[o + 2];
      if (binBox[o + 3] > ax1) ax1 = binBox[o + 3];
      if (binBox[o + 4] > ay1) ay1 = binBox[o + 4];
      if (binBox[o + 5] > az1) az1 = binBox[o + 5];
      n += binCount[j];
      const right = rightCount[j + 1];
      if (n === 0 || right === 0) continue;
      const cost = ((ax1 - ax0) * (ay1 - ay0) + (ay1 - ay0) * (az1 - az0) + (az1 - az0) * (ax1 - ax0)) * n + rightArea[j + 1] * right;
      if (cost < bestCost) {
        bestCost = cost; bestBin = j;
        splitBoxes[0] = ax0; splitBoxes[1] = ay0; splitBoxes[2] = az0;
        splitBoxes[3] = ax1; splitBoxes[4] = ay1; splitBoxes[5] = az1;
      }
    }
    if (bestBin < 0) return medianSplit(start, end);
    for (let q = 0; q < 6; q++) splitBoxes[6 + q] = rightBox[6 * (bestBin + 1) + q];
    // Partition: triangles whose centroid bin ≤ bestBin go left.
    let i = start, j = end - 1;
    while (i <= j) {
      const bin = Math.floor((centroids[3 * order[i] + axis] - lo) * scale);
      if ((bin < BINS ? bin : BINS - 1) <= bestBin) i++;
      else { const tmp = order[i]; order[i] = order[j]; order[j] = tmp; j--; }
    }
    return i;
  };

  /** Writes box[offset …] (min xyz, max xyz), padded and rounded outwards, into slot s of node k. */
  const setSlotBox = (k: number, s: number, box: Float64Array, offset: number): void => {
    const b = 24 * k + s;
    boxes[b] = float32AtMost(box[offset] - pad);
    boxes[b + 4] = float32AtMost(box[offset + 1] - pad);
    boxes[b + 8] = float32AtMost(box[offset + 2] - pad);
    boxes[b + 12] = float32AtLeast(box[offset + 3] + pad);
    boxes[b + 16] = float32AtLeast(box[offset + 4] + pad);
    boxes[b + 20] = float32AtLeast(box[offset + 5] + pad);
  };
  const partBoxes = new Float64Array(4 * 6);

  // Work list of inner nodes still to fill: node index, triangle range, depth.
  const taskNode: number[] = [], taskStart: number[] = [], taskEnd: number[] = [], taskDepth: number[] = [];
  const root = allocNode();
  let depth = 1;
  if (triangleCount > 0 && triangleCount <= LEAF_MAX) {
    rangeBox(0, triangleCount, partBoxes, 0);
    setSlotBox(root, 0, partBoxes, 0);
    child[0] = 0;
    count[0] = triangleCount;
  } else if (triangleCount > 0) {
    taskNode.push(root); taskStart.push(0); taskEnd.push(triangleCount); taskDepth.push(1);
  }
  const parts: number[] = [];
  while (taskNode.length > 0) {
    const k = taskNode.pop()!, start = taskStart.pop()!, end = taskEnd.pop()!, d = taskDepth.pop()!;
    if (d > depth) depth = d;
    const mid = split(start, end);
    const halves = splitBoxes.slice();
    parts.length = 0;
    for (let h = 0; h < 2; h++) {
      const s = h === 0 ? start : mid, e = h === 0 ? mid : end;
      if (e - s > LEAF_MAX) {
        const m = split(s, e);
        partBoxes.set(splitBoxes, 6 * (parts.length >> 1));
        parts.push(s, m, m, e);
      } else {
        partBoxes.set(halves.subarray(6 * h, 6 * h + 6), 6 * (parts.length >> 1));
        parts.push(s, e);
      }
    }
    for (let p = 0; p < parts.length; p += 2) {
      const s = parts[p], e = parts[p + 1], slot = p >> 1;
      setSlotBox(k, slot, partBoxes, 6 * slot);
      if (e - s <= LEAF_MAX) {
        child[4 * k + slot] = s;
        count[4 * k + slot] = e - s;
      } else {
        const c = allocNode();
        child[4 * k + slot] = c;
        count[4 * k + slot] = 0;
        taskNode.push(c); taskStart.push(s); taskEnd.push(e); taskDepth.push(d + 1);
      }
    }
  }

  // Drop the build-only arrays (36 B per triangle) before allocating the kept ones.
  triBounds = centroids = new Float32Array(0);
  const triangleVertices = new Uint32Array(3 * triangleCount);
  for (let i = 0; i < triangleCount; i++) {
    const t = order[i];
    triangleVertices[3 * i] = indices[3 * t];
    triangleVertices[3 * i + 1] = indices[3 * t + 1];
    triangleVertices[3 * i + 2] = indices[3 * t + 2];
  }
  return {
    nodeCount,
    depth,
    boxes: boxes.slice(0, 24 * nodeCount),
    child: child.slice(0, 4 * nodeCount),
    count: count.slice(0, 4 * nodeCount),
    positions,
    triangleVertices,
    triangleIds: order,
    bounds,
  };
}
