// Which stroke paints each vertex (paper §3.1: "the radiance of each mesh vertex is determined by
// the nearest stroke"). A vertex is painted by a stroke when it lies within the stroke's radius of
// its surface path (Euclidean, model units) or is listed in its `vertices`; among several, the
// nearest wins, and on a tie the later stroke (painted on top).

import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import type { Stroke } from '../formats/Session.ts';
import { VertexGridLevels, isSurfaceVertex } from './VertexGrid.ts';
import { surfacePointPosition } from './surfacePoint.ts';
import { StrokeError } from './StrokeError.ts';

/** Called when vertex `v` changes owner; `previous` is −1 when it was unpainted. */
export type OwnerChange = (v: number, previous: number) => void;

export class StrokeAssignment {
  /** Index of the stroke painting each vertex, −1 where none does. */
  readonly owner: Int32Array;
  /** Distance from each painted vertex to its owner's path. */
  readonly distance: Float32Array;
  private readonly grids: VertexGridLevels;
  private readonly a = new Float64Array(3);
  private readonly b = new Float64Array(3);

  constructor(private readonly mesh: TriangleMesh) {
    const count = mesh.positions.length / 3;
    this.owner = new Int32Array(count).fill(-1);
    this.distance = new Float32Array(count).fill(Infinity);
    this.grids = new VertexGridLevels(mesh);
  }

  clear(): void {
    this.owner.fill(-1);
    this.distance.fill(Infinity);
  }

  /** Stroke `index` claims what it paints; only path points from `fromPoint` on are new. */
  claim(index: number, stroke: Stroke, onChange?: OwnerChange, fromPoint = 0): void {
    if (stroke.vertices) this.claimVertices(index, stroke, onChange);
    if (stroke.path) this.claimPath(index, stroke, fromPoint, onChange);
  }

  private offer(index: number, v: number, d: number, onChange?: OwnerChange): void {
    const previous = this.owner[v];
    if (previous === index) {
      if (d < this.distance[v]) this.distance[v] = d;
    } else if (d < this.distance[v] || (d === this.distance[v] && index > previous)) {
      this.owner[v] = index;
      this.distance[v] = d;
      onChange?.(v, previous);
    }
  }

  private claimVertices(index: number, stroke: Stroke, onChange?: OwnerChange): void {
    const count = this.owner.length;
    for (const v of stroke.vertices!) {
      if (!Number.isInteger(v) || v < 0 || v >= count) throw new StrokeError(stroke.id, `vertices: ${v} is not a vertex of this mesh (it has ${count})`);
      // Unreferenced vertices are not on the surface: no transfer, nothing to paint.
      if (isSurfaceVertex(this.mesh.normals, v)) this.offer(index, v, 0, onChange);
    }
  }

  private claimPath(index: number, stroke: Stroke, fromPoint: number, onChange?: OwnerChange): void {
    const path = stroke.path!;
    const radius = stroke.radius;
    if (radius === undefined || !(radius > 0)) throw new StrokeError(stroke.id, `radius: a path needs a positive radius, got ${radius}`);
    const faceCount = this.mesh.indices.length / 3;
    const grid = this.grids.forRadius(radius);
    const visit = (v: number, d: number) => this.offer(index, v, d, onChange);
    // The segment ending at point k is new when k ≥ fromPoint (it joins the old end to the new part).
    const first = Math.max(0, fromPoint - 1);
    for (let k = first; k < path.length; k++) {
      const point = path[k];
      if (!Number.isInteger(point.face) || point.face < 0 || point.face >= faceCount) {
        throw new StrokeError(stroke.id, `path[${k}].face: ${point.face} is not a face of this mesh (it has ${faceCount})`);
      }
      surfacePointPosition(this.mesh, point, this.b);
      if (k === first) grid.forEachNearSegment(this.b, this.b, radius, visit);
      else grid.forEachNearSegment(this.a, this.b, radius, visit);
      this.a.set(this.b);
    }
  }
}
