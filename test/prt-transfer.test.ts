// computeTransfer against known answers: the Funk–Hecke (analytic) unshadowed transfer, a white
// environment on convex, flat and concave geometry (with Lambert's polygon form factor and a
// brute-force visibility oracle), determinism, and input validation.
import { describe, expect, test } from 'vitest';
import { readFileSync } from 'node:fs';
import { evalSH } from '../src/core/sh/basis.ts';
import { unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';
import { sphereQuadrature } from '../src/core/sh/quadrature.ts';
import { icosphere, planeGrid } from '../src/core/mesh/primitives.ts';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { computeVertexNormals, type TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { computeTransfer, ORIGIN_OFFSET } from '../src/core/prt/computeTransfer.ts';
import { cosineHemisphereDirections, hammersleySet, vertexRotation } from '../src/core/prt/hemisphereSampling.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

const dataDir = fixturePath('meshes/');
const SQRT_4PI = Math.sqrt(4 * Math.PI); // c₀ of a uniform environment of radiance 1 (Y₀ = 1/√(4π))

/** Radiance Σ Tᵢcᵢ of vertex v under the white environment: only c₀ = √(4π) is non-zero. */
function whiteRadiance(transfer: Float32Array, bands: number, v: number): number {
  return transfer[v * bands * bands] * SQRT_4PI;
}

function merge(a: TriangleMesh, b: TriangleMesh): TriangleMesh {
  const positions = new Float32Array(a.positions.length + b.positions.length);
  positions.set(a.positions);
  positions.set(b.positions, a.positions.length);
  const shift = a.positions.length / 3;
  const indices = new Uint32Array(a.indices.length + b.indices.length);
  indices.set(a.indices);
  for (let i = 0; i < b.indices.length; i++) indices[a.indices.length + i] = b.indices[i] + shift;
  return { positions, indices, normals: computeVertexNormals(positions, indices) };
}

function diagonal(mesh: TriangleMesh): number {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < mesh.positions.length; i++) {
    lo[i % 3] = Math.min(lo[i % 3], mesh.positions[i]);
    hi[i % 3] = Math.max(hi[i % 3], mesh.positions[i]);
  }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

/**
 * Brute-force transfer of vertex v: the same sample directions as computeTransfer (the
 * documented point set), visibility by Möller–Trumbore against every triangle not touching v,
 * from the documented lifted origin. Returns the transfer and how many rays graze an edge.
 */
function bruteForceTransfer(mesh: TriangleMesh, v: number, bands: number, samples: number, seed: number): { transfer: Float64Array; grazing: number } {
  const n = bands * bands;
  const nrm = [mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]];
  const len = Math.hypot(nrm[0], nrm[1], nrm[2]);
  const [nx, ny, nz] = nrm.map((x) => x / len);
  const rho = new Float64Array(2);
  vertexRotation(v, seed, rho);
  const dx = new Float64Array(samples), dy = new Float64Array(samples), dz = new Float64Array(samples);
  cosineHemisphereDirections(hammersleySet(samples), nx, ny, nz, rho[0], rho[1], dx, dy, dz);
  const lift = ORIGIN_OFFSET * diagonal(mesh);
  const o = [mesh.positions[3 * v] + lift * nx, mesh.positions[3 * v + 1] + lift * ny, mesh.positions[3 * v + 2] + lift * nz];
  const p = mesh.positions, idx = mesh.indices;
  const transfer = new Float64Array(n), y = new Float64Array(n);
  let grazing = 0;
  for (let k = 0; k < samples; k++) {
    let hit = false, graze = false;
    for (let f = 0; f < idx.length && !hit; f += 3) {
      if (idx[f] === v || idx[f + 1] === v || idx[f + 2] === v) continue;
      const a = 3 * idx[f], b = 3 * idx[f + 1], c = 3 * idx[f + 2];
      const e1 = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
      const e2 = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
      const pv = [dy[k] * e2[2] - dz[k] * e2[1], dz[k] * e2[0] - dx[k] * e2[2], dx[k] * e2[1] - dy[k] * e2[0]];
      const det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
      if (det === 0) continue;
      const s = [o[0] - p[a], o[1] - p[a + 1], o[2] - p[a + 2]];
      const u = (s[0] * pv[0] + s[1] * pv[1] + s[2] * pv[2]) / det;
      const q = [s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]];
      const w = (dx[k] * q[0] + dy[k] * q[1] + dz[k] * q[2]) / det;
      const t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
      if (t <= 0) continue;
      const nearest = Math.min(u, w, 1 - u - w);
      if (Math.abs(nearest) < 1e-6) graze = true;
      if (nearest >= 0) hit = true;
    }
    if (graze) grazing++;
    if (hit) continue;
    evalSH(bands, dx[k], dy[k], dz[k], y);
    for (let i = 0; i < n; i++) transfer[i] += y[i] / samples;
  }
  return { transfer, grazing };
}

describe('unshadowed transfer equals the Funk–Hecke answer', () => {
  // Error model: plain Monte Carlo with cosine-weighted sampling has, per coefficient, standard
  // error σᵢ/√N with σᵢ² = E_cos[Yᵢ²] − Tᵢ² (computed here by quadrature). The randomised
  // Hammersley net integrates this smooth integrand with error ~1/N instead of ~1/√N, so we
  // demand: every coefficient of every vertex within 1·σᵢ/√N (plain MC would break that for
  // about a third of them), and an RMS of error/(σᵢ/√N) below 0.1 (MC would give ≈ 1).
  const mesh = icosphere(2); // 162 vertices, normals all over the sphere
  const quadrature = sphereQuadrature(120);
  for (const bands of [3, 8]) {
    test(`bands ${bands}, 1024 samples, 162 icosphere vertices`, () => {
      const samples = 1024, n = bands * bands;
      const transfer = computeTransfer(mesh, { bands, samples, shadows: false });
      expect(transfer.length).toBe(162 * n);
      const exact = new Float64Array(n), y = new Float64Array(n), second = new Float64Array(n);
      let worstRatio = 0, sumSquares = 0, terms = 0, worstError = 0;
      for (let v = 0; v < 162; v++) {
        const nx = mesh.normals[3 * v], ny = mesh.normals[3 * v + 1], nz = mesh.normals[3 * v + 2];
        unshadowedTransfer(bands, nx, ny, nz, exact);
        second.fill(0);
        for (let k = 0; k < quadrature.count; k++) {
          const d = quadrature.directions;
          const cos = nx * d[3 * k] + ny * d[3 * k + 1] + nz * d[3 * k + 2];
          if (cos <= 0) continue;
          evalSH(bands, d[3 * k], d[3 * k + 1], d[3 * k + 2], y);
          for (let i = 0; i < n; i++) second[i] += (quadrature.weights[k] * cos * y[i] * y[i]) / Math.PI;
        }
        for (let i = 0; i < n; i++) {
          const standardError = Math.sqrt(Math.max(second[i] - exact[i] * exact[i], 0) / samples);
          const error = Math.abs(transfer[v * n + i] - exact[i]);
          worstError = Math.max(worstError, error);
          if (standardError < 1e-9) { expect(error).toBeLessThan(1e-6); continue; }
          worstRatio = Math.max(worstRatio, error / standardError);
          sumSquares += (error / standardError) ** 2;
          terms++;
        }
      }
      expect(worstRatio, `worst |error| / (σ/√N) = ${worstRatio}`).toBeLessThan(1);
      expect(Math.sqrt(sumSquares / terms)).toBeLessThan(0.1);
      expect(worstError).toBeLessThan(bands === 3 ? 2e-3 : 4e-3); // measured 0.96e-3 and 2.2e-3
    });
  }

  test('error shrinks about as 1/N (seed 5): 16× the samples, ≥ 8× smaller worst error', () => {
    const worst = (samples: number): number => {
      const t = computeTransfer(mesh, { bands: 3, samples, shadows: false, seed: 5 });
      const exact = new Float64Array(9);
      let w = 0;
      for (let v = 0; v < 162; v++) {
        unshadowedTransfer(3, mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2], exact);
        for (let i = 0; i < 9; i++) w = Math.max(w, Math.abs(t[9 * v + i] - exact[i]));
      }
      return w;
    };
    expect(worst(4096) * 8).toBeLessThan(worst(256));
  });
});

describe('white environment (c₀ = √(4π)): radiance is the visible cosine-weighted fraction', () => {
  test('unshadowed: radiance 1 at every vertex', () => {
    const mesh = icosphere(1);
    const t = computeTransfer(mesh, { bands: 4, samples: 37, shadows: false });
    for (let v = 0; v < 42; v++) expect(Math.abs(whiteRadiance(t, 4, v) - 1)).toBeLessThan(1e-6);
  });

  test('a convex sphere and a flat plane do not shadow themselves: shadowed == unshadowed exactly', () => {
    for (const mesh of [icosphere(3, 2.5), planeGrid(3, 20)]) {
      const options = { bands: 3, samples: 256, seed: 9 };
      const shadowed = computeTransfer(mesh, { ...options, shadows: true });
      const unshadowed = computeTransfer(mesh, { ...options, shadows: false });
      let worst = 0;
      for (let i = 0; i < shadowed.length; i++) worst = Math.max(worst, Math.abs(shadowed[i] - unshadowed[i]));
      expect(worst).toBe(0); // V = 1 on every ray, so the same sum is formed
      for (let v = 0; v < mesh.positions.length / 3; v++) expect(Math.abs(whiteRadiance(shadowed, 3, v) - 1)).toBeLessThan(1e-6);
    }
  });

  test('floor beside a wall: 1 − form factor to the wall (Lambert\'s polygon formula)', () => {
    // Floor y = 0 (normal +y), wall rectangle x = 0.5, 0 ≤ y ≤ 1, −1 ≤ z ≤ 1; the floor vertex at
    // the origin sees the wall over a cosine-weighted fraction equal to the form factor
    // F = (1/2π) Σ γᵢ n·(Rᵢ × Rᵢ₊₁)/|Rᵢ × Rᵢ₊₁| (Lambert 1760; e.g. Cohen & Wallace, "Radiosity
    // and realistic image synthesis", §4.9.1). Radiance under the white sky is 1 − F.
    const floor = planeGrid(4, 8);
    const wall: TriangleMesh = {
      positions: new Float32Array([0.5, 0, -1, 0.5, 0, 1, 0.5, 1, 1, 0.5, 1, -1]),
      indices: new Uint32Array([0, 1, 2, 0, 2, 3]),
      normals: new Float32Array(12),
    };
    const scene = merge(floor, wall);
    const v = 4 * 9 + 4; // floor vertex (0, 0, 0)
    expect(Array.from(scene.positions.slice(3 * v, 3 * v + 3))).toEqual([0, 0, 0]);
    const corners = [[0.5, 0, -1], [0.5, 0, 1], [0.5, 1, 1], [0.5, 1, -1]];
    let f = 0;
    for (let i = 0; i < 4; i++) {
      const r0 = corners[i], r1 = corners[(i + 1) % 4];
      const cross = [r0[1] * r1[2] - r0[2] * r1[1], r0[2] * r1[0] - r0[0] * r1[2], r0[0] * r1[1] - r0[1] * r1[0]];
      const gamma = Math.acos((r0[0] * r1[0] + r0[1] * r1[1] + r0[2] * r1[2]) / (Math.hypot(...r0) * Math.hypot(...r1)));
      f += (gamma * cross[1]) / Math.hypot(...cross); // n = +y
    }
    const formFactor = Math.abs(f) / (2 * Math.PI);
    expect(formFactor).toBeGreaterThan(0.1);
    const samples = 4096;
    const t = computeTransfer(scene, { bands: 3, samples, shadows: true });
    const radiance = whiteRadiance(t, 3, v);
    // Plain MC would have standard error √(F(1 − F)/N) ≈ 0.0066; allow 3 of those.
    const tolerance = 3 * Math.sqrt((formFactor * (1 - formFactor)) / samples);
    expect(Math.abs(radiance - (1 - formFactor)), `radiance ${radiance} vs ${1 - formFactor}`).toBeLessThan(tolerance);
    // And the whole 9-vector agrees with brute-force visibility on the same rays.
    const brute = bruteForceTransfer(scene, v, 3, samples, 0);
    for (let i = 0; i < 9; i++) expect(Math.abs(t[9 * v + i] - brute.transfer[i])).toBeLessThanOrEqual(brute.grazing / samples + 1e-6);
  });

  test('inside a torus ring: shadowed < 1, equal to brute-force visibility on the same rays', () => {
    const torus = parseOBJ(readFileSync(dataDir + 'torus.obj', 'utf8'), 'torus.obj');
    // The vertices facing the hole most directly (normal pointing at the axis, y ≈ 0).
    const candidates: number[] = [];
    for (let v = 0; v < torus.positions.length / 3; v++) {
      const px = torus.positions[3 * v], pz = torus.positions[3 * v + 2];
      const inward = -(torus.normals[3 * v] * px + torus.normals[3 * v + 2] * pz) / Math.hypot(px, pz);
      if (inward > 0.99) candidates.push(v);
    }
    expect(candidates.length).toBeGreaterThan(3);
    const picked = candidates.filter((_, i) => i % Math.ceil(candidates.length / 4) === 0);
    const bands = 4, samples = 512, n = 16;
    const all = computeTransfer(torus, { bands, samples, shadows: true, seed: 3 });
    const open = computeTransfer(torus, { bands, samples, shadows: false, seed: 3 });
    for (const v of picked) {
      const radiance = whiteRadiance(all, bands, v);
      expect(radiance).toBeLessThan(0.9);
      expect(radiance).toBeGreaterThan(0.1);
      expect(whiteRadiance(open, bands, v)).toBeCloseTo(1, 5);
      const brute = bruteForceTransfer(torus, v, bands, samples, 3);
      for (let i = 0; i < n; i++) expect(Math.abs(all[v * n + i] - brute.transfer[i])).toBeLessThanOrEqual(brute.grazing / samples + 1e-6);
    }
  });
});

describe('determinism and the bunny', () => {
  const bunny = parseOBJ(readFileSync(dataDir + 'stanford-bunny.obj', 'utf8'), 'stanford-bunny.obj');

  test('unreferenced vertices get all zeros; others see some sky', () => {
    const bands = 3, t = computeTransfer(bunny, { bands, samples: 8, shadows: true });
    const vertexTotal = bunny.positions.length / 3;
    expect(t.length).toBe(vertexTotal * 9);
    let unreferenced = 0, nonZero = 0, dark = 0;
    for (let v = 0; v < vertexTotal; v++) {
      const zeroNormal = bunny.normals[3 * v] === 0 && bunny.normals[3 * v + 1] === 0 && bunny.normals[3 * v + 2] === 0;
      let any = false;
      for (let i = 0; i < 9; i++) if (t[9 * v + i] !== 0) any = true;
      if (zeroNormal) { unreferenced++; if (any) nonZero++; }
      else if (t[9 * v] === 0) dark++;
    }
    expect(unreferenced).toBe(1113);
    expect(nonZero).toBe(0);
    expect(dark / vertexTotal).toBeLessThan(0.05); // a few vertices deep in folds see nothing with 8 rays
  });

  test('same seed → identical; any split of the vertex range → identical; other seed → different', () => {
    const options = { bands: 3, samples: 64, shadows: true, seed: 42 };
    const vertexTotal = bunny.positions.length / 3;
    const whole = computeTransfer(bunny, options, { start: 10000, end: 14000 });
    const again = computeTransfer(bunny, options, { start: 10000, end: 14000 });
    expect(Buffer.from(again.buffer).equals(Buffer.from(whole.buffer))).toBe(true);
    const pieces = [[10000, 10001], [10001, 11777], [11777, 14000]].map(([start, end]) => computeTransfer(bunny, options, { start, end }));
    const joined = new Float32Array(whole.length);
    let o = 0;
    for (const p of pieces) { joined.set(p, o); o += p.length; }
    expect(Buffer.from(joined.buffer).equals(Buffer.from(whole.buffer))).toBe(true);
    const other = computeTransfer(bunny, { ...options, seed: 43 }, { start: 10000, end: 14000 });
    expect(Buffer.from(other.buffer).equals(Buffer.from(whole.buffer))).toBe(false);
    expect(vertexTotal).toBe(35947);
  });
});

describe('input checks and progress', () => {
  const mesh = icosphere(1);
  test.each([
    [{ bands: 0, samples: 16, shadows: true }, /prt: bands must be an integer 1…8, got 0/],
    [{ bands: 9, samples: 16, shadows: true }, /prt: bands/],
    [{ bands: 2.5, samples: 16, shadows: true }, /prt: bands/],
    [{ bands: 3, samples: 0, shadows: true }, /prt: samples must be an integer ≥ 1, got 0/],
    [{ bands: 3, samples: 1.5, shadows: true }, /prt: samples/],
    [{ bands: 3, samples: 16, shadows: 'yes' }, /prt: shadows must be true or false/],
    [{ bands: 3, samples: 16, shadows: true, seed: -1 }, /prt: seed/],
  ])('rejects %j', (options, message) => {
    expect(() => computeTransfer(mesh, options as never)).toThrow(message);
  });

  test('rejects a bad range and a mesh with mismatched normals', () => {
    expect(() => computeTransfer(mesh, { bands: 2, samples: 4, shadows: false }, { start: 5, end: 43 })).toThrow(/prt: vertex range \[5, 43\) is not inside \[0, 42\)/);
    expect(() => computeTransfer({ ...mesh, normals: new Float32Array(3) }, { bands: 2, samples: 4, shadows: false })).toThrow(/prt: mesh has 1 normals for 42 vertices/);
  });

  test('progress counts up to the vertex count; returning false throws an AbortError', () => {
    const seen: number[] = [];
    computeTransfer(mesh, { bands: 2, samples: 4096, shadows: true }, undefined, (done) => { seen.push(done); });
    expect(seen.length).toBeGreaterThan(3);
    expect(seen[seen.length - 1]).toBe(42);
    for (let i = 1; i < seen.length; i++) expect(seen[i]).toBeGreaterThanOrEqual(seen[i - 1]);
    let calls = 0;
    let caught: unknown;
    try {
      computeTransfer(mesh, { bands: 2, samples: 4096, shadows: true }, undefined, () => ++calls < 2);
    } catch (error) { caught = error; }
    expect((caught as Error).name).toBe('AbortError');
    expect(calls).toBe(2);
  });
});
