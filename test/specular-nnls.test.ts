// Lawson–Hanson NNLS against quadprog (Goldfarb–Idnani) as the second estimator, on random
// problems from a seeded generator; plus the optimality (KKT) conditions, warm starts and
// dependent columns.

import { createRequire } from 'node:module';
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { nnls, nnlsColumns, nnlsSystem } from '../src/core/specular/nnls.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';

type QuadprogResult = { solution: number[]; value: number[]; message: string };
const { solveQP } = createRequire(import.meta.url)('quadprog') as {
  solveQP: (D: number[][], d: number[], A: number[][], b: number[]) => QuadprogResult;
};

/** min ½xᵀHx − fᵀx s.t. x ≥ 0 by quadprog (1-based arrays; the constraints are the identity). */
function quadprogNNLS(H: Float64Array, f: Float64Array, n: number): Float64Array {
  const D: number[][] = [[]], d: number[] = [0], A: number[][] = [[]], b: number[] = [0];
  for (let i = 1; i <= n; i++) {
    D[i] = [0];
    A[i] = [0];
    d[i] = f[i - 1];
    b[i] = 0;
    for (let j = 1; j <= n; j++) {
      D[i][j] = H[(i - 1) * n + j - 1];
      A[i][j] = i === j ? 1 : 0;
    }
  }
  const r = solveQP(D, d, A, b);
  if (r.message) throw new Error(`quadprog: ${r.message}`);
  return Float64Array.from(r.solution.slice(1));
}

/** A (m×n column-major), b, H = AᵀA, f = Aᵀb. Columns are positive-ish bumps, like lobes. */
function problem(seed: number, m: number, n: number) {
  const random = rng(seed);
  const A = new Float64Array(m * n);
  for (let j = 0; j < n; j++) {
    const centre = random() * m, width = 1 + 4 * random();
    for (let i = 0; i < m; i++) A[j * m + i] = Math.exp(-(((i - centre) / width) ** 2)) + 0.3 * (random() - 0.5);
  }
  const b = Float64Array.from({ length: m }, () => 2 * random() - 0.6);
  const H = new Float64Array(n * n), f = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) {
      let s = 0;
      for (let r = 0; r < m; r++) s += A[i * m + r] * A[j * m + r];
      H[i * n + j] = s;
    }
    let s = 0;
    for (let r = 0; r < m; r++) s += A[i * m + r] * b[r];
    f[i] = s;
  }
  return { A, b, H, f };
}

const objective = (H: Float64Array, f: Float64Array, x: Float64Array, n: number) => {
  let s = 0;
  for (let i = 0; i < n; i++) {
    let hx = 0;
    for (let j = 0; j < n; j++) hx += H[i * n + j] * x[j];
    s += 0.5 * x[i] * hx - f[i] * x[i];
  }
  return s;
};

describe('nnls', () => {
  it('agrees with quadprog on random problems (property, seed 7150)', () => {
    fc.assert(fc.property(fc.integer({ min: 1, max: 30 }), fc.integer({ min: 0, max: 12 }), fc.nat(), (n, extra, seed) => {
      const m = n + extra + 1; // full column rank, so H is positive definite for quadprog
      const { A, b, H, f } = problem(seed, m, n);
      const reference = quadprogNNLS(H, f, n);
      const a = nnls(H, f, n);
      const c = nnlsColumns(A, m, n, b);
      expect(a.converged && c.converged).toBe(true);
      const scale = Math.max(1, ...Array.from(reference, Math.abs));
      for (let i = 0; i < n; i++) {
        expect(Math.abs(a.x[i] - reference[i])).toBeLessThan(1e-6 * scale);
        expect(Math.abs(c.x[i] - reference[i])).toBeLessThan(1e-6 * scale);
      }
      const best = objective(H, f, reference, n);
      expect(objective(H, f, a.x, n)).toBeLessThanOrEqual(best + 1e-9 * Math.max(1, Math.abs(best)));
    }), { seed: 7150, numRuns: 150 });
  });

  it('meets the KKT conditions: x ≥ 0, gradient 0 where x > 0 and ≤ 0 where x = 0', () => {
    const n = 40, m = 60;
    const { H, f } = problem(99, m, n);
    const { x } = nnls(H, f, n);
    let positive = 0;
    for (let j = 0; j < n; j++) {
      let w = f[j];
      for (let i = 0; i < n; i++) w -= H[j * n + i] * x[i];
      expect(x[j]).toBeGreaterThanOrEqual(0);
      if (x[j] > 0) { positive++; expect(Math.abs(w)).toBeLessThan(1e-8); } else expect(w).toBeLessThan(1e-8);
    }
    expect(positive).toBeGreaterThan(0);
    expect(positive).toBeLessThan(n); // some constraints bind
  });

  it('a warm start from a nearby solution reaches the same optimum in fewer steps', () => {
    const n = 50, m = 70;
    const { A, b } = problem(5, m, n);
    const cold = nnlsColumns(A, m, n, b);
    const b2 = Float64Array.from(b, (v, i) => v + 0.01 * Math.sin(i));
    const fresh = nnlsColumns(A, m, n, b2);
    const warm = nnlsColumns(A, m, n, b2, { initial: cold.x });
    for (let i = 0; i < n; i++) expect(warm.x[i]).toBeCloseTo(fresh.x[i], 8);
    expect(warm.iterations).toBeLessThan(fresh.iterations);
  });

  it('holds a duplicated column at zero share and still finds the optimum', () => {
    const n = 12, m = 20;
    const { A, b } = problem(11, m, n);
    const doubled = new Float64Array(m * (n + 1));
    doubled.set(A);
    doubled.set(A.subarray(3 * m, 4 * m), n * m); // column n repeats column 3
    const single = nnlsColumns(A, m, n, b);
    const twice = nnlsColumns(doubled, m, n + 1, b);
    expect(twice.converged).toBe(true);
    // Same fit: the two copies share what column 3 did.
    for (let i = 0; i < n; i++) if (i !== 3) expect(twice.x[i]).toBeCloseTo(single.x[i], 8);
    expect(twice.x[3] + twice.x[n]).toBeCloseTo(single.x[3], 8);
  });

  it('returns zero for a target the columns cannot reach with non-negative weights', () => {
    const A = Float64Array.from([1, 1, 0, 2, 0.5, 1]); // 3×2, all positive
    const { x } = nnlsColumns(A, 3, 2, [-1, -2, -0.5]);
    expect(Array.from(x)).toEqual([0, 0]);
  });
});

describe('nnlsSystem (batched entry, entries on demand)', () => {
  /** The problem of `problem()` as a NormalSystem, counting the entries it is asked for. */
  const systemOf = (A: Float64Array, b: Float64Array, m: number, n: number, f: Float64Array) => {
    let asked = 0;
    const residual = new Float64Array(m);
    return {
      asked: () => asked,
      system: {
        n,
        f,
        entry(i: number, j: number) {
          asked++;
          let s = 0;
          for (let r = 0; r < m; r++) s += A[i * m + r] * A[j * m + r];
          return s;
        },
        gradient(x: Float64Array, w: Float64Array) {
          residual.set(b);
          for (let j = 0; j < n; j++) if (x[j] !== 0) for (let r = 0; r < m; r++) residual[r] -= A[j * m + r] * x[j];
          for (let j = 0; j < n; j++) { let s = 0; for (let r = 0; r < m; r++) s += A[j * m + r] * residual[r]; w[j] = s; }
        },
        // Columns whose bump centres (the generator's) are close conflict: here, neighbouring indices.
        conflicts: (i: number, j: number) => Math.abs(i - j) <= 1,
      },
    };
  };

  it('with several variables entering per gradient, reaches the dense oracle\'s optimum (property, seed 4423)', () => {
    fc.assert(fc.property(fc.integer({ min: 1, max: 40 }), fc.integer({ min: 0, max: 12 }), fc.integer({ min: 2, max: 12 }), fc.nat(), (n, extra, batch, seed) => {
      const m = n + extra + 1;
      const { A, b, H, f } = problem(seed, m, n);
      const oracle = nnls(H, f, n);
      const { system } = systemOf(A, b, m, n, f);
      const batched = nnlsSystem(system, { batch });
      expect(batched.converged).toBe(true);
      const scale = Math.max(1, ...Array.from(oracle.x, Math.abs));
      for (let i = 0; i < n; i++) {
        expect(batched.x[i]).toBeGreaterThanOrEqual(0);
        expect(Math.abs(batched.x[i] - oracle.x[i])).toBeLessThan(1e-6 * scale);
      }
      const best = objective(H, f, oracle.x, n);
      expect(objective(H, f, batched.x, n)).toBeLessThanOrEqual(best + 1e-9 * Math.max(1, Math.abs(best)));
    }), { seed: 4423, numRuns: 150 });
  });

  it('batches need fewer gradient evaluations than one variable at a time, for the same optimum', () => {
    const n = 120, m = 150;
    const { A, b, H, f } = problem(31, m, n);
    const single = nnlsSystem(systemOf(A, b, m, n, f).system);
    const batched = nnlsSystem(systemOf(A, b, m, n, f).system, { batch: 12 });
    expect(batched.iterations).toBeLessThan(single.iterations / 2);
    const best = objective(H, f, single.x, n);
    expect(Math.abs(objective(H, f, batched.x, n) - best)).toBeLessThan(1e-9 * Math.max(1, Math.abs(best)));
  });

  it('maxIterations stops early on a feasible point no worse than the start, optimal on its passive set', () => {
    const n = 60, m = 80;
    const { A, b, H, f } = problem(8, m, n);
    const full = nnlsSystem(systemOf(A, b, m, n, f).system, { batch: 4 });
    const short = nnlsSystem(systemOf(A, b, m, n, f).system, { batch: 4, maxIterations: 2 });
    expect(short.converged).toBe(false);
    expect(short.iterations).toBe(2);
    let zero = 0;
    for (let j = 0; j < n; j++) {
      expect(short.x[j]).toBeGreaterThanOrEqual(0);
      // Optimal on its passive set: the gradient vanishes where x > 0.
      let w = f[j];
      for (let i = 0; i < n; i++) w -= H[j * n + i] * short.x[i];
      if (short.x[j] > 0) expect(Math.abs(w)).toBeLessThan(1e-8 * Math.max(1, Math.abs(f[j])));
      else zero++;
    }
    expect(zero).toBeGreaterThan(0);
    const start = objective(H, f, new Float64Array(n), n);
    expect(objective(H, f, short.x, n)).toBeLessThan(start);
    expect(objective(H, f, short.x, n)).toBeGreaterThanOrEqual(objective(H, f, full.x, n) - 1e-9);
    // Going on from the early point reaches the optimum.
    const resumed = nnlsSystem(systemOf(A, b, m, n, f).system, { batch: 4, initial: short.x });
    for (let j = 0; j < n; j++) expect(resumed.x[j]).toBeCloseTo(full.x[j], 8);
  });
});
