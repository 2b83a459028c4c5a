// What the app keeps on a stroke beyond docs/contract.md's fields, in the stroke's `extra.ui` (the
// session format keeps unknown fields, so a saved and reopened session has them again):
//   hex, intensity, exposure — the picked colour it was painted with (colorPick.ts: the target
//                              radiance is targetRadianceFromPick(hex, exposure, intensity));
//   name                     — what the stroke list shows (the id when absent);
//   hidden                   — a hidden stroke takes no part in the solve.
// A stroke from a file without `extra.ui` gets a derived view: its colour normalised to a
// brightest channel of 1 as the hex, that channel's value as the intensity.
// Every helper returns a new stroke and leaves its argument alone (history snapshots share strokes).

import type { Stroke } from '../core/formats/Session.ts';
import { formatHexColor, linearToSrgb, parseHexColor, srgbToLinear, targetRadianceFromPick } from '../core/color/colorPick.ts';

export interface StrokeUi {
  hex: string;
  intensity: number;
  exposure: number;
  name: string;
  hidden: boolean;
}

type UiFields = Partial<Record<keyof StrokeUi, unknown>>;

function storedUi(stroke: Stroke): UiFields {
  const ui = stroke.extra?.ui;
  return ui && typeof ui === 'object' && !Array.isArray(ui) ? (ui as UiFields) : {};
}

const HEX = /^#[0-9a-f]{6}$/i;
const isNumber = (v: unknown): v is number => typeof v === 'number' && Number.isFinite(v);

/** The stroke's colour as picked: stored when it was painted here, else derived from `color`. */
export function strokeUi(stroke: Stroke): StrokeUi {
  const ui = storedUi(stroke);
  const name = typeof ui.name === 'string' && ui.name.trim() !== '' ? ui.name : stroke.id;
  const hidden = ui.hidden === true;
  if (typeof ui.hex === 'string' && HEX.test(ui.hex) && isNumber(ui.intensity) && ui.intensity >= 0) {
    return { hex: ui.hex.toLowerCase(), intensity: ui.intensity, exposure: isNumber(ui.exposure) ? ui.exposure : 0, name, hidden };
  }
  const peak = Math.max(...stroke.color);
  const hex = peak > 0 ? formatHexColor(stroke.color.map((c) => linearToSrgb(Math.max(0, c) / peak))) : '#000000';
  return { hex, intensity: Math.max(0, peak), exposure: 0, name, hidden };
}

/** The brightest channel of the stroke's target radiance relative to its picked colour's. */
export function relativeIntensity(stroke: Stroke): number {
  const { hex } = strokeUi(stroke);
  const pickPeak = Math.max(...parseHexColor(hex).map(srgbToLinear));
  return pickPeak > 0 ? Math.max(...stroke.color) / pickPeak : 0;
}

/** `stroke` with `extra.ui` fields changed (undefined removes one); other extra fields kept. */
export function withUi(stroke: Stroke, change: Partial<Record<keyof StrokeUi, string | number | boolean | undefined>>): Stroke {
  const ui: Record<string, unknown> = { ...storedUi(stroke) };
  for (const [key, value] of Object.entries(change)) {
    if (value === undefined) delete ui[key];
    else ui[key] = value;
  }
  const extra: Record<string, unknown> = { ...stroke.extra };
  if (Object.keys(ui).length > 0) extra.ui = ui;
  else delete extra.ui;
  const next: Stroke = { ...stroke };
  if (Object.keys(extra).length > 0) next.extra = extra;
  else delete next.extra;
  return next;
}

/** A new stroke's picked colour, stored so that the list and a later recolour show it. */
export function withPickedColor(stroke: Stroke, hex: string, intensity: number, exposure: number): Stroke {
  const recoloured = withUi(stroke, { hex: hex.toLowerCase(), intensity, exposure: exposure === 0 ? undefined : exposure });
  recoloured.color = targetRadianceFromPick(hex, exposure, intensity);
  return recoloured;
}

/**
 * Recolours a stroke: the new hex and/or intensity, under the exposure it was painted at (so a
 * recolour changes what was asked for, not the brightness it was judged at).
 */
export function recoloured(stroke: Stroke, change: { hex?: string; intensity?: number }): Stroke {
  const ui = strokeUi(stroke);
  return withPickedColor(stroke, change.hex ?? ui.hex, change.intensity ?? ui.intensity, ui.exposure);
}

export function renamed(stroke: Stroke, name: string): Stroke {
  const trimmed = name.trim();
  return withUi(stroke, { name: trimmed === '' || trimmed === stroke.id ? undefined : trimmed });
}

export function withHidden(stroke: Stroke, hidden: boolean): Stroke {
  return withUi(stroke, { hidden: hidden ? true : undefined });
}

export { isHiddenStroke as isHidden, visibleStrokes } from '../core/strokes/strokeVisibility.ts';
