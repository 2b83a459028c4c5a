// The Preview section: the Path-traced preview checkbox (and P), Export image (enabled once the
// render has a sample), and the badge over the viewport saying what it shows.

import type { PathTracedMode } from '../PathTracedMode.ts';
import { MAX_TRACED_SAMPLES } from '../../render/Viewport.ts';

export interface PathTracedElements {
  pathTraced: HTMLInputElement;
  exportImage: HTMLButtonElement;
  tracedReadout: HTMLParagraphElement;
}

export class PathTracedControls {
  constructor(private readonly ui: PathTracedElements, private readonly mode: PathTracedMode, private readonly handlers: { exportImage(): void; failed(message: string): void; composite(): boolean }) {
    ui.pathTraced.addEventListener('change', () => mode.setEnabled(ui.pathTraced.checked));
    ui.exportImage.addEventListener('click', () => handlers.exportImage());
    mode.on('change', () => this.show());
    mode.on('failed', (message) => {
      ui.pathTraced.checked = false;
      handlers.failed(message);
    });
    this.show();
  }

  toggle(): void {
    this.ui.pathTraced.checked = !this.ui.pathTraced.checked;
    this.mode.setEnabled(this.ui.pathTraced.checked);
  }

  /** Shows what Export image can do now (a background came or went). */
  show(): void {
    const { state, samples } = this.mode;
    const { tracedReadout, exportImage } = this.ui;
    tracedReadout.hidden = state === 'off';
    tracedReadout.dataset.samples = String(samples);
    tracedReadout.textContent = state === 'settling'
      ? 'Real-time view · path tracing when the view rests'
      : samples === 0 ? 'Path tracing… (the first time, its shaders compile: seconds to a minute)'
      : `Path traced · ${samples.toLocaleString('en')} sample${samples === 1 ? '' : 's'}${samples >= MAX_TRACED_SAMPLES ? ' (done)' : ''}`;
    exportImage.disabled = !(state === 'tracing' && samples > 0) && !this.handlers.composite();
  }
}
