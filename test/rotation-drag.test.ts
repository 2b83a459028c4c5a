// The Rotate-lighting drag (paper §3.2, §4.4, Figures 7, 8, 10): at every mouse move the lighting
// rotation is updated so that the radiance under the cursor stays the grabbed radiance.
import { readFileSync } from 'node:fs';
import { describe, expect, test } from 'vitest';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { computeVertexNormals, type TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { computeTransfer } from '../src/core/prt/computeTransfer.ts';
import { cosineLobeBandFactors, unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';
import { evalSH, shCount } from '../src/core/sh/basis.ts';
import { radianceUnderRotation, rotateToKeepRadiance, type SpecularRadiance } from '../src/core/rotation/rotateToKeepRadiance.ts';
import { rotateSHCoefficients, shRotationMatrix } from '../src/core/rotation/shRotation.ts';
import {
  environmentLookupDirection, multiplyQuaternions, quaternionAngle, quaternionFromYawPitchRoll, rotateVector,
  rotationVectorFromQuaternion, type Quaternion,
} from '../src/core/rotation/quaternion.ts';
import { createCubeMap, cubeTexelDirections } from '../src/core/specular/CubeMap.ts';
import { sampleCube } from '../src/core/specular/cubeSampling.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

const BUNNY = fixturePath('meshes/stanford-bunny.obj');

type V3 = [number, number, number];
const unit = (v: number[]): V3 => { const l = Math.hypot(v[0], v[1], v[2]); return [v[0] / l, v[1] / l, v[2] / l]; };
const dot = (a: ArrayLike<number>, b: ArrayLike<number>) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const norm = (a: ArrayLike<number>) => Math.hypot(a[0], a[1], a[2]);
const relativeError = (a: ArrayLike<number>, b: ArrayLike<number>) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) / norm(b);

/** Band-limited clamped-cosine lobes around each direction (a soft "directional-ish" light), plus ambient. */
function lobeLighting(bands: number, lights: { direction: number[]; rgb: V3 }[], ambient: V3 = [0, 0, 0]): Float64Array {
  const n = shCount(bands);
  const factors = cosineLobeBandFactors(bands);
  const y = new Float64Array(n);
  const c = new Float64Array(3 * n);
  for (const { direction, rgb } of lights) {
    const d = unit(direction);
    evalSH(bands, d[0], d[1], d[2], y);
    for (let i = 0; i < n; i++) for (let ch = 0; ch < 3; ch++) c[3 * i + ch] += rgb[ch] * factors[Math.floor(Math.sqrt(i))] * y[i];
  }
  for (let ch = 0; ch < 3; ch++) c[ch] += ambient[ch] * 3.5449077 /* √(4π): radiance 1 everywhere */;
  return c;
}

function unshadowed(mesh: TriangleMesh, bands: number, flip = false): Float32Array {
  const n = shCount(bands), V = mesh.positions.length / 3;
  const T = new Float32Array(V * n);
  const s = flip ? -1 : 1;
  for (let v = 0; v < V; v++) unshadowedTransfer(bands, s * mesh.normals[3 * v], s * mesh.normals[3 * v + 1], s * mesh.normals[3 * v + 2], T, v * n);
  return T;
}

function adjacency(mesh: TriangleMesh): number[][] {
  const sets = Array.from({ length: mesh.positions.length / 3 }, () => new Set<number>());
  const ix = mesh.indices;
  for (let t = 0; t < ix.length; t += 3) {
    const a = ix[t], b = ix[t + 1], c = ix[t + 2];
    sets[a].add(b).add(c); sets[b].add(a).add(c); sets[c].add(a).add(b);
  }
  return sets.map((s) => [...s]);
}

/** Shortest path in edges from a to b (breadth-first), both ends included; null when unconnected. */
function edgePath(neighbours: number[][], a: number, b: number): number[] | null {
  const previous = new Int32Array(neighbours.length).fill(-2);
  previous[a] = -1;
  const queue = [a];
  for (let h = 0; h < queue.length && previous[b] === -2; h++) {
    for (const w of neighbours[queue[h]]) if (previous[w] === -2) { previous[w] = queue[h]; queue.push(w); }
  }
  if (previous[b] === -2) return null;
  const path: number[] = [];
  for (let v = b; v !== -1; v = previous[v]) path.unshift(v);
  return path;
}

/** The vertex whose position is nearest to p among those passing `keep`. */
function nearestVertex(mesh: TriangleMesh, p: number[], keep: (v: number) => boolean = () => true): number {
  let best = -1, bestDistance = Infinity;
  for (let v = 0; v < mesh.positions.length / 3; v++) {
    if (!keep(v)) continue;
    const d = Math.hypot(mesh.positions[3 * v] - p[0], mesh.positions[3 * v + 1] - p[1], mesh.positions[3 * v + 2] - p[2]);
    if (d < bestDistance) { bestDistance = d; best = v; }
  }
  return best;
}

interface Drag {
  target: V3;
  rotation: Quaternion;
  /** Radiance under the cursor after each move. */
  radiance: V3[];
  /** Radiance under the cursor before each move's update. */
  frozen: V3[];
  /** Radiance at the last point under the starting rotation (had the light not turned). */
  unmoved: V3;
}

/** Grabs at path[0] and moves over the rest of the path, one rotateToKeepRadiance per move. */
function drag(path: number[], transfer: Float32Array, bands: number, coefficients: Float64Array, albedo: V3, start: Quaternion = [0, 0, 0, 1], specularAt?: (v: number) => SpecularRadiance): Drag {
  const n = shCount(bands);
  const lighting = { bands, coefficients };
  const point = (v: number) => ({ transferRow: transfer, offset: v * n, albedo });
  const target = radianceUnderRotation(point(path[0]), lighting, start, specularAt?.(path[0]));
  let rotation: Quaternion = [...start];
  const radiance: V3[] = [], frozen: V3[] = [];
  for (const v of path.slice(1)) {
    frozen.push(radianceUnderRotation(point(v), lighting, rotation, specularAt?.(v)));
    const result = rotateToKeepRadiance({ rotation, target, point: point(v), lighting, specular: specularAt?.(v) });
    rotation = result.rotation;
    radiance.push(result.radiance);
    // what the function reports is what the rotation gives
    const check = radianceUnderRotation(point(v), lighting, rotation, specularAt?.(v));
    for (let c = 0; c < 3; c++) expect(result.radiance[c]).toBeCloseTo(check[c], 12);
  }
  const unmoved = radianceUnderRotation(point(path[path.length - 1]), lighting, start, specularAt?.(path[path.length - 1]));
  return { target, rotation, radiance, frozen, unmoved };
}

describe('rotateToKeepRadiance on a sphere', () => {
  const bands = 3;
  const sphere = icosphere(4); // 2562 vertices, ≈ 4° apart
  const neighbours = adjacency(sphere);
  const transfer = unshadowed(sphere, bands);
  const albedo: V3 = [0.8, 0.8, 0.8];
  const key = unit([1, 1, 1]);
  // a warm key light, a blue fill from the other side and a little ambient: the three channels differ
  const coloured = lobeLighting(bands, [{ direction: key, rgb: [1, 0.7, 0.4] }, { direction: [-1, 0, 0.3], rgb: [0.1, 0.2, 0.5] }], [0.05, 0.05, 0.05]);

  test('a drag over ~20 vertices keeps the grabbed colour, and the grabbed highlight follows the cursor (Figure 7)', () => {
    // grab 30° from the key light's peak, on the bright side; drag ≈ 50° across the sphere
    const v0 = nearestVertex(sphere, rotateVector([0, 0, Math.sin(0.26), Math.cos(0.26)], key[0], key[1], key[2]) as number[]);
    const v1 = nearestVertex(sphere, unit([0.9, -0.2, 1]));
    const path = edgePath(neighbours, v0, v1)!;
    expect(path.length).toBeGreaterThanOrEqual(15);
    expect(path.length).toBeLessThanOrEqual(30);
    const result = drag(path, transfer, bands, coloured, albedo);
    // without rotating, the colour under the cursor would change a lot
    expect(relativeError(result.unmoved, result.target)).toBeGreaterThan(0.1);
    // and each move asked for a real correction
    expect(Math.max(...result.frozen.map((f) => relativeError(f, result.target)))).toBeGreaterThan(0.01);
    let worst = 0;
    for (const r of result.radiance) worst = Math.max(worst, relativeError(r, result.target));
    expect(worst).toBeLessThan(0.02);
    expect(relativeError(result.radiance[result.radiance.length - 1], result.target)).toBeLessThan(1e-3);
    // the lighting seen from the cursor's normal is the lighting seen from the grabbed normal:
    // R⁻¹ n(v₁) = n(v₀), so the key light moved with the cursor
    const n0 = [...sphere.normals.slice(3 * v0, 3 * v0 + 3)], n1 = [...sphere.normals.slice(3 * v1, 3 * v1 + 3)];
    const back = rotateVector(result.rotation, n1[0], n1[1], n1[2], [0, 0, 0], true);
    expect(Math.acos(Math.min(1, dot(back, n0)))).toBeLessThan(0.02);
    const keyNow = rotateVector(result.rotation, key[0], key[1], key[2]);
    expect(Math.acos(Math.min(1, dot(keyNow, n1)))).toBeCloseTo(Math.acos(dot(key, n0)), 1);
  });

  test('a grey light (three parallel channels, a rank-1 Jacobian) is stable and the turn is no larger than needed', () => {
    const grey = lobeLighting(bands, [{ direction: key, rgb: [1, 1, 1] }], [0.05, 0.05, 0.05]);
    const v0 = nearestVertex(sphere, unit([0.2, 1, 1]));
    const v1 = nearestVertex(sphere, unit([0.9, 0.1, 1.1]));
    const path = edgePath(neighbours, v0, v1)!;
    const result = drag(path, transfer, bands, grey, albedo);
    for (const r of result.radiance) expect(relativeError(r, result.target)).toBeLessThan(1e-3);
    // the light only has to keep its angle to the cursor's normal: the turn n(v₀) → n(v₁) would do,
    // and the minimum-norm steps turn less (the angle to the normal is all that is constrained)
    const n0 = sphere.normals.slice(3 * v0, 3 * v0 + 3), n1 = sphere.normals.slice(3 * v1, 3 * v1 + 3);
    expect(quaternionAngle([0, 0, 0, 1], result.rotation)).toBeLessThanOrEqual(Math.acos(dot(n0, n1)) * 1.02);
    const keyNow = rotateVector(result.rotation, key[0], key[1], key[2]);
    expect(dot(keyNow, n1)).toBeCloseTo(dot(key, n0), 3);
  });

  test('no special case at gimbal configurations: starting at pitch 90° is the same drag, rigidly turned', () => {
    // World-axis increments q′ = exp(δ) q: a drag that starts at q_g with lighting C gives the same
    // result as one that starts at the identity with C already rotated by q_g, times q_g.
    const gimbal = quaternionFromYawPitchRoll(0.4, Math.PI / 2, -0.3);
    const v0 = nearestVertex(sphere, unit([1, 0.3, 1]));
    const v1 = nearestVertex(sphere, unit([0.1, -0.4, 1]));
    const path = edgePath(neighbours, v0, v1)!;
    const atGimbal = drag(path, transfer, bands, coloured, albedo, gimbal);
    const pre = Float64Array.from(rotateSHCoefficients(shRotationMatrix(bands, gimbal), coloured, bands));
    const fromIdentity = drag(path, transfer, bands, pre, albedo);
    expect(quaternionAngle(atGimbal.rotation, multiplyQuaternions(fromIdentity.rotation, gimbal))).toBeLessThan(1e-6);
    expect(relativeError(atGimbal.radiance[atGimbal.radiance.length - 1], atGimbal.target)).toBeLessThan(1e-3);
    expect(quaternionAngle(gimbal, atGimbal.rotation)).toBeGreaterThan(0.3); // it did turn
  });

  test('8 bands: the same drag works on a sharper light', () => {
    const b8 = 8;
    const t8 = unshadowed(sphere, b8);
    const light = lobeLighting(b8, [{ direction: key, rgb: [1, 0.7, 0.4] }, { direction: [-1, 0, 0.3], rgb: [0.1, 0.2, 0.5] }], [0.05, 0.05, 0.05]);
    const v0 = nearestVertex(sphere, unit([0.3, 1, 1.2]));
    const v1 = nearestVertex(sphere, unit([1, 0.2, 0.6]));
    const result = drag(edgePath(neighbours, v0, v1)!, t8, b8, light, albedo);
    for (const r of result.radiance) expect(relativeError(r, result.target)).toBeLessThan(0.02);
  });

  test('diffuse and specular light rotate together: a highlight from a cube map looked up along R⁻¹ of the reflected ray', () => {
    // Specular lighting in a cube map (a smooth bright spot), seen from the +z direction; the
    // mirror lookup is rotated with the lighting (the texels never move).
    const size = 32;
    const cube = createCubeMap(size);
    const directions = cubeTexelDirections(size);
    const spot = unit([0.3, 0.8, 0.5]);
    for (let t = 0; t < 6 * size * size; t++) {
      const value = 2 * Math.exp(12 * (directions[3 * t] * spot[0] + directions[3 * t + 1] * spot[1] + directions[3 * t + 2] * spot[2] - 1));
      cube.data[3 * t] = value; cube.data[3 * t + 1] = value; cube.data[3 * t + 2] = 0.9 * value;
    }
    const ks = 0.5;
    const view = [0, 0, 1];
    const lookup = [0, 0, 0], sample = [0, 0, 0];
    const specularAt = (v: number): SpecularRadiance => {
      const nn = sphere.normals.slice(3 * v, 3 * v + 3);
      const k = 2 * dot(nn, view);
      const r = [k * nn[0] - view[0], k * nn[1] - view[1], k * nn[2] - view[2]];
      return (q, out) => {
        environmentLookupDirection(q, r[0], r[1], r[2], lookup);
        sampleCube(cube, lookup[0], lookup[1], lookup[2], sample);
        for (let c = 0; c < 3; c++) out[c] = ks * sample[c];
      };
    };
    // grab on the flank of the highlight (the normal half-way between view and the spot is its peak)
    const peak = unit([spot[0] + view[0], spot[1] + view[1], spot[2] + view[2]]);
    const v0 = nearestVertex(sphere, [peak[0] + 0.12, peak[1] - 0.1, peak[2]]);
    const v1 = nearestVertex(sphere, [peak[0] + 0.5, peak[1] - 0.45, peak[2]]);
    const path = edgePath(neighbours, v0, v1)!;
    expect(path.length).toBeGreaterThanOrEqual(8);
    const result = drag(path, transfer, bands, coloured, albedo, [0, 0, 0, 1], specularAt);
    const last = result.radiance[result.radiance.length - 1];
    expect(relativeError(last, result.target)).toBeLessThan(0.02);
    expect(relativeError(result.unmoved, result.target)).toBeGreaterThan(0.1);
    // the highlight really is part of what was kept
    const spec = new Float64Array(3);
    specularAt(v0)([0, 0, 0, 1], spec);
    expect(spec[0] / result.target[0]).toBeGreaterThan(0.2);
  });

  test('nothing to do: the target is already there, or the radiance does not depend on the rotation', () => {
    const n = shCount(bands);
    const lighting = { bands, coefficients: coloured };
    const q = quaternionFromYawPitchRoll(0.2, 0.1, 0.3);
    const point = { transferRow: transfer, offset: 5 * n, albedo };
    const here = radianceUnderRotation(point, lighting, q);
    const same = rotateToKeepRadiance({ rotation: q, target: here, point, lighting });
    expect(same.iterations).toBe(0);
    expect(same.converged).toBe(true);
    expect(quaternionAngle(same.rotation, q)).toBeLessThan(1e-7); // acos near 1 resolves ≈ 3e-8
    // uniform light: every rotation gives the same radiance, so the rotation stays put
    const uniform = new Float64Array(3 * n);
    uniform[0] = uniform[1] = uniform[2] = 3.5449077;
    const stuck = rotateToKeepRadiance({ rotation: q, target: [2, 2, 2], point, lighting: { bands, coefficients: uniform } });
    expect(stuck.converged).toBe(false);
    expect(quaternionAngle(stuck.rotation, q)).toBeLessThan(1e-7);
    expect(stuck.radiance[0]).toBeCloseTo(0.8, 6);
  });

  test('bad input gives clear errors', () => {
    const n = shCount(bands);
    const point = { transferRow: transfer, offset: 0, albedo };
    const lighting = { bands, coefficients: coloured };
    const base = { rotation: [0, 0, 0, 1] as Quaternion, target: [1, 1, 1] as V3, point, lighting };
    expect(() => rotateToKeepRadiance({ ...base, lighting: { bands: 9, coefficients: coloured } })).toThrow(/rotateToKeepRadiance: lighting.bands must be an integer 1…8/);
    expect(() => rotateToKeepRadiance({ ...base, lighting: { bands, coefficients: new Float64Array(5) } })).toThrow(/3-band lighting needs 27 coefficients, got 5/);
    expect(() => rotateToKeepRadiance({ ...base, point: { transferRow: new Float32Array(n), offset: 3, albedo } })).toThrow(/transferRow needs 9 values from offset 3/);
    expect(() => rotateToKeepRadiance({ ...base, target: [1, NaN, 1] })).toThrow(/target must be a finite RGB/);
    expect(() => rotateToKeepRadiance({ ...base, point: { transferRow: transfer, albedo: [1, 1] } })).toThrow(/albedo must be RGB/);
    expect(() => rotateToKeepRadiance({ ...base, rotation: [0, 0, 0, 0] })).toThrow(/quaternion must be finite and non-zero/);
    expect(() => rotateToKeepRadiance({ ...base, maxIterations: -1 })).toThrow(/maxIterations/);
    expect(() => rotateToKeepRadiance({ ...base, stepLimit: 0 })).toThrow(/stepLimit must be positive/);
  });
});

describe('Figure 8: the same screen-space drag turns the light opposite ways on different geometry', () => {
  test('a convex sphere vs a concave bowl (shadowed transfer), each keeping the grabbed colour', () => {
    const bands = 3;
    const sphere = icosphere(5); // 10242 vertices, ≈ 2° apart
    // The bowl: the sphere's far half, seen from inside through the opening (camera on +z looking
    // down −z); faces flipped so the normals point inwards, at the camera.
    const keepFace: number[] = [];
    const ix = sphere.indices, P = sphere.positions;
    for (let t = 0; t < ix.length; t += 3) {
      if (P[3 * ix[t] + 2] < 0.05 && P[3 * ix[t + 1] + 2] < 0.05 && P[3 * ix[t + 2] + 2] < 0.05) keepFace.push(ix[t], ix[t + 2], ix[t + 1]);
    }
    const bowlIndices = Uint32Array.from(keepFace);
    const bowl: TriangleMesh = { positions: P, indices: bowlIndices, normals: computeVertexNormals(P, bowlIndices) };
    const inBowl = new Uint8Array(P.length / 3);
    for (const i of keepFace) inBowl[i] = 1;
    const sphereTransfer = computeTransfer(sphere, { bands, samples: 128, shadows: true });
    const bowlTransfer = computeTransfer(bowl, { bands, samples: 128, shadows: true });
    // the same light for both, from the camera's side
    const light = lobeLighting(bands, [{ direction: [0.4, 0.3, 1], rgb: [1, 0.75, 0.5] }, { direction: [-0.6, -0.2, 1], rgb: [0.1, 0.15, 0.35] }], [0.03, 0.03, 0.03]);
    const albedo: V3 = [0.8, 0.8, 0.8];
    // the drag: 30 mouse moves to the right across the screen, (0.05, 0.05) → (0.55, 0.05)
    const screen = Array.from({ length: 31 }, (_, k) => [0.05 + (0.5 * k) / 30, 0.05]);
    const under = (front: boolean) => (p: number[]) => {
      // the visible surface point under a screen point: front half for the sphere, far half for the bowl
      const z = Math.sqrt(1 - p[0] * p[0] - p[1] * p[1]) * (front ? 1 : -1);
      return nearestVertex(sphere, [p[0], p[1], z], front ? (v) => P[3 * v + 2] > 0 : (v) => inBowl[v] === 1);
    };
    const dedupe = (path: number[]) => path.filter((v, i) => i === 0 || v !== path[i - 1]);
    const convexPath = dedupe(screen.map(under(true)));
    const concavePath = dedupe(screen.map(under(false)));
    expect(convexPath.length).toBeGreaterThan(10);
    expect(concavePath.length).toBeGreaterThan(10);
    const convex = drag(convexPath, sphereTransfer, bands, light, albedo);
    const concave = drag(concavePath, bowlTransfer, bands, light, albedo);
    for (const result of [convex, concave]) expect(relativeError(result.radiance[result.radiance.length - 1], result.target)).toBeLessThan(0.02);
    // Moving right, the sphere's normal turns about +Y and the bowl's about −Y; the light follows
    // the normal under the cursor, so the two rotations have opposite senses.
    const a = rotationVectorFromQuaternion(convex.rotation), b = rotationVectorFromQuaternion(concave.rotation);
    expect(a[1]).toBeGreaterThan(0.1);
    expect(b[1]).toBeLessThan(-0.1);
    expect(dot(a, b)).toBeLessThan(0);
  });
});

describe('rotateToKeepRadiance on the Stanford bunny (shadowed transfer, Figure 7)', () => {
  test('drags of ~20 vertices between open points end within 2 % of the grabbed colour (seed 17)', () => {
    const bands = 3, n = 9;
    const mesh = parseOBJ(readFileSync(BUNNY, 'utf8'), 'stanford-bunny.obj');
    const transfer = computeTransfer(mesh, { bands, samples: 64, shadows: true });
    const neighbours = adjacency(mesh);
    const key = unit([0.5, 1, 0.8]);
    const light = lobeLighting(bands, [{ direction: key, rgb: [1.2, 0.9, 0.6] }, { direction: [-1, 0, 0.3], rgb: [0.1, 0.2, 0.5] }]);
    const albedo: V3 = [0.8, 0.8, 0.8];
    const N = mesh.normals, P = mesh.positions, V = P.length / 3;
    // Open points (cosine-weighted visibility T₀/Y₀ ≥ 0.9): a colour grabbed in the open is
    // reachable at another open point; deep in a crease no rotation may give it.
    const open = (v: number) => transfer[v * n] / 0.2820948 /* Y₀ */ >= 0.9;
    const random = rng(17);
    let drags = 0;
    for (let attempt = 0; attempt < 200 && drags < 3; attempt++) {
      // grab on the lit slope of the key light, facing the camera (+z)
      const v0 = Math.floor(random() * V);
      const c = N[3 * v0] * key[0] + N[3 * v0 + 1] * key[1] + N[3 * v0 + 2] * key[2];
      if (!(N[3 * v0 + 2] > 0.3 && c > 0.6 && c < 0.9 && open(v0))) continue;
      const angle = 2 * Math.PI * random();
      const goal = [P[3 * v0] + 0.025 * Math.cos(angle), P[3 * v0 + 1] + 0.025 * Math.sin(angle), P[3 * v0 + 2]];
      const v1 = nearestVertex(mesh, goal, (v) => N[3 * v + 2] > 0.2 && open(v));
      const path = v1 >= 0 ? edgePath(neighbours, v0, v1) : null;
      if (!path || path.length < 15 || path.length > 30) continue;
      drags++;
      const result = drag(path, transfer, bands, light, albedo);
      expect(relativeError(result.radiance[result.radiance.length - 1], result.target)).toBeLessThan(0.02);
      expect(quaternionAngle([0, 0, 0, 1], result.rotation)).toBeGreaterThan(0.02); // the light did move
    }
    expect(drags).toBe(3);
  }, 30_000);
});
