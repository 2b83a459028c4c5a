// Transfers kept across sessions in IndexedDB (database 'illumination-brush', object store
// 'transfer', keys from core/prt/transferKey.ts), so reopening a model with the same settings
// skips the precompute. It fails soft: without IndexedDB (Node, private browsing, a blocked or
// broken database, a full quota) get() answers undefined and put() does nothing; a cache can
// only ever save time, never cost a result.

export const TRANSFER_DB_NAME = 'illumination-brush';
export const TRANSFER_STORE = 'transfer';
const DB_VERSION = 1;

function request<T>(req: IDBRequest<T>): Promise<T> {
  return new Promise<T>((resolve, reject) => {
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error('transferCache: request failed'));
  });
}

export class TransferCache {
  private readonly factory: IDBFactory | undefined;
  private database: Promise<IDBDatabase | undefined> | undefined;

  /** `factory` defaults to the global indexedDB (absent in Node: the cache is then always empty). */
  constructor(factory: IDBFactory | undefined = (globalThis as { indexedDB?: IDBFactory }).indexedDB) {
    this.factory = factory;
  }

  private open(): Promise<IDBDatabase | undefined> {
    this.database ??= new Promise<IDBDatabase | undefined>((resolve) => {
      try {
        if (!this.factory) { resolve(undefined); return; }
        const req = this.factory.open(TRANSFER_DB_NAME, DB_VERSION);
        req.onupgradeneeded = () => {
          if (!req.result.objectStoreNames.contains(TRANSFER_STORE)) req.result.createObjectStore(TRANSFER_STORE);
        };
        req.onsuccess = () => {
          const db = req.result;
          // Another tab upgrading the database: let it, and stop using ours.
          db.onversionchange = () => { db.close(); this.database = undefined; };
          resolve(db);
        };
        req.onerror = () => resolve(undefined);
        req.onblocked = () => resolve(undefined);
      } catch {
        resolve(undefined);
      }
    });
    return this.database;
  }

  /** The stored transfer, or undefined when absent or when the cache is unavailable. */
  async get(key: string): Promise<Float32Array | undefined> {
    try {
      const db = await this.open();
      if (!db) return undefined;
      const value: unknown = await request(db.transaction(TRANSFER_STORE, 'readonly').objectStore(TRANSFER_STORE).get(key));
      if (value instanceof Float32Array) return value;
      if (value instanceof ArrayBuffer) return new Float32Array(value);
      return undefined;
    } catch {
      return undefined;
    }
  }

  /** Stores a copy of `data` under `key`; errors (quota, no IndexedDB) are swallowed. */
  async put(key: string, data: Float32Array): Promise<void> {
    try {
      const db = await this.open();
      if (!db) return;
      // A plain ArrayBuffer copy: SharedArrayBuffer-backed arrays cannot be stored.
      const copy = new Float32Array(data.length);
      copy.set(data);
      const tx = db.transaction(TRANSFER_STORE, 'readwrite');
      tx.objectStore(TRANSFER_STORE).put(copy.buffer, key);
      await new Promise<void>((resolve, reject) => {
        tx.oncomplete = () => resolve();
        tx.onerror = () => reject(tx.error);
        tx.onabort = () => reject(tx.error);
      });
    } catch {
      // fail soft
    }
  }
}
