// "Show strokes": which vertices the strokes paint, as a per-vertex attribute the PRT material
// hatches in each stroke's target colour (prtShading.glsl.ts). Fed from the design's own painted
// targets, so the marks are exactly the vertices the solve is asked to match. A second attribute
// marks the selected stroke's vertices, which the material outlines whether or not strokes show.

import { BufferAttribute, type BufferGeometry } from 'three';
import type { PaintTargets } from '../core/strokes/paintTargets.ts';

export class StrokeOverlay {
  private readonly marks: Float32Array;
  private readonly attribute: BufferAttribute;
  private readonly selection: Float32Array;
  private readonly selectionAttribute: BufferAttribute;
  private marked = new Uint32Array(0);
  private selected: number[] = [];

  constructor(geometry: BufferGeometry, vertexCount: number) {
    this.marks = new Float32Array(4 * vertexCount);
    this.attribute = new BufferAttribute(this.marks, 4);
    geometry.setAttribute('paintMark', this.attribute);
    this.selection = new Float32Array(vertexCount);
    this.selectionAttribute = new BufferAttribute(this.selection, 1);
    geometry.setAttribute('selectMark', this.selectionAttribute);
  }

  /**
   * Marks exactly the vertices in `targets` (rgb: target radiance, a: 1), and as selected those
   * whose `targets.stroke` is `selectedStroke` (−1: none).
   */
  update(targets: PaintTargets | null, selectedStroke = -1): void {
    for (const v of this.marked) this.marks.fill(0, 4 * v, 4 * v + 4);
    for (const v of this.selected) this.selection[v] = 0;
    this.selected = [];
    const vertices = targets?.vertices ?? new Uint32Array(0);
    for (let k = 0; k < vertices.length; k++) {
      const o = 4 * vertices[k];
      this.marks[o] = targets!.radiance[3 * k];
      this.marks[o + 1] = targets!.radiance[3 * k + 1];
      this.marks[o + 2] = targets!.radiance[3 * k + 2];
      this.marks[o + 3] = 1;
      if (selectedStroke >= 0 && targets!.stroke[k] === selectedStroke) {
        this.selection[vertices[k]] = 1;
        this.selected.push(vertices[k]);
      }
    }
    this.marked = vertices.slice();
    this.attribute.needsUpdate = true;
    this.selectionAttribute.needsUpdate = true;
  }

  /** How many vertices are marked as selected (tests and the status bar). */
  get selectedVertexCount(): number {
    return this.selected.length;
  }
}
