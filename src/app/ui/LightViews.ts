// The panel's pictures of the light: the lat-long panorama and the specular cube's vertical
// cross, kept up with the engine's light (after each solve and each rotation) and drawn under the
// display preferences (shown or not, exposure).

import type { DesignEngine } from '../DesignEngine.ts';
import type { Prefs } from '../prefs.ts';
import { CrossView } from './CrossView.ts';
import { Panorama } from './Panorama.ts';

export class LightViews {
  private readonly panorama: Panorama;
  private readonly cross: CrossView;
  private readonly engine: DesignEngine;
  private exposure = 0;

  constructor(engine: DesignEngine, panorama: HTMLCanvasElement, cross: HTMLCanvasElement) {
    this.engine = engine;
    this.panorama = new Panorama(panorama);
    this.cross = new CrossView(cross);
    // A diffuse-only solve leaves the cross as it is.
    engine.on('solved', (report) => this.update(report.specular !== undefined));
    engine.on('rotated', () => this.update(true));
  }

  showPrefs(prefs: Pick<Prefs, 'showPanorama' | 'showCross' | 'exposure'>): void {
    this.exposure = prefs.exposure;
    this.panorama.setVisible(prefs.showPanorama);
    this.cross.setVisible(prefs.showCross);
    this.update(true);
  }

  private update(specular: boolean): void {
    const { lighting, specularLighting } = this.engine;
    this.panorama.update(lighting.coefficients, lighting.bands, this.exposure);
    if (specular) this.cross.update(specularLighting, this.exposure);
  }
}
