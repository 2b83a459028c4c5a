// The Specular brush (paper §3.1): painted like the Diffuse brush — a left-drag lays a surface
// path with a radius — but the stroke is `kind: 'specular'` and carries the eye it was painted
// from (the camera position when the press began, in model coordinates) and the rest of that
// view (core/strokes/paintingView.ts), so the design can back-project it (§4.2) and Select stroke can fly
// the camera back to it. Its colour is the highlight's own radiance, added to the diffuse shading.
// The gesture itself is DiffuseBrushTool's (one implementation of painting); this tool gives it a
// host that turns each stroke it reports into a specular one.

import type { Stroke } from '../../core/formats/Session.ts';
import { DiffuseBrushTool, type BrushHost } from './DiffuseBrushTool.ts';
import { withPaintingView, type PaintingView } from '../../core/strokes/paintingView.ts';

export interface SpecularBrushHost extends BrushHost {
  /** The camera now: the view a stroke started now is painted from. */
  paintingView(): PaintingView;
}

export class SpecularBrushTool {
  private readonly brush: DiffuseBrushTool;
  private view: PaintingView | null = null;

  constructor(container: HTMLElement, canvas: HTMLCanvasElement, host: SpecularBrushHost) {
    this.brush = new DiffuseBrushTool(container, canvas, {
      paintBlocker: () => host.paintBlocker(),
      pick: (x, y) => host.pick(x, y),
      radius: () => host.radius(),
      color: () => host.color(),
      rotation: () => host.rotation(),
      // Asked once per press, as the stroke is created: the moment its eye is taken.
      newStrokeId: () => {
        this.view = host.paintingView();
        return host.newStrokeId();
      },
      strokeChanged: (stroke) => host.strokeChanged(this.specular(stroke)),
      strokeEnded: (stroke, reason) => host.strokeEnded(stroke ? this.specular(stroke) : null, reason),
      hover: (hit) => host.hover(hit),
    });
    this.brush.active = false;
  }

  get active(): boolean {
    return this.brush.active;
  }

  set active(active: boolean) {
    this.brush.active = active;
  }

  get drawing(): boolean {
    return this.brush.drawing;
  }

  private specular(stroke: Stroke): Stroke {
    if (!this.view) throw new Error('specular brush: a stroke without the view it was painted from');
    return withPaintingView(stroke, this.view);
  }
}
