// The Diffuse brush (paper §3.1): a left-drag on the model draws a stroke; each pointer position is
// projected onto the surface and kept as a SurfacePoint of the stroke's path. Positions over
// nothing are skipped; a stroke that never touches the model is dropped. The host hears about the
// growing stroke at most once per animation frame, so painting never queues work behind itself.
//
// The listeners sit on the viewport's container in the capture phase: they see a press before
// OrbitControls (on the canvas) does, and keep it from the camera when it paints. Alt+left,
// right and middle buttons go through to the camera.

import type { Stroke } from '../../core/formats/Session.ts';
import type { Quaternion, Vec3 } from '../../core/math/geometry.ts';
import type { SurfaceHit } from '../../render/SurfacePicker.ts';
import { FrameBatch } from '../../render/FrameBatch.ts';
import { CapturedPointer } from './PointerDrag.ts';

export interface BrushHost {
  /** Why painting is impossible right now, or null. */
  paintBlocker(): string | null;
  pick(clientX: number, clientY: number): SurfaceHit | null;
  /** Brush radius in model units. */
  radius(): number;
  /** Target radiance of the brush (linear RGB). */
  color(): Vec3;
  /** The lighting rotation a new stroke is painted under, when it is not the identity. */
  rotation(): Quaternion | undefined;
  newStrokeId(): string;
  /** The stroke being drawn, once it has at least one point; a fresh object each time. */
  strokeChanged(stroke: Stroke): void;
  /** The drag ended; null with the reason when it painted nothing (missed the model, or refused). */
  strokeEnded(stroke: Stroke | null, reason: 'missed' | 'refused'): void;
  /** The surface under the pointer (for the brush outline), or null. */
  hover(hit: SurfaceHit | null): void;
}

/** Screen gap (CSS px) above which positions between two pointer events are sampled too. */
const SCREEN_STEP_PX = 6;
const MAX_FILL_SAMPLES = 16;
/** A new path point is kept once it is this many brush radii from the last one. */
const MIN_SPACING = 0.25;

export class DiffuseBrushTool {
  active = true;
  private stroke: Stroke | null = null;
  private readonly pointer: CapturedPointer;
  private last: { x: number; y: number } | null = null;
  private lastPosition: SurfaceHit['position'] | null = null;
  /** Once a frame: the stroke so far to the host (when it grew), and the hover outline. */
  private readonly frame = new FrameBatch(() => this.onFrame());
  private dirty = false;
  private hoverEvent: PointerEvent | null = null;

  constructor(
    container: HTMLElement,
    private readonly canvas: HTMLCanvasElement,
    private readonly host: BrushHost,
  ) {
    this.pointer = new CapturedPointer(canvas);
    container.addEventListener('pointerdown', (e) => this.down(e), { capture: true });
    container.addEventListener('pointermove', (e) => this.move(e), { capture: true });
    container.addEventListener('pointerup', (e) => this.up(e), { capture: true });
    container.addEventListener('pointercancel', (e) => this.up(e), { capture: true });
    container.addEventListener('pointerleave', () => this.host.hover(null));
  }

  get drawing(): boolean {
    return this.stroke !== null;
  }

  private down(e: PointerEvent): void {
    if (!this.active || e.button !== 0 || e.altKey || e.target !== this.canvas || this.stroke) return;
    e.stopPropagation();
    e.preventDefault();
    this.canvas.focus({ preventScroll: true });
    if (this.host.paintBlocker()) {
      this.host.strokeEnded(null, 'refused');
      return;
    }
    this.stroke = { id: this.host.newStrokeId(), kind: 'diffuse', color: this.host.color(), path: [], radius: this.host.radius() };
    const rotation = this.host.rotation();
    if (rotation) this.stroke.rotation = rotation;
    this.pointer.capture(e);
    this.last = null;
    this.lastPosition = null;
    this.addPosition(e.clientX, e.clientY);
    this.host.hover(null);
  }

  private move(e: PointerEvent): void {
    if (!this.stroke) {
      if (this.active && e.buttons === 0) this.queueHover(e);
      return;
    }
    if (!this.pointer.owns(e)) return;
    e.stopPropagation();
    const events = typeof e.getCoalescedEvents === 'function' ? e.getCoalescedEvents() : [];
    for (const c of events.length ? events : [e]) this.addPosition(c.clientX, c.clientY);
  }

  private up(e: PointerEvent): void {
    if (!this.stroke || !this.pointer.owns(e)) return;
    e.stopPropagation();
    if (e.type === 'pointerup') this.addPosition(e.clientX, e.clientY);
    const stroke = this.stroke;
    this.stroke = null;
    this.pointer.release();
    if (this.dirty) this.flush(stroke);
    this.host.strokeEnded(stroke.path!.length > 0 ? { ...stroke, path: stroke.path!.slice() } : null, 'missed');
  }

  /** Projects one screen position (and, after a jump, the positions between) onto the model. */
  private addPosition(x: number, y: number): void {
    const from = this.last;
    const gap = from ? Math.hypot(x - from.x, y - from.y) : 0;
    const steps = from ? Math.min(MAX_FILL_SAMPLES, Math.max(1, Math.ceil(gap / SCREEN_STEP_PX))) : 1;
    for (let s = 1; s <= steps; s++) {
      const t = s / steps;
      const px = from ? from.x + (x - from.x) * t : x;
      const py = from ? from.y + (y - from.y) * t : y;
      const hit = this.host.pick(px, py);
      if (hit) this.addHit(hit);
    }
    this.last = { x, y };
  }

  private addHit(hit: SurfaceHit): void {
    const stroke = this.stroke!;
    if (this.lastPosition && hit.position.distanceTo(this.lastPosition) < MIN_SPACING * stroke.radius!) return;
    stroke.path!.push(hit.point);
    this.lastPosition = hit.position;
    this.dirty = true;
    this.frame.request();
  }

  private onFrame(): void {
    if (this.stroke && this.dirty) this.flush(this.stroke);
    if (this.hoverEvent) {
      const e = this.hoverEvent;
      this.hoverEvent = null;
      this.host.hover(this.host.pick(e.clientX, e.clientY));
    }
  }

  private flush(stroke: Stroke): void {
    this.dirty = false;
    // A fresh object and path array, so the design can tell what grew since the last call.
    this.host.strokeChanged({ ...stroke, path: stroke.path!.slice() });
  }

  private queueHover(e: PointerEvent): void {
    if (e.target !== this.canvas) return;
    this.hoverEvent = e;
    this.frame.request();
  }
}
