// The panel's specular controls: the material's lobe (Phong with a shininess, the paper's model,
// or GGX with a roughness), its specular colour k_s, the vertical-cross view of the specular cube
// and the cube's face size. Each settled change of the material or the cube
// size is one design edit (one undo step; the specular light re-solves with the new lobe). The fields show what the session says after
// every undo, redo or file opened.

import type { Material, Session } from '../../core/formats/Session.ts';
import {
  DEFAULT_SPECULAR_FACE_SIZE, MIN_ROUGHNESS, ggxRoughnessMatchingShininess, specularFaceSizeOf, specularMaterialOf, withSpecularMaterial, type SpecularMaterial,
} from '../../core/specular/SpecularMaterial.ts';
import { albedoFromHex, hexFromAlbedo } from '../../core/color/colorPick.ts';

export interface SpecularControls {
  model: HTMLSelectElement;
  shininessRow: HTMLElement;
  shininess: HTMLInputElement;
  roughnessRow: HTMLElement;
  roughness: HTMLInputElement;
  roughnessValue: HTMLElement;
  specularColor: HTMLInputElement;
  showCross: HTMLInputElement;
  cross: HTMLCanvasElement;
  cubeSize: HTMLSelectElement;
  readout: HTMLElement;
}

function byId<T extends HTMLElement>(id: string, type: new () => T): T {
  const element = document.getElementById(id);
  if (!(element instanceof type)) throw new Error(`ui: #${id} is missing from index.html or is not a ${type.name}`);
  return element;
}

export function findSpecularControls(): SpecularControls {
  return {
    model: byId('specular-model', HTMLSelectElement),
    shininessRow: byId('shininess-row', HTMLDivElement),
    shininess: byId('shininess', HTMLInputElement),
    roughnessRow: byId('roughness-row', HTMLDivElement),
    roughness: byId('roughness', HTMLInputElement),
    roughnessValue: byId('roughness-value', HTMLSpanElement),
    specularColor: byId('specular-color', HTMLInputElement),
    showCross: byId('show-cross', HTMLInputElement),
    cross: byId('cube-cross', HTMLCanvasElement),
    cubeSize: byId('cube-size', HTMLSelectElement),
    readout: byId('specular-readout', HTMLParagraphElement),
  };
}

export interface SpecularPanelHandlers {
  /** A new session material (one undo step); a field settled on what it already said is none. */
  editMaterial(material: Material): void;
  /** The cube's smallest face size (one undo step). */
  editFaceSize(size: number): void;
  showCross(show: boolean): void;
}

/** Shininess the field accepts (a Phong exponent; 1 is a very broad lobe). */
export const SHININESS_RANGE = { min: 1, max: 2000 } as const;

/**
 * The session material after one lobe edit: another model, shininess or roughness. The roughness
 * a switch to GGX starts from is the one kept in the session, else the GGX lobe as wide as the
 * Phong one (ggxRoughnessMatchingShininess); the shininess is kept whatever the model.
 */
export function withLobeChange(material: Material, change: { model?: 'phong' | 'ggx'; shininess?: number; roughness?: number }): Material {
  const current = specularMaterialOf(material);
  const kept = material.extra?.roughness;
  const shininess = change.shininess ?? material.shininess;
  const roughness = change.roughness ?? (typeof kept === 'number' ? kept : ggxRoughnessMatchingShininess(material.shininess));
  const model = change.model ?? current.model;
  const next: SpecularMaterial = model === 'phong' ? { model, shininess, specular: current.specular } : { model, roughness, specular: current.specular };
  // withSpecularMaterial keeps a GGX material's shininess as it was; a shininess edit still counts.
  return { ...withSpecularMaterial(material, next), shininess };
}

/** "GGX, roughness 0.45, specular colour #808080" */
export function describeLobe(material: Material): string {
  const lobe = specularMaterialOf(material);
  const width = lobe.model === 'phong' ? `Phong, shininess ${lobe.shininess}` : `GGX, roughness ${lobe.roughness.toFixed(2)}`;
  return `${width}, specular colour ${hexFromAlbedo(material.specular)}`;
}

export class SpecularPanel {
  /** The session the fields show. */
  private shown: Session | null = null;
  private readonly ui: SpecularControls;

  constructor(ui: SpecularControls, showCross: boolean, handlers: SpecularPanelHandlers) {
    this.ui = ui;
    const edit = (make: (material: Material) => Material) => {
      const session = this.shown;
      if (!session) return;
      const material = make(session.material);
      // A field settled on what it already said (Enter then blur) is no edit.
      if (JSON.stringify(material) === JSON.stringify(session.material)) this.showSession(session);
      else handlers.editMaterial(material);
    };
    ui.showCross.checked = showCross;
    ui.roughness.min = String(MIN_ROUGHNESS);
    ui.shininess.min = String(SHININESS_RANGE.min);
    ui.shininess.max = String(SHININESS_RANGE.max);
    ui.model.addEventListener('change', () => {
      const model = ui.model.value === 'ggx' ? 'ggx' : 'phong';
      edit((m) => withLobeChange(m, { model }));
    });
    ui.shininess.addEventListener('change', () => {
      const value = Number(ui.shininess.value);
      const valid = ui.shininess.value.trim() !== '' && Number.isFinite(value) && value >= SHININESS_RANGE.min && value <= SHININESS_RANGE.max;
      ui.shininess.setAttribute('aria-invalid', String(!valid));
      if (valid) edit((m) => withLobeChange(m, { shininess: value }));
    });
    ui.roughness.addEventListener('input', () => { ui.roughnessValue.textContent = Number(ui.roughness.value).toFixed(2); });
    ui.roughness.addEventListener('change', () => edit((m) => withLobeChange(m, { roughness: Number(ui.roughness.value) })));
    ui.specularColor.addEventListener('change', () => edit((m) => ({ ...m, specular: albedoFromHex(ui.specularColor.value) })));
    ui.showCross.addEventListener('change', () => handlers.showCross(ui.showCross.checked));
    ui.cubeSize.addEventListener('change', () => handlers.editFaceSize(Number(ui.cubeSize.value)));
  }

  showSession(session: Session): void {
    const { ui } = this;
    this.shown = session;
    let material: SpecularMaterial;
    try {
      material = specularMaterialOf(session.material);
    } catch {
      return; // a session the reader let through with a bad model is shown as it was
    }
    ui.model.value = material.model;
    ui.shininessRow.hidden = material.model !== 'phong';
    ui.roughnessRow.hidden = material.model !== 'ggx';
    ui.shininess.value = String(session.material.shininess);
    ui.shininess.setAttribute('aria-invalid', 'false');
    const roughness = material.model === 'ggx' ? material.roughness : ggxRoughnessMatchingShininess(session.material.shininess);
    ui.roughness.value = String(roughness);
    ui.roughnessValue.textContent = roughness.toFixed(2);
    ui.specularColor.value = hexFromAlbedo(session.material.specular);
    try {
      ui.cubeSize.value = String(specularFaceSizeOf(session));
    } catch {
      ui.cubeSize.value = String(DEFAULT_SPECULAR_FACE_SIZE);
    }
  }

  /** The face size the specular light was solved at (the lobe may ask for more than the field). */
  showSolvedSize(size: number): void {
    this.ui.cubeSize.title = this.ui.cubeSize.title.replace(/ Now: .*$/, '') + ` Now: ${size}².`;
  }

  /** One line about the solved specular light. */
  showReadout(text: string): void {
    this.ui.readout.textContent = text;
  }
}
