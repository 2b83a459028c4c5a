// The session reader under random and broken input (fast-check, fixed seeds named in the tests):
// random text, random JSON, every truncation of the contract's example, flipped bytes, fields
// replaced by awkward values, absurd counts and nesting. Each input is either read into a session
// that writes back and reads again to the same session, or refused with a SessionError naming the
// file and the field — never a TypeError/RangeError, a stack overflow or a hang — and
// Object.prototype is never touched.

import { afterAll, describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { checkSessionAgainstMesh, MAX_JSON_DEPTH, MAX_TRANSFER_SAMPLES, parseSession, serializeSession, SessionError } from '../src/core/formats/sessionFile.ts';
import type { Session } from '../src/core/formats/Session.ts';
import { validateTransferOptions } from '../src/core/prt/transferOptions.ts';
import { planeGrid } from '../src/core/mesh/primitives.ts';
import { expectReadOrCleanError, flippedBytes, text, truncations } from './fuzzInputs.ts';

const FILE = 'fuzz.ibsession.json';
const MESH = planeGrid(1, 4); // 25 vertices, 32 triangles

const EXAMPLE = `{
  "format": "illumination-brush-session",
  "version": 1,
  "mesh": "bunny.obj",
  "material": { "albedo": [0.8, 0.8, 0.8], "specular": [0.5, 0.5, 0.5], "shininess": 20 },
  "transfer": { "shadows": true, "samples": 1024, "bounces": 0 },
  "solver": { "bands": 3, "nonNegative": true, "adaptive": true },
  "rotation": [0, 0, 0, 1],
  "strokes": [
    { "id": "a", "kind": "diffuse", "color": [1.0, 0.6, 0.2], "vertices": [12, 13, 20] },
    { "id": "b", "kind": "diffuse", "color": [0.1, 0.2, 0.9],
      "path": [ { "face": 12, "bary": [0.2, 0.3, 0.5] }, { "face": 13, "bary": [0.6, 0.2, 0.2] } ],
      "radius": 0.01, "ui": { "name": "cool" } },
    { "id": "c", "kind": "specular", "color": [2.0, 2.0, 2.0], "eye": [0, 0.1, 0.4],
      "vertices": [3, 4], "rotation": [0, 0.6, 0, 0.8] }
  ],
  "app": { "exposure": -1 }
}`;

/** A session that was read must write back and read again to the same session. */
function checkSession(s: Session): void {
  const again = parseSession(serializeSession(s), FILE);
  expect(serializeSession(again)).toBe(serializeSession(s));
  try {
    checkSessionAgainstMesh(s, MESH, FILE);
  } catch (err) {
    if (!(err instanceof SessionError)) throw err;
  }
}

const readSession = (textIn: string) => expectReadOrCleanError(() => parseSession(textIn, FILE), SessionError, FILE, checkSession);

const prototypeBefore = Object.getOwnPropertyNames(Object.prototype).sort();
afterAll(() => {
  // No input above may have added to (or changed) Object.prototype.
  expect(Object.getOwnPropertyNames(Object.prototype).sort()).toEqual(prototypeBefore);
  expect(({} as Record<string, unknown>).polluted).toBeUndefined();
});

describe('the session reader on random and broken input', () => {
  it('the example reads (the variants below start from a real session)', () => {
    const s = parseSession(EXAMPLE, FILE);
    expect(s.strokes.map((k) => k.id)).toEqual(['a', 'b', 'c']);
    checkSessionAgainstMesh(s, MESH, FILE);
  });

  it('random text (fast-check, seed 901)', async () => {
    await fc.assert(fc.asyncProperty(fc.string({ unit: 'binary', maxLength: 300 }), async (t) => { await readSession(t); }), { seed: 901, numRuns: 500 });
  });

  it('random JSON (fast-check, seed 902)', async () => {
    await fc.assert(fc.asyncProperty(fc.jsonValue({ maxDepth: 4 }), async (json) => {
      await readSession(JSON.stringify(json));
      // The same JSON with the head a session needs, so the reader goes past its first checks.
      if (json !== null && typeof json === 'object' && !Array.isArray(json)) {
        await readSession(JSON.stringify({ ...json, format: 'illumination-brush-session', version: 1, mesh: 'm.obj' }));
      }
    }), { seed: 902, numRuns: 500 });
  });

  it('every truncation of the example', async () => {
    let refused = 0;
    for (const prefix of truncations(text(EXAMPLE))) if ((await readSession(new TextDecoder().decode(prefix))) === 'refused') refused++;
    expect(refused).toBe(EXAMPLE.length); // no proper prefix of a JSON object is JSON
  });

  it('flipped bytes in the example (fast-check, seed 903)', async () => {
    await fc.assert(fc.asyncProperty(flippedBytes(text(EXAMPLE)), async (bytes) => {
      await readSession(new TextDecoder().decode(bytes));
    }), { seed: 903, numRuns: 500 });
  });

  it('a field anywhere replaced by an awkward value (fast-check, seed 904)', async () => {
    type Path = (string | number)[];
    const paths = (v: unknown, prefix: Path = []): Path[] => {
      if (v === null || typeof v !== 'object') return [prefix];
      const entries = Array.isArray(v) ? v.map((x, k) => [k, x] as const) : Object.entries(v);
      return [prefix, ...entries.flatMap(([k, x]) => paths(x, [...prefix, k]))];
    };
    const base = JSON.parse(EXAMPLE);
    const all = paths(base).filter((p) => p.length > 0);
    const awkward = fc.oneof(
      fc.constantFrom(null, -1, 0, 1.5, 2 ** 31, 2 ** 53, -0, 1e308, '', 'x', true, [], {}, [0, 0], [0, 0, 0, 0], ['a', 'b', 'c'],
        { __proto__: null, polluted: true }, JSON.parse('{"__proto__": {"polluted": true}}')),
      fc.jsonValue({ maxDepth: 2 }),
    );
    await fc.assert(fc.asyncProperty(fc.array(fc.tuple(fc.nat(all.length - 1), awkward), { minLength: 1, maxLength: 3 }), async (changes) => {
      const json = structuredClone(base);
      for (const [p, value] of changes) {
        const path = all[p];
        let at = json;
        for (const key of path.slice(0, -1)) { at = at?.[key]; }
        if (at !== null && typeof at === 'object') Object.defineProperty(at, path[path.length - 1], { value, enumerable: true, writable: true, configurable: true });
      }
      await readSession(JSON.stringify(json));
    }), { seed: 904, numRuns: 600 });
  });
});

describe('absurd counts and nesting in a session', () => {
  const HEAD = '"format": "illumination-brush-session", "version": 1, "mesh": "m.obj"';

  it('2³¹ samples is refused by the session reader, at the transfer precomputation\'s own limit', async () => {
    const error = (samples: number) => {
      try { parseSession(`{${HEAD}, "transfer": {"samples": ${samples}}}`, FILE); } catch (err) { return err as SessionError; }
      return undefined;
    };
    expect(error(2 ** 31)?.message).toBe(`${FILE}: transfer.samples: at most ${MAX_TRANSFER_SAMPLES} samples, got 2147483648`);
    expect(error(MAX_TRANSFER_SAMPLES)).toBeUndefined();
    expect(error(MAX_TRANSFER_SAMPLES + 1)).toBeInstanceOf(SessionError);
    // The limit is the precomputation's: what the session takes, it takes, and no more.
    expect(() => validateTransferOptions({ bands: 3, samples: MAX_TRANSFER_SAMPLES, shadows: true })).not.toThrow();
    expect(() => validateTransferOptions({ bands: 3, samples: MAX_TRANSFER_SAMPLES + 1, shadows: true })).toThrow();
  });

  it('vertex 2³¹ parses and is refused against the mesh, naming the stroke', () => {
    const s = parseSession(`{${HEAD}, "strokes": [{"id": "far", "kind": "diffuse", "color": [1, 1, 1], "vertices": [0, 2147483648]}]}`, FILE);
    expect(() => checkSessionAgainstMesh(s, MESH, FILE)).toThrow(`${FILE}: strokes[0].vertices[1]: stroke "far" paints vertex 2147483648, but the mesh "m.obj" has 25 vertices`);
  });

  it('nesting 100,000 levels deep in an unknown field is refused quickly, naming where', async () => {
    const depth = 100_000;
    const deep = `{${HEAD}, "app": {"layers": ${'['.repeat(depth)}${']'.repeat(depth)}}}`;
    expect(await readSession(deep)).toBe('refused');
    expect(() => parseSession(deep, FILE)).toThrow(new RegExp(`^${FILE}: app\\.layers(\\[0\\]){${MAX_JSON_DEPTH - 2}}: nested more than ${MAX_JSON_DEPTH} levels deep$`));
    // As deep as allowed still reads and writes back.
    const ok = `{${HEAD}, "app": ${'['.repeat(MAX_JSON_DEPTH - 1)}${']'.repeat(MAX_JSON_DEPTH - 1)}}`;
    expect(await readSession(ok)).toBe('read');
  });

  it('a session with 20 levels of nested arrays writes back in linear time (the serializer once took 2^depth)', async () => {
    const nested = (d: number): unknown => (d === 0 ? ['a long enough leaf string to need many lines'] : [nested(d - 1), nested(0)]);
    expect(await readSession(JSON.stringify({ format: 'illumination-brush-session', version: 1, mesh: 'm.obj', app: nested(20) }))).toBe('read');
  });

  it('20,000 strokes and a 200,000-vertex stroke read', async () => {
    const strokes = Array.from({ length: 20_000 }, (_, k) => `{"id": "s${k}", "kind": "diffuse", "color": [1, 1, 1], "vertices": [${k % 25}]}`);
    expect(await readSession(`{${HEAD}, "strokes": [${strokes.join(',')}]}`)).toBe('read');
    const many = `{${HEAD}, "strokes": [{"id": "big", "kind": "diffuse", "color": [1, 1, 1], "vertices": [${new Array(200_000).fill(7).join(',')}]}]}`;
    expect(await readSession(many)).toBe('read');
  });
});
