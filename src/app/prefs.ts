// View preferences kept beside the autosaved session: how the artist looks and paints, not what
// the design is (so they are not part of the session file or of undo).

import type { CameraPose } from '../render/Viewport.ts';
import { loadPrefs, savePrefs } from './autosave.ts';
import type { EnvironmentPart } from '../core/export/environmentImages.ts';

export interface Prefs {
  brushColor: string;
  brushIntensity: number;
  /** Percent of the model's size (its bounding-sphere diameter). */
  brushRadius: number;
  exposure: number;
  immediate: boolean;
  showStrokes: boolean;
  showPanorama: boolean;
  /** The specular cube as a vertical cross in the panel. */
  showCross: boolean;
  /** Which of the exported environment's parts the panorama and the cross show. */
  shownPart: EnvironmentPart;
  /** The last camera, and the session mesh it looked at. */
  camera?: { model: string; pose: CameraPose };
  /** Vertical field of view, degrees (of the photograph's height when there is one). */
  fieldOfView: number;
  /** Orbiting, panning and zooming off (a view matched to a photograph stays). */
  lockCamera: boolean;
}

const isNumber = (v: unknown): v is number => typeof v === 'number' && Number.isFinite(v);
const isBool = (v: unknown): v is boolean => typeof v === 'boolean';
const isVec3 = (v: unknown) => Array.isArray(v) && v.length === 3 && v.every(isNumber);

/** The stored preferences, each checked; anything missing or malformed takes its default. */
export function readPrefs(defaults: Prefs): Prefs {
  const stored = loadPrefs();
  const take = <K extends keyof Prefs>(key: K, valid: (v: unknown) => boolean): Prefs[K] => (valid(stored[key]) ? (stored[key] as Prefs[K]) : defaults[key]);
  const camera = stored.camera as Prefs['camera'] | undefined;
  return {
    brushColor: take('brushColor', (v) => typeof v === 'string' && /^#[0-9a-f]{6}$/i.test(v)),
    brushIntensity: take('brushIntensity', (v) => isNumber(v) && v >= 0),
    brushRadius: take('brushRadius', (v) => isNumber(v) && v > 0),
    exposure: take('exposure', isNumber),
    immediate: take('immediate', isBool),
    showStrokes: take('showStrokes', isBool),
    showPanorama: take('showPanorama', isBool),
    showCross: take('showCross', isBool),
    shownPart: take('shownPart', (v) => v === 'environment' || v === 'diffuse' || v === 'specular'),
    fieldOfView: take('fieldOfView', (v) => isNumber(v) && v >= 1 && v <= 150),
    lockCamera: take('lockCamera', isBool),
    camera: camera && typeof camera.model === 'string' && isVec3(camera.pose?.position) && isVec3(camera.pose?.target) ? camera : undefined,
  };
}

export function writePrefs(prefs: Prefs): void {
  savePrefs(prefs);
}
