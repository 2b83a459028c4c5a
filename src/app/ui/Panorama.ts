// The environment as a lat-long panorama (docs/conventions.md layout: row 0 looks at +Y, the centre
// column at +X) in a 2D canvas of the panel: the map Export writes (environmentImages.ts: the whole
// environment, or one of its parts), under the viewport's display transform (×2^exposure, sRGB).

import { environmentImages, type EnvironmentPart, type EnvironmentParts } from '../../core/export/environmentImages.ts';
import { linearToSrgb } from '../../core/color/colorPick.ts';
import { FrameBatch } from '../../render/FrameBatch.ts';

export class Panorama {
  private pending: { parts: EnvironmentParts; part: EnvironmentPart; exposure: number } | null = null;
  private readonly frame = new FrameBatch(() => this.flush());
  private readonly canvas: HTMLCanvasElement;

  constructor(canvas: HTMLCanvasElement) {
    this.canvas = canvas;
  }

  get visible(): boolean {
    return !this.canvas.hidden;
  }

  setVisible(visible: boolean): void {
    this.canvas.hidden = !visible;
    if (visible) this.flush();
  }

  /** Draws on the next animation frame (coalescing updates while painting) when visible. */
  update(parts: EnvironmentParts, part: EnvironmentPart, exposure: number): void {
    this.pending = { parts, part, exposure };
    if (this.visible) this.frame.request();
  }

  private flush(): void {
    const job = this.pending;
    if (!job || !this.visible) return;
    const { width } = this.canvas;
    const { image } = environmentImages(job.parts, 'latlong', { width }, job.part)[0];
    const context = this.canvas.getContext('2d')!;
    const pixels = context.createImageData(width, image.height);
    const gain = 2 ** job.exposure;
    for (let p = 0; p < width * image.height; p++) {
      for (let c = 0; c < 3; c++) pixels.data[4 * p + c] = Math.round(255 * linearToSrgb(image.data[3 * p + c] * gain));
      pixels.data[4 * p + 3] = 255;
    }
    context.putImageData(pixels, 0, 0);
  }
}
