// transferCacheKey (same model + settings → same key; any change → another) and TransferCache
// (round trip through an IndexedDB-shaped store; soft failure without IndexedDB).
import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { icosphere, torus } from '../src/core/mesh/primitives.ts';
import { transferCacheKey, TRANSFER_KERNEL_VERSION } from '../src/core/prt/transferKey.ts';
import { TransferCache, TRANSFER_DB_NAME, TRANSFER_STORE } from '../src/workers/transferCache.ts';

describe('transferCacheKey', () => {
  const mesh = icosphere(2);
  const options = { bands: 3, samples: 256, shadows: true };

  test('same content (a copy) and same settings → same key; seed 0 is the default', () => {
    const copy = { positions: mesh.positions.slice(), normals: mesh.normals.slice(), indices: mesh.indices.slice() };
    expect(transferCacheKey(copy, options)).toBe(transferCacheKey(mesh, options));
    expect(transferCacheKey(mesh, { ...options, seed: 0 })).toBe(transferCacheKey(mesh, options));
    expect(transferCacheKey(mesh, options)).toMatch(new RegExp(`^prt${TRANSFER_KERNEL_VERSION}:V162:T320:[0-9a-f]{16}:b3:s256:shadowed:seed0$`));
  });

  test('every option changes the key', () => {
    const keys = new Set([
      transferCacheKey(mesh, options),
      transferCacheKey(mesh, { ...options, bands: 4 }),
      transferCacheKey(mesh, { ...options, samples: 257 }),
      transferCacheKey(mesh, { ...options, shadows: false }),
      transferCacheKey(mesh, { ...options, seed: 1 }),
    ]);
    expect(keys.size).toBe(5);
    expect(() => transferCacheKey(mesh, { ...options, bands: 0 })).toThrow(/prt: bands/);
  });

  test('property (seed 2024): changing one position, normal or index bit changes the hash', () => {
    const base = torus(1, 0.3, 24, 12);
    const baseKey = transferCacheKey(base, options);
    fc.assert(fc.property(fc.constantFrom('positions', 'normals', 'indices'), fc.nat(), fc.integer({ min: 0, max: 31 }), (field, at, bit) => {
      const changed = { positions: base.positions.slice(), normals: base.normals.slice(), indices: base.indices.slice() };
      const array = changed[field as 'positions' | 'normals' | 'indices'];
      const words = new Uint32Array(array.buffer);
      words[at % words.length] ^= 1 << bit;
      return transferCacheKey(changed, options) !== baseKey;
    }), { seed: 2024, numRuns: 300 });
  });

  test('moving data between arrays changes the hash (positions/normals boundary)', () => {
    const a = { positions: new Float32Array([1, 2, 3, 4, 5, 6]), normals: new Float32Array([0, 0, 1, 0, 0, 1]), indices: new Uint32Array(0) };
    const b = { positions: new Float32Array([1, 2, 3, 4, 5, 6]), normals: new Float32Array([0, 0, 1, 0, 0, 1]), indices: new Uint32Array(0) };
    b.positions[5] = 0; b.normals[0] = 6; // same word multiset, different arrays
    expect(transferCacheKey(a, options)).not.toBe(transferCacheKey(b, options));
  });
});

/**
 * A minimal in-memory IndexedDB (open with upgrade, one transaction per call, get/put with
 * structured clone), enough to run TransferCache's real code path in Node.
 */
function memoryIndexedDB(): { factory: IDBFactory; stores: Map<string, Map<string, Map<string, unknown>>> } {
  const databases = new Map<string, Map<string, Map<string, unknown>>>();
  const later = (f: () => void): void => { setTimeout(f, 0); };
  const makeRequest = <T>(run: () => T): IDBRequest<T> => {
    const req = { result: undefined as T, error: null, onsuccess: null as null | (() => void), onerror: null as null | (() => void) };
    later(() => { req.result = run(); req.onsuccess?.(); });
    return req as unknown as IDBRequest<T>;
  };
  const factory = {
    open(name: string, version: number) {
      const req = { result: undefined as unknown, onupgradeneeded: null as null | (() => void), onsuccess: null as null | (() => void), onerror: null, onblocked: null };
      later(() => {
        const fresh = !databases.has(name);
        if (fresh) databases.set(name, new Map());
        const stores = databases.get(name)!;
        const db = {
          version,
          objectStoreNames: { contains: (s: string) => stores.has(s) },
          createObjectStore: (s: string) => { stores.set(s, new Map()); },
          onversionchange: null,
          close: () => undefined,
          transaction: (storeName: string) => {
            const store = stores.get(storeName);
            if (!store) throw new Error(`NotFoundError: ${storeName}`);
            const tx = {
              oncomplete: null as null | (() => void), onerror: null, onabort: null, error: null,
              objectStore: () => ({
                get: (key: string) => makeRequest(() => (store.has(key) ? structuredClone(store.get(key)) : undefined)),
                put: (value: unknown, key: string) => makeRequest(() => { store.set(key, structuredClone(value)); later(() => tx.oncomplete?.()); return key; }),
              }),
            };
            return tx;
          },
        };
        req.result = db;
        if (fresh) (req.onupgradeneeded as null | (() => void))?.();
        req.onsuccess?.();
      });
      return req;
    },
  };
  return { factory: factory as unknown as IDBFactory, stores: databases };
}

describe('TransferCache', () => {
  test('round trip through an IndexedDB-shaped store', async () => {
    const { factory, stores } = memoryIndexedDB();
    const cache = new TransferCache(factory);
    expect(await cache.get('k')).toBeUndefined();
    const data = new Float32Array([1, -2.5, 3e-8, 4]);
    await cache.put('k', data);
    data[0] = 99; // the cache holds its own copy
    const back = await cache.get('k');
    expect(back).toBeInstanceOf(Float32Array);
    expect(Array.from(back!)).toEqual([1, -2.5, Math.fround(3e-8), 4]);
    expect(stores.get(TRANSFER_DB_NAME)?.has(TRANSFER_STORE)).toBe(true);
    // A second cache object on the same database sees the entry.
    expect(Array.from((await new TransferCache(factory).get('k'))!)).toEqual([1, -2.5, Math.fround(3e-8), 4]);
  });

  test('without IndexedDB (Node) it is an empty cache that accepts puts', async () => {
    expect((globalThis as { indexedDB?: unknown }).indexedDB).toBeUndefined();
    const cache = new TransferCache();
    await expect(cache.put('k', new Float32Array([1, 2]))).resolves.toBeUndefined();
    await expect(cache.get('k')).resolves.toBeUndefined();
  });

  test('a factory that throws or errors behaves as an empty cache', async () => {
    const throwing = { open: () => { throw new Error('SecurityError'); } } as unknown as IDBFactory;
    const erroring = {
      open: () => {
        const req = { onerror: null as null | (() => void), onsuccess: null, onupgradeneeded: null, onblocked: null, error: new Error('QuotaExceeded') };
        setTimeout(() => req.onerror?.(), 0);
        return req;
      },
    } as unknown as IDBFactory;
    for (const factory of [throwing, erroring]) {
      const cache = new TransferCache(factory);
      await cache.put('k', new Float32Array([1]));
      expect(await cache.get('k')).toBeUndefined();
    }
  });
});
