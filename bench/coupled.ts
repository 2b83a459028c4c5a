// Coupled-solve benchmark (src/core/design/coupledSolve.ts): on the Stanford bunny (35,947
// vertices; Stanford Computer Graphics Laboratory), 3 bands, a highlight painted on the back (a
// specular drag, brush radius 0.01), then a diffuse stroke dragged across the side while it is
// there — each move, as the app runs it: both designs' updateLastStroke and one live coupled round
// (SH step + the lights' live step); then the converged solve the app runs when the stroke ends,
// and the command line's cold solve. Baseline in the same run: the same drag with the paper's
// independent solves (the diffuse QP alone per move). Target: a live re-solve under 16 ms at 3
// bands with a highlight present. The transfer is the exact unshadowed one (cosineLobe.ts): the
// solve's cost does not depend on how the transfer was made.
//
// Run alone: npx tsx bench/coupled.ts
import { pathToFileURL } from 'node:url';
import type { SolverSettings, Stroke } from '../src/core/formats/Session.ts';
import type { Vec3 } from '../src/core/math/geometry.ts';
import { DiffuseDesign } from '../src/core/design/DiffuseDesign.ts';
import { SpecularDesign } from '../src/core/specular/SpecularDesign.ts';
import { CoupledSolver } from '../src/core/design/coupledSolve.ts';
import type { SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import { median, percentile } from './stats.ts';
import { frontPath } from './frontPath.ts';
import { unshadowedBunny } from './bunnyScene.ts';

const IDENTITY: [number, number, number, number] = [0, 0, 0, 1];
const BANDS = 3;

const ms = (x: number) => (x < 10 ? x.toFixed(2) : x.toFixed(1));

export async function coupledBench(log: (line: string) => void): Promise<void> {
  const start = performance.now();
  const { mesh, transfer } = unshadowedBunny(BANDS);
  const V = mesh.positions.length / 3;
  const eye: Vec3 = [-0.017, 0.16, 0.4];
  const material: SpecularMaterial = { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] };
  const settings: SolverSettings = { bands: BANDS, nonNegative: true, adaptive: true, coupled: true };
  const highlight: Stroke = { id: 'sheen', kind: 'specular', color: [2, 2, 2], eye, path: frontPath(mesh, eye, [-0.04, 0.13], [0.01, 0.13], 60), radius: 0.01 };
  const side = frontPath(mesh, eye, [-0.07, 0.09], [0.03, 0.08], 120);
  const warm = (points: number): Stroke => ({ id: 'warm', kind: 'diffuse', color: [0.9, 0.55, 0.3], path: side.slice(0, points), radius: 0.01 });

  const fresh = () => {
    const diffuse = new DiffuseDesign(mesh, transfer, BANDS, [0.8, 0.8, 0.8]);
    const specular = new SpecularDesign(mesh, material);
    diffuse.setStrokes([highlight]);
    specular.setStrokes([highlight]);
    return { diffuse, specular };
  };
  for (let rep = 0; rep < 2; rep++) {
    const { diffuse, specular } = fresh();
    const solver = new CoupledSolver();
    solver.solve(diffuse, specular, material, settings, IDENTITY);
    const coupled: number[] = [];
    for (let k = 1; k <= side.length; k++) {
      const t = performance.now();
      diffuse.updateLastStroke(warm(k));
      specular.updateLastStroke(warm(k));
      solver.solve(diffuse, specular, material, settings, IDENTITY, { live: true });
      coupled.push(performance.now() - t);
    }
    const t1 = performance.now();
    const settled = solver.solve(diffuse, specular, material, settings, IDENTITY);
    const settleMs = performance.now() - t1;
    const t2 = performance.now();
    const cold = fresh();
    cold.diffuse.setStrokes([highlight, warm(side.length)]);
    cold.specular.setStrokes([highlight, warm(side.length)]);
    const cli = new CoupledSolver().solve(cold.diffuse, cold.specular, material, settings, IDENTITY, { warmStart: false });
    const cliMs = performance.now() - t2;

    // Baseline: the paper's independent solves, the diffuse QP alone per move.
    const baseline = fresh();
    baseline.specular.solve(IDENTITY);
    const independent: number[] = [];
    for (let k = 1; k <= side.length; k++) {
      const t = performance.now();
      baseline.diffuse.updateLastStroke(warm(k));
      baseline.diffuse.solve(settings, IDENTITY);
      independent.push(performance.now() - t);
    }
    if (rep === 0) continue; // the first pass compiles
    log(`bunny: ${V} vertices, ${BANDS} bands; a highlight of ${specular.paintedVertexCount} painted vertices (${settled.specular.lightCount} lights), then a diffuse drag of ${side.length} moves painting ${diffuse.paintedVertexCount} vertices`);
    log(`live coupled round per move: median ${ms(median(coupled))} ms, p95 ${ms(percentile(coupled, 0.95))} ms, max ${ms(Math.max(...coupled))} ms ` +
      `(independent solves, the diffuse QP alone: median ${ms(median(independent))} ms, p95 ${ms(percentile(independent, 0.95))} ms; ${(median(coupled) / median(independent)).toFixed(1)}×)`);
    log(`converged solve at the stroke's end: ${ms(settleMs)} ms, ${settled.rounds} rounds, E ${settled.objective.toPrecision(6)}; the command line's cold solve: ${ms(cliMs)} ms, ${cli.rounds} rounds, E ${cli.objective.toPrecision(6)}`);
    const p95 = percentile(coupled, 0.95);
    log(`target: a live re-solve < 16 ms at 3 bands with a highlight present: p95 ${ms(p95)} ms (${p95 < 16 ? 'MET' : 'NOT MET'})`);
  }
  log(`(coupled bench took ${((performance.now() - start) / 1000).toFixed(1)} s)`);
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  await coupledBench((line) => console.log(line));
}
