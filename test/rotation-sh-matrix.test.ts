import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { Matrix4, Quaternion as ThreeQuaternion, Vector3 } from 'three';
import { rotateSHCoefficients, rotateSHVectorTransposed, shRotationGenerators, shRotationMatrix, shRotationMatrixFrom3x3 } from '../src/core/rotation/shRotation.ts';
import { environmentLookupDirection, matrix3FromQuaternion, multiplyQuaternions, quaternionFromAxisAngle, type Quaternion } from '../src/core/rotation/quaternion.ts';
import { applySHRotation, shRotationMatrixByQuadrature } from '../src/core/sh/rotationByQuadrature.ts';
import { evalSH, evalSHSum, shCount } from '../src/core/sh/basis.ts';
import { cosineLobeBandFactors } from '../src/core/sh/cosineLobe.ts';
import { fibonacciDirections } from '../src/core/solve/constraintDirections.ts';
import { createCubeMap, cubeTexelDirections, directionToTexel, texelAngle } from '../src/core/specular/CubeMap.ts';
import { sampleCube } from '../src/core/specular/cubeSampling.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';

function randomQuaternion(random: () => number): Quaternion {
  const q = new ThreeQuaternion(random() - 0.5, random() - 0.5, random() - 0.5, random() - 0.5).normalize();
  return [q.x, q.y, q.z, q.w];
}

function matMul(a: Float64Array, b: Float64Array, n: number): Float64Array {
  const c = new Float64Array(n * n);
  for (let i = 0; i < n; i++) for (let k = 0; k < n; k++) for (let j = 0; j < n; j++) c[i * n + j] += a[i * n + k] * b[k * n + j];
  return c;
}

function maxDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  expect(a.length).toBe(b.length);
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

function identity(n: number): Float64Array {
  const m = new Float64Array(n * n);
  for (let i = 0; i < n; i++) m[i * n + i] = 1;
  return m;
}

describe('SH rotation by the Ivanic–Ruedenberg recursion', () => {
  test('equals the quadrature projection of the rotated basis to 1e-6 for every band 1…8 (seed 7)', () => {
    const random = rng(7);
    // random rotations, plus the special ones: half turns about the axes and near-identity
    const rotations: Quaternion[] = [
      ...Array.from({ length: 6 }, () => randomQuaternion(random)),
      [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], quaternionFromAxisAngle([1, 1, 1], 1e-7), quaternionFromAxisAngle([0, 1, 0], Math.PI / 2),
    ];
    let worst = 0;
    for (const q of rotations) {
      for (let bands = 1; bands <= 8; bands++) {
        const d = maxDiff(shRotationMatrix(bands, q), shRotationMatrixByQuadrature(bands, q));
        expect(d, `bands ${bands}, q [${q.join(', ')}]`).toBeLessThan(1e-6);
        worst = Math.max(worst, d);
      }
    }
    // In fact both are exact up to rounding.
    expect(worst).toBeLessThan(1e-12);
  });

  test('orthogonal and block-diagonal by band at 8 bands (seed 8)', () => {
    const random = rng(8);
    const n = 64;
    for (let t = 0; t < 5; t++) {
      const M = shRotationMatrix(8, randomQuaternion(random));
      const MtM = new Float64Array(n * n);
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) for (let k = 0; k < n; k++) MtM[i * n + j] += M[k * n + i] * M[k * n + j];
      expect(maxDiff(MtM, identity(n))).toBeLessThan(1e-12);
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) if (Math.floor(Math.sqrt(i)) !== Math.floor(Math.sqrt(j))) expect(M[i * n + j]).toBe(0);
    }
  });

  test('composition: M(a) M(b) = M(a b) (fast-check, seed 42)', () => {
    fc.assert(
      fc.property(fc.integer(), fc.integer({ min: 1, max: 8 }), (seed, bands) => {
        const random = rng(seed);
        const a = randomQuaternion(random), b = randomQuaternion(random);
        const n = shCount(bands);
        const product = matMul(shRotationMatrix(bands, a), shRotationMatrix(bands, b), n);
        expect(maxDiff(product, shRotationMatrix(bands, multiplyQuaternions(a, b)))).toBeLessThan(1e-12);
      }),
      { seed: 42, numRuns: 40 },
    );
  });

  test('a full turn (360°) about any axis is the identity; so are q and −q alike', () => {
    const n = 64;
    for (const axis of [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.3, -1, 0.5]]) {
      expect(maxDiff(shRotationMatrix(8, quaternionFromAxisAngle(axis, 2 * Math.PI)), identity(n))).toBeLessThan(1e-12);
    }
    // 360° in 36 steps of 10°: the product of the matrices returns to the identity
    const step = shRotationMatrix(8, quaternionFromAxisAngle([2, -1, 0.5], Math.PI / 18));
    let product = identity(n);
    for (let k = 0; k < 36; k++) product = matMul(step, product, n);
    expect(maxDiff(product, identity(n))).toBeLessThan(1e-11);
    const q = randomQuaternion(rng(3));
    expect(maxDiff(shRotationMatrix(8, q), shRotationMatrix(8, [-q[0], -q[1], -q[2], -q[3]]))).toBeLessThan(1e-13);
    // a non-unit quaternion is normalised
    expect(maxDiff(shRotationMatrix(5, [0, 0, 0, 7]), identity(25))).toBe(0);
  });

  test('band 1 is the 3×3 rotation of three.js, rows and columns in the order (y, z, x)', () => {
    const random = rng(11);
    for (let t = 0; t < 5; t++) {
      const q = randomQuaternion(random);
      const m4 = new Matrix4().makeRotationFromQuaternion(new ThreeQuaternion(...q)).elements; // column-major
      const R = (row: number, col: number) => m4[4 * col + row];
      const M = shRotationMatrix(2, q);
      const axis = [1, 2, 0]; // Y₁ ∝ y, Y₂ ∝ z, Y₃ ∝ x
      for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) expect(M[(1 + i) * 4 + 1 + j]).toBeCloseTo(R(axis[i], axis[j]), 14);
      expect(M[0]).toBe(1);
      // and from the 3×3 matrix directly
      expect(maxDiff(shRotationMatrixFrom3x3(4, matrix3FromQuaternion(q)), shRotationMatrix(4, q))).toBe(0);
    }
  });

  test('L′(ω) = L(R⁻¹ω) pointwise at 8 bands, R⁻¹ω by three.js (seed 5)', () => {
    const random = rng(5);
    const bands = 8, n = 64;
    const coefficients = Float64Array.from({ length: 3 * n }, () => random() - 0.5);
    const q = randomQuaternion(random);
    const rotated = rotateSHCoefficients(shRotationMatrix(bands, q), coefficients, bands);
    const inverse = new ThreeQuaternion(...q).invert();
    const channel = (c: ArrayLike<number>, ch: number) => Float64Array.from({ length: n }, (_, i) => c[3 * i + ch]);
    for (let t = 0; t < 40; t++) {
      const w = new Vector3(random() - 0.5, random() - 0.5, random() - 0.5).normalize();
      const back = w.clone().applyQuaternion(inverse);
      for (let ch = 0; ch < 3; ch++) {
        expect(evalSHSum(bands, channel(rotated, ch), w.x, w.y, w.z)).toBeCloseTo(evalSHSum(bands, channel(coefficients, ch), back.x, back.y, back.z), 11);
      }
    }
  });

  test('rotateSHCoefficients equals the dense product, works in place and with a larger matrix (seed 6)', () => {
    const random = rng(6);
    const q = randomQuaternion(random);
    const M8 = shRotationMatrix(8, q);
    for (const bands of [1, 3, 8]) {
      const n = shCount(bands);
      const c = Float64Array.from({ length: 3 * n }, () => random() - 0.5);
      const M = shRotationMatrix(bands, q);
      const dense = applySHRotation(M, c, bands);
      expect(maxDiff(rotateSHCoefficients(M, c, bands), dense)).toBeLessThan(1e-15);
      expect(maxDiff(rotateSHCoefficients(M8, c, bands), dense)).toBeLessThan(1e-15); // leading blocks of the 8-band matrix
      const inPlace = Float64Array.from(c);
      rotateSHCoefficients(M, inPlace, bands, inPlace);
      expect(maxDiff(inPlace, dense)).toBeLessThan(1e-15);
      // transposed rotation of one vector: (Mᵀ t)·c = t·(M c)
      const t = Float64Array.from({ length: n }, () => random() - 0.5);
      const mt = rotateSHVectorTransposed(M8, t, bands);
      let lhs = 0, rhs = 0;
      for (let i = 0; i < n; i++) { lhs += mt[i] * c[3 * i]; rhs += t[i] * dense[3 * i]; }
      expect(lhs).toBeCloseTo(rhs, 13);
    }
  });

  test('the generators are the derivative of M: central differences of the quadrature oracle, and M(exp(t a) q) ≈ (I + t Σ aₖGₖ) M(q)', () => {
    const G = shRotationGenerators();
    const n = 64;
    const h = 1e-5;
    for (let k = 0; k < 3; k++) {
      const axis = [0, 0, 0];
      axis[k] = 1;
      const plus = shRotationMatrixByQuadrature(8, quaternionFromAxisAngle(axis, h));
      const minus = shRotationMatrixByQuadrature(8, quaternionFromAxisAngle(axis, -h));
      const fd = plus.map((p, i) => (p - minus[i]) / (2 * h));
      expect(maxDiff(fd, G[k])).toBeLessThan(1e-8); // O(h²) truncation + rounding/h
      // antisymmetric
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) expect(G[k][i * n + j]).toBeCloseTo(-G[k][j * n + i], 14);
    }
    // band 1 of G_z: d/dt of the permuted rotation about z — (y, z, x) rows: dy/dt = x, dx/dt = −y
    expect(G[2][1 * n + 3]).toBeCloseTo(1, 14);
    expect(G[2][3 * n + 1]).toBeCloseTo(-1, 14);
    // at a general orientation (left-multiplied increments)
    const q = randomQuaternion(rng(9));
    const a = [0.3, -0.5, 0.8];
    const t = 1e-6;
    const Mq = shRotationMatrix(8, q);
    const moved = shRotationMatrix(8, multiplyQuaternions(quaternionFromAxisAngle(a, t * Math.hypot(a[0], a[1], a[2])), q));
    const Ga = new Float64Array(n * n);
    for (let i = 0; i < n * n; i++) Ga[i] = a[0] * G[0][i] + a[1] * G[1][i] + a[2] * G[2][i];
    const predicted = matMul(Ga, Mq, n).map((g, i) => Mq[i] + t * g);
    // the first-order term is ≈ t·‖G‖ ≈ 7e-6; what is left is ½t²‖(Σ aₖGₖ)²‖ ≲ 3e-11
    expect(maxDiff(predicted, moved)).toBeLessThan(1e-10);
    expect(maxDiff(Mq, moved)).toBeGreaterThan(1e-6);
  });

  test('a lobe light around d moves to R d: coefficients, and the brightest direction', () => {
    const bands = 8, n = 64;
    const factors = cosineLobeBandFactors(bands);
    const lobe = (d: Vector3) => {
      const y = new Float64Array(n);
      evalSH(bands, d.x, d.y, d.z, y);
      return Float64Array.from({ length: 3 * n }, (_, k) => factors[Math.floor(Math.sqrt(Math.floor(k / 3)))] * y[Math.floor(k / 3)] * (1 + (k % 3)));
    };
    const d = new Vector3(-0.3, 0.8, 0.5).normalize();
    const q = quaternionFromAxisAngle([0.2, 1, -0.7], 2.3);
    const Rd = d.clone().applyQuaternion(new ThreeQuaternion(...q));
    const rotated = rotateSHCoefficients(shRotationMatrix(bands, q), lobe(d), bands);
    expect(maxDiff(rotated, lobe(Rd))).toBeLessThan(1e-12);
    const dirs = fibonacciDirections(20000);
    const red = Float64Array.from({ length: n }, (_, i) => rotated[3 * i]);
    let best = -Infinity, bestDot = 0;
    for (let j = 0; j < 20000; j++) {
      const v = evalSHSum(bands, red, dirs[3 * j], dirs[3 * j + 1], dirs[3 * j + 2]);
      if (v > best) { best = v; bestDot = dirs[3 * j] * Rd.x + dirs[3 * j + 1] * Rd.y + dirs[3 * j + 2] * Rd.z; }
    }
    expect(Math.acos(Math.min(1, bestDot))).toBeLessThan(0.03); // the set's spacing is ≈ 1.4°
  });

  test('the rotated cube-map lookup and the rotated SH agree on a light’s direction', () => {
    // A design-frame light: a small bright cube-map spot and the SH lobe, both around d (a texel centre).
    const size = 32;
    const cube = createCubeMap(size);
    const directions = cubeTexelDirections(size);
    const seed = directionToTexel(size, 0.4, 0.7, -0.6);
    const d = new Vector3(directions[3 * seed], directions[3 * seed + 1], directions[3 * seed + 2]);
    for (let t = 0; t < 6 * size * size; t++) {
      const cos = directions[3 * t] * d.x + directions[3 * t + 1] * d.y + directions[3 * t + 2] * d.z;
      const value = Math.exp(40 * (cos - 1)); // a peaked spot, ≈ 9° wide
      cube.data[3 * t] = value; cube.data[3 * t + 1] = 0.5 * value; cube.data[3 * t + 2] = 0.25 * value;
    }
    const bands = 8, n = 64;
    const factors = cosineLobeBandFactors(bands);
    const y = new Float64Array(n);
    evalSH(bands, d.x, d.y, d.z, y);
    const sh = Float64Array.from({ length: n }, (_, i) => factors[Math.floor(Math.sqrt(i))] * y[i]);
    const M = shRotationMatrix(bands, [0, 0, 0, 1]);
    const world = fibonacciDirections(40000);
    const lookup = [0, 0, 0];
    const sample = [0, 0, 0];
    const random = rng(12);
    for (let trial = 0; trial < 4; trial++) {
      const q = randomQuaternion(random);
      shRotationMatrix(bands, q, M);
      const rotatedSH = new Float64Array(n); // M sh
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) rotatedSH[i] += M[i * n + j] * sh[j];
      const Rd = d.clone().applyQuaternion(new ThreeQuaternion(...q));
      let bestSH = -Infinity, bestCube = -Infinity, dirSH = -1, dirCube = -1;
      for (let j = 0; j < 40000; j++) {
        const x = world[3 * j], yy = world[3 * j + 1], z = world[3 * j + 2];
        const s = evalSHSum(bands, rotatedSH, x, yy, z);
        if (s > bestSH) { bestSH = s; dirSH = j; }
        environmentLookupDirection(q, x, yy, z, lookup);
        sampleCube(cube, lookup[0], lookup[1], lookup[2], sample);
        if (sample[0] > bestCube) { bestCube = sample[0]; dirCube = j; }
      }
      const angleTo = (j: number, v: Vector3) => Math.acos(Math.min(1, world[3 * j] * v.x + world[3 * j + 1] * v.y + world[3 * j + 2] * v.z));
      // fibonacci spacing ≈ 1°; the cube's bilinear peak lies within a texel of d
      expect(angleTo(dirSH, Rd)).toBeLessThan(0.025);
      expect(angleTo(dirCube, Rd)).toBeLessThan(texelAngle(size));
      const between = Math.acos(Math.min(1, world[3 * dirSH] * world[3 * dirCube] + world[3 * dirSH + 1] * world[3 * dirCube + 1] + world[3 * dirSH + 2] * world[3 * dirCube + 2]));
      expect(between).toBeLessThan(texelAngle(size) + 0.025);
      // exactly: the world direction R d looks up the design texel d
      environmentLookupDirection(q, Rd.x, Rd.y, Rd.z, lookup);
      expect(directionToTexel(size, lookup[0], lookup[1], lookup[2])).toBe(seed);
    }
  });

  test('bad input gives clear errors', () => {
    expect(() => shRotationMatrix(0, [0, 0, 0, 1])).toThrow(/rotation: bands must be an integer 1…8/);
    expect(() => shRotationMatrix(9, [0, 0, 0, 1])).toThrow(/rotation: bands/);
    expect(() => shRotationMatrix(3, [0, 0, 0, 0])).toThrow(/quaternion must be finite and non-zero/);
    expect(() => shRotationMatrix(3, [NaN, 0, 0, 1])).toThrow(/quaternion must be finite/);
    expect(() => shRotationMatrix(3, [0, 0, 0, 1], new Float64Array(10))).toThrow(/output for 3 bands needs 81/);
    const M = shRotationMatrix(2, [0, 0, 0, 1]);
    expect(() => rotateSHCoefficients(M, new Float64Array(27), 3)).toThrow(/cannot rotate 3-band lighting/);
    expect(() => rotateSHCoefficients(M, new Float64Array(9), 2)).toThrow(/2-band RGB lighting needs 12 coefficients, got 9/);
    expect(() => rotateSHCoefficients(new Float64Array(10), new Float64Array(3), 1)).toThrow(/10-entry matrix/);
  });
});
