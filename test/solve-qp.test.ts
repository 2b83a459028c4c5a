import { createRequire } from 'node:module';
import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { DualActiveSetQP, solveQP, VIOLATION_TOLERANCE, type QPSolution } from '../src/core/solve/activeSetQP.ts';
import { constraintMatrix } from '../src/core/solve/constraintDirections.ts';
import { choleskyFactor, choleskySolve } from '../src/core/solve/cholesky.ts';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';

// quadprog (Goldfarb–Idnani as ported from R's quadprog) is the second estimator.
type QuadprogResult = { solution: number[]; message: string };
const { solveQP: quadprogSolveQP } = createRequire(import.meta.url)('quadprog') as {
  solveQP: (D: number[][], d: number[], A: number[][], b: number[]) => QuadprogResult;
};

/** min ½xᵀHx − gᵀx s.t. A x ≥ lower (default 0) by quadprog (1-based arrays; A's columns are the constraints). */
function quadprog(H: Float64Array, g: Float64Array, A: Float64Array, m: number, n: number, lower?: ArrayLike<number>): Float64Array {
  const D: number[][] = [[]], d: number[] = [0], Am: number[][] = [[]], b: number[] = [0];
  for (let i = 1; i <= n; i++) {
    D[i] = [0];
    Am[i] = [0];
    d[i] = g[i - 1];
    for (let j = 1; j <= n; j++) D[i][j] = H[(i - 1) * n + j - 1];
    for (let j = 1; j <= m; j++) Am[i][j] = A[(j - 1) * n + i - 1];
  }
  for (let j = 1; j <= m; j++) b[j] = lower ? lower[j - 1] : 0;
  const result = quadprogSolveQP(D, d, Am, b);
  if (result.message) throw new Error(`quadprog: ${result.message}`);
  return Float64Array.from(result.solution.slice(1));
}

/** A painted problem at `bands` bands: icosphere normals, bright inside a cap around d, dark elsewhere (LS rings negative). */
function paintedProblem(bands: number): { H: Float64Array; g: Float64Array; n: number } {
  const n = bands * bands;
  const mesh = icosphere(3);
  const V = mesh.normals.length / 3;
  const row = new Float64Array(n);
  const H = new Float64Array(n * n);
  const g = new Float64Array(n);
  const d = [0.6, 0.64, 0.48];
  for (let v = 0; v < V; v++) {
    const nx = mesh.normals[3 * v], ny = mesh.normals[3 * v + 1], nz = mesh.normals[3 * v + 2];
    const l = Math.hypot(nx, ny, nz);
    unshadowedTransfer(bands, nx / l, ny / l, nz / l, row);
    const target = (nx * d[0] + ny * d[1] + nz * d[2]) / l > 0.8 ? 1 : 0;
    for (let i = 0; i < n; i++) {
      g[i] += target * row[i];
      for (let j = 0; j < n; j++) H[i * n + j] += row[i] * row[j];
    }
  }
  let trace = 0;
  for (let i = 0; i < n; i++) trace += H[i * n + i];
  for (let i = 0; i < n * n; i++) H[i] /= trace / n;
  for (let i = 0; i < n; i++) H[i * n + i] += 1e-10;
  return { H, g, n };
}

/** H = BᵀB + 0.01 I with B (n+2)×n uniform in ±½, and g uniform in ±2 (in that order from `random`). */
function randomProblem(random: () => number, n: number): { H: Float64Array; g: Float64Array } {
  const B = Array.from({ length: (n + 2) * n }, () => random() - 0.5);
  const H = new Float64Array(n * n);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) for (let r = 0; r < n + 2; r++) H[i * n + j] += B[r * n + i] * B[r * n + j];
    H[i * n + i] += 0.01;
  }
  return { H, g: Float64Array.from({ length: n }, () => 4 * (random() - 0.5)) };
}

function objective(H: Float64Array, g: Float64Array, x: ArrayLike<number>, n: number): number {
  let f = 0;
  for (let i = 0; i < n; i++) {
    f -= g[i] * x[i];
    for (let j = 0; j < n; j++) f += 0.5 * x[i] * H[i * n + j] * x[j];
  }
  return f;
}

/** Largest violations of the KKT conditions of min ½xᵀHx − gᵀx s.t. A x ≥ 0, relative to the problem's scale. */
function kktResiduals(H: Float64Array, g: Float64Array, A: Float64Array, m: number, n: number, s: QPSolution) {
  // Scales: ‖x‖, but at least ‖H⁻¹g‖ (when the answer is x = 0, x itself is only rounding).
  const L = new Float64Array(n * n);
  choleskyFactor(H, n, L);
  const unconstrained = new Float64Array(n);
  choleskySolve(L, n, g, unconstrained);
  let xNorm = 0, uNorm = 0, gNorm = 0, aNorm = 0;
  for (let i = 0; i < n; i++) { xNorm += s.x[i] ** 2; uNorm += unconstrained[i] ** 2; gNorm = Math.max(gNorm, Math.abs(g[i])); }
  for (let j = 0; j < m; j++) {
    let r = 0;
    for (let i = 0; i < n; i++) r += A[j * n + i] ** 2;
    aNorm = Math.max(aNorm, Math.sqrt(r));
  }
  xNorm = Math.max(Math.sqrt(xNorm), Math.sqrt(uNorm));
  // stationarity: H x − g − Σ uⱼ aⱼ = 0
  const grad = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    let v = -g[i];
    for (let j = 0; j < n; j++) v += H[i * n + j] * s.x[j];
    grad[i] = v;
  }
  let minMultiplier = Infinity;
  s.active.forEach((j, a) => {
    minMultiplier = Math.min(minMultiplier, s.multipliers[a]);
    for (let i = 0; i < n; i++) grad[i] -= s.multipliers[a] * A[j * n + i];
  });
  let stationarity = 0;
  for (let i = 0; i < n; i++) stationarity = Math.max(stationarity, Math.abs(grad[i]) / gNorm);
  // primal feasibility over every constraint, complementary slackness over the active ones
  let infeasibility = 0;
  for (let j = 0; j < m; j++) {
    let s2 = 0;
    for (let i = 0; i < n; i++) s2 += A[j * n + i] * s.x[i];
    infeasibility = Math.max(infeasibility, -s2 / (aNorm * xNorm));
  }
  let slackness = 0;
  s.active.forEach((j, a) => {
    let s2 = 0;
    for (let i = 0; i < n; i++) s2 += A[j * n + i] * s.x[i];
    slackness = Math.max(slackness, Math.abs(s.multipliers[a] * s2) / (gNorm * xNorm));
  });
  return { stationarity, minMultiplier, infeasibility, slackness };
}

describe('dual active-set QP (Goldfarb–Idnani)', () => {
  test('a 2-D problem with a known answer: min ½‖x‖² − (1, −2)·x s.t. x₂ ≥ 0, x₁ − x₂ ≥ 0', () => {
    // Unconstrained minimum (1, −2) violates x₂ ≥ 0; the answer is (1, 0) with multiplier 2 on it.
    const A = Float64Array.from([0, 1, 1, -1]);
    const s = solveQP(Float64Array.from([1, 0, 0, 1]), Float64Array.from([1, -2]), A, 2, 2);
    expect(s.converged).toBe(true);
    expect(s.x[0]).toBeCloseTo(1, 14);
    expect(s.x[1]).toBeCloseTo(0, 14);
    expect(Array.from(s.active)).toEqual([0]);
    expect(s.multipliers[0]).toBeCloseTo(2, 14);
  });

  test('KKT conditions hold to tight tolerance on painted problems at 3, 5 and 8 bands', () => {
    for (const bands of [3, 5, 8]) {
      const { H, g, n } = paintedProblem(bands);
      const { A, m, rowNorm } = constraintMatrix(bands);
      const s = solveQP(H, g, A, m, n, { rowNorm });
      expect(s.converged).toBe(true);
      expect(s.active.length).toBeGreaterThan(2); // the constraint genuinely binds
      const r = kktResiduals(H, g, A, m, n, s);
      expect(r.stationarity).toBeLessThan(1e-10);
      expect(r.minMultiplier).toBeGreaterThanOrEqual(0);
      expect(r.infeasibility).toBeLessThanOrEqual(VIOLATION_TOLERANCE);
      expect(r.slackness).toBeLessThan(1e-10);
    }
  });

  test('agrees with quadprog on painted problems at 3 and 4 bands (2,562 constraints)', () => {
    for (const bands of [3, 4]) {
      const { H, g, n } = paintedProblem(bands);
      const { A, m } = constraintMatrix(bands);
      const ours = solveQP(H, g, A, m, n);
      const theirs = quadprog(H, g, A, m, n);
      for (let i = 0; i < n; i++) expect(Math.abs(ours.x[i] - theirs[i])).toBeLessThan(1e-9);
    }
  });

  test('agrees with quadprog on random problems (fast-check, seed 42)', () => {
    fc.assert(
      fc.property(fc.integer({ min: 2, max: 12 }), fc.integer({ min: 1, max: 60 }), fc.integer(), (n, m, seed) => {
        const random = rng(seed);
        const { H, g } = randomProblem(random, n);
        // Rows with a positive first entry, like Y₀ > 0 in the lighting problem: the feasible cone
        // has an interior (e₀ is strictly feasible), as there (a constant light is positive).
        const A = Float64Array.from({ length: m * n }, (_, i) => (i % n === 0 ? 0.2 + random() : random() - 0.5));
        const ours = solveQP(H, g, A, m, n);
        const theirs = quadprog(H, g, A, m, n);
        expect(ours.converged).toBe(true);
        let scale = 1;
        for (let i = 0; i < n; i++) scale = Math.max(scale, Math.abs(theirs[i]));
        for (let i = 0; i < n; i++) expect(Math.abs(ours.x[i] - theirs[i])).toBeLessThan(1e-8 * scale);
        expect(objective(H, g, ours.x, n)).toBeLessThanOrEqual(objective(H, g, theirs, n) + 1e-10 * scale * scale);
      }),
      { seed: 42, numRuns: 200 },
    );
  });

  test('with lower bounds A x ≥ b (b ≤ 0), cold and warm-started, agrees with quadprog (fast-check, seed 13)', () => {
    let binding = 0;
    fc.assert(
      fc.property(fc.integer({ min: 2, max: 12 }), fc.integer({ min: 1, max: 60 }), fc.integer(), (n, m, seed) => {
        const random = rng(seed);
        const { H, g } = randomProblem(random, n);
        const A = Float64Array.from({ length: m * n }, () => random() - 0.5);
        // Bounds below zero: x = 0 is strictly feasible (quadprog needs an interior), and they often bind.
        const lower = Float64Array.from({ length: m }, () => -0.02 - random());
        const theirs = quadprog(H, g, A, m, n, lower);
        let scale = 1;
        for (let i = 0; i < n; i++) scale = Math.max(scale, Math.abs(theirs[i]));
        const qp = new DualActiveSetQP(n);
        qp.setHessian(H);
        const cold = qp.solve(g, A, m, { lower });
        expect(cold.converged).toBe(true);
        const coldX = cold.x.slice();
        for (let i = 0; i < n; i++) expect(Math.abs(coldX[i] - theirs[i])).toBeLessThan(1e-8 * scale);
        if (cold.active.length > 0) binding++;
        for (let j = 0; j < m; j++) {
          let s = 0;
          for (let i = 0; i < n; i++) s += A[j * n + i] * coldX[i];
          expect(s - lower[j]).toBeGreaterThanOrEqual(-1e-9 * scale);
        }
        // Warm-started from its own active set, and from a wrong one (every constraint): the same answer.
        for (const warmStart of [Array.from(cold.active), Array.from({ length: m }, (_, j) => j)]) {
          const warm = qp.solve(g, A, m, { lower, warmStart });
          expect(warm.converged).toBe(true);
          for (let i = 0; i < n; i++) expect(Math.abs(warm.x[i] - theirs[i])).toBeLessThan(1e-8 * scale);
        }
      }),
      { seed: 13, numRuns: 200 },
    );
    expect(binding).toBeGreaterThan(100);
    // A bound above zero would make x = 0 infeasible: refused.
    expect(() => solveQP(Float64Array.from([1]), Float64Array.from([0]), Float64Array.from([1]), 1, 1, { lower: [0.5] })).toThrow(/not ≤ 0/);
  });

  test('satisfies the KKT conditions on random problems, degenerate ones included (fast-check, seed 7)', () => {
    // Unlike the test above, A's rows are unrestricted: often they positively span the space and
    // the only feasible point is x = 0, where quadprog reports "inconsistent constraints".
    let zeroAnswers = 0;
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 12 }), fc.integer({ min: 1, max: 60 }), fc.integer(), (n, m, seed) => {
        const random = rng(seed);
        const { H, g } = randomProblem(random, n);
        const A = Float64Array.from({ length: m * n }, () => random() - 0.5);
        const s = solveQP(H, g, A, m, n);
        expect(s.converged).toBe(true);
        const r = kktResiduals(H, g, A, m, n, s);
        expect(r.stationarity).toBeLessThan(1e-9);
        if (s.active.length > 0) expect(r.minMultiplier).toBeGreaterThanOrEqual(0);
        expect(r.infeasibility).toBeLessThanOrEqual(VIOLATION_TOLERANCE);
        expect(r.slackness).toBeLessThan(1e-9);
        if (s.x.every((v) => Math.abs(v) < 1e-12)) zeroAnswers++;
      }),
      { seed: 7, numRuns: 300 },
    );
    expect(zeroAnswers).toBeGreaterThan(10);
  });

  test('equals the unconstrained minimum H⁻¹g, in 0 iterations, when that is feasible', () => {
    const { H, n } = paintedProblem(3);
    const g = new Float64Array(n);
    // g = H x* with x* a clearly positive light (a constant plus a weak lobe).
    const xStar = Float64Array.from([1, 0.1, 0.2, -0.1, 0.05, 0, 0.02, 0, -0.03]);
    for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) g[i] += H[i * n + j] * xStar[j];
    const { A, m } = constraintMatrix(3);
    const s = solveQP(H, g, A, m, n);
    expect(s.iterations).toBe(0);
    expect(s.active.length).toBe(0);
    const L = new Float64Array(n * n);
    expect(choleskyFactor(H, n, L)).toBe(true);
    const direct = new Float64Array(n);
    choleskySolve(L, n, g, direct);
    for (let i = 0; i < n; i++) {
      expect(s.x[i]).toBeCloseTo(direct[i], 12);
      expect(s.x[i]).toBeCloseTo(xStar[i], 8);
    }
  });

  test('warm starts (exact, perturbed, garbage) reach the cold answer; the exact one in ~no steps', () => {
    const bands = 5;
    const { H, g, n } = paintedProblem(bands);
    const { A, m } = constraintMatrix(bands);
    const qp = new DualActiveSetQP(n);
    qp.setHessian(H);
    const cold = qp.solve(g, A, m);
    const coldX = cold.x.slice();
    const coldActive = cold.active.slice();
    const random = rng(9);
    const garbage = Array.from({ length: 40 }, () => Math.floor(random() * (m + 20)) - 10);
    const perturbedG = g.map((v, i) => v * (1 + 0.02 * Math.sin(i)));
    const starts: [string, ArrayLike<number>, Float64Array][] = [
      ['exact', coldActive, g],
      ['garbage', garbage, g],
      ['previous problem', coldActive, perturbedG],
    ];
    for (const [name, start, gg] of starts) {
      const reference = solveQP(H, gg, A, m, n);
      const warm = qp.solve(gg, A, m, { warmStart: start });
      expect(warm.converged, name).toBe(true);
      for (let i = 0; i < n; i++) expect(Math.abs(warm.x[i] - reference.x[i]), name).toBeLessThan(1e-11);
      if (name === 'exact') expect(warm.iterations).toBeLessThanOrEqual(2);
      if (name === 'previous problem') expect(warm.iterations).toBeLessThan(reference.iterations);
    }
    for (let i = 0; i < n; i++) expect(Math.abs(coldX[i] - solveQP(H, g, A, m, n).x[i])).toBe(0);
  });

  test('a non-positive-definite Hessian is rejected with a clear error', () => {
    const qp = new DualActiveSetQP(2);
    expect(() => qp.setHessian(Float64Array.from([1, 2, 2, 1]))).toThrow(/solve: .*not positive definite/);
    expect(() => qp.solve(Float64Array.from([1, 1]), new Float64Array(2), 1)).toThrow(/solve: /);
  });
});
