import { describe, expect, test } from 'vitest';
import { History } from '../src/app/History.ts';

describe('History', () => {
  test('undo and redo walk back and forth through pushed states', () => {
    const h = new History<string>('a');
    expect(h.canUndo).toBe(false);
    h.push('b');
    h.push('c');
    expect(h.undo()).toBe('b');
    expect(h.undo()).toBe('a');
    expect(h.undo()).toBeUndefined();
    expect(h.current).toBe('a');
    expect(h.redo()).toBe('b');
    expect(h.canRedo).toBe(true);
    expect(h.current).toBe('b');
  });

  test('a new edit after undo drops the redo branch', () => {
    const h = new History<number>(0);
    h.push(1);
    h.push(2);
    h.undo();
    h.push(3);
    expect(h.canRedo).toBe(false);
    expect(h.undo()).toBe(1);
    expect(h.undo()).toBe(0);
  });

  test('keeps at most `limit` undo steps, dropping the oldest', () => {
    const h = new History<number>(0, 3);
    for (let i = 1; i <= 5; i++) h.push(i);
    const seen: number[] = [];
    for (let s = h.undo(); s !== undefined; s = h.undo()) seen.push(s);
    expect(seen).toEqual([4, 3, 2]);
  });

  test('replace changes the present without an undo step; reset forgets everything', () => {
    const h = new History<string>('a');
    h.push('b');
    h.replace('b2');
    expect(h.undo()).toBe('a');
    expect(h.redo()).toBe('b2');
    h.reset('z');
    expect(h.canUndo || h.canRedo).toBe(false);
    expect(h.current).toBe('z');
  });
});
