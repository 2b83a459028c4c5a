import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { Quaternion, Vector3 } from 'three';
import { applySHRotation, shRotationMatrixByQuadrature, type QuaternionXYZW } from '../src/core/sh/rotationByQuadrature.ts';
import { evalSH, evalSHSum, shCount } from '../src/core/sh/basis.ts';
import { cosineLobeBandFactors } from '../src/core/sh/cosineLobe.ts';
import { fibonacciDirections } from '../src/core/solve/constraintDirections.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';

function randomQuaternion(random: () => number): QuaternionXYZW {
  const q = new Quaternion(random() - 0.5, random() - 0.5, random() - 0.5, random() - 0.5).normalize();
  return [q.x, q.y, q.z, q.w];
}

function axisAngle(axis: [number, number, number], angle: number): QuaternionXYZW {
  const q = new Quaternion().setFromAxisAngle(new Vector3(...axis).normalize(), angle);
  return [q.x, q.y, q.z, q.w];
}

function matMul(a: Float64Array, b: Float64Array, n: number): Float64Array {
  const c = new Float64Array(n * n);
  for (let i = 0; i < n; i++) for (let k = 0; k < n; k++) for (let j = 0; j < n; j++) c[i * n + j] += a[i * n + k] * b[k * n + j];
  return c;
}

function maxDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

function identity(n: number): Float64Array {
  const m = new Float64Array(n * n);
  for (let i = 0; i < n; i++) m[i * n + i] = 1;
  return m;
}

describe('SH rotation by quadrature', () => {
  test('M is orthogonal and block-diagonal by band, up to 8 bands', () => {
    const random = rng(1);
    for (const bands of [1, 3, 8]) {
      const n = shCount(bands);
      const M = shRotationMatrixByQuadrature(bands, randomQuaternion(random));
      const MtM = new Float64Array(n * n);
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) for (let k = 0; k < n; k++) MtM[i * n + j] += M[k * n + i] * M[k * n + j];
      expect(maxDiff(MtM, identity(n))).toBeLessThan(1e-12);
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) if (Math.floor(Math.sqrt(i)) !== Math.floor(Math.sqrt(j))) expect(M[i * n + j]).toBe(0);
    }
  });

  test('the identity and a full turn give the identity matrix; a half turn twice too', () => {
    const n = shCount(6);
    expect(maxDiff(shRotationMatrixByQuadrature(6, [0, 0, 0, 1]), identity(n))).toBeLessThan(1e-12);
    expect(maxDiff(shRotationMatrixByQuadrature(6, axisAngle([0.3, -1, 0.5], 2 * Math.PI)), identity(n))).toBeLessThan(1e-12);
    const half = shRotationMatrixByQuadrature(6, axisAngle([1, 2, 3], Math.PI));
    expect(maxDiff(matMul(half, half, n), identity(n))).toBeLessThan(1e-12);
    // a non-unit quaternion is normalised
    expect(maxDiff(shRotationMatrixByQuadrature(4, [0, 0, 0, 5]), identity(16))).toBeLessThan(1e-12);
  });

  test('L′(ω) = L(R⁻¹ω) pointwise, with R⁻¹ω computed by three.js', () => {
    const random = rng(2);
    const bands = 5, n = shCount(bands);
    const coefficients = Float64Array.from({ length: 3 * n }, () => random() - 0.5);
    const q = randomQuaternion(random);
    const rotated = applySHRotation(shRotationMatrixByQuadrature(bands, q), coefficients, bands);
    const inverse = new Quaternion(...q).invert();
    const channel = (c: Float64Array, ch: number) => Float64Array.from({ length: n }, (_, i) => c[3 * i + ch]);
    for (let t = 0; t < 50; t++) {
      const w = new Vector3(random() - 0.5, random() - 0.5, random() - 0.5).normalize();
      const back = w.clone().applyQuaternion(inverse);
      for (let ch = 0; ch < 3; ch++) {
        expect(evalSHSum(bands, channel(rotated, ch), w.x, w.y, w.z)).toBeCloseTo(evalSHSum(bands, channel(coefficients, ch), back.x, back.y, back.z), 12);
      }
    }
  });

  test('rotating a lobe around d moves it to R d: coefficients and peak', () => {
    // A zonal lobe around d: cᵢ = Âₗ Yᵢ(d) (the clamped cosine around d, band-limited), peaked at d.
    const bands = 8, n = shCount(bands);
    const factors = cosineLobeBandFactors(bands);
    const lobe = (d: Vector3) => {
      const y = new Float64Array(n);
      evalSH(bands, d.x, d.y, d.z, y);
      return Float64Array.from({ length: 3 * n }, (_, k) => factors[Math.floor(Math.sqrt(Math.floor(k / 3)))] * y[Math.floor(k / 3)] * (1 + (k % 3)));
    };
    const d = new Vector3(0.2, 0.9, -0.4).normalize();
    const q = axisAngle([1, 0.5, -0.2], 1.1);
    const Rd = d.clone().applyQuaternion(new Quaternion(...q));
    const rotated = applySHRotation(shRotationMatrixByQuadrature(bands, q), lobe(d), bands);
    expect(maxDiff(rotated, lobe(Rd))).toBeLessThan(1e-12);
    // and the brightest of 20,000 directions is the one nearest R d
    const dirs = fibonacciDirections(20000);
    const red = Float64Array.from({ length: n }, (_, i) => rotated[3 * i]);
    let best = -Infinity, bestDot = 0;
    for (let j = 0; j < 20000; j++) {
      const v = evalSHSum(bands, red, dirs[3 * j], dirs[3 * j + 1], dirs[3 * j + 2]);
      if (v > best) { best = v; bestDot = dirs[3 * j] * Rd.x + dirs[3 * j + 1] * Rd.y + dirs[3 * j + 2] * Rd.z; }
    }
    expect(Math.acos(Math.min(1, bestDot))).toBeLessThan(0.03); // within the set's spacing (≈ 1.4°)
  });

  test('composition: M(a) M(b) = M(a b) (fast-check, seed 42)', () => {
    fc.assert(
      fc.property(fc.integer(), fc.integer({ min: 1, max: 6 }), (seed, bands) => {
        const random = rng(seed);
        const a = randomQuaternion(random), b = randomQuaternion(random);
        const ab = new Quaternion(...a).multiply(new Quaternion(...b));
        const n = shCount(bands);
        const product = matMul(shRotationMatrixByQuadrature(bands, a), shRotationMatrixByQuadrature(bands, b), n);
        expect(maxDiff(product, shRotationMatrixByQuadrature(bands, [ab.x, ab.y, ab.z, ab.w]))).toBeLessThan(1e-12);
      }),
      { seed: 42, numRuns: 20 },
    );
  });

  test('bad input gives clear errors', () => {
    expect(() => shRotationMatrixByQuadrature(3, [0, 0, 0, 0])).toThrow(/sh: rotation quaternion/);
    expect(() => shRotationMatrixByQuadrature(3, [NaN, 0, 0, 1])).toThrow(/sh: rotation quaternion/);
    expect(() => shRotationMatrixByQuadrature(0, [0, 0, 0, 1])).toThrow(/sh: rotation bands/);
    const M = shRotationMatrixByQuadrature(2, [0, 0, 0, 1]);
    expect(() => applySHRotation(M, new Float64Array(27), 3)).toThrow(/sh: rotation matrix/);
    expect(() => applySHRotation(M, new Float64Array(9), 2)).toThrow(/sh: 2-band RGB lighting needs 12/);
  });
});
