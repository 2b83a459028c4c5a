// The Rotate lighting tool (paper §3.2): a left-drag that starts on the model grabs the light
// there — a highlight, a shadow — and turns the whole environment so that it follows the cursor
// (RotationDrag does the turning). The host hears about motion at most once per animation frame,
// with the surface under the latest pointer position; positions off the model are skipped. The
// release makes one undo step; Esc (cancel) puts the rotation back.
//
// Like the other tools, the listeners sit on the viewport's container in the capture phase, so a
// left press is kept from OrbitControls (right-drag and Alt+left-drag still orbit).

import type { SurfaceHit } from '../../render/SurfacePicker.ts';

export interface RotateHost {
  /** Why the tool cannot grab the light right now (no light transport yet), or null. */
  blocker(): string | null;
  pick(clientX: number, clientY: number): SurfaceHit | null;
  /** A press on the model: grab the light at `hit`; false when that is not possible. */
  begin(hit: SurfaceHit): boolean;
  /** The cursor is over `hit` (at most once per frame). */
  moveTo(hit: SurfaceHit): void;
  /** Released (keep) or cancelled. */
  end(keep: boolean): void;
  /** A press that grabbed nothing, with why. */
  refused(reason: 'missed' | 'blocked'): void;
}

export class RotateLightingTool {
  active = false;
  private gesture: { pointerId: number; x: number; y: number; moved: boolean } | null = null;
  private frameQueued = false;

  constructor(
    container: HTMLElement,
    private readonly canvas: HTMLCanvasElement,
    private readonly host: RotateHost,
  ) {
    container.addEventListener('pointerdown', (e) => this.down(e), { capture: true });
    container.addEventListener('pointermove', (e) => this.move(e), { capture: true });
    container.addEventListener('pointerup', (e) => this.up(e, true), { capture: true });
    container.addEventListener('pointercancel', (e) => this.up(e, false), { capture: true });
  }

  get dragging(): boolean {
    return this.gesture !== null;
  }

  /** Esc during a drag: the lighting goes back to where it was at the press. */
  cancel(): boolean {
    const g = this.gesture;
    if (!g) return false;
    this.gesture = null;
    if (this.canvas.hasPointerCapture(g.pointerId)) this.canvas.releasePointerCapture(g.pointerId);
    this.host.end(false);
    return true;
  }

  private down(e: PointerEvent): void {
    if (!this.active || e.button !== 0 || e.altKey || e.target !== this.canvas || this.gesture) return;
    e.stopPropagation();
    e.preventDefault();
    this.canvas.focus({ preventScroll: true });
    if (this.host.blocker()) {
      this.host.refused('blocked');
      return;
    }
    const hit = this.host.pick(e.clientX, e.clientY);
    if (!hit) {
      this.host.refused('missed');
      return;
    }
    if (!this.host.begin(hit)) return;
    this.gesture = { pointerId: e.pointerId, x: e.clientX, y: e.clientY, moved: false };
    this.canvas.setPointerCapture(e.pointerId);
  }

  private move(e: PointerEvent): void {
    const g = this.gesture;
    if (!g || e.pointerId !== g.pointerId) return;
    e.stopPropagation();
    g.x = e.clientX;
    g.y = e.clientY;
    g.moved = true;
    this.queueFrame();
  }

  private up(e: PointerEvent, released: boolean): void {
    const g = this.gesture;
    if (!g || e.pointerId !== g.pointerId) return;
    e.stopPropagation();
    if (released && (g.moved || e.clientX !== g.x || e.clientY !== g.y)) {
      g.x = e.clientX;
      g.y = e.clientY;
      this.flush(g);
    }
    this.gesture = null;
    if (this.canvas.hasPointerCapture(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId);
    this.host.end(released);
  }

  private queueFrame(): void {
    if (this.frameQueued) return;
    this.frameQueued = true;
    requestAnimationFrame(() => {
      this.frameQueued = false;
      const g = this.gesture;
      if (g?.moved) this.flush(g);
    });
  }

  /** The latest position, if it is over the model (a move off it does nothing). */
  private flush(g: { x: number; y: number; moved: boolean }): void {
    g.moved = false;
    const hit = this.host.pick(g.x, g.y);
    if (hit) this.host.moveTo(hit);
  }
}
