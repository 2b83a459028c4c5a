// The path-traced preview's states (the checkbox Path-traced preview; render/PathTracedPreview.ts):
//
//   off ──enable──▶ settling ──(nothing changed for SETTLE_MS, no pointer held)──▶ tracing
//                      ▲                                                              │
//                      └──────── changed(...) / a pointer pressed on the viewport ────┘
//
// While settling the viewport shows the real-time view (painting, orbiting and every solve stay as
// they are); on entering tracing, what changed meanwhile (the model, the material, and the
// environment when a change said so) is handed to the tracer and it starts over from the camera
// as it is. The environment
// is the one Export writes, so the preview is what a path tracer makes of the exported file.
// Emits 'change' when the state or the sample count changes (the readout, Export image), and
// 'failed' (the message) when the tracer cannot run here — the mode is off then.

import type { BufferGeometry } from 'three';
import type { RGBImage } from '../core/specular/cubeLayouts.ts';
import type { PathTracerMaterial } from '../render/pathTracerMaterial.ts';
import { MAX_TRACED_SAMPLES, type Viewport } from '../render/Viewport.ts';
import { Emitter } from './Emitter.ts';

/** Quiet time after the last change before tracing starts again (a drag's pauses are shorter). */
export const SETTLE_MS = 400;

export type PathTracedState = 'off' | 'settling' | 'tracing';

export interface PathTracedSources {
  /** The shown model's geometry (null before there is one). */
  geometry(): BufferGeometry | null;
  /** The designed environment as Export writes it: lat-long, world frame. */
  environment(): RGBImage;
  material(): PathTracerMaterial;
}

export interface PathTracedEvents {
  /** The state or the sample count shown changed. */
  change: PathTracedState;
  /** The tracer could not start (the message); the mode is off again. */
  failed: string;
}

export class PathTracedMode extends Emitter<PathTracedEvents> {
  private current: PathTracedState = 'off';
  private environmentStale = true;
  private tracedGeometry: BufferGeometry | null = null;
  private tracedMaterial = '';
  private timer: ReturnType<typeof setTimeout> | null = null;
  private pressed = false;
  private shownSamples = -1;
  /** Which start the sample watch belongs to (a restart begins a new one). */
  private watch = 0;
  private exposure = 0;

  constructor(private readonly viewport: Viewport, private readonly sources: PathTracedSources) {
    super();
    const canvas = viewport.canvas;
    canvas.addEventListener('pointerdown', () => {
      this.pressed = true;
      this.interrupt();
    });
    const release = () => {
      if (!this.pressed) return;
      this.pressed = false;
      this.interrupt();
    };
    window.addEventListener('pointerup', release);
    window.addEventListener('pointercancel', release);
  }

  get state(): PathTracedState {
    return this.current;
  }

  /** Whole samples per pixel traced since the last start (0 unless tracing). */
  get samples(): number {
    return this.current === 'tracing' ? this.viewport.tracedPreview?.samples ?? 0 : 0;
  }

  setEnabled(on: boolean): void {
    if (on === (this.current !== 'off')) return;
    if (on) {
      this.enter('settling');
      this.schedule();
    } else {
      this.clearTimer();
      this.viewport.setTracing(false);
      this.enter('off');
    }
  }

  /** The display's exposure (EV), applied at once: the render is linear. */
  setExposure(ev: number): void {
    this.exposure = ev;
    this.viewport.tracedPreview?.setExposure(ev);
    if (this.current !== 'off') this.viewport.requestRender();
  }

  /**
   * Something the preview shows may have changed: the environment (a solve, a rotation), or the
   * view, the model or the material (read again at the restart: nothing to say but that).
   */
  changed(what: 'environment' | 'view'): void {
    if (what === 'environment') this.environmentStale = true;
    this.interrupt();
  }

  /** The linear render so far and its coverage (null unless tracing). */
  radiance(): { image: RGBImage; alpha: Float32Array } | null {
    return this.current === 'tracing' ? this.viewport.tracedPreview?.readRadiance() ?? null : null;
  }

  private interrupt(): void {
    if (this.current === 'off') return;
    if (this.current === 'tracing') {
      this.viewport.setTracing(false);
      this.enter('settling');
    }
    this.schedule();
  }

  private schedule(): void {
    this.clearTimer();
    if (this.pressed) return; // (the release schedules)
    this.timer = setTimeout(() => {
      this.timer = null;
      void this.start();
    }, SETTLE_MS);
  }

  private async start(): Promise<void> {
    if (this.current !== 'settling' || !this.sources.geometry()) return;
    try {
      const preview = await this.viewport.pathTraced();
      // (the first time the module loads: the view may have moved meanwhile, or the mode gone off)
      const geometry = this.sources.geometry();
      if (this.current !== 'settling' || this.timer !== null || this.pressed || !geometry) return;
      const camera = this.viewport.camera;
      if (geometry !== this.tracedGeometry) preview.setGeometry(geometry, camera);
      this.tracedGeometry = geometry;
      const material = this.sources.material();
      const materialKey = JSON.stringify(material);
      if (materialKey !== this.tracedMaterial) preview.setMaterial(material);
      this.tracedMaterial = materialKey;
      if (this.environmentStale) preview.setEnvironment(this.sources.environment());
      this.environmentStale = false;
      preview.setExposure(this.exposure);
      preview.restart(camera);
    } catch (error) {
      this.tracedGeometry = null; // (built again on the next try)
      this.enter('off');
      this.emit('failed', (error as Error).message);
      return;
    }
    this.viewport.setTracing(true);
    this.enter('tracing');
    this.watchSamples(++this.watch);
  }

  /** Reports the sample count as it grows (once a frame while this start's trace runs). */
  private watchSamples(watch: number): void {
    if (this.current !== 'tracing' || watch !== this.watch) return;
    const samples = this.samples;
    if (samples !== this.shownSamples) {
      this.shownSamples = samples;
      this.emit('change', this.current);
    }
    if (samples < MAX_TRACED_SAMPLES) requestAnimationFrame(() => this.watchSamples(watch));
  }

  private enter(state: PathTracedState): void {
    this.current = state;
    this.shownSamples = -1;
    this.emit('change', state);
  }

  private clearTimer(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
  }
}
