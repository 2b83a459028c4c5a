// What each solve says under the panels: the diffuse light's bands, painted count and time (or that
// it is out of date in deferred mode), the specular light's lights, fit and time; and the canvas's
// data-solves / data-transfer attributes the browser tests wait on.

import type { DesignEngine, SolveReport } from '../DesignEngine.ts';
import type { SpecularLighting } from '../../core/specular/SpecularLighting.ts';
import type { SpecularPanel } from './SpecularPanel.ts';

export interface ReadoutElements {
  lightingReadout: HTMLElement;
  solve: HTMLButtonElement;
  canvas: HTMLCanvasElement;
  /** The specular cross (its data-lights attribute). */
  cross: HTMLElement;
}

export function showSolveReadouts(engine: DesignEngine, elements: ReadoutElements, specularPanel: SpecularPanel): void {
  let solves = 0;
  engine.on('solved', (report: SolveReport) => {
    const { lighting } = report;
    if (report.specular) showSpecular(report.specular.lighting, report.specular.milliseconds);
    const n = lighting.bands * lighting.bands;
    const preview = engine.previewing;
    const painted = report.paintedVertices.toLocaleString('en');
    if (engine.stale) elements.lightingReadout.textContent = `${painted} painted vertices · out of date: press Solve`;
    else if (report.diffuse) {
      elements.lightingReadout.textContent = `${lighting.bands} bands (${n} coefficients) · ${painted} painted vertices · ` +
        `solved in ${report.milliseconds.toFixed(1)} ms${preview ? ' · preview transport (no shadows yet)' : ''}`;
    }
    elements.solve.classList.toggle('stale', engine.stale);
    if (!engine.stale) elements.canvas.dataset.solves = String(++solves);
    elements.canvas.dataset.transfer = preview ? 'preview' : 'computed';
  });

  function showSpecular(lighting: SpecularLighting, milliseconds: number): void {
    specularPanel.showSolvedSize(lighting.cube.size);
    const { fit } = lighting;
    elements.cross.dataset.lights = String(lighting.lightCount);
    specularPanel.showReadout(fit.constrained === 0
      ? 'No highlights painted: paint with the Specular brush.'
      : `${lighting.lightCount.toLocaleString('en')} lights in a ${lighting.cube.size}² cube · ${fit.constrained.toLocaleString('en')} painted vertices within ` +
        `${fit.maxError.toPrecision(2)} of their colour from the painting eyes · solved in ${milliseconds.toFixed(1)} ms`);
  }
}
