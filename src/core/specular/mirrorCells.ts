// Cells of mirror directions: the grid that bounds the specular solve by the lobe, not by the
// painted count. A broad sheen paints thousands of vertices whose mirror directions lie far
// closer together than the lobe can tell apart (their lights' columns are nearly equal), so the
// design groups them: a gnomonic cube grid of M × M cells a face, M the smallest size whose
// face-centre cell spans at most CELL_FRACTION of the lobe's half-maximum angle h (cells shrink
// towards face corners). Each occupied cell is one row of the solve (its painted vertices,
// weighted, at their centroid) and one light. With CELL_FRACTION = 0.45 a cell's diagonal is at
// most 0.64 h, so painted points 0.7 h or more apart always keep lights and rows of their own and
// a sparse design is solved exactly as one light per painted point; the unknowns are at most the
// number of cells the strokes reach (about 4π / (0.45 h)², 1,600 for Phong 20), whatever the
// number of painted vertices.
//
// A light sits at its cell's centroid, except in a boundary cell (one with an empty neighbour):
// there it sits at the member furthest towards the empty neighbours, so the lights reach the edge
// of the painted region as one light per painted point would (a centroid is half a cell inside,
// and the highlight would fall off before the paint does).

import type { SpecularLobe } from './SpecularMaterial.ts';
import { cubeTexelDirections, directionToTexel } from './CubeMap.ts';
import { seamlessTexelIndex } from './cubeSampling.ts';
import { lobeHalfMaxAngle } from './specularLobe.ts';

/** Face-centre cell angle as a fraction of the lobe's half-maximum angle (see the header). */
export const CELL_FRACTION = 0.45;

/** Cells a face edge for a lobe: 2·atan(1/M) ≤ fraction · h. */
export function cellFaceSize(lobe: SpecularLobe, fraction = CELL_FRACTION): number {
  return Math.max(1, Math.ceil(1 / Math.tan((fraction * lobeHalfMaxAngle(lobe)) / 2)));
}

/** The coarse cell (grid cells/2) holding fine cell `fine` of a grid with `cells` (even) a face edge. */
export function coarseCellOf(cells: number, fine: number): number {
  const perFace = cells * cells;
  const face = Math.floor(fine / perFace);
  const rest = fine - face * perFace;
  const j = Math.floor(rest / cells), i = rest - j * cells;
  const half = cells >> 1;
  return (face * half + (j >> 1)) * half + (i >> 1);
}

/** The four fine cells (grid 2·coarse) of coarse cell `cell`, into out; returns 4. */
export function fineCellsOf(coarse: number, cell: number, out: Int32Array): number {
  const perFace = coarse * coarse;
  const face = Math.floor(cell / perFace);
  const rest = cell - face * perFace;
  const j = Math.floor(rest / coarse), i = rest - j * coarse;
  const fine = 2 * coarse;
  let k = 0;
  for (let dj = 0; dj < 2; dj++) for (let di = 0; di < 2; di++) out[k++] = (face * fine + 2 * j + dj) * fine + 2 * i + di;
  return 4;
}

/** The cell (texelIndex of the size-M grid) holding a direction. */
export function cellOfDirection(cells: number, x: number, y: number, z: number): number {
  return directionToTexel(cells, x, y, z);
}

/** The up to 8 cells around `cell` (across face edges; none past a cube corner), into out; returns the count. */
export function cellNeighbours(cells: number, cell: number, out: Int32Array): number {
  const perFace = cells * cells;
  const face = Math.floor(cell / perFace);
  const rest = cell - face * perFace;
  const j = Math.floor(rest / cells), i = rest - j * cells;
  let count = 0;
  for (let dj = -1; dj <= 1; dj++) {
    for (let di = -1; di <= 1; di++) {
      if (di === 0 && dj === 0) continue;
      const t = seamlessTexelIndex(cells, face, i + di, j + dj);
      if (t >= 0 && t !== cell) out[count++] = t;
    }
  }
  return count;
}

/**
 * Where a cell's light goes (header): writes the unit direction into out. `members` are the
 * cell's painted points (indices into `rho`, 3 per point), `weights` their g²; `occupied` tells
 * whether a cell holds paint.
 */
export function cellLightDirection(
  cells: number, cell: number, members: ArrayLike<number>, rho: Float64Array, weights: Float64Array,
  occupied: (cell: number) => boolean, neighbours: Int32Array, out: Float64Array,
): void {
  let x = 0, y = 0, z = 0;
  for (let k = 0; k < members.length; k++) {
    const m = members[k], w = weights[m];
    x += w * rho[3 * m]; y += w * rho[3 * m + 1]; z += w * rho[3 * m + 2];
  }
  const length = Math.hypot(x, y, z);
  out[0] = x / length; out[1] = y / length; out[2] = z / length;
  if (members.length < 2) return;
  const count = cellNeighbours(cells, cell, neighbours);
  const centres = cubeTexelDirections(cells);
  let ox = 0, oy = 0, oz = 0, empty = 0;
  for (let k = 0; k < count; k++) {
    const t = neighbours[k];
    if (occupied(t)) continue;
    empty++;
    ox += centres[3 * t] - centres[3 * cell];
    oy += centres[3 * t + 1] - centres[3 * cell + 1];
    oz += centres[3 * t + 2] - centres[3 * cell + 2];
  }
  // Empty all round (an isolated cell) or symmetrically: the centroid.
  if (empty === 0 || Math.hypot(ox, oy, oz) < 1e-9) return;
  let best = -1, bestReach = -Infinity;
  for (let k = 0; k < members.length; k++) {
    const m = members[k];
    const reach = ox * rho[3 * m] + oy * rho[3 * m + 1] + oz * rho[3 * m + 2];
    if (reach > bestReach) { bestReach = reach; best = m; }
  }
  out[0] = rho[3 * best]; out[1] = rho[3 * best + 1]; out[2] = rho[3 * best + 2];
}
