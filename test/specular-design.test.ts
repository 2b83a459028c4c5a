// The specular design: from the painting eye the shaded highlight equals the painted colour
// (Phong and GGX, several widths, strokes whose lights overlap), overlapping lights do not add
// up past what was painted, the light sits in the mirror direction, the highlight moves when
// the eye moves, rotations (session and per stroke), incremental painting, materials.

import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import type { TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import type { Session, Stroke } from '../src/core/formats/Session.ts';
import type { Quaternion, SurfacePoint, Vec3 } from '../src/core/math/geometry.ts';
import { defaultSession } from '../src/core/formats/Session.ts';
import { parseSession, serializeSession } from '../src/core/formats/sessionFile.ts';
import { SpecularDesign } from '../src/core/specular/SpecularDesign.ts';
import { materialOf, specularFaceSizeOf, withSpecularMaterial, ggxRoughnessMatchingShininess, type SpecularLobe, type SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import { specularRadianceFromSources, specularRadianceTowardEye, vertexMirror } from '../src/core/specular/specularShading.ts';
import type { SpecularLighting } from '../src/core/specular/SpecularLighting.ts';
import { footprintRadius, lightFootprint } from '../src/core/specular/lightFootprint.ts';
import { lobeHalfMaxAngle } from '../src/core/specular/specularLobe.ts';
import { createCubeMap, cubeTexelDirections, texelAngle, type CubeMap } from '../src/core/specular/CubeMap.ts';
import { cubeToLatLong } from '../src/core/specular/cubeLatLong.ts';
import { rotateVector } from '../src/core/rotation/quaternion.ts';
import { latLongDirection } from '../src/core/sh/latlong.ts';
import { fixturePath } from './fixtures/fixturePath.ts';
import type { SolverSettings } from '../src/core/formats/Session.ts';
import { DiffuseDesign } from '../src/core/design/DiffuseDesign.ts';
import { CoupledSolver } from '../src/core/design/coupledSolve.ts';
import { unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';

const torusPath = fixturePath('meshes/torus.obj');
const IDENTITY: Quaternion = [0, 0, 0, 1];
const angle = (a: ArrayLike<number>, b: ArrayLike<number>) => Math.acos(Math.max(-1, Math.min(1, a[0] * b[0] + a[1] * b[1] + a[2] * b[2])));
const unit = (v: number[]): Vec3 => { const l = Math.hypot(v[0], v[1], v[2]); return [v[0] / l, v[1] / l, v[2] / l]; };
const quaternion = (axis: number[], radians: number): Quaternion => {
  const a = unit(axis), s = Math.sin(radians / 2);
  return [a[0] * s, a[1] * s, a[2] * s, Math.cos(radians / 2)];
};

const sphere = icosphere(4); // 2562 vertices, ~2.3° apart
const E1: Vec3 = [0.3, 0.6, 5];
const E2: Vec3 = [-1.2, 0.2, 4.5];

interface Pick { v: number; eye: Vec3; r: Float64Array }

/**
 * Painted points from two eyes whose design-frame mirror directions lie near r0, greedily at
 * least `separation` apart (radians), each vertex once.
 */
function pickPoints(mesh: TriangleMesh, eyes: Vec3[], r0: Vec3, separation: number, count: number, rotation: Quaternion | null = null): Pick[] {
  const pool: Pick[] = [];
  const V = mesh.positions.length / 3;
  for (const eye of eyes) {
    for (let v = 0; v < V; v++) {
      const r = new Float64Array(3);
      if (vertexMirror(mesh, v, eye, rotation, r) > 0.4) pool.push({ v, eye, r });
    }
  }
  pool.sort((a, b) => angle(a.r, r0) - angle(b.r, r0));
  const chosen: Pick[] = [];
  for (const p of pool) {
    if (chosen.length >= count) break;
    if (chosen.some((c) => c.v === p.v || angle(c.r, p.r) < separation)) continue;
    chosen.push(p);
  }
  return chosen;
}

/** The specular radiance at each painted vertex, seen from its own eye, via the public shading. */
function shadedAtPaint(mesh: TriangleMesh, cube: CubeMap, material: SpecularMaterial, strokes: Stroke[], rotation: Quaternion = IDENTITY): number[][] {
  const out: number[][] = [];
  for (const s of strokes) {
    const S = specularRadianceTowardEye(mesh, cube, material, s.eye!, rotation);
    for (const v of s.vertices!) out.push([S[3 * v], S[3 * v + 1], S[3 * v + 2]]);
  }
  return out;
}

/** The paper's rule: each painted point's light on its own, intensity = colour / BRDF; summed. */
function naiveCube(mesh: TriangleMesh, material: SpecularMaterial, strokes: Stroke[]): CubeMap {
  let sum: CubeMap | null = null;
  for (const s of strokes) {
    for (const v of s.vertices!) {
      const d = new SpecularDesign(mesh, material);
      d.setStrokes([{ ...s, vertices: [v] }]);
      const { cube } = d.solve(IDENTITY);
      if (!sum) sum = cube;
      else for (let k = 0; k < cube.data.length; k++) sum.data[k] += cube.data[k];
    }
  }
  return sum!;
}

const materials: SpecularMaterial[] = [
  { model: 'phong', shininess: 10, specular: [0.5, 0.4, 0.6] },
  { model: 'phong', shininess: 20, specular: [0.5, 0.4, 0.6] },
  { model: 'phong', shininess: 50, specular: [0.5, 0.4, 0.6] },
  { model: 'ggx', roughness: 0.3, specular: [0.5, 0.4, 0.6] },
  { model: 'ggx', roughness: 0.5, specular: [0.5, 0.4, 0.6] },
  { model: 'ggx', roughness: 0.8, specular: [0.5, 0.4, 0.6] },
];
const label = (m: SpecularMaterial) => (m.model === 'phong' ? `phong s=${m.shininess}` : `ggx roughness ${m.roughness}`);

describe('exact from the painting eye', () => {
  it.each(materials.map((m) => [label(m), m] as const))('%s: two strokes from two eyes, lights overlapping (1.5 half-max apart)', (_name, material) => {
    const half = lobeHalfMaxAngle(material);
    const picks = pickPoints(sphere, [E1, E2], unit([0.1, 0.3, 1]), 1.5 * half, 8);
    const strokes: Stroke[] = [
      { id: 'white', kind: 'specular', color: [2, 2, 2], eye: E1, vertices: picks.filter((p) => p.eye === E1).map((p) => p.v) },
      { id: 'warm', kind: 'specular', color: [1.6, 1.3, 1.1], eye: E2, vertices: picks.filter((p) => p.eye === E2).map((p) => p.v) },
    ];
    expect(strokes[0].vertices!.length).toBeGreaterThanOrEqual(2);
    expect(strokes[1].vertices!.length).toBeGreaterThanOrEqual(2);
    const design = new SpecularDesign(sphere, material);
    design.setStrokes(strokes);
    const lighting = design.solve(IDENTITY);
    expect(picks.length).toBeGreaterThanOrEqual(6);
    expect(lighting.lightCount).toBe(picks.length);
    const shaded = shadedAtPaint(sphere, lighting.cube, material, strokes);
    const painted = strokes.flatMap((s) => s.vertices!.map(() => s.color));
    shaded.forEach((rgb, k) => rgb.forEach((x, c) => expect(Math.abs(x - painted[k][c])).toBeLessThan(1e-5 * painted[k][c])));
    expect(lighting.fit.maxError).toBeLessThan(1e-9);
    // The lights overlap: dividing each colour by its own BRDF would overshoot.
    const naive = shadedAtPaint(sphere, naiveCube(sphere, material, strokes), material, strokes);
    const excess = Math.max(...naive.map((rgb, k) => Math.max(...rgb.map((x, c) => x / painted[k][c] - 1))));
    expect(excess).toBeGreaterThan(0.02);
  });

  it.each(materials.map((m) => [label(m), m] as const))('%s: ten one-vertex strokes 0.7 half-max apart, colours made by known lights, are reproduced exactly', (_name, material) => {
    const half = lobeHalfMaxAngle(material);
    const picks = pickPoints(sphere, [E1, E2], unit([-0.1, 0.2, 1]), 0.7 * half, 10);
    // Known non-negative lights at exactly the design's light positions and sizes.
    const design = new SpecularDesign(sphere, material);
    const truth = createCubeMap(design.faceSize);
    const radius = footprintRadius(design.faceSize, material);
    picks.forEach((p, k) => {
      const fp = lightFootprint(design.faceSize, p.r[0], p.r[1], p.r[2], radius);
      const w = [0.6 + 0.1 * k, 1.4 - 0.08 * k, 0.9 + 0.05 * ((k * 7) % 5)];
      for (let q = 0; q < fp.texels.length; q++) for (let c = 0; c < 3; c++) truth.data[3 * fp.texels[q] + c] += w[c] * fp.radiance[q];
    });
    const strokes: Stroke[] = picks.map((p, k) => {
      const S = specularRadianceTowardEye(sphere, truth, material, p.eye);
      return { id: `s${k}`, kind: 'specular', color: [S[3 * p.v], S[3 * p.v + 1], S[3 * p.v + 2]], eye: p.eye, vertices: [p.v] };
    });
    design.setStrokes(strokes);
    const lighting = design.solve(IDENTITY);
    const shaded = shadedAtPaint(sphere, lighting.cube, material, strokes);
    shaded.forEach((rgb, k) => rgb.forEach((x, c) => expect(Math.abs(x / strokes[k].color[c] - 1)).toBeLessThan(1e-5)));
    // Overlap is strong here: the naive rule overshoots by far.
    const naive = shadedAtPaint(sphere, naiveCube(sphere, material, strokes), material, strokes);
    const excess = Math.max(...naive.map((rgb, k) => Math.max(...rgb.map((x, c) => x / strokes[k].color[c] - 1))));
    expect(excess).toBeGreaterThan(0.3);
  });
});

/**
 * Points over every face whose three corners are in `vertices`, at the lattice of `steps` steps
 * an edge, with interpolated positions and unit normals (as the viewport shades between vertices).
 */
function paintedFacePoints(mesh: TriangleMesh, vertices: ArrayLike<number>, steps: number): TriangleMesh {
  const painted = new Set(Array.from(vertices));
  const { positions: p, normals: n, indices } = mesh;
  const positions: number[] = [], normals: number[] = [];
  for (let f = 0; f < indices.length / 3; f++) {
    const a = indices[3 * f], b = indices[3 * f + 1], c = indices[3 * f + 2];
    if (!painted.has(a) || !painted.has(b) || !painted.has(c)) continue;
    for (let j = 0; j <= steps; j++) {
      for (let i = 0; i <= steps - j; i++) {
        const wb = i / steps, wc = j / steps, wa = 1 - wb - wc;
        const at = (q: Float32Array, k: number) => wa * q[3 * a + k] + wb * q[3 * b + k] + wc * q[3 * c + k];
        const normal = [at(n, 0), at(n, 1), at(n, 2)], length = Math.hypot(normal[0], normal[1], normal[2]);
        positions.push(at(p, 0), at(p, 1), at(p, 2));
        normals.push(normal[0] / length, normal[1] / length, normal[2] / length);
      }
    }
  }
  return { positions: Float32Array.from(positions), normals: Float32Array.from(normals), indices: new Uint32Array(0) };
}

describe('one dab, one highlight (a 3 % dab on the torus, Phong 50)', () => {
  // Where the tube faces the eye, below its middle, as a person dabs it (brush radius 3 % of the
  // model's size): its few vertices reflect directions over 60° of elevation, far more than the
  // lobe's half-maximum angle h (9.5°) apart.
  const torus = parseOBJ(readFileSync(torusPath, 'utf8'), 'torus.obj');
  const { positions: p, indices } = torus;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let v = 0; v < p.length / 3; v++) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[3 * v + k]); hi[k] = Math.max(hi[k], p[3 * v + k]); }
  const size = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2;
  const eye: Vec3 = [0, 0.8 * size, 3.2 * size];
  const target = [0, lo[1] + 0.35 * (hi[1] - lo[1]), hi[2]];
  let face = -1, nearest = Infinity;
  for (let f = 0; f < indices.length / 3; f++) {
    const d = Math.hypot(...[0, 1, 2].map((k) => (p[3 * indices[3 * f] + k] + p[3 * indices[3 * f + 1] + k] + p[3 * indices[3 * f + 2] + k]) / 3 - target[k]));
    if (d < nearest) { nearest = d; face = f; }
  }
  const material: SpecularMaterial = { model: 'phong', shininess: 50, specular: [0.5, 0.5, 0.5] };
  const h = lobeHalfMaxAngle(material);
  const dab: Stroke = { id: 'dab', kind: 'specular', color: [1, 1, 1], eye, path: [{ face, bary: [1 / 3, 1 / 3, 1 / 3] }], radius: 0.03 * 2 * size };

  /** The lit lights' directions (over 1 % of the brightest), linked when closer than `link`: the number of linked groups. */
  function lightGroups(design: SpecularDesign, link: number): { lights: number; groups: number } {
    const w = design.intensities(), directions = design.units().directions;
    const lit: number[] = [];
    let brightest = 0;
    for (let q = 0; q < w.length / 3; q++) brightest = Math.max(brightest, w[3 * q]);
    for (let q = 0; q < w.length / 3; q++) if (w[3 * q] > 0.01 * brightest) lit.push(q);
    // (a light sits at its unit's row direction or at a member of it, within a cell: the rows show where the lights are)
    const group = new Int32Array(lit.length).fill(-1);
    let groups = 0;
    for (let i = 0; i < lit.length; i++) {
      if (group[i] >= 0) continue;
      group[i] = groups;
      const stack = [i];
      while (stack.length) {
        const a = lit[stack.pop()!];
        for (let j = 0; j < lit.length; j++) {
          const b = lit[j];
          const cos = directions[3 * a] * directions[3 * b] + directions[3 * a + 1] * directions[3 * b + 1] + directions[3 * a + 2] * directions[3 * b + 2];
          if (group[j] < 0 && Math.acos(Math.min(1, cos)) < link) { group[j] = groups; stack.push(j); }
        }
      }
      groups++;
    }
    return { lights: lit.length, groups };
  }

  // The surface near the dab (faces within half the model's size of it) as a welded lattice of
  // 8 steps a face edge, positions and normals interpolated as the viewport shades.
  const centre = [0, 1, 2].map((k) => (p[3 * indices[3 * face] + k] + p[3 * indices[3 * face + 1] + k] + p[3 * indices[3 * face + 2] + k]) / 3);
  const near = (() => {
    const STEPS = 8;
    const positions: number[] = [], normals: number[] = [], edges: [number, number][] = [];
    const ids = new Map<string, number>();
    const n = torus.normals;
    for (let f = 0; f < indices.length / 3; f++) {
      const [a, b, c] = [indices[3 * f], indices[3 * f + 1], indices[3 * f + 2]];
      if (Math.hypot(...[0, 1, 2].map((k) => (p[3 * a + k] + p[3 * b + k] + p[3 * c + k]) / 3 - centre[k])) > 0.5 * size) continue;
      const id = (i: number, j: number): number => {
        const wb = i / STEPS, wc = j / STEPS, wa = 1 - wb - wc;
        const at = (q: Float32Array, k: number) => wa * q[3 * a + k] + wb * q[3 * b + k] + wc * q[3 * c + k];
        const key = [0, 1, 2].map((k) => at(p, k).toFixed(5)).join();
        let known = ids.get(key);
        if (known === undefined) {
          ids.set(key, (known = positions.length / 3));
          const normal = [at(n, 0), at(n, 1), at(n, 2)], length = Math.hypot(normal[0], normal[1], normal[2]);
          positions.push(at(p, 0), at(p, 1), at(p, 2));
          normals.push(normal[0] / length, normal[1] / length, normal[2] / length);
        }
        return known;
      };
      for (let j = 0; j < STEPS; j++) {
        for (let i = 0; i < STEPS - j; i++) {
          const x = id(i, j), y = id(i + 1, j), z = id(i, j + 1);
          edges.push([x, y], [x, z], [y, z]);
        }
      }
    }
    const mesh: TriangleMesh = { positions: Float32Array.from(positions), normals: Float32Array.from(normals), indices: new Uint32Array(0) };
    return { mesh, edges };
  })();

  /**
   * The lights' highlight seen from `at` on the surface near the dab (without a coupled design's
   * broad SH part): its points over a third of its peak, as connected pieces (sizes, largest first).
   */
  function highlightPieces(lighting: SpecularLighting, at: Vec3): number[] {
    const shown = specularRadianceFromSources(near.mesh, lighting.sources, material, at);
    const count = shown.length / 3;
    let peak = 0;
    for (let q = 0; q < count; q++) peak = Math.max(peak, shown[3 * q]);
    const lit = Array.from({ length: count }, (_, q) => shown[3 * q] > peak / 3);
    const links: number[][] = Array.from({ length: count }, () => []);
    for (const [x, y] of near.edges) if (lit[x] && lit[y]) { links[x].push(y); links[y].push(x); }
    const seen = new Uint8Array(count), pieces: number[] = [];
    for (let q = 0; q < count; q++) {
      if (!lit[q] || seen[q]) continue;
      seen[q] = 1;
      const stack = [q];
      let piece = 0;
      while (stack.length) {
        piece++;
        for (const r of links[stack.pop()!]) if (!seen[r]) { seen[r] = 1; stack.push(r); }
      }
      pieces.push(piece);
    }
    return pieces.sort((x, y) => y - x);
  }
  /** The eye turned 30° about the vertical through the torus's centre. */
  const orbited: Vec3 = [Math.sin(Math.PI / 6) * eye[2], eye[1], Math.cos(Math.PI / 6) * eye[2]];

  it('lights the dab\'s whole mirror image as one light, not one bead per vertex, and shows the paint between its vertices', () => {
    const design = new SpecularDesign(torus, material);
    design.setStrokes([dab]);
    const lighting = design.solve(IDENTITY);
    const painted = design.targets().vertices;
    expect(painted.length).toBeGreaterThanOrEqual(4);
    // Lights closer than 0.7 h blur into one highlight; one light per vertex left them 0.85 h apart (5 groups of 6).
    // One highlight from the painting eye and from an eye 30° round (lights at the vertices: 3 and 2 pieces, below).
    expect(highlightPieces(lighting, eye)).toHaveLength(1);
    expect(highlightPieces(lighting, orbited)).toHaveLength(1);
    const { lights, groups } = lightGroups(design, 0.7 * h);
    expect(lights).toBeGreaterThan(6 * painted.length);
    expect(groups).toBe(1);
    // Seen from the painting eye, the painted faces show the paint, between the vertices too.
    expect(lighting.fit.maxError).toBeLessThan(0.05);
    const inside = paintedFacePoints(torus, painted, 6);
    const shown = specularRadianceTowardEye(inside, lighting.cube, material, eye);
    expect(shown.length / 3).toBeGreaterThan(50);
    let sq = 0, worst = 0;
    for (let k = 0; k < shown.length; k++) { sq += (shown[k] - 1) ** 2; worst = Math.max(worst, Math.abs(shown[k] - 1)); }
    // (lights at the vertices alone: rms 36 %, down to a third of the paint between them)
    expect(Math.sqrt(sq / shown.length)).toBeLessThan(0.07);
    expect(worst).toBeLessThan(0.2);
    // A vertex list of the same vertices paints those points only: one light each, exactly.
    const points = new SpecularDesign(torus, material);
    points.setStrokes([{ ...dab, path: undefined, radius: undefined, vertices: Array.from(painted) }]);
    const exact = points.solve(IDENTITY);
    expect(exact.lightCount).toBe(painted.length);
    expect(exact.fit.maxError).toBeLessThan(1e-9);
    expect(lightGroups(points, 0.7 * h).groups).toBeGreaterThan(1);
    expect(highlightPieces(exact, eye).length).toBeGreaterThan(1);
    expect(highlightPieces(exact, orbited).length).toBeGreaterThan(1);
  });

  it('stays one highlight in one environment, with diffuse paint beside it: the coupled rounds settle with the prior in both steps', () => {
    const bands = 3, n = bands * bands, V = p.length / 3;
    const transfer = new Float32Array(V * n);
    for (let v = 0; v < V; v++) unshadowedTransfer(bands, torus.normals[3 * v], torus.normals[3 * v + 1], torus.normals[3 * v + 2], transfer, v * n);
    const warm: Stroke = { id: 'warm', kind: 'diffuse', color: [0.6, 0.4, 0.2], vertices: Array.from({ length: V }, (_, v) => v).filter((v) => torus.normals[3 * v] > 0.9) };
    const diffuse = new DiffuseDesign(torus, transfer, bands, [0.8, 0.8, 0.8]);
    diffuse.setStrokes([warm, dab]);
    const specular = new SpecularDesign(torus, material);
    specular.setStrokes([warm, dab]);
    const settings: SolverSettings = { bands, nonNegative: true, adaptive: false };
    const cold = new CoupledSolver().solve(diffuse, specular, material, settings, IDENTITY, { warmStart: false });
    expect(cold.converged).toBe(true);
    expect(cold.rounds).toBeLessThan(20);
    expect(highlightPieces(cold.specular, eye)).toHaveLength(1);
    expect(highlightPieces(cold.specular, orbited)).toHaveLength(1);
    // A minimum: two more rounds of SH step then light step, each exact for its block, find nothing lower
    // (they would if the joint step and the light step posed different problems).
    const again = new CoupledSolver().solve(diffuse, specular, material, settings, IDENTITY, { maxRounds: 2 });
    expect(again.objective).toBeGreaterThan(cold.objective * (1 - 1e-4));
  });
});

describe('a dense stroke (a brushed path on the torus)', () => {
  const torus = parseOBJ(readFileSync(torusPath, 'utf8'), 'torus.obj');
  const eye: Vec3 = [0, 1.5, 4];
  // A short path over the top front of the ring, on faces near the highlight.
  const path: SurfacePoint[] = [];
  const V = torus.positions.length / 3;
  const r = new Float64Array(3);
  for (let f = 0; f < torus.indices.length / 3 && path.length < 6; f++) {
    const v = torus.indices[3 * f];
    const x = torus.positions[3 * v], z = torus.positions[3 * v + 2];
    if (vertexMirror(torus, v, eye, null, r) > 0.6 && Math.abs(x) < 0.3 && z > 0) path.push({ face: f, bary: [1, 0, 0] });
  }
  const material: SpecularMaterial = { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] };

  it('keeps the painted region near the painted colour, between its vertices too, and never far above it, unlike dividing by the BRDF', () => {
    expect(V).toBe(2304);
    const stroke: Stroke = { id: 'dab', kind: 'specular', color: [2, 2, 2], eye, path, radius: 0.15 };
    const design = new SpecularDesign(torus, material);
    design.setStrokes([stroke]);
    const lighting = design.solve(IDENTITY);
    const painted = design.targets().vertices;
    expect(painted.length).toBeGreaterThan(15);
    const S = specularRadianceTowardEye(torus, lighting.cube, material, eye);
    let sq = 0, excess = 0;
    for (const v of painted) for (let c = 0; c < 3; c++) { sq += (S[3 * v + c] - 2) ** 2; excess = Math.max(excess, S[3 * v + c] - 2); }
    const rms = Math.sqrt(sq / (3 * painted.length));
    // The solve answers to the painted faces, not only their corners (SpecularDesign.placeFace):
    // at the vertices alone a sparse set of lights did better (4.0 %), between them worse.
    expect(rms / 2).toBeLessThan(0.06);
    expect(excess / 2).toBeLessThan(0.15);
    expect(lighting.fit.rmsError).toBeCloseTo(rms, 5);
    // As the viewport shades it, at 28 points a painted face (interpolated position and normal):
    // lights at the vertices only gave rms 4.7 %, down to 0.83 of the paint between them.
    const inside = paintedFacePoints(torus, painted, 6);
    const shown = specularRadianceTowardEye(inside, lighting.cube, material, eye);
    let insideSq = 0, darkest = Infinity, brightest = 0;
    for (let k = 0; k < shown.length; k++) { insideSq += (shown[k] - 2) ** 2; darkest = Math.min(darkest, shown[k]); brightest = Math.max(brightest, shown[k]); }
    expect(shown.length / 3).toBeGreaterThan(1000);
    expect(Math.sqrt(insideSq / shown.length) / 2).toBeLessThan(0.045);
    expect(darkest / 2).toBeGreaterThan(0.87);
    expect(brightest / 2).toBeLessThan(1.15);
    const naive = specularRadianceTowardEye(torus, naiveCube(torus, material, [{ ...stroke, path: undefined, radius: undefined, vertices: Array.from(painted) }]), material, eye);
    let naiveMax = 0;
    for (const v of painted) naiveMax = Math.max(naiveMax, naive[3 * v]);
    expect(naiveMax / 2).toBeGreaterThan(2);
  });

  it('painting the path point by point (updateLastStroke) shades the same as solving it at once', () => {
    const design = new SpecularDesign(torus, material);
    let lighting = design.solve(IDENTITY);
    for (let k = 1; k <= path.length; k++) {
      design.updateLastStroke({ id: 'dab', kind: 'specular', color: [2, 2, 2], eye, path: path.slice(0, k), radius: 0.15 });
      lighting = design.solve(IDENTITY);
    }
    const once = new SpecularDesign(torus, material);
    once.setStrokes([{ id: 'dab', kind: 'specular', color: [2, 2, 2], eye, path, radius: 0.15 }]);
    const reference = once.solve(IDENTITY);
    expect(design.paintedVertexCount).toBe(once.paintedVertexCount);
    const a = specularRadianceTowardEye(torus, lighting.cube, material, eye);
    const b = specularRadianceTowardEye(torus, reference.cube, material, eye);
    for (let k = 0; k < a.length; k++) expect(Math.abs(a[k] - b[k])).toBeLessThan(1e-6 * 2);
    // A vertex list that grows takes the incremental path too (a list paints its vertices, not the faces between).
    const listed = new SpecularDesign(torus, material);
    const vertices = Array.from(once.targets().vertices);
    listed.updateLastStroke({ id: 'v', kind: 'specular', color: [2, 2, 2], eye, vertices: vertices.slice(0, 5) });
    listed.updateLastStroke({ id: 'v', kind: 'specular', color: [2, 2, 2], eye, vertices });
    const listedOnce = new SpecularDesign(torus, material);
    listedOnce.setStrokes([{ id: 'v', kind: 'specular', color: [2, 2, 2], eye, vertices }]);
    const c = specularRadianceTowardEye(torus, listed.solve(IDENTITY).cube, material, eye);
    const d = specularRadianceTowardEye(torus, listedOnce.solve(IDENTITY).cube, material, eye);
    for (let k = 0; k < c.length; k++) expect(Math.abs(c[k] - d[k])).toBeLessThan(1e-6 * 2);
    // Solved cold, the incrementally built design gives the fresh design's cube, light for light.
    const cold = design.solve(IDENTITY, { warmStart: false });
    for (let k = 0; k < cold.cube.data.length; k++) expect(Math.abs(cold.cube.data[k] - reference.cube.data[k])).toBeLessThanOrEqual(1e-9 * Math.abs(reference.cube.data[k]) + 1e-12);
  });
});

describe('where the light goes', () => {
  const material: SpecularMaterial = { model: 'phong', shininess: 50, specular: [0.5, 0.5, 0.5] };
  const v0 = pickPoints(sphere, [E1], unit([0.1, 0.3, 1]), 1, 1)[0];

  it('the brightest light is in the mirror direction (the cube, and the exported lat-long with the rotation)', () => {
    const design = new SpecularDesign(sphere, material);
    design.setStrokes([{ id: 'a', kind: 'specular', color: [3, 3, 3], eye: E1, vertices: [v0.v] }]);
    const { cube } = design.solve(IDENTITY);
    const dirs = cubeTexelDirections(cube.size);
    let best = 0;
    for (let t = 1; t < cube.data.length / 3; t++) if (cube.data[3 * t] > cube.data[3 * best]) best = t;
    expect(angle(dirs.subarray(3 * best, 3 * best + 3), v0.r)).toBeLessThan(texelAngle(cube.size));
    // Shown rotated by q, the bright spot is at R r.
    const q = quaternion([0.3, 1, -0.2], 1.1);
    const W = 256, H = 128;
    const image = cubeToLatLong(cube, W, q);
    let bp = 0;
    for (let p = 1; p < W * H; p++) if (image[3 * p] > image[3 * bp]) bp = p;
    const d = new Float64Array(3), expected = new Float64Array(3);
    latLongDirection(bp % W, Math.floor(bp / W), W, H, d);
    rotateVector(q, v0.r[0], v0.r[1], v0.r[2], expected);
    expect(angle(d, expected)).toBeLessThan(2 * Math.PI / W * 1.5);
  });

  it('seen from elsewhere the highlight moves to where that eye sees the light mirrored', () => {
    const design = new SpecularDesign(sphere, material);
    design.setStrokes([{ id: 'a', kind: 'specular', color: [3, 3, 3], eye: E1, vertices: [v0.v] }]);
    const { cube } = design.solve(IDENTITY);
    const brightest = (S: Float32Array) => { let b = 0; for (let v = 1; v < S.length / 3; v++) if (S[3 * v] > S[3 * b]) b = v; return b; };
    const fromE1 = specularRadianceTowardEye(sphere, cube, material, E1);
    expect(brightest(fromE1)).toBe(v0.v);
    expect(fromE1[3 * v0.v]).toBeCloseTo(3, 5);
    const fromE2 = specularRadianceTowardEye(sphere, cube, material, E2);
    const b = brightest(fromE2);
    expect(b).not.toBe(v0.v);
    // It is the vertex whose mirror direction from E2 is nearest the light (up to neighbours).
    let nearest = -1, nearestAngle = Infinity;
    const r = new Float64Array(3);
    for (let v = 0; v < sphere.positions.length / 3; v++) {
      if (vertexMirror(sphere, v, E2, null, r) === 0) continue;
      const a = angle(r, v0.r);
      if (a < nearestAngle) { nearestAngle = a; nearest = v; }
    }
    const p = (v: number) => [sphere.positions[3 * v], sphere.positions[3 * v + 1], sphere.positions[3 * v + 2]];
    expect(angle(unit(p(b)), unit(p(nearest)))).toBeLessThan(0.05);
    expect(angle(unit(p(b)), unit(p(v0.v)))).toBeGreaterThan(0.1);
    // And the painted point, seen from E2, is no longer at its painted colour.
    expect(fromE2[3 * v0.v]).toBeLessThan(0.5 * 3);
  });

  it('painted vertices whose eye sees their back are left out and counted', () => {
    const design = new SpecularDesign(sphere, material);
    const back = pickPoints(sphere, [[0, 0, -5]], unit([0, 0, -1]), 0.5, 3).map((p) => p.v);
    design.setStrokes([{ id: 'a', kind: 'specular', color: [3, 3, 3], eye: E1, vertices: [v0.v, ...back] }]);
    const { fit } = design.solve(IDENTITY);
    expect(fit.constrained).toBe(1);
    expect(fit.unseen).toBe(3);
  });
});

describe('rotations (docs/contract.md: strokes count in the frame they were painted in)', () => {
  const material: SpecularMaterial = { model: 'ggx', roughness: 0.4, specular: [0.6, 0.6, 0.6] };
  const qs = quaternion([0, 1, 0], 0.7);
  const half = lobeHalfMaxAngle(material);

  it('a stroke painted under rotation q is exact when shown with q, and turns rigidly with the session rotation', () => {
    const picks = pickPoints(sphere, [E1], unit([0.1, 0.3, 1]), 1.5 * half, 3);
    const stroke: Stroke = { id: 'a', kind: 'specular', color: [2, 1.8, 1.5], eye: E1, vertices: picks.map((p) => p.v), rotation: qs };
    const design = new SpecularDesign(sphere, material);
    design.setStrokes([stroke]);
    const lighting = design.solve(qs);
    expect(lighting.rotation).toEqual(qs);
    const S = specularRadianceTowardEye(sphere, lighting.cube, material, E1, qs);
    for (const p of picks) for (let c = 0; c < 3; c++) expect(S[3 * p.v + c]).toBeCloseTo(stroke.color[c], 5);
    // The cube holds the light in the design frame: along R_s⁻¹ r.
    const dirs = cubeTexelDirections(lighting.cube.size);
    let best = 0;
    for (let t = 1; t < lighting.cube.data.length / 3; t++) if (lighting.cube.data[3 * t] > lighting.cube.data[3 * best]) best = t;
    const nearestLight = Math.min(...picks.map((p) => { const d = new Float64Array(3); rotateVector(qs, p.r[0], p.r[1], p.r[2], d, true); return angle(dirs.subarray(3 * best, 3 * best + 3), d); }));
    expect(nearestLight).toBeLessThan(2 * texelAngle(lighting.cube.size));
    // The same strokes painted without rotation give the same picture under the identity.
    const plain = new SpecularDesign(sphere, material);
    plain.setStrokes([{ ...stroke, rotation: undefined }]);
    const P = specularRadianceTowardEye(sphere, plain.solve(IDENTITY).cube, material, E1);
    for (let k = 0; k < S.length; k++) expect(Math.abs(P[k] - S[k])).toBeLessThan(2e-3 * 2);
    // Turning the session rotation further moves the highlight off the painted points.
    const moved = specularRadianceTowardEye(sphere, lighting.cube, material, E1, quaternion([0, 1, 0], 1.7));
    for (const p of picks) expect(moved[3 * p.v]).toBeLessThan(0.5 * stroke.color[0]);
  });
});

describe('materials', () => {
  it('materialOf reads model and roughness from material.extra, with defaults for old sessions', () => {
    const old = parseSession(serializeSession(defaultSession()), 'old.ibsession.json');
    expect(materialOf(old).specular).toEqual({ model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] });
    const text = JSON.stringify({ format: 'illumination-brush-session', version: 1, mesh: 'builtin:bunny', material: { albedo: [0.7, 0.7, 0.7], specular: [0.3, 0.4, 0.5], shininess: 50, model: 'ggx', roughness: 0.35 } });
    const s = parseSession(text, 'ggx.ibsession.json');
    expect(materialOf(s).specular).toEqual({ model: 'ggx', roughness: 0.35, specular: [0.3, 0.4, 0.5] });
    expect(materialOf(s).albedo).toEqual([0.7, 0.7, 0.7]);
    // Saved and loaded again, nothing is lost.
    const again = parseSession(serializeSession(s), 'again.ibsession.json');
    expect(materialOf(again).specular).toEqual(materialOf(s).specular);
    // GGX without a roughness takes the one matching the shininess.
    const noRoughness = parseSession(JSON.stringify({ format: 'illumination-brush-session', version: 1, mesh: 'builtin:bunny', material: { shininess: 20, model: 'ggx' } }), 'x.ibsession.json');
    expect(materialOf(noRoughness).specular).toMatchObject({ model: 'ggx', roughness: ggxRoughnessMatchingShininess(20) });
    // withSpecularMaterial writes the fields back where the reader finds them.
    const session: Session = defaultSession();
    session.material = withSpecularMaterial(session.material, { model: 'ggx', roughness: 0.6, specular: [0.2, 0.2, 0.2] });
    const written = JSON.parse(serializeSession(session));
    expect(written.material).toMatchObject({ model: 'ggx', roughness: 0.6, specular: [0.2, 0.2, 0.2], shininess: 20 });
  });

  it('rejects a bad model or roughness naming the field', () => {
    const bad = (material: Record<string, unknown>) => () => materialOf(parseSession(JSON.stringify({ format: 'illumination-brush-session', version: 1, mesh: 'builtin:bunny', material }), 'bad.ibsession.json'), 'bad.ibsession.json');
    expect(bad({ model: 'blinn' })).toThrow(/bad\.ibsession\.json: material\.model: expected "phong" or "ggx", got "blinn"/);
    expect(bad({ model: 'ggx', roughness: 0 })).toThrow(/material\.roughness: expected a number from 0\.01 to 1, got 0/);
    expect(bad({ model: 'ggx', roughness: 'rough' })).toThrow(/material\.roughness/);
  });

  it('a new specular colour or lobe re-solves to the painted colour', () => {
    const material: SpecularMaterial = { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] };
    const picks = pickPoints(sphere, [E1], unit([0.1, 0.3, 1]), 1.5 * lobeHalfMaxAngle({ model: 'phong', shininess: 10 }), 3);
    const stroke: Stroke = { id: 'a', kind: 'specular', color: [2, 1, 0.5], eye: E1, vertices: picks.map((p) => p.v) };
    const design = new SpecularDesign(sphere, material);
    design.setStrokes([stroke]);
    for (const next of [{ ...material, specular: [0.2, 0.9, 0.4] }, { model: 'phong', shininess: 10, specular: [0.2, 0.9, 0.4] }, { model: 'ggx', roughness: 0.45, specular: [0.3, 0.3, 0.3] }] as SpecularMaterial[]) {
      design.setMaterial(next);
      const { cube } = design.solve(IDENTITY);
      const S = specularRadianceTowardEye(sphere, cube, next, E1);
      for (const p of picks) for (let c = 0; c < 3; c++) expect(S[3 * p.v + c]).toBeCloseTo(stroke.color[c], 5);
    }
    // A black specular channel cannot be painted: it stays dark.
    design.setMaterial({ ...material, specular: [0.5, 0, 0.5] });
    const S = specularRadianceTowardEye(sphere, design.solve(IDENTITY).cube, { ...material, specular: [0.5, 0, 0.5] }, E1);
    expect(S[3 * picks[0].v + 1]).toBe(0);
  });

  it('recolouring a stroke (setStrokes or updateLastStroke) re-solves to the new colour', () => {
    const material: SpecularMaterial = { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] };
    const picks = pickPoints(sphere, [E1], unit([0.1, 0.3, 1]), 1.5 * lobeHalfMaxAngle(material), 3);
    const stroke: Stroke = { id: 'a', kind: 'specular', color: [2, 1, 0.5], eye: E1, vertices: picks.map((p) => p.v) };
    const design = new SpecularDesign(sphere, material);
    design.setStrokes([stroke]);
    design.solve(IDENTITY);
    for (const [how, color] of [['set', [0.4, 0.9, 3]], ['update', [1, 1, 1]]] as const) {
      if (how === 'set') design.setStrokes([{ ...stroke, color: [...color] }]);
      else design.updateLastStroke({ ...stroke, color: [...color] });
      const S = specularRadianceTowardEye(sphere, design.solve(IDENTITY).cube, material, E1);
      for (const p of picks) for (let c = 0; c < 3; c++) expect(S[3 * p.v + c]).toBeCloseTo(color[c], 5);
    }
  });

  it('a specular stroke without an eye is an error naming the stroke', () => {
    const design = new SpecularDesign(sphere, { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] });
    expect(() => design.setStrokes([{ id: 'noeye', kind: 'specular', color: [1, 1, 1], vertices: [0] }])).toThrow(/stroke "noeye": eye:/);
  });

  it('a session may ask for a finer cube: "specular": {"faceSize": N}', () => {
    const session = (extra: unknown) => parseSession(JSON.stringify({ format: 'illumination-brush-session', version: 1, mesh: 'builtin:bunny', ...(extra === undefined ? {} : { specular: extra }) }), 's.ibsession.json');
    expect(specularFaceSizeOf(session(undefined))).toBe(128);
    expect(specularFaceSizeOf(session({ faceSize: 512 }))).toBe(512);
    expect(() => specularFaceSizeOf(session({ faceSize: 300 }), 's.ibsession.json')).toThrow(/s\.ibsession\.json: specular\.faceSize: expected 128, 256, 512 or 1024, got 300/);
    expect(() => specularFaceSizeOf(session(3), 's.ibsession.json')).toThrow(/specular: expected an object/);
  });

  it('sharp lobes get a larger cube', () => {
    const lobe: SpecularLobe = { model: 'phong', shininess: 2000 };
    const design = new SpecularDesign(sphere, { ...lobe, specular: [1, 1, 1] });
    expect(design.faceSize).toBeGreaterThan(128);
    expect(new SpecularDesign(sphere, { model: 'phong', shininess: 20, specular: [1, 1, 1] }).faceSize).toBe(128);
    expect(new SpecularDesign(sphere, { model: 'phong', shininess: 20, specular: [1, 1, 1] }, { faceSize: 256 }).faceSize).toBe(256);
  });
});
