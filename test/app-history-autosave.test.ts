// The undo history kept with the autosave (src/app/historyAutosave.ts): a document's steps written
// as a record and read back give the same states (as session text) on both sides of the present;
// a step that changed the model ends what is kept; the step and text limits drop the oldest first;
// a record one write behind the design gives its present as the last undo step; a state that no
// longer reads ends its side there. Property test seeded 2026-12-18.
import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { serializeSession } from '../src/core/formats/sessionFile.ts';
import { defaultSession } from '../src/core/formats/Session.ts';
import { DesignDocument } from '../src/app/DesignDocument.ts';
import type { DesignState, LoadedModel } from '../src/app/DesignState.ts';
import { SessionTexts, historyRecord, restoredSteps } from '../src/app/historyAutosave.ts';
import { builtinModel } from '../src/app/sessionLoading.ts';

const bunny: LoadedModel = builtinModel('builtin:bunny');
const torus: LoadedModel = { ref: 'torus.obj', mesh: bunny.mesh }; // (another model; its mesh is not read here)
const start = (model: LoadedModel): DesignState => ({ model, session: defaultSession(model.ref) });
const dab = (id: string, vertex: number) => ({ kind: 'addStroke' as const, stroke: { id, kind: 'diffuse' as const, color: [1, 0.5, 0.25] as [number, number, number], vertices: [vertex] } });
const text = (state: DesignState) => serializeSession(state.session);

/** A document with `strokes` painted one step each, then `undone` of them undone. */
function painted(strokes: number, undone: number, model = bunny): DesignDocument {
  const doc = new DesignDocument(start(model));
  for (let k = 0; k < strokes; k++) doc.apply(dab(`s${k + 1}`, 10 * k));
  for (let k = 0; k < undone; k++) doc.undo();
  return doc;
}

describe('the undo history kept with the autosave', () => {
  test('seed 20261218: written and read back, both sides of the present are the same states', () => {
    fc.assert(fc.property(fc.integer({ min: 0, max: 12 }), fc.integer({ min: 0, max: 12 }), (strokes, undoneWanted) => {
      const undone = Math.min(strokes, undoneWanted);
      const doc = painted(strokes, undone);
      const record = historyRecord(doc.state, doc.steps, new SessionTexts());
      const steps = restoredSteps(record, doc.state, text(doc.state))!;
      expect(steps.past.map(text)).toEqual(doc.steps.past.map(text));
      expect(steps.future.map(text)).toEqual(doc.steps.future.map(text));
      // A document made from them undoes and redoes as the first did.
      const again = new DesignDocument(doc.state, steps);
      while (doc.canUndo) expect(text(again.undo()!)).toBe(text(doc.undo()!));
      expect(again.canUndo).toBe(false);
      while (doc.canRedo) expect(text(again.redo()!)).toBe(text(doc.redo()!));
      expect(again.canRedo).toBe(false);
    }), { seed: 20261218, numRuns: 40 });
  });

  test('a step that changed the model ends what is kept', () => {
    const doc = painted(2, 0, torus);
    doc.apply({ kind: 'replace', state: start(bunny) });
    doc.apply(dab('b1', 5));
    const record = historyRecord(doc.state, doc.steps, new SessionTexts());
    expect(record.model).toBe('builtin:bunny');
    expect(record.past).toHaveLength(1); // the bunny's start; the torus before it is not kept
    expect(restoredSteps(record, start(torus), text(start(torus)))).toBeNull(); // another model's history
  });

  test('the limits keep the newest steps: 200 steps, and a text budget', () => {
    const doc = painted(230, 10);
    const record = historyRecord(doc.state, doc.steps, new SessionTexts());
    expect(record.past).toHaveLength(200);
    expect(record.past[199]).toBe(text(doc.steps.past[doc.steps.past.length - 1]));
    expect(record.future).toHaveLength(10);
    const few = historyRecord(doc.state, doc.steps, new SessionTexts(), { steps: 5, text: Infinity });
    expect([few.past.length, few.future.length]).toEqual([5, 5]);
    expect(few.future[0]).toBe(text(doc.steps.future[0])); // the nearest redo first
    const budget = record.present.length + record.past.slice(-3).reduce((n, t) => n + t.length, 0);
    expect(historyRecord(doc.state, doc.steps, new SessionTexts(), { steps: 200, text: budget }).past).toEqual(record.past.slice(-3));
  });

  test("one write behind the design: the history's present is the last step before the design's", () => {
    const doc = painted(3, 1);
    const record = historyRecord(doc.state, doc.steps, new SessionTexts());
    doc.apply(dab('late', 99)); // written to the slot, not yet to the history
    const steps = restoredSteps(record, doc.state, text(doc.state))!;
    expect(steps.past.map(text)).toEqual(doc.steps.past.map(text));
    expect(steps.future).toEqual([]);
  });

  test('a state that no longer reads ends its side of the history there', () => {
    const doc = painted(4, 2);
    const record = historyRecord(doc.state, doc.steps, new SessionTexts());
    record.past[1] = '{ not a session';
    record.future[1] = '';
    const steps = restoredSteps(record, doc.state, text(doc.state))!;
    expect(steps.past.map(text)).toEqual(doc.steps.past.slice(2).map(text));
    expect(steps.future.map(text)).toEqual(doc.steps.future.slice(0, 1).map(text));
  });
});
