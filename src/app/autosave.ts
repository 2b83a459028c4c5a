// Where autosaves live in the browser. Each tab edits its own design, kept in its own localStorage
// slot: the session as its file text (`illumination-brush:design:ID`) beside a small record of who
// wrote it and when (`…:design-info:ID`, recentDesigns.ts). The tab's design id is in
// sessionStorage, so a reload of the same tab finds its slot again. The bytes of a model the user
// opened are in IndexedDB (too big for localStorage) under a key made once per opened model and
// never rewritten, so two tabs never overwrite each other's model. A design's undo history is in
// IndexedDB too (`histories`, under the design's id; historyAutosave.ts), removed with the design.
// View preferences (exposure, brush, camera) are kept beside the designs, shared by all tabs.
//
// Writes throw what the browser throws (QuotaExceededError, SecurityError in a locked-down
// window): the caller tells the user. Reads answer null when there is nothing readable.

import { parseDesignInfo, type DesignInfo } from './recentDesigns.ts';

const PREFIX = 'illumination-brush:';
const DESIGN_PREFIX = `${PREFIX}design:`;
const INFO_PREFIX = `${PREFIX}design-info:`;
const PREFS_KEY = `${PREFIX}prefs`;
/** The single slot every tab shared before designs were kept per tab. */
export const LEGACY_SESSION_KEY = `${PREFIX}session`;
/** An autosave that could not be read, kept aside rather than thrown away. */
export const UNREADABLE_KEY = `${PREFIX}unreadable-design`;
/** sessionStorage: the id of the design this tab edits. */
export const TAB_DESIGN_KEY = `${PREFIX}tab-design`;
const DB_NAME = 'illumination-brush-app';
const STORE = 'models';
const HISTORIES = 'histories';
/** The model the single-slot autosave kept. */
export const LEGACY_MODEL_KEY = 'current';

export const designKey = (id: string) => `${DESIGN_PREFIX}${id}`;
export const designInfoKey = (id: string) => `${INFO_PREFIX}${id}`;

/** A model opened from disk: its main file first, then any files it refers to (glTF buffers). */
export interface StoredModel {
  name: string;
  files: { name: string; bytes: Uint8Array }[];
}

/** A random id (design ids, model keys): 96 bits, from crypto.getRandomValues (also in plain http). */
export function randomId(): string {
  const bytes = crypto.getRandomValues(new Uint8Array(12));
  return Array.from(bytes, (b) => b.toString(16).padStart(2, '0')).join('');
}

function read(key: string): string | null {
  try {
    return localStorage.getItem(key);
  } catch {
    return null;
  }
}

function remove(key: string): void {
  try {
    localStorage.removeItem(key);
  } catch {
    /* nothing stored */
  }
}

export function readDesignText(id: string): string | null {
  return read(designKey(id));
}

export function readDesignInfo(id: string): DesignInfo | null {
  const text = read(designInfoKey(id));
  return text === null ? null : parseDesignInfo(id, text);
}

/** Writes a design's session text, then its record (so a record never names text not written). */
export function writeDesign(info: DesignInfo, text: string): void {
  localStorage.setItem(designKey(info.id), text);
  localStorage.setItem(designInfoKey(info.id), JSON.stringify(info));
}

export function removeDesign(id: string): void {
  remove(designKey(id));
  remove(designInfoKey(id));
  void deleteHistory(id).catch(() => undefined); // (a history left behind is only unused space)
}

/**
 * Every design in this browser's storage. A slot whose record is missing or unreadable (a write
 * cut short) is listed as saved at time 0, so it is offered last and pruned first.
 */
export function listDesigns(): DesignInfo[] {
  const ids = new Set<string>();
  try {
    for (let k = 0; k < localStorage.length; k++) {
      const key = localStorage.key(k);
      if (key?.startsWith(DESIGN_PREFIX)) ids.add(key.slice(DESIGN_PREFIX.length));
      else if (key?.startsWith(INFO_PREFIX)) ids.add(key.slice(INFO_PREFIX.length));
    }
  } catch {
    return [];
  }
  return [...ids].map((id) => readDesignInfo(id) ?? { id, savedAt: 0, writer: '', strokes: 0, mesh: '' });
}

export function readLegacySession(): string | null {
  return read(LEGACY_SESSION_KEY);
}

export function removeLegacySession(): void {
  remove(LEGACY_SESSION_KEY);
}

/** Keeps an unreadable autosave's text aside (one, the latest). */
export function keepUnreadable(text: string): void {
  try {
    localStorage.setItem(UNREADABLE_KEY, text);
  } catch {
    /* no room: the message has told the user it could not be read */
  }
}

export function readTabDesignId(): string | null {
  try {
    return sessionStorage.getItem(TAB_DESIGN_KEY);
  } catch {
    return null;
  }
}

export function writeTabDesignId(id: string): void {
  try {
    sessionStorage.setItem(TAB_DESIGN_KEY, id);
  } catch {
    /* without it a reload opens the design like a new tab does: the most recent free one */
  }
}

export function savePrefs(prefs: object): void {
  try {
    localStorage.setItem(PREFS_KEY, JSON.stringify(prefs));
  } catch {
    /* preferences are a convenience */
  }
}

/** The stored preferences object, or {} when there is none or it is unreadable. */
export function loadPrefs(): Record<string, unknown> {
  try {
    const value: unknown = JSON.parse(localStorage.getItem(PREFS_KEY) ?? '{}');
    return value && typeof value === 'object' && !Array.isArray(value) ? (value as Record<string, unknown>) : {};
  } catch {
    return {};
  }
}

function openDb(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const request = indexedDB.open(DB_NAME, 2);
    request.onupgradeneeded = () => {
      const db = request.result;
      if (!db.objectStoreNames.contains(STORE)) db.createObjectStore(STORE);
      if (!db.objectStoreNames.contains(HISTORIES)) db.createObjectStore(HISTORIES);
    };
    request.onsuccess = () => resolve(request.result);
    request.onerror = () => reject(request.error ?? new Error('autosave: cannot open IndexedDB'));
    request.onblocked = () => reject(new Error('autosave: IndexedDB is blocked by another tab'));
  });
}

async function withStore<R>(mode: IDBTransactionMode, use: (store: IDBObjectStore) => IDBRequest<R>, name = STORE): Promise<R> {
  const db = await openDb();
  try {
    return await new Promise<R>((resolve, reject) => {
      const transaction = db.transaction(name, mode);
      const request = use(transaction.objectStore(name));
      let result: R;
      request.onsuccess = () => (result = request.result);
      // A write counts once it is committed, not when the request succeeds.
      transaction.oncomplete = () => resolve(result);
      transaction.onerror = () => reject(transaction.error ?? request.error ?? new Error('autosave: IndexedDB request failed'));
      transaction.onabort = () => reject(transaction.error ?? new Error('autosave: IndexedDB transaction aborted'));
    });
  } finally {
    db.close();
  }
}

export async function saveModel(key: string, model: StoredModel): Promise<void> {
  await withStore('readwrite', (store) => store.put(model, key));
}

export async function loadModel(key: string): Promise<StoredModel | null> {
  try {
    const value = (await withStore('readonly', (store) => store.get(key))) as StoredModel | undefined;
    return value && typeof value.name === 'string' && Array.isArray(value.files) ? value : null;
  } catch {
    return null;
  }
}

export async function modelKeys(): Promise<string[]> {
  const keys = await withStore('readonly', (store) => store.getAllKeys());
  return keys.filter((k): k is string => typeof k === 'string');
}

export async function deleteModel(key: string): Promise<void> {
  await withStore('readwrite', (store) => store.delete(key));
}

/** A design's undo history as session texts (historyAutosave.ts). */
export interface StoredHistory {
  /** The model every state is painted on (its ref). */
  model: string;
  /** The state the history was written at; `past` leads to it, `future` (nearest first) away from it. */
  present: string;
  past: string[];
  future: string[];
}

export async function saveHistory(id: string, history: StoredHistory): Promise<void> {
  await withStore('readwrite', (store) => store.put(history, id), HISTORIES);
}

export async function loadHistory(id: string): Promise<StoredHistory | null> {
  try {
    const value = (await withStore('readonly', (store) => store.get(id), HISTORIES)) as StoredHistory | undefined;
    const texts = (v: unknown) => Array.isArray(v) && v.every((t) => typeof t === 'string');
    return value && typeof value.model === 'string' && typeof value.present === 'string' && texts(value.past) && texts(value.future) ? value : null;
  } catch {
    return null;
  }
}

export async function deleteHistory(id: string): Promise<void> {
  await withStore('readwrite', (store) => store.delete(id), HISTORIES);
}
