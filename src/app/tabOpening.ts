// Which design a tab opens on, as a Blender or Photoshop user would expect of a second window:
//   reload     the tab's own design again (its id is in sessionStorage, its lock free once the
//              page it replaces has gone);
//   copy       a duplicated tab (the browser copied the sessionStorage, but the tab it came from
//              still holds the design): a copy of that design, from now on autosaved on its own;
//   recovered  a new tab: the most recent design that no live tab has open, claimed atomically;
//   new        a new tab when every design is open elsewhere (or there is none): a fresh design.
// The single-slot autosave of earlier versions is moved into a design slot first.

import type { TabPresence } from './TabPresence.ts';
import type { DesignSlot } from './TabAutosave.ts';
import {
  LEGACY_MODEL_KEY, LEGACY_SESSION_KEY, listDesigns, randomId, readDesignInfo, readDesignText, readLegacySession, readTabDesignId,
  removeDesign, removeLegacySession, writeDesign, writeTabDesignId,
} from './autosave.ts';
import { restorable, type DesignInfo } from './recentDesigns.ts';

export type Opening =
  | { kind: 'reload'; slot: DesignSlot }
  | { kind: 'copy'; slot: DesignSlot; from: string }
  | { kind: 'recovered'; slot: DesignSlot }
  /** `busy`: how many designs are open in other tabs. */
  | { kind: 'new'; slot: DesignSlot; busy: number };

/** How long a reloaded tab waits for the page it replaces to let go of its design. */
const RELOAD_WAIT_MS = 2000;

async function newSlot(presence: TabPresence): Promise<DesignSlot> {
  const id = randomId();
  await presence.claim(id);
  writeTabDesignId(id);
  return { id, text: null, info: null };
}

/**
 * The design this tab opens on, claimed. `fresh`: the tab opens something else (`?session=`), so
 * it takes a new slot and leaves every autosaved design as it is.
 */
export async function openTabDesign(presence: TabPresence, options: { fresh: boolean }): Promise<Opening> {
  await migrateSingleSlot(presence);
  if (options.fresh) return { kind: 'new', slot: await newSlot(presence), busy: 0 };
  const own = readTabDesignId();
  const ownText = own === null ? null : readDesignText(own);
  if (own !== null && ownText !== null) {
    const info = readDesignInfo(own);
    if (await presence.claim(own, RELOAD_WAIT_MS)) return { kind: 'reload', slot: { id: own, text: ownText, info, model: info?.model, plate: info?.plate, environment: info?.environment } };
    const slot = await newSlot(presence);
    return { kind: 'copy', from: own, slot: { ...slot, text: ownText, model: info?.model, plate: info?.plate, environment: info?.environment } };
  }
  const live = (await presence.liveIds()) ?? new Set<string>();
  const designs = listDesigns();
  for (const design of restorable(designs, '', live)) {
    const text = readDesignText(design.id);
    if (text === null || !(await presence.claim(design.id))) continue;
    writeTabDesignId(design.id);
    return { kind: 'recovered', slot: { id: design.id, text, info: design, model: design.model } };
  }
  return { kind: 'new', slot: await newSlot(presence), busy: designs.filter((d) => live.has(d.id)).length };
}

/** What the single shared slot held, as a design of its own; the old key is then removed. */
async function migrateSingleSlot(presence: TabPresence): Promise<void> {
  if (readLegacySession() === null) return;
  await presence.exclusive('migrate', async () => {
    const text = readLegacySession(); // another tab may have moved it meanwhile
    if (text === null) return;
    let strokes = 0;
    let mesh = '';
    try {
      const value = JSON.parse(text) as { strokes?: unknown; mesh?: unknown };
      if (Array.isArray(value.strokes)) strokes = value.strokes.length;
      if (typeof value.mesh === 'string') mesh = value.mesh;
    } catch {
      /* unreadable: moved all the same, restoring it says what is wrong */
    }
    const info: DesignInfo = {
      id: randomId(), savedAt: Date.now(), writer: 'single-slot autosave', strokes, mesh,
      ...(mesh && !mesh.startsWith('builtin:') ? { model: LEGACY_MODEL_KEY } : {}),
    };
    try {
      writeDesign(info, text);
    } catch (error) {
      // Storage near its quota may hold the design only once: make room by removing the old key,
      // and put it back (into the room just freed) if the move still fails.
      if (!(error instanceof DOMException && error.name === 'QuotaExceededError')) return;
      removeLegacySession();
      try {
        writeDesign(info, text);
      } catch {
        removeDesign(info.id);
        try {
          localStorage.setItem(LEGACY_SESSION_KEY, text);
        } catch {
          /* the room freed was taken meanwhile: nothing more can be done here */
        }
        return;
      }
    }
    removeLegacySession();
  });
}
