// Pointer gestures on the canvas. CapturedPointer is the press every tool's gesture starts with:
// the pressed pointer captured, its later events told from other pointers', let go once. On it,
// PointerDrag is a drag whose moves are batched to animation frames: each move of the held pointer
// records its latest position and, at most once an animation frame, `onFrame` gets it; `finish`
// (its pointerup or pointercancel) and `cancel` (Esc) let the pointer go. The drags that turn the
// light (RotateLightingTool, CornerTrackball) are one each; what a position means is theirs. The
// brushes (every coalesced position counts) and Select stroke (a press that becomes a drag past a
// threshold) hold a CapturedPointer themselves.

import { FrameBatch } from '../../render/FrameBatch.ts';

export class CapturedPointer {
  private pointerId: number | null = null;
  private readonly canvas: HTMLCanvasElement;

  constructor(canvas: HTMLCanvasElement) {
    this.canvas = canvas;
  }

  /** Captures `e`'s pointer: its moves and release come to the canvas wherever it goes. */
  capture(e: PointerEvent): void {
    this.pointerId = e.pointerId;
    this.canvas.setPointerCapture(e.pointerId);
  }

  /** Whether `e` is the held pointer's. */
  owns(e: PointerEvent): boolean {
    return this.pointerId !== null && e.pointerId === this.pointerId;
  }

  /** Lets the held pointer go; false when none was held. */
  release(): boolean {
    const id = this.pointerId;
    if (id === null) return false;
    this.pointerId = null;
    if (this.canvas.hasPointerCapture(id)) this.canvas.releasePointerCapture(id);
    return true;
  }
}

export interface DragPosition<T> {
  x: number;
  y: number;
  /** Moved since `onFrame` last saw it. */
  moved: boolean;
  /** The tool's own state of this drag. */
  data: T;
}

export class PointerDrag<T> {
  private held: DragPosition<T> | null = null;
  private readonly pointer: CapturedPointer;
  private readonly frame: FrameBatch;

  constructor(canvas: HTMLCanvasElement, onFrame: (drag: DragPosition<T>) => void) {
    this.pointer = new CapturedPointer(canvas);
    this.frame = new FrameBatch(() => {
      const held = this.held;
      if (held?.moved) {
        held.moved = false;
        onFrame(held);
      }
    });
  }

  get active(): boolean {
    return this.held !== null;
  }

  start(e: PointerEvent, data: T): void {
    this.held = { x: e.clientX, y: e.clientY, moved: false, data };
    this.pointer.capture(e);
  }

  /** A move: true when it is the held pointer's (recorded, a frame asked for). */
  move(e: PointerEvent): boolean {
    const held = this.held;
    if (!held || !this.pointer.owns(e)) return false;
    held.x = e.clientX;
    held.y = e.clientY;
    held.moved = true;
    this.frame.request();
    return true;
  }

  /**
   * The held pointer's pointerup or pointercancel: lets it go and returns the drag, with the
   * event's position and whether it differs from the one `onFrame` saw last; null for another pointer.
   */
  finish(e: PointerEvent): DragPosition<T> | null {
    const held = this.held;
    if (!held || !this.pointer.owns(e)) return null;
    this.held = null;
    this.pointer.release();
    const moved = held.moved || e.clientX !== held.x || e.clientY !== held.y;
    return { x: e.clientX, y: e.clientY, moved, data: held.data };
  }

  /** Lets the pointer go without a last position; false when no drag was held. */
  cancel(): boolean {
    if (!this.held) return false;
    this.held = null;
    return this.pointer.release();
  }
}
