// Specular-brush benchmark: a broad sheen painted with one drag on the Stanford bunny (35,947
// vertices; Stanford Computer Graphics Laboratory) — a path across the front with a wide brush
// (radius 0.037 model units) that paints about 8,000 vertices its eye sees — with the default
// Phong 20 and GGX 0.45 lobes and 128² faces:
//   - the command line's solve: a fresh SpecularDesign, setStrokes, solve (exact fit included);
//     the median wall time of five (after one that compiles), and the memory one holds (RSS and
//     heap + array buffers, before → after);
//   - a live drag painting the stroke point by point: per update, updateLastStroke + the app's
//     live solve (SpecularEngine: the lights near the change re-solved, fit estimated at the
//     cells), median, p95 and max of each update's least time over three runs of the drag (and
//     the slowest single update), after one drag that compiles the live paths (its median and
//     max reported apart); then the settling solve the app runs when the stroke ends;
//   - the same against today's one-light-per-painted-point design, measured in the same run at
//     the counts it can reach (its k × k matrix is 8k² bytes, and a solve at 8,000 takes minutes):
//     the dense solve (denseSpecularSolve) on the 1,000 and 2,000 painted vertices nearest the
//     stroke's middle, with both fits, and a live drag up to ~600 painted vertices re-solved by
//     the dense solve at every update, next to the new design's drag over the same updates.
//
// Run alone: npx tsx bench/specular.ts
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import type { Stroke } from '../src/core/formats/Session.ts';
import type { Vec3 } from '../src/core/math/geometry.ts';
import { SpecularDesign } from '../src/core/specular/SpecularDesign.ts';
import { denseSpecularSolve } from '../src/core/specular/denseSpecularSolve.ts';
import type { SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import type { SpecularFit } from '../src/core/specular/SpecularLighting.ts';
import { median, percentile } from './stats.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';
import { frontPath } from './frontPath.ts';

const bunnyPath = fixturePath('meshes/stanford-bunny.obj');
const RADIUS = 0.037;
/** Today's design's live drag is measured with a narrow brush (about ten vertices a segment). */
const NARROW_RADIUS = 0.006;
const IDENTITY: [number, number, number, number] = [0, 0, 0, 1];

/** Resident and JavaScript-held (heap + array buffers) memory, MiB. */
function memory(): { rss: number; held: number } {
  const m = process.memoryUsage();
  return { rss: m.rss / 2 ** 20, held: (m.heapUsed + m.arrayBuffers) / 2 ** 20 };
}

const percent = (x: number) => `${(100 * x).toFixed(2)}%`;
const fitText = (fit: SpecularFit, painted: number) =>
  `rms ${percent(fit.rmsError / painted)}, max ${percent(fit.maxError / painted)}, max excess ${percent(fit.maxExcess / painted)} of the painted radiance`;
const ms = (x: number) => (x < 10 ? x.toFixed(1) : x.toFixed(0));

export async function specularBench(log: (line: string) => void): Promise<void> {
  const start = performance.now();
  const mesh = parseOBJ(readFileSync(bunnyPath, 'utf8'), 'stanford-bunny.obj');
  const V = mesh.positions.length / 3;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let v = 0; v < V; v++) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], mesh.positions[3 * v + k]); hi[k] = Math.max(hi[k], mesh.positions[3 * v + k]); }
  const c = [0, 1, 2].map((k) => (lo[k] + hi[k]) / 2);
  const eye: Vec3 = [c[0], c[1] + 0.05, c[2] + 0.4];
  const path = frontPath(mesh, eye, [c[0] - 0.06, c[1], 0], [c[0] + 0.06, c[1], 0], 240);
  const PAINTED = 2;
  const stroke = (points: number): Stroke => ({ id: 'sheen', kind: 'specular', color: [PAINTED, PAINTED, PAINTED], eye, path: path.slice(0, points), radius: RADIUS });
  const materials: SpecularMaterial[] = [
    { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] },
    { model: 'ggx', roughness: 0.45, specular: [0.5, 0.5, 0.5] },
  ];
  log(`bunny: ${V} vertices; one drag: ${path.length} path points, brush radius ${RADIUS}; eye [${eye.map((x) => x.toFixed(3)).join(', ')}]; 128² faces; painted colour ${PAINTED}`);
  const verdicts: string[] = [];
  for (const material of materials) {
    const lobe = material.model === 'phong' ? `Phong ${material.shininess}` : `GGX ${material.roughness}`;
    log(`\n### ${lobe}`);
    // The command line's solve, after one unmeasured run (compilation).
    const cli = (strokes: Stroke[]) => {
      const design = new SpecularDesign(mesh, material);
      design.setStrokes(strokes);
      return { design, lighting: design.solve(IDENTITY) };
    };
    let t0 = performance.now();
    cli([stroke(path.length)]);
    const firstMs = performance.now() - t0;
    const before = memory();
    t0 = performance.now();
    const { design, lighting } = cli([stroke(path.length)]);
    const solveTimes = [performance.now() - t0];
    const after = memory();
    for (let k = 0; k < 4; k++) {
      t0 = performance.now();
      cli([stroke(path.length)]);
      solveTimes.push(performance.now() - t0);
    }
    const solveMs = median(solveTimes);
    const painted = design.paintedVertexCount;
    log(`solve (as \`illumbrush solve\`): ${painted} painted vertices seen from the eye → ${design.cellCountInUse} cells, ${lighting.lightCount} lights: ` +
      `median ${ms(solveMs)} ms of ${solveTimes.length} (${solveTimes.map(ms).join(', ')}; the process's first, compiling, ${ms(firstMs)} ms), ` +
      `+${(after.rss - before.rss).toFixed(0)} MiB resident (+${(after.held - before.held).toFixed(0)} MiB held); fit ${fitText(lighting.fit, PAINTED)}`);

    // A live drag painting it, as the app updates the light: once to compile the live paths (the
    // process's first drag, reported apart as the first solve is), then measured on a fresh design.
    const drag = () => {
      const design = new SpecularDesign(mesh, material);
      const times: number[] = [], painting: number[] = [];  // painting: the updates that painted new vertices
      for (let k = 1; k <= path.length; k++) {
        const before = design.paintedVertexCount;
        const t = performance.now();
        design.updateLastStroke(stroke(k));
        design.solve(IDENTITY, { live: true });
        times.push(performance.now() - t);
        if (design.paintedVertexCount !== before) painting.push(k - 1);
      }
      return { design, times, painting };
    };
    const firstDrag = drag().times;
    // Each update's cost is the least of three runs of the same drag: on a shared two-core machine
    // one run's slowest update is often another process's time slice, not this code's work (the
    // same update measures 20 ms in one run and 60 in the next). The slowest of all runs is
    // reported too.
    const runs = [drag(), drag(), drag()];
    const { design: live, painting } = runs[0];
    const updates = runs[0].times.map((_, k) => Math.min(...runs.map((run) => run.times[k])));
    const paintingUpdates = painting.map((k) => updates[k]);
    const rawMax = Math.max(...runs.flatMap((run) => run.times));
    const t1 = performance.now();
    const settled = live.solve(IDENTITY);
    const settleMs = performance.now() - t1;
    log(`live drag: ${updates.length} updates up to ${live.paintedVertexCount} painted, each the least of ${runs.length} runs: median ${ms(median(updates))} ms, p95 ${ms(percentile(updates, 0.95))} ms, max ${ms(Math.max(...updates))} ms ` +
      `(slowest single update of all runs ${ms(rawMax)} ms; ` +
      `the ${painting.length} that painted new vertices: median ${ms(median(paintingUpdates))} ms); ` +
      `settling solve at the end ${ms(settleMs)} ms (fit ${fitText(settled.fit, PAINTED)}); the process's first drag, compiling: median ${ms(median(firstDrag))} ms, max ${ms(Math.max(...firstDrag))} ms`);

    // Today's dense design at the counts it can reach, on the painted vertices nearest the middle.
    const middle = path[Math.floor(path.length / 2)];
    const [a, b, cc] = mesh.indices.subarray(3 * middle.face, 3 * middle.face + 3);
    const m = [0, 1, 2].map((k) => (mesh.positions[3 * a + k] + mesh.positions[3 * b + k] + mesh.positions[3 * cc + k]) / 3);
    const seen = Array.from(design.targets().vertices).filter((v) => {
      const dx = eye[0] - mesh.positions[3 * v], dy = eye[1] - mesh.positions[3 * v + 1], dz = eye[2] - mesh.positions[3 * v + 2];
      return mesh.normals[3 * v] * dx + mesh.normals[3 * v + 1] * dy + mesh.normals[3 * v + 2] * dz > 0;
    });
    const distance = (v: number) => Math.hypot(mesh.positions[3 * v] - m[0], mesh.positions[3 * v + 1] - m[1], mesh.positions[3 * v + 2] - m[2]);
    seen.sort((x, y) => distance(x) - distance(y));
    for (const count of [1000, 2000]) {
      const vertices = seen.slice(0, count).sort((x, y) => x - y);
      const strokes: Stroke[] = [{ id: 'patch', kind: 'specular', color: [PAINTED, PAINTED, PAINTED], eye, vertices }];
      const m0 = memory();
      const t2 = performance.now();
      const dense = denseSpecularSolve(mesh, strokes, material);
      const denseMs = performance.now() - t2;
      const m1 = memory();
      const t3 = performance.now();
      const cells = cli(strokes);
      const cellsMs = performance.now() - t3;
      log(`${dense.fit.constrained} painted: today's dense solve ${ms(denseMs)} ms (+${(m1.rss - m0.rss).toFixed(0)} MiB resident), fit ${fitText(dense.fit, PAINTED)}; ` +
        `cells ${ms(cellsMs)} ms (${(denseMs / cellsMs).toFixed(0)}× faster), fit ${fitText(cells.lighting.fit, PAINTED)}`);
    }

    // A live drag with a narrow brush, while the dense solve stays under a second an update (to
    // ~600 painted): the dense solve from scratch at every update (today's design warm-started its
    // NNLS, so it was somewhat quicker than this), and the new design's live update.
    const narrow = (points: number): Stroke => ({ ...stroke(points), radius: NARROW_RADIUS });
    const fresh = new SpecularDesign(mesh, material);
    const denseUpdates: number[] = [], newUpdates: number[] = [];
    let densePainted = 0;
    for (let k = 1; k <= path.length && densePainted < 600; k++) {
      let t = performance.now();
      densePainted = denseSpecularSolve(mesh, [narrow(k)], material).fit.constrained;
      denseUpdates.push(performance.now() - t);
      t = performance.now();
      fresh.updateLastStroke(narrow(k));
      fresh.solve(IDENTITY, { live: true });
      newUpdates.push(performance.now() - t);
    }
    log(`live drag, brush radius ${NARROW_RADIUS}, ${denseUpdates.length} updates up to ${densePainted} painted: dense solve per update median ${ms(median(denseUpdates))} ms, ` +
      `last ${ms(denseUpdates[denseUpdates.length - 1])} ms, max ${ms(Math.max(...denseUpdates))} ms; cells median ${ms(median(newUpdates))} ms, max ${ms(Math.max(...newUpdates))} ms`);

    const p95 = percentile(updates, 0.95);
    verdicts.push(`${lobe}: solve of ${painted} painted ${ms(solveMs)} ms (< 300: ${solveMs < 300 ? 'MET' : 'NOT MET'}), ` +
      `+${(after.rss - before.rss).toFixed(0)} MiB (< 100: ${after.rss - before.rss < 100 ? 'MET' : 'NOT MET'}), ` +
      `live update p95 ${ms(p95)} ms / max ${ms(Math.max(...updates))} ms (< 50: ${p95 < 50 ? 'MET' : 'NOT MET'} at p95, ${Math.max(...updates) < 50 ? 'MET' : 'NOT MET'} at max; ` +
      `slowest single update of ${runs.length} runs ${ms(rawMax)} ms)`);
  }
  log('');
  log('targets (8,000 painted specular vertices): solve < 0.3 s and < 100 MiB extra, each live update < 50 ms (on this machine):');
  for (const line of verdicts) log(`  ${line}`);
  log(`(specular bench took ${((performance.now() - start) / 1000).toFixed(1)} s)`);
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  await specularBench((line) => console.log(line));
}
