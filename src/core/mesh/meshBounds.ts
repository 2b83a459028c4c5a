// The axis-aligned box around a mesh's vertices.

import type { TriangleMesh } from './TriangleMesh.ts';

export interface Bounds {
  lo: [number, number, number];
  hi: [number, number, number];
}

/** The box around the mesh's vertices (lo > hi, infinite, when it has none). */
export function meshBounds(mesh: Pick<TriangleMesh, 'positions'>): Bounds {
  const p = mesh.positions;
  const lo: [number, number, number] = [Infinity, Infinity, Infinity], hi: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      if (p[i + k] < lo[k]) lo[k] = p[i + k];
      if (p[i + k] > hi[k]) hi[k] = p[i + k];
    }
  }
  return { lo, hi };
}

/** The length of the box's diagonal (0 without vertices). */
export function boundsDiagonal({ lo, hi }: Bounds): number {
  return lo[0] <= hi[0] ? Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) : 0;
}
