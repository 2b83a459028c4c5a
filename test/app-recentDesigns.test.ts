// The rules over the autosaved designs (src/app/recentDesigns.ts): which are pruned (never an open
// one, the most recent kept), which are offered, the stored record read back, the line shown.
import fc from 'fast-check';
import { describe, expect, test } from 'vitest';
import {
  KEEP_DESIGNS, byRecency, describeDesign, designsToPrune, parseDesignInfo, restorable, unreferencedModels, type DesignInfo,
} from '../src/app/recentDesigns.ts';

const design = (id: string, savedAt: number, extra: Partial<DesignInfo> = {}): DesignInfo => ({ id, savedAt, writer: 'w', strokes: 1, mesh: 'builtin:bunny', ...extra });

/** Up to 30 designs with distinct ids, save times that may tie, and a random subset open. */
const designsAndOpen = fc
  .uniqueArray(fc.record({ id: fc.stringMatching(/^[0-9a-f]{4}$/), savedAt: fc.integer({ min: 0, max: 40 }) }), { maxLength: 30, selector: (d) => d.id })
  .chain((list) => fc.tuple(fc.constant(list.map((d) => design(d.id, d.savedAt))), fc.subarray(list.map((d) => d.id)), fc.integer({ min: 0, max: 12 })));

describe('recent designs', () => {
  test('pruning (fast-check seed 7): never an open design; the most recent kept, up to the cap', () => {
    fc.assert(fc.property(designsAndOpen, ([designs, openIds, keep]) => {
      const open = new Set(openIds);
      const pruned = new Set(designsToPrune(designs, open, keep));
      for (const id of open) expect(pruned.has(id)).toBe(false);
      const kept = designs.filter((d) => !pruned.has(d.id));
      expect(kept.length).toBe(Math.min(designs.length, Math.max(keep, open.size)));
      // Every pruned design comes after every kept closed one in the recency order.
      const rank = new Map(byRecency(designs).map((d, k) => [d.id, k]));
      const lastKeptClosed = Math.max(-1, ...kept.filter((d) => !open.has(d.id)).map((d) => rank.get(d.id)!));
      for (const id of pruned) expect(rank.get(id)!).toBeGreaterThan(lastKeptClosed);
    }), { seed: 7, numRuns: 400 });
  });

  test('the default cap keeps the 10 most recent closed designs and every open one', () => {
    const designs = Array.from({ length: 14 }, (_, k) => design(`d${k}`, 1000 + k)); // d13 newest
    expect(KEEP_DESIGNS).toBe(10);
    expect(designsToPrune(designs, new Set()).sort()).toEqual(['d0', 'd1', 'd2', 'd3']);
    // d0 is open in a tab: it stays, and the next-oldest closed one goes in its place.
    expect(designsToPrune(designs, new Set(['d0'])).sort()).toEqual(['d1', 'd2', 'd3', 'd4']);
    // More open designs than the cap: all of them stay, every closed one goes.
    const open = new Set(designs.slice(0, 11).map((d) => d.id));
    expect(designsToPrune(designs, open).sort()).toEqual(['d11', 'd12', 'd13']);
  });

  test('offered: newest first, not this tab\'s, not one open in a live tab', () => {
    const designs = [design('a', 5), design('b', 9), design('c', 7), design('d', 7)];
    expect(restorable(designs, 'c', new Set(['b'])).map((d) => d.id)).toEqual(['d', 'a']);
    expect(restorable(designs, '', new Set()).map((d) => d.id)).toEqual(['b', 'c', 'd', 'a']);
  });

  test('models no kept design refers to', () => {
    const designs = [design('a', 1, { model: 'model:1' }), design('b', 2), design('c', 3, { model: 'model:3' })];
    expect(unreferencedModels(['model:1', 'model:2', 'current', 'model:3'], designs)).toEqual(['model:2', 'current']);
  });

  test('a design\'s background photograph is kept as its model is, and read back with the record', () => {
    const designs = [design('a', 1, { model: 'model:1', plate: 'plate:1' }), design('b', 2, { plate: 'plate:2' })];
    expect(unreferencedModels(['model:1', 'plate:1', 'plate:2', 'plate:3'], designs)).toEqual(['plate:3']);
    expect(parseDesignInfo('a', JSON.stringify(designs[0]))).toEqual(designs[0]);
    expect(parseDesignInfo('a', JSON.stringify({ ...designs[0], plate: 7 }))).toBeNull();
  });

  test('a design\'s base environment is kept as its model is, and read back with the record', () => {
    const designs = [design('a', 1, { plate: 'plate:1', environment: 'environment:1' }), design('b', 2, {})];
    expect(unreferencedModels(['plate:1', 'environment:1', 'environment:2'], designs)).toEqual(['environment:2']);
    expect(parseDesignInfo('a', JSON.stringify(designs[0]))).toEqual(designs[0]);
    expect(parseDesignInfo('a', JSON.stringify({ ...designs[0], environment: ['x'] }))).toBeNull();
  });

  test('a stored record reads back as written; a malformed one is not a record', () => {
    const info = design('abc', 1_700_000_000_000, { writer: 'f00', strokes: 3, mesh: 'models/torus.obj', model: 'model:9' });
    expect(parseDesignInfo('abc', JSON.stringify(info))).toEqual(info);
    const { model: _, ...builtin } = info;
    expect(parseDesignInfo('abc', JSON.stringify(builtin))).toEqual(builtin);
    for (const bad of ['', '{', 'null', '[]', JSON.stringify({ ...info, savedAt: 'x' }), JSON.stringify({ ...info, strokes: -1 }),
      JSON.stringify({ ...info, strokes: 1.5 }), JSON.stringify({ ...info, mesh: 3 }), JSON.stringify({ ...info, model: 4 })]) {
      expect(parseDesignInfo('abc', bad), bad).toBeNull();
    }
  });

  test('the line the notice shows', () => {
    const at = new Date(2024, 2, 12, 14, 5).getTime();
    expect(describeDesign(design('a', at, { strokes: 3 }), new Date(2024, 2, 12, 20, 0).getTime())).toBe('bunny · 3 strokes · 14:05');
    expect(describeDesign(design('a', at, { strokes: 1, mesh: 'models/torus.obj' }), new Date(2024, 2, 13, 9, 0).getTime())).toBe('torus.obj · 1 stroke · 12 Mar 14:05');
    expect(describeDesign(design('a', 0, { strokes: 0 }))).toBe('bunny · 0 strokes · time unknown');
    expect(describeDesign(design('a', at, { strokes: 2 }), new Date(2025, 0, 2).getTime())).toBe('bunny · 2 strokes · 12 Mar 2024 14:05');
  });
});
