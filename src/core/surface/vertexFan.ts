// Turning about a mesh vertex through the fan of faces around it. A direction leaving vertex v is
// named by a fan position (face, corner of v in that face, angle): the angle is measured in that
// face's plane from the edge towards corner+1 (counter-clockwise about the face normal, see
// FaceFrame.cornerBasis) and lies in [0, corner angle]. Rotating by δ moves through neighbouring
// faces, spending each face's corner angle in turn; this is the intrinsic ("unrolled") angle
// around the vertex, the measure Polthier & Schmies use for straightest geodesics through a
// vertex ("Straightest Geodesics on Polyhedral Surfaces", 1998, §3): the total angle θ around
// an interior vertex need not be 2π, and a straightest geodesic leaves a vertex with θ/2 on
// either side of it.
//
// Faces joined with opposite vertex orders (MeshTopology.flipped) reverse the sense of the angle;
// `parity` counts such crossings so the caller can keep the same side up.

import type { MeshTopology } from './MeshTopology.ts';
import { FaceFrame } from './FaceFrame.ts';

export interface FanPosition {
  face: number;
  corner: number;
  angle: number;
  /** 1 when the face reached has the opposite vertex order to the face started from. */
  parity: number;
}

const frame = new FaceFrame();
const MAX_FAN_STEPS = 10_000; // far more faces than any real vertex has; stops a corrupt cycle

/**
 * Rotates the fan position (face, corner, angle) by `delta` radians (positive: towards corner+2
 * of the starting face). Returns null when the rotation runs into an open boundary by more than
 * `slack` radians (within it, the position stops on the boundary edge: rounding must not end a
 * walk that runs exactly along a boundary). Each face entered is pushed onto `visited`.
 */
export function rotateAroundVertex(
  topology: MeshTopology, face: number, corner: number, angle: number, delta: number, slack = 1e-9, visited?: number[],
): FanPosition | null {
  const { mesh, neighbour, flipped } = topology;
  const indices = mesh.indices;
  const vertex = indices[3 * face + corner];
  let f = face, c = corner, beta = angle, parity = 0;
  let sense = delta >= 0 ? 1 : -1;
  let remaining = Math.abs(delta);
  for (let step = 0; step < MAX_FAN_STEPS; step++) {
    const gamma = frame.load(mesh, f).cornerAngle(c);
    const room = sense > 0 ? gamma - beta : beta;
    if (remaining <= room) return { face: f, corner: c, angle: beta + sense * remaining, parity };
    remaining -= room;
    // Towards corner+2 the edge (v, p_{c+2}) is crossed, which is edge c+1 (opposite corner c+1).
    const edge = sense > 0 ? (c + 1) % 3 : (c + 2) % 3;
    const other = indices[3 * f + (sense > 0 ? (c + 2) % 3 : (c + 1) % 3)];
    const g = neighbour[3 * f + edge];
    if (g < 0) return remaining <= slack ? { face: f, corner: c, angle: sense > 0 ? gamma : 0, parity } : null;
    parity ^= flipped[3 * f + edge];
    const cg = topology.cornerOf(g, vertex);
    if (cg < 0) return null; // cannot happen for a consistent topology
    f = g;
    c = cg;
    visited?.push(g);
    // Entering across the edge to `other`: when `other` is corner+1 of the new face, the angle
    // starts at 0 and grows; otherwise it starts at the far side and shrinks.
    if (indices[3 * g + ((cg + 1) % 3)] === other) {
      beta = 0;
      sense = 1;
    } else {
      beta = frame.load(mesh, g).cornerAngle(cg);
      sense = -1;
    }
  }
  return null;
}

/** Total angle θ around the vertex at `corner` of `face`; −1 when its fan is open (a boundary vertex). */
export function vertexAngleSum(topology: MeshTopology, face: number, corner: number): number {
  const { mesh, neighbour } = topology;
  const indices = mesh.indices;
  const vertex = indices[3 * face + corner];
  let f = face, c = corner, sense = 1, sum = 0;
  for (let step = 0; step < MAX_FAN_STEPS; step++) {
    sum += frame.load(mesh, f).cornerAngle(c);
    const edge = sense > 0 ? (c + 1) % 3 : (c + 2) % 3;
    const other = indices[3 * f + (sense > 0 ? (c + 2) % 3 : (c + 1) % 3)];
    const g = neighbour[3 * f + edge];
    if (g < 0) return -1;
    if (g === face) return sum;
    const cg = topology.cornerOf(g, vertex);
    if (cg < 0) return -1;
    f = g;
    c = cg;
    sense = indices[3 * g + ((cg + 1) % 3)] === other ? 1 : -1;
  }
  return -1;
}
