// A design's undo history kept with its autosave, so that Undo after a reload steps back as it
// would have before (autosave.ts keeps it in IndexedDB under the design's id). What is kept: the
// steps painted on the current model — a step that changed the model ends it, as that model may be
// gone — at most MAX_STEPS of them and MAX_TEXT characters of session text (the oldest go first;
// the redo side likewise, farthest first).
//
// The history is written a moment after the last change (the design itself is written at once);
// a reload inside that moment finds the history one write behind the design, and the history's
// state then becomes the last step before the design's (steps made in between are one step).

import { parseSession, serializeSession } from '../core/formats/sessionFile.ts';
import type { Session } from '../core/formats/Session.ts';
import type { StoredHistory } from './autosave.ts';
import type { DesignSteps } from './DesignDocument.ts';
import type { DesignState } from './DesignState.ts';
import { sessionOn } from './sessionLoading.ts';

export const MAX_STEPS = 200;
/** ~50 MB of UTF-16 text. */
export const MAX_TEXT = 25 * 2 ** 20;

export interface HistoryLimits {
  steps: number;
  text: number;
}

const LIMITS: HistoryLimits = { steps: MAX_STEPS, text: MAX_TEXT };

/** Session texts, each made once per (immutable) session. */
export class SessionTexts {
  private readonly texts = new WeakMap<Session, string>();

  of(session: Session): string {
    let text = this.texts.get(session);
    if (text === undefined) this.texts.set(session, (text = serializeSession(session)));
    return text;
  }
}

/** The record to keep of `present` and its steps, bounded by `limits`. */
export function historyRecord(present: DesignState, steps: DesignSteps, texts: SessionTexts, limits: HistoryLimits = LIMITS): StoredHistory {
  const presentText = texts.of(present.session);
  let budget = limits.text - presentText.length;
  // Nearest first, while on the same model and within the limits.
  const keep = (states: readonly DesignState[]): string[] => {
    const kept: string[] = [];
    for (const state of states) {
      if (state.model !== present.model || kept.length >= limits.steps) break;
      const text = texts.of(state.session);
      if (text.length > budget) break;
      budget -= text.length;
      kept.push(text);
    }
    return kept;
  };
  const past = keep([...steps.past].reverse()).reverse();
  const future = keep(steps.future);
  return { model: present.model.ref, present: presentText, past, future };
}

/**
 * The steps `record` keeps around `present` (whose autosaved text is `presentText`), or null when
 * it is another model's. A state that no longer reads ends its side of the history there.
 */
export function restoredSteps(record: StoredHistory, present: DesignState, presentText: string): DesignSteps | null {
  if (record.model !== present.model.ref) return null;
  const read = (texts: readonly string[]): DesignState[] => {
    const states: DesignState[] = [];
    for (const text of texts) {
      try {
        const state = sessionOn(parseSession(text, 'autosaved history'), present.model, 'autosaved history');
        // (the photograph the design has now, where a step shows the same one)
        if (present.plate && state.session.background?.image === present.plate.ref) state.plate = present.plate;
        if (present.environment && state.session.environment?.image === present.environment.ref && state.session.environment.strength === present.session.environment?.strength) state.environment = present.environment;
        states.push(state);
      } catch {
        break;
      }
    }
    return states;
  };
  if (record.present === presentText) return { past: read([...record.past].reverse()).reverse(), future: read(record.future) };
  // One write behind: the history's present is the step before the design's, and its redo side is gone.
  return { past: read([record.present, ...[...record.past].reverse()]).reverse(), future: [] };
}
