// The designs autosaved in this browser, one per tab that edited one: the record kept beside each
// (who wrote it last and when, what it is) and the rules over them — which are offered to restore,
// which are pruned. Pure: autosave.ts reads and writes the records.

export interface DesignInfo {
  id: string;
  /** When its session was last written (ms since the epoch). */
  savedAt: number;
  /** The page that wrote it last (one id per page load): how a tab sees that another wrote its slot. */
  writer: string;
  strokes: number;
  /** The session's `mesh`. */
  mesh: string;
  /** Its model's key in IndexedDB, when the model came from a file. */
  model?: string;
  /** Its background photograph's key in IndexedDB (the same store as the models'). */
  plate?: string;
  /** Its base environment's key in IndexedDB (the same store). */
  environment?: string;
}

/** How many designs are kept; older ones are pruned unless their tab is open. */
export const KEEP_DESIGNS = 10;

const isCount = (v: unknown): v is number => typeof v === 'number' && Number.isInteger(v) && v >= 0;

/** The record stored for design `id`, or null when it is not one. */
export function parseDesignInfo(id: string, text: string): DesignInfo | null {
  let value: Record<string, unknown>;
  try {
    value = JSON.parse(text) as Record<string, unknown>;
  } catch {
    return null;
  }
  if (!value || typeof value !== 'object') return null;
  const { savedAt, writer, strokes, mesh, model, plate, environment } = value;
  if (typeof savedAt !== 'number' || !Number.isFinite(savedAt) || typeof writer !== 'string' || !isCount(strokes) || typeof mesh !== 'string') return null;
  if (model !== undefined && typeof model !== 'string') return null;
  if (plate !== undefined && typeof plate !== 'string') return null;
  if (environment !== undefined && typeof environment !== 'string') return null;
  return {
    id, savedAt, writer, strokes, mesh,
    ...(model === undefined ? {} : { model }), ...(plate === undefined ? {} : { plate }), ...(environment === undefined ? {} : { environment }),
  };
}

/** Most recently saved first (ties: by id, so every tab sees the same order). */
export function byRecency(designs: readonly DesignInfo[]): DesignInfo[] {
  return [...designs].sort((a, b) => b.savedAt - a.savedAt || (a.id < b.id ? -1 : a.id > b.id ? 1 : 0));
}

/**
 * The designs to delete so that at most `keep` remain, oldest first to go; a design in `open`
 * (its tab is live, or it is this tab's) is never deleted, and counts towards `keep`.
 */
export function designsToPrune(designs: readonly DesignInfo[], open: ReadonlySet<string>, keep = KEEP_DESIGNS): string[] {
  const ordered = byRecency(designs);
  let room = Math.max(0, keep - ordered.filter((d) => open.has(d.id)).length);
  const prune: string[] = [];
  for (const design of ordered) {
    if (open.has(design.id)) continue;
    if (room > 0) room--;
    else prune.push(design.id);
  }
  return prune;
}

/** The model (photograph, environment) keys no kept design refers to. */
export function unreferencedModels(keys: readonly string[], designs: readonly DesignInfo[]): string[] {
  const used = new Set(designs.flatMap((d) => [d.model, d.plate, d.environment]).filter((m) => m !== undefined));
  return keys.filter((k) => !used.has(k));
}

/** The designs a tab may offer to restore: not its own, not open in a live tab; newest first. */
export function restorable(designs: readonly DesignInfo[], own: string, live: ReadonlySet<string>): DesignInfo[] {
  return byRecency(designs).filter((d) => d.id !== own && !live.has(d.id));
}

const plural = (n: number, word: string) => `${n.toLocaleString('en')} ${word}${n === 1 ? '' : 's'}`;

/**
 * "bunny · 3 strokes · 14:05"; "… · 12 Mar 14:05" when not today, "… · 12 Mar 2023 14:05" when not
 * this year (in the user's time zone).
 */
export function describeDesign(design: DesignInfo, now = Date.now()): string {
  const model = design.mesh.startsWith('builtin:') ? design.mesh.slice('builtin:'.length) : (design.mesh.split(/[\\/]/).pop() || 'a model');
  const when = new Date(design.savedAt);
  const today = new Date(now);
  const time = when.toLocaleTimeString('en-GB', { hour: '2-digit', minute: '2-digit' });
  const day = when.toLocaleDateString('en-GB', { day: 'numeric', month: 'short', ...(when.getFullYear() === today.getFullYear() ? {} : { year: 'numeric' }) });
  const stamp = design.savedAt <= 0 ? 'time unknown' : today.toDateString() === when.toDateString() ? time : `${day} ${time}`;
  return `${model} · ${plural(design.strokes, 'stroke')} · ${stamp}`;
}
