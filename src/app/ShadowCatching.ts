// Shadow catcher (the checkbox): an invisible ground under the model, at its lowest point, that
// darkens the photograph by the ratio of the irradiance it receives with the model to without it
// under the designed light (shadowCatcher.ts, differential rendering). The ground's transfer is
// computed once per model in a worker (progress in the status bar, painting goes on); the ratio
// follows every solve and every turn of the light.

import { groundPlane, shadowRatio } from '../core/compositing/shadowCatcher.ts';
import type { DesignLighting } from '../core/design/DesignLighting.ts';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import type { Viewport } from '../render/Viewport.ts';
import type { DesignEngine } from './DesignEngine.ts';
import type { DesignState } from './DesignState.ts';
import type { StatusBar } from './ui/StatusBar.ts';
import type { GroundTransferRequest } from '../workers/groundTransferWorker.ts';

/** Rays per ground vertex: the catcher's shadow is soft (SH), so fewer than the model's own. */
const GROUND_SAMPLES = 512;
/** SH bands of the ground's transfer (the solve's largest; fewer are its prefix). */
const GROUND_BANDS = 8;

export interface ShadowCatchingHost {
  readonly status: StatusBar;
  readonly viewport: Viewport;
  readonly engine: DesignEngine;
  readonly checkbox: HTMLInputElement;
  state(): DesignState | null;
}

export class ShadowCatching {
  /** The ground of the model it was made for, and its transfer once computed. */
  private ground: { model: TriangleMesh; mesh: TriangleMesh; transfer: Float32Array | null } | null = null;
  private worker: Worker | null = null;
  private lighting: DesignLighting | null = null;

  constructor(private readonly host: ShadowCatchingHost) {
    host.checkbox.addEventListener('change', () => this.setOn(host.checkbox.checked));
    host.engine.on('solved', (report) => this.light(report.lighting));
    host.engine.on('rotated', (lighting) => this.light(lighting));
  }

  /** The document's state is on screen: a new model needs a new ground. */
  show(state: DesignState): void {
    if (this.host.checkbox.checked && this.ground?.model !== state.model.mesh) this.setOn(true);
  }

  private setOn(on: boolean): void {
    const { host } = this;
    this.worker?.terminate();
    this.worker = null;
    this.ground = null;
    host.viewport.setShadowCatcher(null);
    const state = host.state();
    if (!on || !state) return;
    const model = state.model.mesh;
    const mesh = groundPlane(model);
    this.ground = { model, mesh, transfer: null };
    host.viewport.setShadowCatcher(mesh);
    host.status.show('Shadow catcher: computing the ground\'s shadow…', 'busy');
    const worker = new Worker(new URL('../workers/groundTransferWorker.ts', import.meta.url), { type: 'module' });
    this.worker = worker;
    worker.onmessage = (event: MessageEvent<{ transfer?: Float32Array; error?: string }>) => {
      worker.terminate();
      if (this.worker !== worker || !this.ground) return;
      this.worker = null;
      if (!event.data.transfer) {
        host.status.error(`Shadow catcher: the ground's shadow could not be computed (${event.data.error ?? 'unknown error'}).`);
        return;
      }
      this.ground.transfer = event.data.transfer;
      this.update();
      host.status.show(host.state()?.plate ? 'Shadow catcher on: the model\'s shadow darkens the photograph under it.' : 'Shadow catcher on: it darkens the photograph under the model — open a background to see it.');
    };
    const request: GroundTransferRequest = { model, ground: mesh, options: { bands: GROUND_BANDS, samples: GROUND_SAMPLES, shadows: true } };
    worker.postMessage(request);
  }

  private light(lighting: DesignLighting): void {
    this.lighting = lighting;
    this.update();
  }

  /** The ratio under the light shown now. */
  private update(): void {
    const { ground, lighting } = this;
    if (!ground?.transfer || !lighting) return;
    this.host.viewport.setShadowRatio(shadowRatio(ground.transfer, lighting.bands, lighting.coefficients, [0, 1, 0], GROUND_BANDS * GROUND_BANDS));
  }
}
