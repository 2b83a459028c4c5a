// Specular-brush benchmark: the time to update the specular cube map per painted stroke segment
// while a highlight is being painted — extend the stroke's path (its new segment paints about
// ten more vertices), re-solve the light intensities (warm-started NNLS) and rebuild the cube and
// its source list — on the shared Stanford bunny (35,947 vertices; Stanford Computer Graphics
// Laboratory) with 128² and 256² faces, starting from a stroke of about 200 painted vertices.
// Also: a full rebuild of the same stroke, and `shade --eye`'s per-vertex specular evaluation.
//
// Run alone: npx tsx bench/specular.ts
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import type { TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import type { Stroke, SurfacePoint, Vec3 } from '../src/core/formats/Session.ts';
import { SpecularDesign } from '../src/core/specular/SpecularDesign.ts';
import type { SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import { specularRadianceFromSources } from '../src/core/specular/specularShading.ts';
import { median } from './stats.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';

const bunnyPath = fixturePath('meshes/stanford-bunny.obj');

/**
 * A horizontal path across the front of the mesh as seen from `eye`: at each step the
 * front-most vertex (largest z) near the line, facing the eye, as a surface point of one of its faces.
 */
function frontPath(mesh: TriangleMesh, eye: Vec3, from: Vec3, to: Vec3, steps: number): SurfacePoint[] {
  const { positions: p, normals: n, indices } = mesh;
  const V = p.length / 3;
  const faceOf = new Int32Array(V).fill(-1);
  const corner = new Int8Array(V);
  for (let f = 0; f < indices.length / 3; f++) for (let k = 0; k < 3; k++) if (faceOf[indices[3 * f + k]] < 0) { faceOf[indices[3 * f + k]] = f; corner[indices[3 * f + k]] = k; }
  const path: SurfacePoint[] = [];
  for (let s = 0; s <= steps; s++) {
    const t = s / steps;
    const x = from[0] + t * (to[0] - from[0]), y = from[1] + t * (to[1] - from[1]);
    let best = -1, bestZ = -Infinity;
    for (let v = 0; v < V; v++) {
      if (faceOf[v] < 0 || Math.hypot(p[3 * v] - x, p[3 * v + 1] - y) > 0.002) continue;
      const vx = eye[0] - p[3 * v], vy = eye[1] - p[3 * v + 1], vz = eye[2] - p[3 * v + 2];
      if (n[3 * v] * vx + n[3 * v + 1] * vy + n[3 * v + 2] * vz <= 0.2 * Math.hypot(vx, vy, vz)) continue;
      if (p[3 * v + 2] > bestZ) { bestZ = p[3 * v + 2]; best = v; }
    }
    if (best < 0) continue;
    const bary: Vec3 = [0, 0, 0];
    bary[corner[best]] = 1;
    path.push({ face: faceOf[best], bary });
  }
  return path;
}

export async function specularBench(log: (line: string) => void): Promise<void> {
  const start = performance.now();
  const mesh = parseOBJ(readFileSync(bunnyPath, 'utf8'), 'stanford-bunny.obj');
  const V = mesh.positions.length / 3;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let v = 0; v < V; v++) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], mesh.positions[3 * v + k]); hi[k] = Math.max(hi[k], mesh.positions[3 * v + k]); }
  const c = [0, 1, 2].map((k) => (lo[k] + hi[k]) / 2);
  const eye: Vec3 = [c[0], c[1] + 0.05, c[2] + 0.4];
  const path = frontPath(mesh, eye, [c[0] - 0.04, c[1] + 0.01, 0], [c[0] + 0.04, c[1] + 0.01, 0], 160);
  const radius = 0.004;
  const stroke = (points: number): Stroke => ({ id: 'shine', kind: 'specular', color: [2, 2, 2], eye, path: path.slice(0, points), radius });
  const materials: SpecularMaterial[] = [
    { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] },
    { model: 'ggx', roughness: 0.45, specular: [0.5, 0.5, 0.5] },
  ];
  log(`bunny: ${V} vertices; path of ${path.length} points, brush radius ${radius}; eye [${eye.map((x) => x.toFixed(3)).join(', ')}]`);
  let target = 0;
  for (const faceSize of [128, 256]) {
    for (const material of materials) {
      const design = new SpecularDesign(mesh, material, { faceSize });
      // Grow the stroke to ~200 painted vertices.
      let points = 1;
      design.setStrokes([stroke(points)]);
      while (design.paintedVertexCount < 200 && points < path.length) design.updateLastStroke(stroke(++points));
      design.solve([0, 0, 0, 1]);
      const startCount = design.paintedVertexCount;
      const times: number[] = [], added: number[] = [];
      let fit = design.solve([0, 0, 0, 1]).fit;
      // Segments of ~10 new vertices each, 12 of them.
      for (let seg = 0; seg < 12 && points < path.length; seg++) {
        const before = design.paintedVertexCount;
        const t0 = performance.now();
        let next = points;
        do design.updateLastStroke(stroke(++next)); while (design.paintedVertexCount < before + 10 && next < path.length);
        points = next;
        const lighting = design.solve([0, 0, 0, 1]);
        times.push(performance.now() - t0);
        added.push(design.paintedVertexCount - before);
        fit = lighting.fit;
      }
      const t1 = performance.now();
      const fresh = new SpecularDesign(mesh, material, { faceSize });
      fresh.setStrokes([stroke(points)]);
      const lighting = fresh.solve([0, 0, 0, 1]);
      const rebuild = performance.now() - t1;
      const t2 = performance.now();
      specularRadianceFromSources(mesh, lighting.sources, lighting.material, eye);
      const shade = performance.now() - t2;
      const lobe = material.model === 'phong' ? `phong s=${material.shininess}` : `ggx roughness ${material.roughness}`;
      const perSegment = median(times);
      log(
        `${faceSize}² faces (source level ${design.levelSize}²), ${lobe}: ${startCount} → ${design.paintedVertexCount} painted, ` +
          `segment of ${(added.reduce((a, b) => a + b, 0) / added.length).toFixed(1)} vertices: median ${perSegment.toFixed(1)} ms ` +
          `(max ${Math.max(...times).toFixed(1)} ms) | full rebuild ${rebuild.toFixed(0)} ms | ${lighting.lightCount} lights, ` +
          `${lighting.sources.count} sources | fit rms ${(fit.rmsError / 2 * 100).toFixed(1)}% of the painted 2.0, max excess ${(fit.maxExcess / 2 * 100).toFixed(1)}% | ` +
          `specular of all ${V} vertices ${shade.toFixed(0)} ms`,
      );
      if (faceSize === 128 && material.model === 'phong') target = perSegment;
    }
  }
  log(`target: a painted segment updates the specular cube within a frame at 60 Hz (< 16.7 ms) at 128²: ${target.toFixed(1)} ms → ${target < 16.7 ? 'MET' : 'NOT MET'}`);
  log(`(specular bench took ${((performance.now() - start) / 1000).toFixed(1)} s)`);
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  await specularBench((line) => console.log(line));
}
