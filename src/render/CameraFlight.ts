// A smooth camera move to a stored view (a specular stroke's painting view, core/strokes/paintingView.ts):
// about 0.4 s, eased, orbiting about a moving target — the direction from target to camera turns
// along the great circle (slerp), the distance changes geometrically, target and field of view
// linearly — so the camera never cuts through the model on the way. Any user camera gesture
// (OrbitControls 'start') cancels it where it is.

import type { PerspectiveCamera } from 'three';
import type { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { PaintingView } from '../core/strokes/paintingView.ts';

export const FLIGHT_SECONDS = 0.4;

type V3 = [number, number, number];
const sub = (a: readonly number[], b: readonly number[]): V3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const len = (a: readonly number[]) => Math.hypot(a[0], a[1], a[2]);
const scale = (a: readonly number[], s: number): V3 => [a[0] * s, a[1] * s, a[2] * s];

/** Great-circle interpolation between unit vectors (antipodal: turns about any perpendicular). */
export function slerpUnit(a: readonly number[], b: readonly number[], t: number): V3 {
  const dot = Math.max(-1, Math.min(1, a[0] * b[0] + a[1] * b[1] + a[2] * b[2]));
  const angle = Math.acos(dot);
  if (angle < 1e-9) return [a[0], a[1], a[2]];
  if (Math.PI - angle < 1e-6) {
    // b = −a: go through a perpendicular.
    const p = Math.abs(a[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
    const q = sub(p, scale(a, p[0] * a[0] + p[1] * a[1] + p[2] * a[2]));
    const mid = scale(q, 1 / len(q));
    return t < 0.5 ? slerpUnit(a, mid, 2 * t) : slerpUnit(mid, b, 2 * t - 1);
  }
  const s = Math.sin(angle);
  const wa = Math.sin((1 - t) * angle) / s, wb = Math.sin(t * angle) / s;
  return [wa * a[0] + wb * b[0], wa * a[1] + wb * b[1], wa * a[2] + wb * b[2]];
}

/** The view a fraction t ∈ [0, 1] of the way from `from` to `to` (see the header); t = 1 is `to`. */
export function interpolateView(from: PaintingView, to: PaintingView, t: number): PaintingView {
  if (t >= 1) return { position: [...to.position], target: [...to.target], up: [...to.up], fov: to.fov };
  const target = from.target.map((x, k) => x + (to.target[k] - x) * t) as V3;
  const a = sub(from.position, from.target), b = sub(to.position, to.target);
  const la = len(a), lb = len(b);
  const direction = slerpUnit(scale(a, 1 / la), scale(b, 1 / lb), t);
  const distance = la * (lb / la) ** t;
  const up = slerpUnit(scale(from.up, 1 / len(from.up)), scale(to.up, 1 / len(to.up)), t);
  return {
    position: [target[0] + distance * direction[0], target[1] + distance * direction[1], target[2] + distance * direction[2]],
    target,
    up,
    fov: from.fov + (to.fov - from.fov) * t,
  };
}

/** Smoothstep easing: zero speed at both ends. */
export function ease(t: number): number {
  const x = Math.max(0, Math.min(1, t));
  return x * x * (3 - 2 * x);
}

export class CameraFlight {
  private frame = 0;
  private running = false;
  /** Called after every step (the viewport renders on it). */
  onStep: (() => void) | null = null;

  constructor(
    private readonly camera: PerspectiveCamera,
    private readonly controls: OrbitControls,
  ) {
    controls.addEventListener('start', () => this.cancel());
  }

  get flying(): boolean {
    return this.running;
  }

  /** The camera as a view. */
  current(): PaintingView {
    const c = this.camera;
    return {
      position: c.position.toArray() as V3,
      target: this.controls.target.toArray() as V3,
      up: c.up.toArray() as V3,
      fov: c.fov,
    };
  }

  /** Puts the camera at `view` now. */
  set(view: PaintingView): void {
    const c = this.camera;
    c.position.fromArray(view.position);
    c.up.fromArray(view.up).normalize();
    if (c.fov !== view.fov) {
      c.fov = view.fov;
      c.updateProjectionMatrix();
    }
    this.controls.target.fromArray(view.target);
    this.controls.update();
  }

  /** Flies to `view` in `seconds`; resolves when there (true) or cancelled (false). */
  flyTo(view: PaintingView, seconds = FLIGHT_SECONDS): Promise<boolean> {
    this.cancel();
    const from = this.current();
    const started = performance.now();
    this.running = true;
    return new Promise((resolve) => {
      const step = () => {
        if (!this.running) return resolve(false);
        const t = seconds > 0 ? (performance.now() - started) / (1000 * seconds) : 1;
        this.set(interpolateView(from, view, ease(t)));
        this.onStep?.();
        if (t >= 1) {
          this.running = false;
          resolve(true);
        } else this.frame = requestAnimationFrame(step);
      };
      this.cancelled = () => resolve(false);
      step();
    });
  }

  private cancelled: (() => void) | null = null;

  cancel(): void {
    if (!this.running) return;
    this.running = false;
    cancelAnimationFrame(this.frame);
    this.cancelled?.();
    this.cancelled = null;
  }
}
