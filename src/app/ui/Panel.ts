// The right-hand panel: brush, lighting, material and light-transport controls. Preferences go
// back through `setPref`; design settings become design edits (undoable, autosaved). The brush
// colour and intensity go to the host, which either keeps them as preferences or, with a stroke
// selected, recolours it: live on `input`, one undo step on `change`. The panel shows what the
// current state says after every undo, redo or file opened. The Yaw / Pitch / Roll fields show the
// lighting rotation (live while it is dragged) and edit it on `change`, one undo step each; they
// keep the angles as typed while the rotation is the one they make (rotationFields.ts), and a
// field emptied or not a number goes back to its last value, saying why.

import { isCoupled, type Session } from '../../core/formats/Session.ts';
import type { Quaternion } from '../../core/math/geometry.ts';
import { isIdentityQuaternion } from '../../core/rotation/quaternion.ts';
import { ROTATION_AXES, anglesInDegrees, formatDegrees, rotationFromDegrees, sameRotation } from '../rotationFields.ts';
import type { DesignEdit } from '../DesignDocument.ts';
import { triangleCount, vertexCount } from '../../core/mesh/TriangleMesh.ts';
import { albedoFromHex, hexFromAlbedo } from '../../core/color/colorPick.ts';
import type { LoadedModel } from '../DesignState.ts';
import { baseName } from '../files.ts';
import type { Prefs } from '../prefs.ts';
import { BUILTIN_PREFIX } from '../sessionLoading.ts';
import type { Controls } from './dom.ts';

/** `input`: the value is being dragged or typed; `change`: the user settled on it. */
export type EditPhase = 'input' | 'change';

export interface PanelHandlers {
  setPref<K extends keyof Prefs>(key: K, value: Prefs[K]): void;
  editSession(edit: (session: Session) => DesignEdit): void;
  brushColor(hex: string, phase: EditPhase): void;
  brushIntensity(value: number, phase: EditPhase): void;
  /** A rotation field settled on a value: the rotation the three fields make. */
  rotation(rotation: Quaternion): void;
  resetRotation(): void;
  /** A field's value was refused (the message says why; the field shows its last value again). */
  refused(message: string): void;
}

type Angles = [yaw: number, pitch: number, roll: number];

export class Panel {
  /** The angles the rotation fields hold (degrees, exactly: as typed, or the rotation's own) and the rotation they make. */
  private angles: { degrees: Angles; rotation: Quaternion } | null = null;
  private readonly ui: Controls;

  constructor(ui: Controls, prefs: Prefs, handlers: PanelHandlers) {
    this.ui = ui;
    ui.brushColor.value = prefs.brushColor;
    ui.brushIntensity.value = String(prefs.brushIntensity);
    ui.brushRadius.value = String(prefs.brushRadius);
    ui.exposure.value = String(prefs.exposure);
    ui.immediate.checked = prefs.immediate;
    ui.showStrokes.checked = prefs.showStrokes;
    ui.showPanorama.checked = prefs.showPanorama;
    ui.shownPart.value = prefs.shownPart;
    this.showPrefs(prefs);

    const { setPref, editSession } = handlers;
    for (const phase of ['input', 'change'] as const) {
      ui.brushColor.addEventListener(phase, () => handlers.brushColor(ui.brushColor.value, phase));
      ui.brushIntensity.addEventListener(phase, () => {
        const value = Number(ui.brushIntensity.value);
        const valid = ui.brushIntensity.value.trim() !== '' && Number.isFinite(value) && value >= 0;
        ui.brushIntensity.setAttribute('aria-invalid', String(!valid));
        if (valid) handlers.brushIntensity(value, phase);
      });
    }
    ROTATION_AXES.forEach((axis, k) => {
      const field = this.rotationFields[k];
      const valid = () => field.value.trim() !== '' && Number.isFinite(Number(field.value));
      field.addEventListener('input', () => field.setAttribute('aria-invalid', String(!valid())));
      field.addEventListener('change', () => {
        const held = this.angles;
        if (!held) return;
        if (!valid()) {
          field.value = formatDegrees(held.degrees[k]);
          field.setAttribute('aria-invalid', 'false');
          const label = `${axis[0].toUpperCase()}${axis.slice(1)}`;
          handlers.refused(`${label} takes a number of degrees: it is back to ${field.value}°.`);
          return;
        }
        const degrees: Angles = [...held.degrees];
        degrees[k] = Number(field.value);
        this.angles = { degrees, rotation: rotationFromDegrees(degrees) };
        handlers.rotation(this.angles.rotation);
      });
    });
    ui.resetRotation.addEventListener('click', () => handlers.resetRotation());
    ui.brushRadius.addEventListener('input', () => setPref('brushRadius', Number(ui.brushRadius.value)));
    ui.exposure.addEventListener('input', () => setPref('exposure', Number(ui.exposure.value)));
    ui.immediate.addEventListener('change', () => setPref('immediate', ui.immediate.checked));
    ui.showStrokes.addEventListener('change', () => setPref('showStrokes', ui.showStrokes.checked));
    ui.showPanorama.addEventListener('change', () => setPref('showPanorama', ui.showPanorama.checked));
    ui.shownPart.addEventListener('change', () => setPref('shownPart', ui.shownPart.value === 'diffuse' || ui.shownPart.value === 'specular' ? ui.shownPart.value : 'environment'));

    ui.albedo.addEventListener('change', () => editSession((s) => ({ kind: 'material', material: { ...s.material, albedo: albedoFromHex(ui.albedo.value) } })));
    ui.maxBands.addEventListener('change', () => editSession((s) => ({ kind: 'solver', solver: { ...s.solver, bands: Number(ui.maxBands.value) } })));
    ui.nonNegative.addEventListener('change', () => editSession((s) => ({ kind: 'solver', solver: { ...s.solver, nonNegative: ui.nonNegative.checked } })));
    ui.adaptive.addEventListener('change', () => editSession((s) => ({ kind: 'solver', solver: { ...s.solver, adaptive: ui.adaptive.checked } })));
    ui.coupled.addEventListener('change', () => editSession((s) => ({ kind: 'solver', solver: { ...s.solver, coupled: ui.coupled.checked } })));
    ui.shadows.addEventListener('change', () => editSession((s) => ({ kind: 'transfer', transfer: { ...s.transfer, shadows: ui.shadows.checked } })));
    ui.samples.addEventListener('change', () => editSession((s) => ({ kind: 'transfer', transfer: { ...s.transfer, samples: Number(ui.samples.value) } })));
  }

  /** The value labels of the sliders. */
  showPrefs(prefs: Prefs): void {
    const { ui } = this;
    ui.brushRadius.value = String(prefs.brushRadius);
    ui.brushRadiusValue.textContent = `${prefs.brushRadius}%`;
    ui.brushRadius.setAttribute('aria-valuetext', `${prefs.brushRadius}% of the model's size`);
    ui.exposureValue.textContent = `${prefs.exposure >= 0 ? '+' : '−'}${Math.abs(prefs.exposure).toFixed(1)} EV`;
    ui.exposure.setAttribute('aria-valuetext', ui.exposureValue.textContent);
  }

  showSession(session: Session): void {
    const { ui } = this;
    ui.albedo.value = hexFromAlbedo(session.material.albedo);
    ui.maxBands.value = String(session.solver.bands);
    ui.nonNegative.checked = session.solver.nonNegative;
    ui.adaptive.checked = session.solver.adaptive;
    ui.coupled.checked = isCoupled(session.solver);
    ui.shadows.checked = session.transfer.shadows;
    const samples = String(session.transfer.samples);
    if (![...ui.samples.options].some((o) => o.value === samples)) ui.samples.add(new Option(samples));
    ui.samples.value = samples;
    this.showRotation(session.rotation);
  }

  /**
   * The rotation fields (degrees, one decimal) and whether Reset has anything to do: the angles
   * they hold while `rotation` is the one they make, else the rotation's own.
   */
  showRotation(rotation: Quaternion): void {
    if (!this.angles || !sameRotation(rotation, this.angles.rotation)) this.angles = { degrees: anglesInDegrees(rotation), rotation };
    const { degrees } = this.angles;
    this.rotationFields.forEach((field, k) => {
      field.value = formatDegrees(degrees[k]);
      field.setAttribute('aria-invalid', 'false');
    });
    this.ui.resetRotation.disabled = isIdentityQuaternion(rotation);
  }

  private get rotationFields(): [HTMLInputElement, HTMLInputElement, HTMLInputElement] {
    return [this.ui.rotationYaw, this.ui.rotationPitch, this.ui.rotationRoll];
  }

  showModel(model: LoadedModel): void {
    const name = model.ref.startsWith(BUILTIN_PREFIX) ? `${model.ref.slice(BUILTIN_PREFIX.length)} (built-in)` : baseName(model.ref);
    this.ui.modelReadout.textContent = `${name} · ${describeMesh(model)}`;
  }
}

export function describeMesh(model: LoadedModel): string {
  return `${vertexCount(model.mesh).toLocaleString('en')} vertices · ${triangleCount(model.mesh).toLocaleString('en')} triangles`;
}
