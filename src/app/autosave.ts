// Nothing lost on reload (JOURNEYS.md 6): the session, as its file text, in localStorage after
// every change; the bytes of a model the user opened in IndexedDB (too big for localStorage);
// view preferences (exposure, brush, camera) beside the session.

const SESSION_KEY = 'illumination-brush:session';
const PREFS_KEY = 'illumination-brush:prefs';
const DB_NAME = 'illumination-brush-app';
const STORE = 'models';
const MODEL_KEY = 'current';

/** A model opened from disk: its main file first, then any files it refers to (glTF buffers). */
export interface StoredModel {
  name: string;
  files: { name: string; bytes: Uint8Array }[];
}

export function saveSessionText(text: string): boolean {
  try {
    localStorage.setItem(SESSION_KEY, text);
    return true;
  } catch {
    return false; // quota or storage disabled: the app keeps working, only reload loses the design
  }
}

export function loadSessionText(): string | null {
  try {
    return localStorage.getItem(SESSION_KEY);
  } catch {
    return null;
  }
}

export function clearSessionText(): void {
  try {
    localStorage.removeItem(SESSION_KEY);
  } catch {
    /* nothing stored */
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
    const request = indexedDB.open(DB_NAME, 1);
    request.onupgradeneeded = () => request.result.createObjectStore(STORE);
    request.onsuccess = () => resolve(request.result);
    request.onerror = () => reject(request.error ?? new Error('autosave: cannot open IndexedDB'));
  });
}

async function withStore<R>(mode: IDBTransactionMode, use: (store: IDBObjectStore) => IDBRequest<R>): Promise<R> {
  const db = await openDb();
  try {
    return await new Promise<R>((resolve, reject) => {
      const request = use(db.transaction(STORE, mode).objectStore(STORE));
      request.onsuccess = () => resolve(request.result);
      request.onerror = () => reject(request.error ?? new Error('autosave: IndexedDB request failed'));
    });
  } finally {
    db.close();
  }
}

export async function saveModel(model: StoredModel): Promise<void> {
  await withStore('readwrite', (store) => store.put(model, MODEL_KEY));
}

export async function loadModel(): Promise<StoredModel | null> {
  try {
    const value = (await withStore('readonly', (store) => store.get(MODEL_KEY))) as StoredModel | undefined;
    return value && typeof value.name === 'string' && Array.isArray(value.files) ? value : null;
  } catch {
    return null;
  }
}
