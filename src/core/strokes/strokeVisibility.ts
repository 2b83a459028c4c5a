// A stroke the artist hid (`ui.hidden`, one of the fields this project adds to a stroke:
// docs/contract.md) takes no part in the solve — in the app and on the command line alike, so a
// saved session gives the same light in both.

import type { Stroke } from '../formats/Session.ts';

export function isHiddenStroke(stroke: Stroke): boolean {
  const ui = stroke.extra?.ui;
  return ui !== null && typeof ui === 'object' && !Array.isArray(ui) && (ui as Record<string, unknown>).hidden === true;
}

/** The strokes that count, in their order. */
export function visibleStrokes(strokes: readonly Stroke[]): Stroke[] {
  return strokes.filter((s) => !isHiddenStroke(s));
}
