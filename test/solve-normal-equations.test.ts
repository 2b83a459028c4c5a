import { describe, expect, test } from 'vitest';
import { NormalEquations } from '../src/core/solve/NormalEquations.ts';
import { unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';

/** Deterministic PRNG (mulberry32) so failures reproduce. */
function randomRows(count: number, stride: number, seed: number): { rows: Float32Array; targets: Float64Array; weights: Float64Array } {
  const random = rng(seed);
  const rows = new Float32Array(count * stride);
  const targets = new Float64Array(count * 3);
  const weights = new Float64Array(count);
  for (let v = 0; v < count; v++) {
    const z = 2 * random() - 1, phi = 2 * Math.PI * random(), s = Math.sqrt(1 - z * z);
    unshadowedTransfer(8, s * Math.cos(phi), s * Math.sin(phi), z, rows, v * stride);
    for (let c = 0; c < 3; c++) targets[3 * v + c] = 2 * random() - 0.5;
    weights[v] = 0.5 + random();
  }
  return { rows, targets, weights };
}

describe('NormalEquations', () => {
  test('H, rhs and bb equal PᵀWP, PᵀWb and bᵀWb computed directly (9 of 64 transfer values per row)', () => {
    const n = 9, stride = 64, count = 50;
    const { rows, targets, weights } = randomRows(count, stride, 1);
    const ne = new NormalEquations(n);
    for (let v = 0; v < count; v++) ne.add(rows, v * stride, targets[3 * v], targets[3 * v + 1], targets[3 * v + 2], weights[v]);
    expect(ne.rows).toBe(count);
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        let h = 0;
        for (let v = 0; v < count; v++) h += weights[v] * rows[v * stride + i] * rows[v * stride + j];
        expect(ne.H[i * n + j]).toBeCloseTo(h, 12);
      }
      for (let c = 0; c < 3; c++) {
        let r = 0;
        for (let v = 0; v < count; v++) r += weights[v] * targets[3 * v + c] * rows[v * stride + i];
        expect(ne.rhs[c * n + i]).toBeCloseTo(r, 12);
      }
    }
    for (let c = 0; c < 3; c++) {
      let bb = 0;
      for (let v = 0; v < count; v++) bb += weights[v] * targets[3 * v + c] ** 2;
      expect(ne.bb[c]).toBeCloseTo(bb, 12);
    }
  });

  test('the residual Cᵀ H C − 2 Cᵀ rhs + bb equals Σ w (b − p·C)² for an arbitrary C', () => {
    const n = 16, stride = 64, count = 40;
    const { rows, targets, weights } = randomRows(count, stride, 2);
    const ne = new NormalEquations(n);
    for (let v = 0; v < count; v++) ne.add(rows, v * stride, targets[3 * v], targets[3 * v + 1], targets[3 * v + 2], weights[v]);
    const random = rng(3);
    const C = Array.from({ length: n }, () => random() - 0.5);
    for (let c = 0; c < 3; c++) {
      let direct = 0;
      for (let v = 0; v < count; v++) {
        let pc = 0;
        for (let i = 0; i < n; i++) pc += rows[v * stride + i] * C[i];
        direct += weights[v] * (targets[3 * v + c] - pc) ** 2;
      }
      let quadratic = ne.bb[c];
      for (let i = 0; i < n; i++) {
        quadratic -= 2 * C[i] * ne.rhs[c * n + i];
        for (let j = 0; j < n; j++) quadratic += C[i] * ne.H[i * n + j] * C[j];
      }
      expect(quadratic).toBeCloseTo(direct, 10);
    }
  });

  test('remove() undoes add(); removing the last row leaves exact zeros; clone() is independent', () => {
    const n = 9, stride = 64;
    const { rows, targets } = randomRows(30, stride, 4);
    const base = new NormalEquations(n);
    for (let v = 0; v < 20; v++) base.add(rows, v * stride, targets[3 * v], targets[3 * v + 1], targets[3 * v + 2]);
    const painted = base.clone();
    for (let v = 20; v < 30; v++) painted.add(rows, v * stride, targets[3 * v], targets[3 * v + 1], targets[3 * v + 2], 2);
    expect(painted.rows).toBe(30);
    expect(base.rows).toBe(20);
    for (let v = 20; v < 30; v++) painted.remove(rows, v * stride, targets[3 * v], targets[3 * v + 1], targets[3 * v + 2], 2);
    expect(painted.rows).toBe(20);
    for (let i = 0; i < n * n; i++) expect(painted.H[i]).toBeCloseTo(base.H[i], 13);
    for (let i = 0; i < 3 * n; i++) expect(painted.rhs[i]).toBeCloseTo(base.rhs[i], 13);
    for (let v = 0; v < 20; v++) painted.remove(rows, v * stride, targets[3 * v], targets[3 * v + 1], targets[3 * v + 2]);
    expect(painted.rows).toBe(0);
    expect(painted.H.every((h) => h === 0)).toBe(true);
    expect(painted.rhs.every((h) => h === 0)).toBe(true);
    expect(base.H.some((h) => h !== 0)).toBe(true);
  });

  test('bad input is rejected with an error naming what was wrong', () => {
    const ne = new NormalEquations(9);
    const row = new Float32Array(64);
    expect(() => ne.add(row, 60, 1, 1, 1)).toThrow(/solve: .*offset 60/);
    expect(() => ne.add(row, 0, NaN, 1, 1)).toThrow(/solve: .*target radiance must be finite/);
    expect(() => ne.add(row, 0, 1, Infinity, 1)).toThrow(/solve: .*target radiance/);
    expect(() => ne.add(row, 0, 1, 1, 1, -1)).toThrow(/solve: .*add\(\) weight must be finite and ≥ 0, got -1/);
    ne.add(row, 0, 1, 1, 1);
    expect(() => ne.remove(row, 0, 1, 1, 1, -2)).toThrow(/solve: .*remove\(\) weight .* got -2/);
    ne.remove(row, 0, 1, 1, 1);
    const bad = new Float32Array(9);
    bad[4] = NaN;
    expect(() => ne.add(bad, 0, 1, 1, 1)).toThrow(/solve: .*transfer value 4/);
    expect(() => ne.remove(row, 0, 1, 1, 1)).toThrow(/solve: .*no rows/);
    expect(() => new NormalEquations(0)).toThrow(/solve: /);
    expect(ne.rows).toBe(0);
    expect(ne.H.every((h) => h === 0)).toBe(true);
  });
});
