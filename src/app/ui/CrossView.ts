// The environment as a vertical cross (paper Fig. 4) in a 2D canvas of the panel: the cube Export
// writes (environmentImages.ts: the whole environment, its SH part or its lights) unfolded as
// cubeLayouts.ts lays it out (+Y on top, then −X −Z +X, −Y, +Z), with the session rotation
// applied, under the viewport's display transform (×2^exposure, sRGB). Drawn on the next
// animation frame after a change, only while shown; outside the cross stays transparent. Cubes
// finer than 256² are shown averaged down to 256² (a panel does not show more); with no lights,
// at 32².

import { environmentImages, type EnvironmentPart, type EnvironmentParts } from '../../core/export/environmentImages.ts';
import { downsampleCube, verticalCrossDirection } from '../../core/specular/cubeLayouts.ts';
import { linearToSrgb } from '../../core/color/colorPick.ts';
import { FrameBatch } from '../../render/FrameBatch.ts';

/** Largest face size drawn. */
export const MAX_SHOWN_FACE = 256;
/** Face size drawn when there are no lights (the SH part alone is smooth). */
const BARE_FACE = 32;

export class CrossView {
  private pending: { parts: EnvironmentParts; part: EnvironmentPart; exposure: number } | null = null;
  private readonly frame = new FrameBatch(() => this.flush());
  /** Times drawn (tests wait on it). */
  draws = 0;

  constructor(private readonly canvas: HTMLCanvasElement) {}

  get visible(): boolean {
    return !this.canvas.hidden;
  }

  setVisible(visible: boolean): void {
    this.canvas.hidden = !visible;
    if (visible) this.frame.request();
  }

  update(parts: EnvironmentParts, part: EnvironmentPart, exposure: number): void {
    this.pending = { parts, part, exposure };
    if (this.visible) this.frame.request();
  }

  private flush(): void {
    const job = this.pending;
    if (!job || !this.visible) return;
    const { sh, specular } = job.parts;
    const shown: EnvironmentParts = specular && specular.cube.size > MAX_SHOWN_FACE
      ? { sh, specular: { cube: downsampleCube(specular.cube, MAX_SHOWN_FACE), rotation: specular.rotation } } : job.parts;
    const cross = environmentImages(shown, 'cross', { width: 2, faceSize: BARE_FACE }, job.part)[0].image;
    const size = cross.width / 3;
    const width = 3 * size, height = 4 * size;
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.canvas.width = width;
      this.canvas.height = height;
    }
    const context = this.canvas.getContext('2d')!;
    const image = context.createImageData(width, height);
    const gain = 2 ** job.exposure;
    const d = new Float64Array(3);
    for (let py = 0; py < height; py++) {
      for (let px = 0; px < width; px++) {
        if (!verticalCrossDirection(size, px, py, d)) continue; // transparent outside the cross
        const p = py * width + px;
        for (let c = 0; c < 3; c++) image.data[4 * p + c] = Math.round(255 * linearToSrgb(cross.data[3 * p + c] * gain));
        image.data[4 * p + 3] = 255;
      }
    }
    context.putImageData(image, 0, 0);
    this.draws++;
  }
}
