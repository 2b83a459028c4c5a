// A captured HDRI as the design's base light (README, "A captured HDRI as the base"): Open
// environment reads a lat-long .hdr or .exr and makes it the light strokes correct (one undo
// step, session `environment`); Environment strength scales it (the map read again at the new
// strength, one undo step); Remove environment paints from no base again. The readout says
// what is open, or that the design names a map not opened here yet. A file that cannot be read,
// or is not a lat-long, changes nothing and says why.

import { baseName } from './files.ts';
import type { DesignEdit } from './DesignDocument.ts';
import type { DesignState } from './DesignState.ts';
import { decodeEnvironmentFile } from './environmentFiles.ts';
import type { Controls } from './ui/dom.ts';
import type { StatusBar } from './ui/StatusBar.ts';

export interface CapturedEnvironmentHost {
  readonly status: StatusBar;
  readonly controls: Pick<Controls, 'openEnvironment' | 'removeEnvironment' | 'environmentFile' | 'environmentReadout' | 'environmentStrength'>;
  state(): DesignState | null;
  commit(edit: DesignEdit): Promise<void>;
}

/**
 * Asks what a dropped HDR/EXR file is to be (drop-choice dialog): the environment, the background,
 * or nothing (Cancel, Esc).
 */
export function askHDRUse(ui: Pick<Controls, 'dropChoice' | 'dropChoiceTitle' | 'dropAsEnvironment' | 'dropAsBackground' | 'dropCancel'>, file: File): Promise<'environment' | 'background' | null> {
  ui.dropChoiceTitle.textContent = `Open ${file.name} as…`;
  return new Promise((resolve) => {
    const answer = (use: 'environment' | 'background' | null) => () => {
      ui.dropAsEnvironment.onclick = ui.dropAsBackground.onclick = ui.dropCancel.onclick = null;
      ui.dropChoice.onclose = null;
      if (ui.dropChoice.open) ui.dropChoice.close();
      resolve(use);
    };
    ui.dropAsEnvironment.onclick = answer('environment');
    ui.dropAsBackground.onclick = answer('background');
    ui.dropCancel.onclick = answer(null);
    ui.dropChoice.onclose = answer(null); // (Esc)
    ui.dropChoice.showModal();
    ui.dropAsEnvironment.focus();
  });
}

export class CapturedEnvironment {
  constructor(private readonly host: CapturedEnvironmentHost) {
    const ui = host.controls;
    ui.openEnvironment.addEventListener('click', () => ui.environmentFile.click());
    ui.environmentFile.addEventListener('change', () => {
      const file = ui.environmentFile.files?.[0];
      ui.environmentFile.value = '';
      if (file) void this.open(file);
    });
    ui.removeEnvironment.addEventListener('click', () => void this.remove());
    ui.environmentStrength.addEventListener('change', () => void this.setStrength());
  }

  /** Environment strength: the open map read again at the typed strength; a bad value says why and is put back. */
  private async setStrength(): Promise<void> {
    const { host } = this;
    const field = host.controls.environmentStrength;
    const current = host.state();
    const open = current?.environment;
    const was = current?.session.environment?.strength ?? 1;
    const strength = Number(field.value);
    if (!current || !open?.file) return;
    if (field.value.trim() === '' || !Number.isFinite(strength) || strength < 0) {
      field.setAttribute('aria-invalid', 'true');
      host.status.error(`Environment strength takes a number ≥ 0: it is back to ${was}.`);
      field.value = String(was);
      return;
    }
    field.removeAttribute('aria-invalid');
    if (strength === was) return;
    const { name, bytes } = open.file;
    try {
      const environment = await decodeEnvironmentFile(new File([bytes.slice()], name), strength, (step) => host.status.show(`Reading ${name}: ${step}…`, 'busy'));
      await host.commit({ kind: 'environment', environment: { ...environment, ref: open.ref }, strength });
      host.status.show(`Environment ${open.ref} at strength ${strength}.`);
    } catch (error) {
      host.status.error(`Could not change the environment's strength: ${(error as Error).message}.`);
    }
  }

  /** Reads `file` as the base light, at the session's strength when it is the map the design names. */
  async open(file: File): Promise<void> {
    const { host } = this;
    const current = host.state();
    if (!current) return;
    host.status.show(`Reading ${file.name}…`, 'busy');
    const named = current.session.environment;
    const strength = named && baseName(named.image).toLowerCase() === file.name.toLowerCase() ? named.strength : 1;
    let environment;
    try {
      environment = await decodeEnvironmentFile(file, strength, (step) => host.status.show(`Reading ${file.name}: ${step}…`, 'busy'));
    } catch (error) {
      host.status.error(`Could not open the environment: ${(error as Error).message}. The design is unchanged.`);
      return;
    }
    await host.commit({ kind: 'environment', environment });
    const { width, height } = environment.base.image;
    host.status.show(`Environment ${file.name}, ${width} × ${height}: the model is lit by it; strokes paint corrections to it.`);
  }

  async remove(): Promise<void> {
    const { host } = this;
    const current = host.state();
    if (!current || (!current.environment && !current.session.environment)) return;
    await host.commit({ kind: 'environment', environment: null });
    host.status.show('Environment removed: Undo brings it back.');
  }

  /** The document's state is on screen: what the readout and Remove environment say of its base. */
  show(state: DesignState): void {
    const ui = this.host.controls;
    const open = state.environment, named = state.session.environment;
    ui.removeEnvironment.disabled = !open && !named;
    ui.environmentStrength.disabled = !open;
    ui.environmentStrength.value = String(named?.strength ?? 1);
    ui.environmentStrength.removeAttribute('aria-invalid');
    ui.environmentReadout.textContent = open
      ? `${open.ref}: ${open.base.image.width} × ${open.base.image.height}, strength ${named?.strength ?? 1}`
      : named ? `The design's environment, ${baseName(named.image)}, is not open here: Open environment to light it.` : '';
  }
}
