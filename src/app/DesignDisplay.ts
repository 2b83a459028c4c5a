// What the engine shows of a design, in the viewport: the model, its albedo and transfer, the
// lighting on the model and the corner sphere, the painted marks with the selected stroke
// outlined, and the specular light (prefiltered coarsely while it is live). The engine decides
// what to show; this is the one place that knows how the viewport takes it.

import type { DesignLighting } from '../core/design/DesignLighting.ts';
import type { Quaternion, Vec3 } from '../core/math/geometry.ts';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import type { SpecularLighting } from '../core/specular/SpecularLighting.ts';
import type { PaintTargets } from '../core/strokes/paintTargets.ts';
import type { ModelView, Viewport } from '../render/Viewport.ts';

export class DesignDisplay {
  /** The model on screen (picker, overlay, size), or null before the first. */
  view: ModelView | null = null;
  private readonly viewport: Viewport;

  constructor(viewport: Viewport) {
    this.viewport = viewport;
  }

  /** Another model: it replaces the last (and its specular light); `frame`: the camera frames it. */
  showModel(mesh: TriangleMesh, frame: boolean): void {
    this.view = this.viewport.setModel(mesh);
    if (frame) this.viewport.frameModel();
    this.viewport.setSpecular(null);
  }

  setAlbedo(albedo: Vec3): void {
    this.viewport.material.setAlbedo(albedo);
  }

  /** The transfer texture (V × bands² floats); throws when the GPU cannot hold it. */
  setTransfer(transfer: Float32Array, bands: number, vertexCount: number): void {
    this.viewport.material.setTransfer(transfer, bands, vertexCount);
  }

  /** The diffuse lighting on the model and the corner sphere, with the marks. */
  showLighting(lighting: DesignLighting, targets: PaintTargets | null, selected: number): void {
    this.viewport.material.setLighting(lighting.coefficients, lighting.bands);
    this.viewport.corner.setLighting(lighting.coefficients, lighting.bands);
    this.showMarks(targets, selected);
  }

  /** The painted vertices' marks; `selected`: the index of the stroke outlined, or −1. */
  showMarks(targets: PaintTargets | null, selected: number): void {
    this.view?.overlay.update(targets, selected);
    this.viewport.requestRender();
  }

  /** How many vertices the outlined stroke paints now. */
  get selectedVertexCount(): number {
    return this.view?.overlay.selectedVertexCount ?? 0;
  }

  /** The specular light; `preview`: a coarse prefilter (while it changes live). */
  showSpecular(lighting: SpecularLighting | null, preview = false): void {
    this.viewport.setSpecular(lighting, { preview });
  }

  turnSpecular(rotation: Quaternion): void {
    this.viewport.setSpecularRotation(rotation);
  }

  /** The camera's position in model coordinates (the eye a grabbed highlight is seen from). */
  get eye(): Vec3 {
    return this.viewport.camera.position.toArray();
  }
}
