import { describe, expect, test } from 'vitest';
import { evalSH, MAX_SH_BANDS } from '../src/core/sh/basis.ts';
import { shBasisBody, shBasisGlsl } from '../src/render/shBasis.glsl.ts';

// The generated GLSL body is also JavaScript once `float` declarations read `let`: run it.
function runGenerated(bands: number): (d: { x: number; y: number; z: number }) => number[] {
  const body = shBasisBody(bands).map((line) => line.replace(/^float /, 'let ')).join('\n');
  const fn = new Function('d', 'Y', body) as (d: unknown, y: number[]) => void;
  return (d) => {
    const y = new Array<number>(bands * bands).fill(NaN);
    fn(d, y);
    return y;
  };
}

// Deterministic directions (seeded LCG) plus the poles and axes, where φ is degenerate.
function directions(seed: number, count: number): number[][] {
  let s = seed >>> 0;
  const next = () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32) * 2 - 1;
  const out = [[0, 0, 1], [0, 0, -1], [1, 0, 0], [0, 1, 0], [0, -1, 0], [-1, 0, 0]];
  while (out.length < count) {
    const v = [next(), next(), next()];
    const len = Math.hypot(v[0], v[1], v[2]);
    if (len > 0.1 && len <= 1) out.push(v.map((c) => c / len));
  }
  return out;
}

describe('shBasis GLSL generator', () => {
  test('every band count 1…8 equals evalSH at 500 directions (seed 7)', () => {
    for (let bands = 1; bands <= MAX_SH_BANDS; bands++) {
      const generated = runGenerated(bands);
      const expected = new Float64Array(bands * bands);
      let worst = 0;
      for (const [x, y, z] of directions(7, 500)) {
        evalSH(bands, x, y, z, expected);
        const got = generated({ x, y, z });
        for (let i = 0; i < expected.length; i++) worst = Math.max(worst, Math.abs(got[i] - expected[i]));
      }
      expect(worst, `bands ${bands}`).toBeLessThan(1e-12);
    }
  });

  test('writes every output exactly once and only float literals with a point or exponent', () => {
    const body = shBasisBody(MAX_SH_BANDS);
    const written = body.map((l) => /^Y\[(\d+)\]/.exec(l)?.[1]).filter((i) => i !== undefined).map(Number);
    expect(written.sort((a, b) => a - b)).toEqual(Array.from({ length: 64 }, (_, i) => i));
    const glsl = shBasisGlsl(MAX_SH_BANDS);
    // An integer literal in float arithmetic is a GLSL ES compile error; only Y[...] indices may be integers.
    const bareIntegers = glsl.replace(/Y\[\d+\]/g, '').replace(/[a-z]\w*/gi, '').match(/(?<![\d.eE+-])\d+(?![\d.eE])/g);
    expect(bareIntegers).toBeNull();
  });

  test('rejects band counts outside 1…8', () => {
    expect(() => shBasisBody(0)).toThrow(/bands must be 1…8/);
    expect(() => shBasisBody(9)).toThrow(/bands must be 1…8/);
  });
});
