import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { NormalEquations } from '../src/core/solve/NormalEquations.ts';
import { LightingSolver, RIDGE, solveLighting, type SolveOptions, type SolveResult } from '../src/core/solve/LightingSolver.ts';
import { constraintMatrix, fibonacciDirections } from '../src/core/solve/constraintDirections.ts';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';
import { evalSH, shCount } from '../src/core/sh/basis.ts';
import { sphereQuadrature } from '../src/core/sh/quadrature.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';

const STRIDE = 64; // transfer computed at 8 bands, as the app does

/** Unshadowed transfer (V·64, Float32 like the app's) and unit normals of an icosphere. */
function sphereScene(subdivisions: number): { transfer: Float32Array; normals: Float64Array; V: number } {
  const mesh = icosphere(subdivisions);
  const V = mesh.normals.length / 3;
  const transfer = new Float32Array(V * STRIDE);
  const normals = new Float64Array(3 * V);
  for (let v = 0; v < V; v++) {
    const x = mesh.normals[3 * v], y = mesh.normals[3 * v + 1], z = mesh.normals[3 * v + 2];
    const l = Math.hypot(x, y, z);
    normals.set([x / l, y / l, z / l], 3 * v);
    unshadowedTransfer(8, x / l, y / l, z / l, transfer, v * STRIDE);
  }
  return { transfer, normals, V };
}

/** SH coefficients (bands, RGB coefficient-major) of a radiance function, by exact quadrature. */
function projectLight(bands: number, radiance: (x: number, y: number, z: number) => [number, number, number]): Float64Array {
  const n = shCount(bands);
  const q = sphereQuadrature(2 * bands + 2);
  const y = new Float64Array(n);
  const c = new Float64Array(3 * n);
  for (let k = 0; k < q.count; k++) {
    const dx = q.directions[3 * k], dy = q.directions[3 * k + 1], dz = q.directions[3 * k + 2];
    const L = radiance(dx, dy, dz);
    evalSH(bands, dx, dy, dz, y);
    for (let i = 0; i < n; i++) for (let ch = 0; ch < 3; ch++) c[3 * i + ch] += q.weights[k] * L[ch] * y[i];
  }
  return c;
}

/** Outgoing radiance of vertex v (albedo 1): Σᵢ Tᵢ cᵢ per channel. */
function vertexRadiance(transfer: Float32Array, v: number, c: Float64Array, bands: number): [number, number, number] {
  const out: [number, number, number] = [0, 0, 0];
  for (let i = 0; i < shCount(bands); i++) for (let ch = 0; ch < 3; ch++) out[ch] += transfer[v * STRIDE + i] * c[3 * i + ch];
  return out;
}

/** Light values Σ cᵢ Yᵢ(ω) over a direction set, per channel: { min, max }. */
function lightRange(c: Float64Array, bands: number, dirs: Float64Array): { min: number[]; max: number[] } {
  const n = shCount(bands);
  const y = new Float64Array(n);
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (let j = 0; j < dirs.length / 3; j++) {
    evalSH(bands, dirs[3 * j], dirs[3 * j + 1], dirs[3 * j + 2], y);
    for (let ch = 0; ch < 3; ch++) {
      let s = 0;
      for (let i = 0; i < n; i++) s += y[i] * c[3 * i + ch];
      min[ch] = Math.min(min[ch], s);
      max[ch] = Math.max(max[ch], s);
    }
  }
  return { min, max };
}

/** E_c = ‖b_c − P C_c‖² from the normal equations. */
function residual(ne: NormalEquations, c: Float64Array, bands: number, ch: number): number {
  const n = ne.n, k = shCount(bands);
  let e = ne.bb[ch];
  for (let i = 0; i < k; i++) {
    e -= 2 * c[3 * i + ch] * ne.rhs[ch * n + i];
    for (let j = 0; j < k; j++) e += c[3 * i + ch] * ne.H[i * n + j] * c[3 * j + ch];
  }
  return e;
}

function maxAbs(a: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i]));
  return m;
}

function expectFinite(result: SolveResult): void {
  expect(result.coefficients.length).toBe(3 * shCount(result.bands));
  for (const v of result.coefficients) expect(Number.isFinite(v)).toBe(true);
}

const constraintDirs = fibonacciDirections(2562);
const denseDirs = fibonacciDirections(20000);

// A non-negative 3-band light: red touches zero (at −d₁), green and blue are strictly positive.
const d1 = [0.6, 0.64, 0.48], d2 = [-0.8, 0, 0.6], d3 = [0, -1, 0];
const dot = (d: number[], x: number, y: number, z: number) => d[0] * x + d[1] * y + d[2] * z;
const knownLight3 = projectLight(3, (x, y, z) => [
  0.8 * (1 + dot(d1, x, y, z)) ** 2,
  0.3 + 0.125 * (1 + dot(d2, x, y, z)) ** 2,
  0.1 + 0.05 * (1 + dot(d3, x, y, z)) ** 2,
]);

describe('LightingSolver', () => {
  test('recovers a known non-negative light (touching zero) from painted radiance: coefficients and radiance', () => {
    const { transfer, normals, V } = sphereScene(2); // 162 vertices
    const ne = new NormalEquations(STRIDE);
    // Paint only the vertices with y > −0.3 (the light must still be found everywhere).
    for (let v = 0; v < V; v++) {
      if (normals[3 * v + 1] <= -0.3) continue;
      const [r, g, b] = vertexRadiance(transfer, v, knownLight3, 3);
      ne.add(transfer, v * STRIDE, r, g, b);
    }
    const result = new LightingSolver().solve(ne, { maxBands: 3, nonNegative: true, adaptive: true });
    expect(result.bands).toBe(3);
    expect(result.rank).toBe(9);
    for (let i = 0; i < 27; i++) expect(Math.abs(result.coefficients[i] - knownLight3[i])).toBeLessThan(1e-7);
    for (let v = 0; v < V; v++) {
      const want = vertexRadiance(transfer, v, knownLight3, 3), got = vertexRadiance(transfer, v, result.coefficients, 3);
      for (let ch = 0; ch < 3; ch++) expect(Math.abs(got[ch] - want[ch])).toBeLessThan(1e-7);
    }
  });

  test('bands the transfer cannot see: a 5-band light is reproduced in radiance, its visible bands recovered', () => {
    // (1 + d·ω)⁴ has content in band 3, which unshadowed transfer cannot see (Â₃ = 0).
    const light = projectLight(5, (x, y, z) => [0.2 * (1 + dot(d1, x, y, z)) ** 4, 0.3 + 0.1 * (1 + dot(d2, x, y, z)) ** 4, 0.05]);
    const { transfer, V } = sphereScene(3);
    const ne = new NormalEquations(STRIDE);
    for (let v = 0; v < V; v++) ne.add(transfer, v * STRIDE, ...vertexRadiance(transfer, v, light, 5));
    const result = solveLighting(ne, { maxBands: 5, nonNegative: true, adaptive: false });
    expect(result.bands).toBe(5);
    let worst = 0;
    for (let v = 0; v < V; v++) {
      const want = vertexRadiance(transfer, v, light, 5), got = vertexRadiance(transfer, v, result.coefficients, 5);
      for (let ch = 0; ch < 3; ch++) worst = Math.max(worst, Math.abs(got[ch] - want[ch]));
    }
    expect(worst).toBeLessThan(1e-6);
    for (let i = 0; i < 25; i++) {
      if (i >= 9 && i < 16) continue; // band 3
      for (let ch = 0; ch < 3; ch++) expect(Math.abs(result.coefficients[3 * i + ch] - light[3 * i + ch])).toBeLessThan(1e-5);
    }
    expect(Math.min(...lightRange(result.coefficients, 5, constraintDirs).min)).toBeGreaterThan(-1e-9);
  });

  test('equals plain least squares, with no QP steps, when least squares is already non-negative', () => {
    const { transfer, V } = sphereScene(2);
    const ne = new NormalEquations(STRIDE);
    const light = projectLight(3, (x, y, z) => [0.2 + 0.5 * (1 + x) ** 2, 0.4 + 0.2 * y * y, 1 + 0.3 * z]);
    const random = rng(3);
    for (let v = 0; v < V; v++) {
      const [r, g, b] = vertexRadiance(transfer, v, light, 3);
      ne.add(transfer, v * STRIDE, r * (1 + 0.01 * (random() - 0.5)), g, b); // slightly noisy red
    }
    const qp = solveLighting(ne, { maxBands: 3, nonNegative: true, adaptive: true });
    const ls = solveLighting(ne, { maxBands: 3, nonNegative: false, adaptive: true });
    expect(qp.iterations).toBe(0);
    expect(ls.iterations).toBe(0);
    for (let i = 0; i < 27; i++) expect(qp.coefficients[i]).toBeCloseTo(ls.coefficients[i], 13);
    // and least squares solves the ridge-regularised normal equations (H + RIDGE · tr(H)/9 · I) c = rhs
    let trace = 0;
    for (let i = 0; i < 9; i++) trace += ne.H[i * STRIDE + i];
    for (let ch = 0; ch < 3; ch++) {
      for (let i = 0; i < 9; i++) {
        let hc = RIDGE * (trace / 9) * ls.coefficients[3 * i + ch];
        for (let j = 0; j < 9; j++) hc += ne.H[i * STRIDE + j] * ls.coefficients[3 * j + ch];
        expect(Math.abs(hc - ne.rhs[ch * STRIDE + i])).toBeLessThan(1e-13 * maxAbs(ne.rhs));
      }
    }
  });

  test('colours no light can make: the answer is feasible and at least as good as any feasible alternative', () => {
    const { transfer, normals, V } = sphereScene(3);
    const ne = new NormalEquations(STRIDE);
    for (let v = 0; v < V; v++) {
      const y = normals[3 * v + 1], x = normals[3 * v];
      // A hard step (top white, bottom black), a saturated stripe, and negative blue below.
      ne.add(transfer, v * STRIDE, y > 0 ? 1 : 0, Math.abs(x) < 0.2 ? 2 : 0, y < -0.5 ? -1 : 0.1);
    }
    const options: SolveOptions = { maxBands: 3, nonNegative: true, adaptive: true };
    const result = solveLighting(ne, options);
    const ls = solveLighting(ne, { ...options, nonNegative: false });
    expect(result.iterations).toBeGreaterThan(0);
    const range = lightRange(result.coefficients, 3, constraintDirs);
    const lsRange = lightRange(ls.coefficients, 3, constraintDirs);
    for (let ch = 0; ch < 3; ch++) {
      expect(lsRange.min[ch]).toBeLessThan(-0.01 * lsRange.max[ch]); // least squares goes negative…
      expect(range.min[ch]).toBeGreaterThan(-1e-10 * range.max[ch]); // …the constrained solve does not
      // Least squares lifted by a constant until feasible is one feasible light: ours is no worse,
      // and no feasible light beats the unconstrained optimum.
      const lifted = ls.coefficients.slice();
      lifted[ch] -= lsRange.min[ch] / 0.28209479177387814; // c₀ += δ/Y₀₀ raises L by δ everywhere
      const eOurs = residual(ne, result.coefficients, 3, ch);
      expect(eOurs).toBeLessThanOrEqual(residual(ne, lifted, 3, ch));
      expect(eOurs).toBeGreaterThanOrEqual(residual(ne, ls.coefficients, 3, ch) - 1e-9);
    }
  });

  test('negative and contradictory targets: entirely negative paint gives zero light', () => {
    const { transfer, V } = sphereScene(2);
    const ne = new NormalEquations(STRIDE);
    for (let v = 0; v < V; v++) ne.add(transfer, v * STRIDE, -1, -5, -0.001);
    const result = solveLighting(ne, { maxBands: 3, nonNegative: true, adaptive: true });
    expect(maxAbs(result.coefficients)).toBeLessThan(1e-12);
    // One vertex painted two contradictory colours: the fit is their mean (and non-negative).
    const one = new NormalEquations(STRIDE);
    one.add(transfer, 0, 1, 0, 0);
    one.add(transfer, 0, 0, 1, 0);
    const mean = solveLighting(one, { maxBands: 3, nonNegative: true, adaptive: true });
    expect(mean.bands).toBe(1);
    const got = vertexRadiance(transfer, 0, mean.coefficients, 1);
    expect(got[0]).toBeCloseTo(0.5, 8);
    expect(got[1]).toBeCloseTo(0.5, 8);
    expect(got[2]).toBeCloseTo(0, 12);
  });

  test('scale-free: painting 1e30× (or 1e-30×) brighter scales the answer exactly', () => {
    const { transfer, normals, V } = sphereScene(2);
    const results = [1, 1e30, 1e-30].map((scale) => {
      const ne = new NormalEquations(STRIDE);
      for (let v = 0; v < V; v++) ne.add(transfer, v * STRIDE, scale * (normals[3 * v] > 0.3 ? 1 : 0), scale * 0.2, scale * Math.max(0, normals[3 * v + 2]));
      return solveLighting(ne, { maxBands: 3, nonNegative: true, adaptive: true });
    });
    for (let i = 0; i < 27; i++) {
      expect(results[1].coefficients[i] / 1e30).toBeCloseTo(results[0].coefficients[i], 12);
      expect(results[2].coefficients[i] * 1e30).toBeCloseTo(results[0].coefficients[i], 12);
    }
  });

  test('never NaN: adversarial paint (fast-check, seed 42)', () => {
    const { transfer, V } = sphereScene(1); // 42 vertices
    fc.assert(
      fc.property(
        fc.array(fc.record({
          vertex: fc.integer({ min: 0, max: V - 1 }),
          colour: fc.tuple(fc.double({ min: -1e6, max: 1e6, noNaN: true }), fc.double({ min: -1e6, max: 1e6, noNaN: true }), fc.constantFrom(0, 1, -1, 1e-300, 1e30)),
          weight: fc.constantFrom(1, 0, 1e-12, 1e6),
          occluded: fc.boolean(),
        }), { maxLength: 30 }),
        fc.integer({ min: 1, max: 8 }), fc.boolean(), fc.boolean(),
        (paint, maxBands, nonNegative, adaptive) => {
          const ne = new NormalEquations(STRIDE);
          const zeros = new Float32Array(STRIDE);
          for (const p of paint) ne.add(p.occluded ? zeros : transfer, p.occluded ? 0 : p.vertex * STRIDE, ...p.colour, p.weight);
          const result = solveLighting(ne, { maxBands, nonNegative, adaptive });
          expectFinite(result);
          expect(result.bands).toBeLessThanOrEqual(maxBands);
          if (nonNegative) {
            // Feasible up to rounding relative to the light's or else the paint's magnitude.
            const { min, max } = lightRange(result.coefficients, result.bands, constraintDirs);
            const paintScale = Math.max(0, ...paint.map((p) => Math.max(...p.colour.map(Math.abs))));
            for (let ch = 0; ch < 3; ch++) expect(min[ch]).toBeGreaterThanOrEqual(-1e-9 * Math.max(max[ch], paintScale));
          }
        },
      ),
      { seed: 42, numRuns: 60 },
    );
  });

  test('nothing painted, or only occluded (zero-transfer) vertices: 1 band, zero light', () => {
    const ne = new NormalEquations(STRIDE);
    for (const options of [{ maxBands: 3, nonNegative: true, adaptive: true }, { maxBands: 8, nonNegative: false, adaptive: false }]) {
      const empty = solveLighting(ne, options);
      expect(empty).toEqual({ bands: 1, coefficients: new Float64Array(3), rank: 0, iterations: 0 });
    }
    ne.add(new Float32Array(STRIDE), 0, 1, 1, 1);
    expect(solveLighting(ne, { maxBands: 3, nonNegative: true, adaptive: true }).coefficients).toEqual(new Float64Array(3));
  });

  test('the three channels are solved independently', () => {
    const { transfer, normals, V } = sphereScene(2);
    const targets = (v: number): [number, number, number] => [normals[3 * v] > 0 ? 1 : 0, Math.max(0, normals[3 * v + 1]) ** 3, 0.5];
    const all = new NormalEquations(STRIDE);
    for (let v = 0; v < V; v++) all.add(transfer, v * STRIDE, ...targets(v));
    const together = solveLighting(all, { maxBands: 3, nonNegative: true, adaptive: true });
    for (let ch = 0; ch < 3; ch++) {
      const alone = new NormalEquations(STRIDE);
      for (let v = 0; v < V; v++) {
        const t = targets(v);
        alone.add(transfer, v * STRIDE, ch === 0 ? t[0] : 0, ch === 1 ? t[1] : 0, ch === 2 ? t[2] : 0);
      }
      const single = solveLighting(alone, { maxBands: 3, nonNegative: true, adaptive: true });
      for (let i = 0; i < 9; i++) expect(Math.abs(single.coefficients[3 * i + ch] - together.coefficients[3 * i + ch])).toBeLessThan(1e-12);
    }
  });

  test('warm-started re-solves while painting equal cold solves, in fewer QP steps', () => {
    const { transfer, normals, V } = sphereScene(3);
    for (const maxBands of [3, 6]) {
      const solver = new LightingSolver();
      const ne = new NormalEquations(STRIDE);
      const options: SolveOptions = { maxBands, nonNegative: true, adaptive: false };
      let warmSteps = 0, coldSteps = 0;
      // A stroke sweeping over the sphere, re-solved after every 8 painted vertices.
      const order = Array.from({ length: V }, (_, v) => v).sort((a, b) => normals[3 * a] - normals[3 * b]);
      for (let start = 0; start < 160; start += 8) {
        for (const v of order.slice(start, start + 8)) ne.add(transfer, v * STRIDE, 1, 0.6 * (normals[3 * v + 1] > 0 ? 1 : 0), 0.2);
        const warm = solver.solve(ne, options);
        const cold = solveLighting(ne, options);
        warmSteps += warm.iterations;
        coldSteps += cold.iterations;
        // Radiance at the painted vertices agrees to rounding. The coefficients agree up to the
        // directions the painted rows do not see (fewer than 9 vertices at first; bands 3 and 5
        // of unshadowed transfer at 6 bands): held there only by the ridge, the regularised
        // matrix has condition ~1/RIDGE, and different elimination orders differ by ~ε/RIDGE.
        const scale = maxAbs(cold.coefficients);
        for (let i = 0; i < cold.coefficients.length; i++) expect(Math.abs(warm.coefficients[i] - cold.coefficients[i])).toBeLessThan(1e-6 * scale);
        for (const v of order.slice(0, start + 8)) {
          const a = vertexRadiance(transfer, v, warm.coefficients, maxBands), b = vertexRadiance(transfer, v, cold.coefficients, maxBands);
          for (let ch = 0; ch < 3; ch++) expect(Math.abs(a[ch] - b[ch])).toBeLessThan(1e-9);
        }
      }
      // A sparse painting growing by 5% per step moves the answer a lot: a modest saving.
      expect(coldSteps).toBeGreaterThan(0);
      expect(warmSteps).toBeLessThan(coldSteps);
    }
  });

  test('live painting on a large painted set: a few more vertices re-solve in a handful of QP steps', () => {
    const { transfer, normals, V } = sphereScene(4); // 2,562 vertices
    const paintColour = (v: number): [number, number, number] => [normals[3 * v] > 0.5 ? 1.5 : 0.1, normals[3 * v + 1] > 0 ? 0.8 : 0, 0.3];
    for (const maxBands of [3, 6]) {
      const options: SolveOptions = { maxBands, nonNegative: true, adaptive: false };
      const ne = new NormalEquations(STRIDE);
      for (let v = 0; v < V; v += 2) ne.add(transfer, v * STRIDE, ...paintColour(v));
      const solver = new LightingSolver();
      const first = solver.solve(ne, options);
      let warmSteps = 0;
      for (let v = 1; v < 60; v += 2) {
        ne.add(transfer, v * STRIDE, ...paintColour(v));
        const warm = solver.solve(ne, options);
        warmSteps += warm.iterations;
        if (v % 20 === 1) {
          const cold = solveLighting(ne, options);
          for (let i = 0; i < cold.coefficients.length; i++) expect(Math.abs(warm.coefficients[i] - cold.coefficients[i])).toBeLessThan(1e-6 * maxAbs(cold.coefficients));
        }
      }
      // 30 re-solves together take fewer steps than the one cold solve.
      expect(first.iterations).toBeGreaterThan(20);
      expect(warmSteps).toBeLessThan(first.iterations);
    }
  });

  test('bad options and overflowing normal equations give clear errors', () => {
    const ne = new NormalEquations(9);
    ne.add(new Float32Array(9).fill(0.1), 0, 1, 1, 1);
    expect(() => solveLighting(ne, { maxBands: 4, nonNegative: true, adaptive: true })).toThrow(/solve: maxBands 4 needs 16 coefficients/);
    expect(() => solveLighting(ne, { maxBands: 0, nonNegative: true, adaptive: true })).toThrow(/solve: maxBands/);
    expect(() => solveLighting(ne, { maxBands: 2.5, nonNegative: true, adaptive: true })).toThrow(/solve: maxBands/);
    const huge = new NormalEquations(9);
    huge.add(new Float32Array(9).fill(1e30), 0, 1e300, 1, 1);
    huge.add(new Float32Array(9).fill(1e30), 0, 1e300, 1, 1);
    expect(() => solveLighting(huge, { maxBands: 3, nonNegative: true, adaptive: true })).toThrow(/solve: normal equations are not finite/);
  });

  test('non-negativity holds between the constraint directions too (20,000 directions, 3–8 bands)', () => {
    // Sharp paint (a bright cap, black elsewhere) pushes the light against zero over much of the sphere.
    const random = rng(21);
    for (const bands of [3, 6, 8]) {
      const ne = new NormalEquations(STRIDE);
      const row = new Float64Array(STRIDE);
      const lobe = new Float64Array(STRIDE);
      for (let v = 0; v < 1500; v++) {
        const z = 2 * random() - 1, phi = 2 * Math.PI * random(), s = Math.sqrt(1 - z * z);
        const x = s * Math.cos(phi), y = s * Math.sin(phi);
        unshadowedTransfer(8, x, y, z, row);
        evalSH(8, -y, z, x, lobe); // a little of every band, as shadows bring
        for (let i = 0; i < STRIDE; i++) row[i] += 0.05 * lobe[i];
        ne.add(row, 0, x > 0.8 ? 2 : 0, y > 0.9 ? 1 : 0, z < -0.5 ? 0.5 : 0);
      }
      const result = solveLighting(ne, { maxBands: bands, nonNegative: true, adaptive: false });
      const { A, m, k } = constraintMatrix(bands);
      let active = 0;
      for (let j = 0; j < m; j++) {
        let s = 0;
        for (let i = 0; i < k; i++) s += A[j * k + i] * result.coefficients[3 * i];
        if (s < 1e-9) active++;
      }
      expect(active).toBeGreaterThan(3);
      const { min, max } = lightRange(result.coefficients, bands, denseDirs);
      for (let ch = 0; ch < 3; ch++) expect(min[ch]).toBeGreaterThan(-2e-3 * max[ch]);
    }
  });
});
