// The panel's pictures of the light: the lat-long panorama and the vertical cross of the
// environment Export writes (the whole of it, or the part the preferences pick), kept up with the
// engine's light (after each solve and each rotation) and drawn under the display preferences
// (shown or not, exposure).

import type { DesignEngine } from '../DesignEngine.ts';
import type { EnvironmentPart } from '../../core/export/environmentImages.ts';
import type { Prefs } from '../prefs.ts';
import { CrossView } from './CrossView.ts';
import { Panorama } from './Panorama.ts';

export class LightViews {
  private readonly panorama: Panorama;
  private readonly cross: CrossView;
  private readonly engine: DesignEngine;
  private exposure = 0;
  private part: EnvironmentPart = 'environment';

  constructor(engine: DesignEngine, panorama: HTMLCanvasElement, cross: HTMLCanvasElement) {
    this.engine = engine;
    this.panorama = new Panorama(panorama);
    this.cross = new CrossView(cross);
    // (a diffuse-only solve leaves the lights as they are, but changes the environment they are in)
    engine.on('solved', (report) => this.update(this.part !== 'specular' || report.specular !== undefined));
    engine.on('rotated', () => this.update(true));
  }

  showPrefs(prefs: Pick<Prefs, 'showPanorama' | 'showCross' | 'exposure' | 'shownPart'>): void {
    this.exposure = prefs.exposure;
    this.part = prefs.shownPart;
    this.panorama.setVisible(prefs.showPanorama);
    this.cross.setVisible(prefs.showCross);
    this.update(true);
  }

  private update(cross: boolean): void {
    const parts = this.engine.shownEnvironment;
    this.panorama.update(parts, this.part, this.exposure);
    if (cross) this.cross.update(parts, this.part, this.exposure);
  }
}
