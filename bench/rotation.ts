// Lighting-rotation benchmark: building the SH rotation matrix by the Ivanic–Ruedenberg recursion
// against the quadrature projection it replaces, rotating RGB coefficients, and one update of the
// Rotate-lighting drag (rotateToKeepRadiance for one mouse move), at 3 and 8 bands.
// Target (interactive dragging): a drag update well inside a 60 Hz frame — under 2 ms at 8 bands.
//
// The drag is a real one: a warm key and a blue fill light on a unit icosphere (unshadowed
// transfer), grabbed on the key's slope and dragged over neighbouring vertices; every mouse move is
// timed, so the figure includes the iterations each move needs.
//
// Run alone: npx tsx bench/rotation.ts
import { pathToFileURL } from 'node:url';
import { rotateSHCoefficients, shRotationGenerators, shRotationMatrix } from '../src/core/rotation/shRotation.ts';
import { radianceUnderRotation, rotateToKeepRadiance } from '../src/core/rotation/rotateToKeepRadiance.ts';
import type { Quaternion } from '../src/core/rotation/quaternion.ts';
import { applySHRotation, shRotationMatrixByQuadrature } from '../src/core/sh/rotationByQuadrature.ts';
import { evalSH, shCount } from '../src/core/sh/basis.ts';
import { cosineLobeBandFactors, unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';
import { median, percentile } from './stats.ts';

function randomQuaternion(random: () => number): Quaternion {
  const q = [random() - 0.5, random() - 0.5, random() - 0.5, random() - 0.5];
  const l = Math.hypot(q[0], q[1], q[2], q[3]);
  return [q[0] / l, q[1] / l, q[2] / l, q[3] / l];
}

/** Median µs per call of f over `batches` batches of `perBatch` calls. */
function microseconds(f: (k: number) => void, perBatch: number, batches: number): number {
  const times: number[] = [];
  for (let b = 0; b < batches; b++) {
    const t = performance.now();
    for (let k = 0; k < perBatch; k++) f(k);
    times.push(((performance.now() - t) * 1000) / perBatch);
  }
  return median(times);
}

function lobeLighting(bands: number): Float64Array {
  const n = shCount(bands);
  const factors = cosineLobeBandFactors(bands);
  const y = new Float64Array(n);
  const c = new Float64Array(3 * n);
  const lights: [number[], number[]][] = [[[1, 1, 1], [1, 0.7, 0.4]], [[-1, 0, 0.3], [0.1, 0.2, 0.5]]];
  for (const [direction, rgb] of lights) {
    const l = Math.hypot(direction[0], direction[1], direction[2]);
    evalSH(bands, direction[0] / l, direction[1] / l, direction[2] / l, y);
    for (let i = 0; i < n; i++) for (let ch = 0; ch < 3; ch++) c[3 * i + ch] += rgb[ch] * factors[Math.floor(Math.sqrt(i))] * y[i];
  }
  for (let ch = 0; ch < 3; ch++) c[ch] += 0.05 * 3.5449077; // ambient 0.05, × √(4π)
  return c;
}

export async function rotationBench(log: (line: string) => void): Promise<void> {
  const benchStart = performance.now();
  const random = rng(1);
  const rotations = Array.from({ length: 64 }, () => randomQuaternion(random));

  // Matrix build: recursion vs quadrature oracle.
  for (const bands of [3, 8]) {
    const n = shCount(bands);
    const out = new Float64Array(n * n);
    shRotationMatrix(bands, rotations[0], out); // warm-up / JIT
    const recursion = microseconds((k) => shRotationMatrix(bands, rotations[k & 63], out), bands === 3 ? 20000 : 4000, 15);
    const quadrature = microseconds((k) => shRotationMatrixByQuadrature(bands, rotations[k & 63]), bands === 3 ? 500 : 20, 7);
    log(`matrix build, ${bands} bands (${n}×${n}): recursion ${recursion.toFixed(2)} µs, quadrature ${quadrature.toFixed(1)} µs (×${(quadrature / recursion).toFixed(0)} faster)`);
  }
  {
    const t = performance.now();
    shRotationGenerators();
    log(`rotation generators (8 bands, once per process): ${((performance.now() - t) * 1000).toFixed(0)} µs`);
  }

  // Coefficient rotation: block-diagonal vs dense product.
  for (const bands of [3, 8]) {
    const n = shCount(bands);
    const M = shRotationMatrix(bands, rotations[1]);
    const c = Float64Array.from({ length: 3 * n }, () => random() - 0.5);
    const out = new Float64Array(3 * n);
    const block = microseconds(() => rotateSHCoefficients(M, c, bands, out), 20000, 15);
    const dense = microseconds(() => applySHRotation(M, c, bands), 20000, 15);
    log(`RGB coefficient rotation, ${bands} bands: block-diagonal ${block.toFixed(3)} µs, dense ${dense.toFixed(3)} µs (×${(dense / block).toFixed(1)})`);
  }

  // Drag updates: one rotateToKeepRadiance per mouse move along vertex paths on a sphere.
  let worst8 = 0;
  const mesh = icosphere(4);
  const V = mesh.positions.length / 3;
  const neighbours: number[][] = Array.from({ length: V }, () => []);
  for (let t = 0; t < mesh.indices.length; t += 3) {
    const a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    neighbours[a].push(b, c); neighbours[b].push(a, c); neighbours[c].push(a, b);
  }
  const P = mesh.positions, N = mesh.normals;
  for (const bands of [3, 8]) {
    const n = shCount(bands);
    const transfer = new Float32Array(V * n);
    for (let v = 0; v < V; v++) unshadowedTransfer(bands, N[3 * v], N[3 * v + 1], N[3 * v + 2], transfer, v * n);
    const coefficients = lobeLighting(bands);
    const lighting = { bands, coefficients };
    const albedo = [0.8, 0.8, 0.8];
    const key = [1 / Math.sqrt(3), 1 / Math.sqrt(3), 1 / Math.sqrt(3)];
    const times: number[] = [];
    let iterations = 0, moves = 0, worstError = 0;
    const dragRandom = rng(2);
    for (let d = 0; d < 40; d++) {
      // grab on the key's slope (its cosine 0.6…0.9), then 20 moves, each to a random neighbour
      let v = -1;
      while (v < 0) {
        const c = Math.floor(dragRandom() * V);
        const cos = N[3 * c] * key[0] + N[3 * c + 1] * key[1] + N[3 * c + 2] * key[2];
        if (cos > 0.6 && cos < 0.9) v = c;
      }
      let rotation: Quaternion = [0, 0, 0, 1];
      const target = radianceUnderRotation({ transferRow: transfer, offset: v * n, albedo }, lighting, rotation);
      const direction = [dragRandom() - 0.5, dragRandom() - 0.5, dragRandom() - 0.5];
      for (let m = 0; m < 20; m++) {
        // walk roughly in one direction: the neighbour that goes furthest along it
        let next = neighbours[v][0], best = -Infinity;
        for (const w of neighbours[v]) {
          const s = (P[3 * w] - P[3 * v]) * direction[0] + (P[3 * w + 1] - P[3 * v + 1]) * direction[1] + (P[3 * w + 2] - P[3 * v + 2]) * direction[2];
          if (s > best) { best = s; next = w; }
        }
        v = next;
        const t = performance.now();
        const result = rotateToKeepRadiance({ rotation, target, point: { transferRow: transfer, offset: v * n, albedo }, lighting });
        times.push((performance.now() - t) * 1000);
        rotation = result.rotation;
        iterations += result.iterations;
        moves++;
        worstError = Math.max(worstError, result.residual / Math.hypot(target[0], target[1], target[2]));
      }
    }
    const p90 = percentile(times, 0.9);
    if (bands === 8) worst8 = p90;
    log(
      `drag update (one mouse move), ${bands} bands: median ${median(times).toFixed(1)} µs, p90 ${p90.toFixed(1)} µs, max ${Math.max(...times).toFixed(1)} µs ` +
        `(${(iterations / moves).toFixed(1)} iterations per move over ${moves} moves; worst colour error after a move ${(100 * worstError).toFixed(3)} %)`,
    );
  }
  log(`target: drag update at 8 bands < 2 ms (p90): ${(worst8 / 1000).toFixed(3)} ms → ${worst8 < 2000 ? 'MET' : 'NOT MET'} (×${(2000 / worst8).toFixed(0)} margin)`);
  log(`(rotation bench took ${((performance.now() - benchStart) / 1000).toFixed(1)} s)`);
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  await rotationBench((line) => console.log(line));
}
