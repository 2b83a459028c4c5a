// The Select stroke tool: a left click on a stroke selects it, a click on bare surface or beside
// the model deselects; a press on a stroke that moves more than a few pixels drags the stroke over
// the surface (the host does the surface walk). A left-drag that starts off every stroke orbits
// the camera, as with the right button. The host hears about drag motion at most once per
// animation frame, with the latest pointer position.
//
// Like the brush, the listeners sit on the viewport's container in the capture phase, so a press
// on a stroke is kept from OrbitControls.

import type { SurfaceHit } from '../../render/SurfacePicker.ts';
import { FrameBatch } from '../../render/FrameBatch.ts';
import { CapturedPointer } from './PointerDrag.ts';

export interface SelectHost {
  pick(clientX: number, clientY: number): SurfaceHit | null;
  /** The stroke painting the surface at `hit`, or null. */
  strokeAt(hit: SurfaceHit): string | null;
  select(id: string | null): void;
  /** A drag of stroke `id` begins at the press; false when it cannot be dragged (nothing happens). */
  dragStart(id: string, press: { hit: SurfaceHit; clientX: number; clientY: number }): boolean;
  dragMove(clientX: number, clientY: number): void;
  /** The drag ended: keep the result (pointer released) or throw it away (cancelled). */
  dragEnd(keep: boolean): void;
  /** Over a stroke or not, for the cursor. */
  hover(overStroke: boolean): void;
}

/** Pointer travel (CSS px) that turns a press into a drag. */
const DRAG_THRESHOLD_PX = 4;

/** A press on a stroke (captured), its drag (captured), or a press beside every stroke (left to the camera). */
type Gesture =
  | { kind: 'pressed'; id: string; hit: SurfaceHit; x: number; y: number }
  | { kind: 'dragging'; x: number; y: number }
  | { kind: 'background'; x: number; y: number; pointerId: number };

export class SelectStrokeTool {
  active = false;
  private gesture: Gesture | null = null;
  /** Once a frame: the stroke's drag to the latest position, and the hover test. */
  private readonly frame = new FrameBatch(() => this.onFrame());
  private moved = false;
  private hoverEvent: PointerEvent | null = null;
  private readonly pointer: CapturedPointer;

  constructor(
    container: HTMLElement,
    private readonly canvas: HTMLCanvasElement,
    private readonly host: SelectHost,
  ) {
    this.pointer = new CapturedPointer(canvas);
    container.addEventListener('pointerdown', (e) => this.down(e), { capture: true });
    container.addEventListener('pointermove', (e) => this.move(e), { capture: true });
    container.addEventListener('pointerup', (e) => this.up(e, true), { capture: true });
    container.addEventListener('pointercancel', (e) => this.up(e, false), { capture: true });
    container.addEventListener('pointerleave', () => this.host.hover(false));
  }

  get dragging(): boolean {
    return this.gesture?.kind === 'dragging';
  }

  /** Esc during a drag: the stroke goes back to where it was. */
  cancel(): boolean {
    if (this.gesture?.kind !== 'dragging') return false;
    this.gesture = null;
    this.pointer.release();
    this.host.dragEnd(false);
    return true;
  }

  private down(e: PointerEvent): void {
    if (!this.active || e.button !== 0 || e.altKey || e.target !== this.canvas || this.gesture) return;
    this.canvas.focus({ preventScroll: true });
    const hit = this.host.pick(e.clientX, e.clientY);
    const id = hit ? this.host.strokeAt(hit) : null;
    if (!hit || !id) {
      // Left to OrbitControls: a drag orbits, a click (no travel) deselects on release.
      this.gesture = { kind: 'background', x: e.clientX, y: e.clientY, pointerId: e.pointerId };
      return;
    }
    e.stopPropagation();
    e.preventDefault();
    this.host.select(id);
    this.gesture = { kind: 'pressed', id, hit, x: e.clientX, y: e.clientY };
    this.pointer.capture(e);
  }

  private move(e: PointerEvent): void {
    const g = this.gesture;
    if (!g) {
      if (this.active && e.buttons === 0 && e.target === this.canvas) this.queueHover(e);
      return;
    }
    if (g.kind === 'background' || !this.pointer.owns(e)) return;
    e.stopPropagation();
    if (g.kind === 'pressed') {
      if (Math.hypot(e.clientX - g.x, e.clientY - g.y) < DRAG_THRESHOLD_PX) return;
      if (!this.host.dragStart(g.id, { hit: g.hit, clientX: g.x, clientY: g.y })) {
        this.gesture = null;
        this.pointer.release();
        return;
      }
      this.gesture = { kind: 'dragging', x: e.clientX, y: e.clientY };
    } else {
      g.x = e.clientX;
      g.y = e.clientY;
    }
    this.moved = true;
    this.frame.request();
  }

  private up(e: PointerEvent, released: boolean): void {
    const g = this.gesture;
    if (!g || (g.kind === 'background' ? e.pointerId !== g.pointerId : !this.pointer.owns(e))) return;
    this.gesture = null;
    if (g.kind === 'background') {
      if (released && Math.hypot(e.clientX - g.x, e.clientY - g.y) < DRAG_THRESHOLD_PX) this.host.select(null);
      return;
    }
    e.stopPropagation();
    this.pointer.release();
    if (g.kind === 'dragging') {
      if (released) this.host.dragMove(e.clientX, e.clientY);
      this.moved = false;
      this.host.dragEnd(released);
    }
  }

  private onFrame(): void {
    const g = this.gesture;
    if (g?.kind === 'dragging' && this.moved) {
      this.moved = false;
      this.host.dragMove(g.x, g.y);
    }
    if (this.hoverEvent) {
      const e = this.hoverEvent;
      this.hoverEvent = null;
      const hit = this.host.pick(e.clientX, e.clientY);
      this.host.hover(hit !== null && this.host.strokeAt(hit) !== null);
    }
  }

  private queueHover(e: PointerEvent): void {
    this.hoverEvent = e;
    this.frame.request();
  }
}
