// Pick color: the paper's eyedropper (§5: "the function to pick a color from the background image
// was particularly useful"). Pick color (I) arms it for one click, and Ctrl+click (⌘ on macOS)
// picks at once while a brush is in hand; the ring on the cursor shows the disc it averages. Over
// the model it reads what the viewport shows there; over the photograph, the plate's own linear
// pixels (so an HDR plate's bright parts keep their radiance past what the screen shows). Either
// way the radiance becomes the brush: colour and intensity such that the brush's target radiance
// (colorPick.ts targetRadianceFromPick) is the picked radiance, so painting with it makes the model
// show that colour, exactly up to the colour input's 8 bits.

import { formatHexColor, linearToSrgb, srgbToLinear } from '../core/color/colorPick.ts';
import { meanRadiance } from '../core/compositing/plateImage.ts';
import type { Vec3 } from '../core/math/geometry.ts';
import type { SurfaceHit } from '../render/SurfacePicker.ts';
import type { Viewport } from '../render/Viewport.ts';
import type { StatusBar } from './ui/StatusBar.ts';

/** The picked disc's radius, CSS pixels. */
export const PICK_RADIUS = 3;

export interface ColorPickingHost {
  readonly status: StatusBar;
  readonly viewport: Viewport;
  readonly viewportWrap: HTMLElement;
  readonly button: HTMLButtonElement;
  readonly ring: HTMLElement;
  pick(clientX: number, clientY: number): SurfaceHit | null;
  /** The view's exposure (EV): the display transform's gain is 2^exposure. */
  exposure(): number;
  /** The background's exposure (EV): the plate's radiance is its pixel value × 2^exposure. */
  plateExposure(): number;
  /** A brush is in hand (Ctrl+click picks only then: other tools' clicks stay theirs). */
  brushActive(): boolean;
  /** The cursor is over the corner sphere (its trackball's). */
  overCorner(): boolean;
  setBrush(hex: string, intensity: number): void;
}

/** The brush colour (#rrggbb) and intensity (a multiple of 0.1, at least 1) whose target radiance is `radiance` under `exposure` EV. */
export function brushForRadiance(radiance: Vec3, exposure: number): { hex: string; intensity: number } {
  const gain = 2 ** exposure;
  const shown = radiance.map((c) => Math.max(0, c) * gain);
  const peak = Math.max(...shown);
  const intensity = peak > 1 ? Math.ceil(peak * 10) / 10 : 1;
  return { hex: formatHexColor(shown.map((c) => linearToSrgb(c / intensity))), intensity };
}

export class ColorPicking {
  private armed = false;
  private readonly readback = document.createElement('canvas');

  constructor(private readonly host: ColorPickingHost) {
    host.button.addEventListener('click', () => (this.armed ? this.cancel() : this.arm()));
    // Capture, on the window: before the tools (capturing on the viewport's wrapper) and the orbit controls see the press.
    window.addEventListener('pointerdown', (e) => {
      if (e.button !== 0 || host.overCorner()) return;
      const now = this.armed || ((e.ctrlKey || e.metaKey) && host.brushActive());
      if (!now || e.target !== host.viewport.canvas) return;
      e.preventDefault();
      e.stopPropagation();
      this.pickAt(e.clientX, e.clientY);
    }, { capture: true });
    host.viewportWrap.addEventListener('pointermove', (e) => this.placeRing(e.clientX, e.clientY));
    host.viewportWrap.addEventListener('pointerleave', () => (host.ring.hidden = true));
  }

  get active(): boolean {
    return this.armed;
  }

  /** The next click on the viewport picks. */
  arm(): void {
    this.setArmed(true);
    this.host.status.show('Pick color: click the photograph or the model for the brush colour (Esc cancels).');
  }

  /** Esc: puts the picker down; true if it was armed. */
  cancel(): boolean {
    if (!this.armed) return false;
    this.setArmed(false);
    this.host.status.show('Pick color cancelled.');
    return true;
  }

  private setArmed(armed: boolean): void {
    this.armed = armed;
    this.host.button.setAttribute('aria-pressed', String(armed));
    this.host.viewportWrap.classList.toggle('picking', armed);
    if (!armed) this.host.ring.hidden = true;
  }

  private placeRing(clientX: number, clientY: number): void {
    const { ring, viewportWrap } = this.host;
    ring.hidden = !this.armed;
    if (!this.armed) return;
    const box = viewportWrap.getBoundingClientRect();
    ring.style.left = `${clientX - box.left}px`;
    ring.style.top = `${clientY - box.top}px`;
    ring.style.width = ring.style.height = `${2 * PICK_RADIUS}px`;
  }

  private pickAt(clientX: number, clientY: number): void {
    const { host } = this;
    this.setArmed(false);
    const onModel = host.pick(clientX, clientY) !== null;
    const radiance = onModel ? this.shownRadiance(clientX, clientY) : this.plateRadiance(clientX, clientY);
    if (!radiance) {
      host.status.show('Nothing to pick there: click the photograph or the model.');
      return;
    }
    const { hex, intensity } = brushForRadiance(radiance, host.exposure());
    host.setBrush(hex, intensity);
    const from = onModel ? 'the model' : 'the photograph';
    host.status.show(`Picked ${hex}${intensity !== 1 ? ` × ${intensity}` : ''} from ${from}: painting with it makes the model show that colour.`);
  }

  /** The plate's mean radiance over the ring (its own pixels × 2^background exposure), or null off the plate. */
  private plateRadiance(clientX: number, clientY: number): Vec3 | null {
    const { viewport } = this.host;
    const at = viewport.platePoint(clientX, clientY);
    const image = viewport.plate.image;
    if (!at || !image) return null;
    const mean = meanRadiance(image, at.x, at.y, PICK_RADIUS * at.scale);
    if (!mean) return null;
    const gain = 2 ** this.host.plateExposure();
    return [mean[0] * gain, mean[1] * gain, mean[2] * gain];
  }

  /** The mean radiance the viewport shows over the ring: its pixels through the inverse display transform. */
  private shownRadiance(clientX: number, clientY: number): Vec3 | null {
    const { canvas } = this.host.viewport;
    const rect = canvas.getBoundingClientRect();
    const scale = canvas.width / rect.width;
    const cx = (clientX - rect.left) * scale, cy = (clientY - rect.top) * scale, r = PICK_RADIUS * scale;
    const x0 = Math.max(0, Math.floor(cx - r)), y0 = Math.max(0, Math.floor(cy - r));
    const x1 = Math.min(canvas.width, Math.ceil(cx + r)), y1 = Math.min(canvas.height, Math.ceil(cy + r));
    if (x1 <= x0 || y1 <= y0) return null;
    const w = x1 - x0, h = y1 - y0;
    this.readback.width = w;
    this.readback.height = h;
    const context = this.readback.getContext('2d', { willReadFrequently: true })!;
    context.drawImage(canvas, x0, y0, w, h, 0, 0, w, h);
    const { data } = context.getImageData(0, 0, w, h);
    const sum: Vec3 = [0, 0, 0];
    let count = 0;
    for (let j = 0; j < h; j++) {
      for (let i = 0; i < w; i++) {
        if (Math.hypot(x0 + i + 0.5 - cx, y0 + j + 0.5 - cy) > Math.max(r, 0.71)) continue;
        const at = 4 * (j * w + i);
        for (let c = 0; c < 3; c++) sum[c] += srgbToLinear(data[at + c] / 255);
        count++;
      }
    }
    if (count === 0) return null;
    const gain = 2 ** this.host.exposure();
    return [sum[0] / count / gain, sum[1] / count / gain, sum[2] / count / gain];
  }
}
