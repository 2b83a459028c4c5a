// The any-hit kernel (Bvh4 + shared-origin packets) against two independent oracles: three-mesh-
// bvh's raycastFirst on a three.js BufferGeometry, and a brute-force Möller–Trumbore loop over
// every triangle. Meshes: the Stanford bunny (Stanford Computer Graphics Laboratory, via
// alecjacobson/common-3d-test-models) and Oded Stein's torus (CC BY 4.0).
import { describe, expect, test } from 'vitest';
import { readFileSync } from 'node:fs';
import { BufferAttribute, BufferGeometry, DoubleSide, Ray } from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import type { TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { buildBvh4, LEAF_MAX } from '../src/core/prt/buildBvh.ts';
import { OcclusionKernel } from '../src/core/prt/occlusion.ts';
import { hash32 } from '../src/core/prt/hemisphereSampling.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

const dataDir = fixturePath('meshes/');
const bunny = parseOBJ(readFileSync(dataDir + 'stanford-bunny.obj', 'utf8'), 'stanford-bunny.obj');
const torusMesh = parseOBJ(readFileSync(dataDir + 'torus.obj', 'utf8'), 'torus.obj');

/** Deterministic uniform [0, 1) stream from a seed. */
function rng(seed: number): () => number {
  let state = seed >>> 0;
  return () => {
    state = (state + 0x9e3779b9) >>> 0;
    return hash32(state) / 4294967296;
  };
}

function bounds(mesh: TriangleMesh): { min: number[]; max: number[]; diagonal: number } {
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < mesh.indices.length; i++) {
    for (let a = 0; a < 3; a++) {
      const x = mesh.positions[3 * mesh.indices[i] + a];
      min[a] = Math.min(min[a], x);
      max[a] = Math.max(max[a], x);
    }
  }
  return { min, max, diagonal: Math.hypot(max[0] - min[0], max[1] - min[1], max[2] - min[2]) };
}

interface RayBatch { ox: number; oy: number; oz: number; dirs: Float64Array[]; normal?: { x: number; y: number; z: number } }

/** Origins uniform in the box grown by 20 %, directions uniform on the sphere (or on a random hemisphere). */
function randomBatches(mesh: TriangleMesh, origins: number, perOrigin: number, hemisphere: boolean, seed: number): RayBatch[] {
  const random = rng(seed);
  const { min, max } = bounds(mesh);
  const unit = (): number[] => {
    const z = 2 * random() - 1, phi = 2 * Math.PI * random(), s = Math.sqrt(1 - z * z);
    return [s * Math.cos(phi), s * Math.sin(phi), z];
  };
  const batches: RayBatch[] = [];
  for (let o = 0; o < origins; o++) {
    const p = [0, 1, 2].map((a) => min[a] + (max[a] - min[a]) * (1.2 * random() - 0.1));
    const nrm = unit();
    const dirs = [new Float64Array(perOrigin), new Float64Array(perOrigin), new Float64Array(perOrigin)];
    for (let k = 0; k < perOrigin; k++) {
      let d = unit();
      if (hemisphere && d[0] * nrm[0] + d[1] * nrm[1] + d[2] * nrm[2] <= 0) d = d.map((x) => -x);
      dirs[0][k] = d[0]; dirs[1][k] = d[1]; dirs[2][k] = d[2];
    }
    batches.push({ ox: p[0], oy: p[1], oz: p[2], dirs, normal: hemisphere ? { x: nrm[0], y: nrm[1], z: nrm[2] } : undefined });
  }
  return batches;
}

function kernelHits(kernel: OcclusionKernel, batch: RayBatch): Uint8Array {
  const count = batch.dirs[0].length;
  const open = new Uint8Array(count).fill(1);
  kernel.occlude({ ox: batch.ox, oy: batch.oy, oz: batch.oz, dirX: batch.dirs[0], dirY: batch.dirs[1], dirZ: batch.dirs[2], count, cullNormal: batch.normal }, open);
  return open.map((x) => 1 - x);
}

/**
 * Brute force over all triangles, Möller–Trumbore (1997) in float64. Returns 1 for a hit at
 * t > 0, and sets grazing when the ray passes within `tolerance` (barycentric) of an edge of
 * some triangle in front of it, where two exact methods may legitimately disagree.
 */
function bruteForce(mesh: TriangleMesh, ox: number, oy: number, oz: number, dx: number, dy: number, dz: number, tolerance: number): { hit: boolean; grazing: boolean } {
  const p = mesh.positions, idx = mesh.indices;
  let hit = false, grazing = false;
  for (let f = 0; f < idx.length; f += 3) {
    const a = 3 * idx[f], b = 3 * idx[f + 1], c = 3 * idx[f + 2];
    const e1x = p[b] - p[a], e1y = p[b + 1] - p[a + 1], e1z = p[b + 2] - p[a + 2];
    const e2x = p[c] - p[a], e2y = p[c + 1] - p[a + 1], e2z = p[c + 2] - p[a + 2];
    const px = dy * e2z - dz * e2y, py = dz * e2x - dx * e2z, pz = dx * e2y - dy * e2x;
    const det = e1x * px + e1y * py + e1z * pz;
    const scale = Math.hypot(e1x, e1y, e1z) * Math.hypot(e2x, e2y, e2z);
    if (Math.abs(det) <= 1e-9 * scale) {
      // Ray (nearly) parallel to the plane: only a grazing contact is possible.
      const sx = ox - p[a], sy = oy - p[a + 1], sz = oz - p[a + 2];
      const nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
      if (Math.abs(sx * nx + sy * ny + sz * nz) <= 1e-6 * scale) grazing = true;
      continue;
    }
    const inv = 1 / det;
    const sx = ox - p[a], sy = oy - p[a + 1], sz = oz - p[a + 2];
    const u = (sx * px + sy * py + sz * pz) * inv;
    const qx = sy * e1z - sz * e1y, qy = sz * e1x - sx * e1z, qz = sx * e1y - sy * e1x;
    const v = (dx * qx + dy * qy + dz * qz) * inv;
    const t = (e2x * qx + e2y * qy + e2z * qz) * inv;
    if (t <= 0) continue;
    const w = 1 - u - v;
    const nearest = Math.min(u, v, w);
    if (Math.abs(nearest) <= tolerance) grazing = true;
    if (nearest >= 0) hit = true;
  }
  return { hit, grazing };
}

function threeBvh(mesh: TriangleMesh): MeshBVH {
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(mesh.positions.slice(), 3));
  geometry.setIndex(new BufferAttribute(mesh.indices.slice(), 1));
  return new MeshBVH(geometry);
}

function compareWithThreeMeshBvh(mesh: TriangleMesh, name: string, hemisphere: boolean, seed: number): void {
  const kernel = new OcclusionKernel(buildBvh4(mesh.positions, mesh.indices));
  const reference = threeBvh(mesh);
  const ray = new Ray();
  let rays = 0, hits = 0, disagreements = 0, excused = 0;
  for (const batch of randomBatches(mesh, 150, 64, hemisphere, seed)) {
    const ours = kernelHits(kernel, batch);
    for (let k = 0; k < ours.length; k++) {
      const d = [batch.dirs[0][k], batch.dirs[1][k], batch.dirs[2][k]];
      ray.origin.set(batch.ox, batch.oy, batch.oz);
      ray.direction.set(d[0], d[1], d[2]);
      const theirs = reference.raycastFirst(ray, DoubleSide, 0, Infinity) ? 1 : 0;
      rays++;
      hits += theirs;
      if (theirs !== ours[k]) {
        // Excused only if the ray grazes an edge within 1e-6 (barycentric) of some triangle.
        const brute = bruteForce(mesh, batch.ox, batch.oy, batch.oz, d[0], d[1], d[2], 1e-6);
        if (brute.grazing) excused++;
        else disagreements++;
      }
    }
  }
  expect(rays, name).toBe(150 * 64);
  // Not a vacuous test: a good share of rays hit and a good share miss.
  expect(hits / rays, name).toBeGreaterThan(0.1);
  expect(hits / rays, name).toBeLessThan(0.9);
  expect(disagreements, `${name}: ${disagreements} non-grazing disagreements (${excused} grazing)`).toBe(0);
  expect(excused, name).toBeLessThanOrEqual(2);
}

describe('Bvh4 build', () => {
  test('every triangle sits in exactly one leaf, inside all its ancestors\' boxes', () => {
    const bvh = buildBvh4(bunny.positions, bunny.indices);
    const triangleCount = bunny.indices.length / 3;
    const seen = new Uint8Array(triangleCount);
    let violations = 0, oversized = 0;
    const check = (node: number, box: number[] | null, depth: number): number => {
      let maxDepth = depth;
      for (let s = 0; s < 4; s++) {
        const c = bvh.count[4 * node + s];
        if (c < 0) continue;
        const b = [0, 1, 2, 3, 4, 5].map((q) => bvh.boxes[24 * node + 4 * q + s]);
        if (box) for (let a = 0; a < 3; a++) if (b[a] < box[a] || b[3 + a] > box[3 + a]) violations++;
        if (c === 0) maxDepth = Math.max(maxDepth, check(bvh.child[4 * node + s], b, depth + 1));
        else {
          if (c > LEAF_MAX) oversized++;
          for (let t = bvh.child[4 * node + s]; t < bvh.child[4 * node + s] + c; t++) {
            seen[bvh.triangleIds[t]]++;
            for (let q = 0; q < 9; q++) {
              const x = bvh.positions[3 * bvh.triangleVertices[3 * t + Math.floor(q / 3)] + (q % 3)];
              if (x < b[q % 3] || x > b[3 + (q % 3)]) violations++;
            }
            // The leaf's corners are the mesh triangle's, in order.
            const id = bvh.triangleIds[t];
            for (let c = 0; c < 3; c++) if (bvh.triangleVertices[3 * t + c] !== bunny.indices[3 * id + c]) violations++;
          }
        }
      }
      return maxDepth;
    };
    const depth = check(0, null, 1);
    expect(depth).toBe(bvh.depth);
    expect(violations).toBe(0);
    expect(oversized).toBe(0);
    expect(Array.from(seen).every((x) => x === 1)).toBe(true);
    // A 4-wide tree over 69,451 triangles in leaves of ≤ 4 needs ≥ log₄(69451/4) ≈ 7 levels; SAH stays close.
    expect(bvh.depth).toBeGreaterThanOrEqual(7);
    expect(bvh.depth).toBeLessThan(20);
  });

  test('rejects indices past the last vertex', () => {
    expect(() => buildBvh4(new Float32Array(9), new Uint32Array([0, 1, 3]))).toThrow(/prt: triangle 0 refers to vertex 3/);
  });
});

describe('any-hit kernel agrees ray for ray with three-mesh-bvh', () => {
  test('bunny, rays in all directions (seed 11)', () => compareWithThreeMeshBvh(bunny, 'bunny', false, 11));
  test('bunny, hemisphere rays with tangent-plane culling (seed 12)', () => compareWithThreeMeshBvh(bunny, 'bunny culled', true, 12));
  test('torus, rays in all directions (seed 13)', () => compareWithThreeMeshBvh(torusMesh, 'torus', false, 13));
  test('torus, hemisphere rays with tangent-plane culling (seed 14)', () => compareWithThreeMeshBvh(torusMesh, 'torus culled', true, 14));
});

describe('any-hit kernel agrees with brute force', () => {
  test('torus, rays from vertices with one-ring exclusion (seed 21)', () => {
    // Rays from (just above) the surface are the case the precompute needs: origin lifted by
    // 1e-5 of the diagonal, own faces excluded, tangent plane culled.
    const mesh = torusMesh;
    const kernel = new OcclusionKernel(buildBvh4(mesh.positions, mesh.indices));
    const lift = 1e-5 * bounds(mesh).diagonal;
    const random = rng(21);
    let rays = 0, hits = 0, disagreements = 0;
    for (let sample = 0; sample < 60; sample++) {
      const v = Math.floor(random() * (mesh.positions.length / 3));
      const n = [mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]];
      const o = [0, 1, 2].map((a) => mesh.positions[3 * v + a] + lift * n[a]);
      const count = 48;
      const dirs = [new Float64Array(count), new Float64Array(count), new Float64Array(count)];
      for (let k = 0; k < count; k++) {
        let d: number[];
        do {
          const z = 2 * random() - 1, phi = 2 * Math.PI * random(), s = Math.sqrt(1 - z * z);
          d = [s * Math.cos(phi), s * Math.sin(phi), z];
        } while (d[0] * n[0] + d[1] * n[1] + d[2] * n[2] <= 0);
        dirs[0][k] = d[0]; dirs[1][k] = d[1]; dirs[2][k] = d[2];
      }
      const open = new Uint8Array(count).fill(1);
      kernel.occlude({ ox: o[0], oy: o[1], oz: o[2], dirX: dirs[0], dirY: dirs[1], dirZ: dirs[2], count, cullNormal: { x: n[0], y: n[1], z: n[2] }, excludeVertex: v }, open);
      // The oracle: the same mesh without the faces around v.
      const keep: number[] = [];
      for (let f = 0; f < mesh.indices.length; f += 3) {
        if (mesh.indices[f] !== v && mesh.indices[f + 1] !== v && mesh.indices[f + 2] !== v) keep.push(mesh.indices[f], mesh.indices[f + 1], mesh.indices[f + 2]);
      }
      const rest: TriangleMesh = { positions: mesh.positions, normals: mesh.normals, indices: new Uint32Array(keep) };
      for (let k = 0; k < count; k++) {
        const brute = bruteForce(rest, o[0], o[1], o[2], dirs[0][k], dirs[1][k], dirs[2][k], 1e-6);
        rays++;
        hits += brute.hit ? 1 : 0;
        if (brute.hit !== (open[k] === 0) && !brute.grazing) disagreements++;
      }
    }
    expect(hits / rays).toBeGreaterThan(0.05);
    expect(disagreements).toBe(0);
  });

  test('an empty mesh occludes nothing; a single triangle is found', () => {
    const empty = new OcclusionKernel(buildBvh4(new Float32Array(0), new Uint32Array(0)));
    const dirs = [new Float64Array([0, 1]), new Float64Array([1, 0]), new Float64Array([0, 0])];
    const open = new Uint8Array(2).fill(1);
    expect(empty.occlude({ ox: 0, oy: 0, oz: 0, dirX: dirs[0], dirY: dirs[1], dirZ: dirs[2], count: 2 }, open)).toBe(2);
    // Triangle in the plane y = 1 around x = z = 0.
    const one = new OcclusionKernel(buildBvh4(new Float32Array([-1, 1, -1, 1, 1, -1, 0, 1, 2]), new Uint32Array([0, 1, 2])));
    expect(one.occlude({ ox: 0, oy: 0, oz: 0, dirX: dirs[0], dirY: dirs[1], dirZ: dirs[2], count: 2 }, open)).toBe(1);
    expect(Array.from(open)).toEqual([0, 1]); // (0,1,0) hits, (1,0,0) misses
  });
});
