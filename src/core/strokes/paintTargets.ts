import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import type { Stroke } from '../formats/Session.ts';
import { StrokeAssignment } from './StrokeAssignment.ts';

/** The painted vertices and the outgoing radiance each should have, in vertex order. */
export interface PaintTargets {
  vertices: Uint32Array;
  /** Target outgoing radiance, linear RGB, 3 per painted vertex. */
  radiance: Float32Array;
  /** Index into the strokes array of the stroke painting each vertex. */
  stroke: Uint32Array;
}

/** Diffuse paint targets of a set of strokes (specular strokes are ignored here). */
export function diffusePaintTargets(mesh: TriangleMesh, strokes: readonly Stroke[]): PaintTargets {
  const assignment = new StrokeAssignment(mesh);
  strokes.forEach((stroke, index) => {
    if (stroke.kind === 'diffuse') assignment.claim(index, stroke);
  });
  return targetsOf(assignment.owner, strokes);
}

export function targetsOf(owner: Int32Array, strokes: readonly Stroke[]): PaintTargets {
  let count = 0;
  for (let v = 0; v < owner.length; v++) if (owner[v] >= 0) count++;
  const vertices = new Uint32Array(count);
  const stroke = new Uint32Array(count);
  const radiance = new Float32Array(3 * count);
  let k = 0;
  for (let v = 0; v < owner.length; v++) {
    const s = owner[v];
    if (s < 0) continue;
    vertices[k] = v;
    stroke[k] = s;
    radiance.set(strokes[s].color, 3 * k);
    k++;
  }
  return { vertices, radiance, stroke };
}
