// Shadow catcher (the checkbox, and Ground height / pitch / roll): an invisible ground under the
// model that darkens the photograph by the ratio of the irradiance it receives with the model to
// without it under the designed light (shadowCatcher.ts, differential rendering). The settings are
// the design's (session `ground`, one undo step a change); the ground's transfer is computed in a
// worker for each placement (progress in the status bar, painting goes on) while the ground shown
// before stays, and the ratio follows every solve and every turn of the light.

import { groundNormal, groundPlane, shadowRatio } from '../core/compositing/shadowCatcher.ts';
import type { DesignLighting } from '../core/design/DesignLighting.ts';
import type { GroundSettings } from '../core/formats/Session.ts';
import { boundsDiagonal, meshBounds } from '../core/mesh/meshBounds.ts';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import type { Viewport } from '../render/Viewport.ts';
import type { DesignEdit } from './DesignDocument.ts';
import type { DesignEngine } from './DesignEngine.ts';
import type { DesignState } from './DesignState.ts';
import type { Controls } from './ui/dom.ts';
import type { StatusBar } from './ui/StatusBar.ts';
import type { GroundTransferRequest } from '../workers/groundTransferWorker.ts';

/** Rays per ground vertex: the catcher's shadow is soft (SH), so fewer than the model's own. */
const GROUND_SAMPLES = 512;
/** SH bands of the ground's transfer (the solve's largest; fewer are its prefix). */
const GROUND_BANDS = 8;
/** A slider's pause before its placement is computed (a drag's steps come faster). */
const PLACE_DELAY_MS = 120;
/** Ground height's range, ± this fraction of the model's bounding-box diagonal. */
const HEIGHT_RANGE = 0.5;
/** Ground height's steps a diagonal. */
const HEIGHT_STEPS = 400;

const NO_GROUND: GroundSettings = { shadowCatcher: false, height: 0, pitch: 0, roll: 0 };

export interface ShadowCatchingHost {
  readonly status: StatusBar;
  readonly viewport: Viewport;
  readonly engine: DesignEngine;
  readonly controls: Pick<Controls, 'shadowCatcher' | 'groundHeight' | 'groundHeightValue' | 'groundPitch' | 'groundPitchValue' | 'groundRoll' | 'groundRollValue'>;
  state(): DesignState | null;
  commit(edit: DesignEdit): Promise<void>;
}

/** A ground placed: the mesh, and its transfer once computed. */
interface PlacedGround {
  model: TriangleMesh;
  key: string;
  mesh: TriangleMesh;
  normal: [number, number, number];
  transfer: Float32Array | null;
}

const placementKey = (g: GroundSettings) => `${g.height} ${g.pitch} ${g.roll}`;

export class ShadowCatching {
  /** The ground on screen (its transfer known), and the one being computed. */
  private shown: PlacedGround | null = null;
  private pending: PlacedGround | null = null;
  private worker: Worker | null = null;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private lighting: DesignLighting | null = null;

  constructor(private readonly host: ShadowCatchingHost) {
    const ui = host.controls;
    ui.shadowCatcher.addEventListener('change', () => this.commit());
    for (const slider of [ui.groundHeight, ui.groundPitch, ui.groundRoll]) {
      slider.addEventListener('input', () => {
        const state = host.state();
        if (!state) return;
        const settings = this.fromControls();
        this.showValues(settings);
        this.clearTimer();
        this.timer = setTimeout(() => this.place(settings, state.model.mesh), PLACE_DELAY_MS);
      });
      slider.addEventListener('change', () => this.commit());
    }
    host.engine.on('solved', (report) => this.light(report.lighting));
    host.engine.on('rotated', (lighting) => this.light(lighting));
  }

  /** The document's state is on screen: its ground settings in the controls and the view. */
  show(state: DesignState): void {
    const ground = state.session.ground ?? NO_GROUND;
    const ui = this.host.controls;
    const diagonal = boundsDiagonal(meshBounds(state.model.mesh)) || 1;
    // Whole steps either side of 0, so that 0 (the lowest point) is on the slider's grid.
    const step = diagonal / HEIGHT_STEPS, steps = Math.ceil(Math.max(HEIGHT_RANGE * diagonal, Math.abs(ground.height)) / step);
    ui.groundHeight.min = String(-steps * step);
    ui.groundHeight.max = String(steps * step);
    ui.groundHeight.step = String(step);
    ui.shadowCatcher.checked = ground.shadowCatcher;
    ui.groundHeight.value = String(ground.height);
    ui.groundPitch.value = String(ground.pitch);
    ui.groundRoll.value = String(ground.roll);
    for (const slider of [ui.groundHeight, ui.groundPitch, ui.groundRoll]) slider.disabled = !ground.shadowCatcher;
    this.showValues(ground);
    this.clearTimer();
    this.place(ground, state.model.mesh);
  }

  /** The controls' settings as a design edit (one undo step). */
  private commit(): void {
    this.clearTimer();
    if (this.host.state()) void this.host.commit({ kind: 'ground', ground: this.fromControls() });
  }

  private fromControls(): GroundSettings {
    const ui = this.host.controls;
    return { shadowCatcher: ui.shadowCatcher.checked, height: Number(ui.groundHeight.value), pitch: Number(ui.groundPitch.value), roll: Number(ui.groundRoll.value) };
  }

  private showValues(ground: GroundSettings): void {
    const ui = this.host.controls;
    ui.groundHeightValue.textContent = String(Number(ground.height.toPrecision(3)));
    ui.groundPitchValue.textContent = `${ground.pitch}°`;
    ui.groundRollValue.textContent = `${ground.roll}°`;
  }

  /** Shows the ground for `settings` under `model`: at once if it is the one shown, else once its transfer is computed. */
  private place(settings: GroundSettings, model: TriangleMesh): void {
    const { host } = this;
    if (!settings.shadowCatcher) {
      this.cancel();
      this.shown = null;
      host.viewport.setShadowCatcher(null);
      this.shownKey('off');
      return;
    }
    if (this.shown && this.shown.model !== model) {
      this.shown = null; // (another model's ground is no guide to this one's)
      host.viewport.setShadowCatcher(null);
    }
    const key = placementKey(settings);
    const same = (g: PlacedGround | null) => g?.model === model && g.key === key;
    if (same(this.pending)) return;
    if (same(this.shown)) {
      this.cancel();
      return;
    }
    this.cancel();
    const mesh = groundPlane(model, settings);
    const ground: PlacedGround = { model, key, mesh, normal: groundNormal(settings.pitch, settings.roll), transfer: null };
    this.pending = ground;
    host.status.show('Shadow catcher: computing the ground\'s shadow…', 'busy');
    const worker = new Worker(new URL('../workers/groundTransferWorker.ts', import.meta.url), { type: 'module' });
    this.worker = worker;
    worker.onmessage = (event: MessageEvent<{ transfer?: Float32Array; error?: string }>) => {
      worker.terminate();
      if (this.worker !== worker) return;
      this.worker = null;
      this.pending = null;
      if (!event.data.transfer) {
        host.status.error(`Shadow catcher: the ground's shadow could not be computed (${event.data.error ?? 'unknown error'}).`);
        return;
      }
      ground.transfer = event.data.transfer;
      this.shown = ground;
      host.viewport.setShadowCatcher(mesh);
      this.update();
      this.shownKey(key);
      host.status.show(host.state()?.plate ? 'Shadow catcher on: the model\'s shadow darkens the photograph under it.' : 'Shadow catcher on: it darkens the photograph under the model — open a background to see it.');
    };
    const request: GroundTransferRequest = { model, ground: mesh, options: { bands: GROUND_BANDS, samples: GROUND_SAMPLES, shadows: true } };
    worker.postMessage(request);
  }

  /** The placement on screen ("off", or "height pitch roll") on the checkbox's `data-shown`, for tests and tools that watch the view. */
  private shownKey(key: string): void {
    this.host.controls.shadowCatcher.dataset.shown = key;
  }

  /** Stops computing a ground not yet shown (the one shown stays). */
  private cancel(): void {
    this.worker?.terminate();
    this.worker = null;
    this.pending = null;
  }

  private clearTimer(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
  }

  private light(lighting: DesignLighting): void {
    this.lighting = lighting;
    this.update();
  }

  /** The ratio under the light shown now. */
  private update(): void {
    const { shown, lighting } = this;
    if (!shown?.transfer || !lighting) return;
    this.host.viewport.setShadowRatio(shadowRatio(shown.transfer, lighting.bands, lighting.coefficients, shown.normal, GROUND_BANDS * GROUND_BANDS));
  }
}
