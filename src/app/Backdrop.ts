// The photograph behind the model (paper §5, Figures 13–14; a backplate in HDR Light Studio's and
// KeyShot's words): Open background and a dropped image set it (one undo step, with
// session.background), Remove background takes it away, Background exposure scales an HDR plate,
// Field of view matches the camera to the photograph's lens (its full height spans the angle,
// plateFrame.ts) and Lock camera keeps the matched view from being orbited away. The plate shown
// follows the document's state; a design that names a photograph not opened yet says so.

import { baseName } from './files.ts';
import type { DesignEdit } from './DesignDocument.ts';
import type { DesignState } from './DesignState.ts';
import { decodePlateFile } from './plateFiles.ts';
import type { Viewport } from '../render/Viewport.ts';
import type { Controls } from './ui/dom.ts';
import type { StatusBar } from './ui/StatusBar.ts';

/** The Field of view control's range (degrees), as the session's `camera.fov` (docs/contract.md). */
const FOV_RANGE = [1, 150] as const;

export interface BackdropHost {
  readonly status: StatusBar;
  readonly viewport: Viewport;
  readonly controls: Pick<Controls, 'openBackground' | 'removeBackground' | 'backgroundFile' | 'backgroundExposure' | 'backgroundExposureValue' | 'fieldOfView' | 'lockCamera' | 'backgroundReadout'>;
  state(): DesignState | null;
  commit(edit: DesignEdit): Promise<void>;
  /** The field of view and camera lock changed (kept with the view preferences). */
  viewChanged(fieldOfView: number, locked: boolean): void;
}

const signedEv = (ev: number) => `${ev >= 0 ? '+' : '−'}${Math.abs(ev).toFixed(1)} EV`;

export class Backdrop {
  constructor(private readonly host: BackdropHost) {
    const ui = host.controls;
    ui.openBackground.addEventListener('click', () => ui.backgroundFile.click());
    ui.backgroundFile.addEventListener('change', () => {
      const file = ui.backgroundFile.files?.[0];
      ui.backgroundFile.value = '';
      if (file) void this.open(file);
    });
    ui.removeBackground.addEventListener('click', () => void this.remove());
    ui.backgroundExposure.addEventListener('input', () => {
      const ev = Number(ui.backgroundExposure.value);
      ui.backgroundExposureValue.textContent = signedEv(ev);
      host.viewport.plate.setPlateExposure(ev);
      host.viewport.requestRender();
    });
    ui.backgroundExposure.addEventListener('change', () => {
      const plate = host.state()?.plate;
      if (plate) void host.commit({ kind: 'background', plate, exposure: Number(ui.backgroundExposure.value) });
    });
    ui.fieldOfView.addEventListener('change', () => this.editFieldOfView());
    ui.lockCamera.addEventListener('change', () => this.setView(host.viewport.fieldOfView, ui.lockCamera.checked));
  }

  /** Reads `file` as the background: one undo step; a file that cannot be read changes nothing and says why. */
  async open(file: File): Promise<void> {
    const { host } = this;
    if (!host.state()) return;
    host.status.show(`Reading ${file.name}…`, 'busy');
    let decoded;
    try {
      decoded = await decodePlateFile(file, host.viewport.maxTextureSize);
    } catch (error) {
      host.status.error(`Could not open the background: ${(error as Error).message}. The background and the design are unchanged.`);
      return;
    }
    const current = host.state();
    if (!current) return;
    const { plate, shrunkFrom } = decoded;
    const exposure = current.session.background?.image === plate.ref ? current.session.background.exposure : 0;
    await host.commit({ kind: 'background', plate, exposure });
    const size = `${plate.image.width} × ${plate.image.height}`;
    const shrunk = shrunkFrom ? ` (shrunk from ${shrunkFrom.width} × ${shrunkFrom.height} to fit the GPU)` : '';
    host.status.show(`Background ${plate.ref}, ${size}${shrunk}: set Field of view to its lens, then Pick color (I) from it.`);
  }

  async remove(): Promise<void> {
    const { host } = this;
    const current = host.state();
    if (!current || (!current.plate && !current.session.background)) return;
    await host.commit({ kind: 'background', plate: null, exposure: 0 });
    host.status.show('Background removed: Undo brings it back.');
  }

  /** The document's state is on screen: show its plate and what the controls can do with it. */
  show(state: DesignState): void {
    const { viewport, controls: ui } = this.host;
    const plate = state.plate ?? null;
    const exposure = state.session.background?.exposure ?? 0;
    viewport.setPlate(plate?.image ?? null);
    viewport.plate.setPlateExposure(exposure);
    viewport.requestRender();
    ui.removeBackground.disabled = !plate && !state.session.background;
    ui.backgroundExposure.disabled = !plate;
    ui.backgroundExposure.value = String(exposure);
    ui.backgroundExposureValue.textContent = signedEv(exposure);
    const named = state.session.background?.image;
    ui.backgroundReadout.textContent = plate
      ? `${plate.ref}: ${plate.image.width} × ${plate.image.height}, ${plate.hdr ? 'HDR (linear)' : '8-bit sRGB'}`
      : named ? `The design's photograph, ${baseName(named)}, is not open here: Open background to show it.` : '';
  }

  /** Shows a field of view and camera lock (a view preference, or a session's camera). */
  setView(fieldOfView: number, locked: boolean): void {
    const { viewport, controls: ui } = this.host;
    viewport.fieldOfView = fieldOfView;
    viewport.controls.enabled = !locked;
    ui.fieldOfView.value = String(fieldOfView);
    ui.fieldOfView.removeAttribute('aria-invalid');
    ui.lockCamera.checked = locked;
    this.host.viewChanged(fieldOfView, locked);
  }

  private editFieldOfView(): void {
    const { host } = this;
    const field = host.controls.fieldOfView;
    const degrees = Number(field.value);
    const [min, max] = FOV_RANGE;
    if (field.value.trim() === '' || !Number.isFinite(degrees) || degrees < min || degrees > max) {
      field.setAttribute('aria-invalid', 'true');
      host.status.error(`Field of view takes degrees from ${min} to ${max}: it is back to ${host.viewport.fieldOfView}°.`);
      field.value = String(host.viewport.fieldOfView);
      return;
    }
    this.setView(degrees, host.controls.lockCamera.checked);
    host.status.show(`Field of view ${degrees}°${host.state()?.plate ? ' across the photograph\'s height' : ''}.`);
  }
}
