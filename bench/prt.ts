// PRT precompute benchmark: the shadowed transfer of the Stanford bunny (35,947 vertices, Stanford
// Computer Graphics Laboratory) on all cores, against the 10 s target of the issue, three-mesh-bvh's
// raycastFirst on the same rays, and Embree's ~4 Mrays/s per core; then peak memory of the
// precompute on a ≥ 1M-vertex mesh (the bunny, midpoint-subdivided) at 3 and 8 bands.
// Run alone with `npx tsx bench/prt.ts`, or through `npm run bench`.

import os from 'node:os';
import { readFileSync } from 'node:fs';
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { BufferAttribute, BufferGeometry, DoubleSide, Ray } from 'three';
import { MeshBVH } from 'three-mesh-bvh';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { computeVertexNormals, type TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { buildBvh4 } from '../src/core/prt/buildBvh.ts';
import { bvhByteLength } from '../src/core/prt/Bvh4.ts';
import { OcclusionKernel } from '../src/core/prt/occlusion.ts';
import { ORIGIN_OFFSET } from '../src/core/prt/computeTransfer.ts';
import { cosineHemisphereDirections, hammersleySet, vertexRotation } from '../src/core/prt/hemisphereSampling.ts';
import { NodeTransferPool } from '../src/workers/NodeTransferPool.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';

const BUNNY = fixturePath('meshes/stanford-bunny.obj');
const TARGET_SECONDS = 10; // issue: shadowed bunny at 1024 samples in under 10 s on 2 cores
const EMBREE_MRAYS_PER_CORE = 4; // Embree's occlusion rays, ~4 Mrays/s per core (as quoted in the issue)
const MEMORY_VERTICES = 1_000_000;
const MEMORY_SAMPLES = 4; // memory does not depend on samples; time does (per-vertex work)

const MB = 2 ** 20;
const fmt = (x: number, digits = 2): string => x.toFixed(digits);

function loadBunny(): TriangleMesh {
  return parseOBJ(readFileSync(BUNNY, 'utf8'), 'stanford-bunny.obj');
}

function referencedVertices(mesh: TriangleMesh): number {
  let n = 0;
  for (let v = 0; v < mesh.normals.length; v += 3) if (mesh.normals[v] !== 0 || mesh.normals[v + 1] !== 0 || mesh.normals[v + 2] !== 0) n++;
  return n;
}

/**
 * One midpoint subdivision: every triangle into four, one new vertex per edge (an open-addressing
 * table keyed by the sorted edge). Unreferenced vertices are kept, as loaders keep them.
 */
function subdivide(mesh: TriangleMesh): TriangleMesh {
  const { positions, indices } = mesh;
  const vertexTotal = positions.length / 3, triangleTotal = indices.length / 3;
  let size = 1;
  while (size < 4 * triangleTotal) size <<= 1;
  const keys = new Float64Array(size).fill(-1);
  const values = new Int32Array(size);
  const edgeVertex: number[] = [];
  const out = new Uint32Array(12 * triangleTotal);
  const extra: number[] = [];
  const midpoint = (a: number, b: number): number => {
    const lo = a < b ? a : b, hi = a < b ? b : a;
    const key = lo * vertexTotal + hi;
    let slot = (Math.imul(lo, 0x9e3779b1) ^ Math.imul(hi, 0x85ebca77)) & (size - 1);
    while (keys[slot] !== -1) {
      if (keys[slot] === key) return values[slot];
      slot = (slot + 1) & (size - 1);
    }
    const v = vertexTotal + edgeVertex.length;
    edgeVertex.push(v);
    keys[slot] = key;
    values[slot] = v;
    for (let a3 = 0; a3 < 3; a3++) extra.push(0.5 * (positions[3 * lo + a3] + positions[3 * hi + a3]));
    return v;
  };
  for (let t = 0; t < triangleTotal; t++) {
    const a = indices[3 * t], b = indices[3 * t + 1], c = indices[3 * t + 2];
    const ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.set([a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca], 12 * t);
  }
  const p = new Float32Array(positions.length + extra.length);
  p.set(positions);
  p.set(extra, positions.length);
  return { positions: p, indices: out, normals: computeVertexNormals(p, out) };
}

/** Rays of `vertices` vertices spread over the mesh, as the precompute traces them. */
function sampleRays(mesh: TriangleMesh, vertices: number, samples: number): { origins: Float64Array; normals: Float64Array; vertex: Int32Array; dirs: Float64Array[] } {
  const all: number[] = [];
  for (let v = 0; v < mesh.positions.length / 3; v++) if (mesh.normals[3 * v] !== 0 || mesh.normals[3 * v + 1] !== 0 || mesh.normals[3 * v + 2] !== 0) all.push(v);
  const step = all.length / vertices;
  const set = hammersleySet(samples);
  const rho = new Float64Array(2);
  const origins = new Float64Array(3 * vertices), normals = new Float64Array(3 * vertices), vertex = new Int32Array(vertices);
  const dirs = [new Float64Array(vertices * samples), new Float64Array(vertices * samples), new Float64Array(vertices * samples)];
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < mesh.positions.length; i++) { lo[i % 3] = Math.min(lo[i % 3], mesh.positions[i]); hi[i % 3] = Math.max(hi[i % 3], mesh.positions[i]); }
  const lift = ORIGIN_OFFSET * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  for (let i = 0; i < vertices; i++) {
    const v = all[Math.floor(i * step)];
    vertex[i] = v;
    const n = [mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]];
    for (let a = 0; a < 3; a++) { normals[3 * i + a] = n[a]; origins[3 * i + a] = mesh.positions[3 * v + a] + lift * n[a]; }
    vertexRotation(v, 0, rho);
    cosineHemisphereDirections(set, n[0], n[1], n[2], rho[0], rho[1],
      dirs[0].subarray(i * samples, (i + 1) * samples), dirs[1].subarray(i * samples, (i + 1) * samples), dirs[2].subarray(i * samples, (i + 1) * samples));
  }
  return { origins, normals, vertex, dirs };
}

async function throughput(log: (line: string) => void, bunny: TriangleMesh): Promise<void> {
  const threads = os.availableParallelism();
  const rayVertices = referencedVertices(bunny);
  log(`bunny: ${bunny.positions.length / 3} vertices (${rayVertices} referenced), ${bunny.indices.length / 3} triangles; ${threads} threads; load average before: ${os.loadavg().map((x) => fmt(x)).join(' ')}`);
  const bvh = buildBvh4(bunny.positions, bunny.indices);
  log(`Bvh4: ${bvh.nodeCount} nodes, depth ${bvh.depth}, ${fmt(bvhByteLength(bvh) / MB, 1)} MiB`);
  let perCore1024 = 0;
  for (const samples of [256, 1024]) {
    const pool = new NodeTransferPool(threads);
    const cpu0 = process.cpuUsage();
    const start = performance.now();
    await pool.compute(bunny, { bands: 3, samples, shadows: true });
    const wall = (performance.now() - start) / 1000;
    const used = process.cpuUsage(cpu0);
    const cpu = (used.user + used.system) / 1e6; // all threads of this process: the workers' work
    pool.dispose();
    const rays = rayVertices * samples;
    const total = rays / wall / 1e6;
    const perCore = total / threads;
    if (samples === 1024) perCore1024 = rays / cpu / 1e6;
    log(`shadowed, bands 3, ${samples} samples, NodeTransferPool(${threads}) cold (worker start + ${threads}× BVH build included): ` +
      `${fmt(wall)} s wall, ${fmt(total)} Mrays/s total, ${fmt(perCore)} Mrays/s per core` +
      (samples === 1024 ? `; target ${TARGET_SECONDS} s → ${fmt(wall / TARGET_SECONDS)}× the budget (${wall < TARGET_SECONDS ? 'met' : 'NOT met'})` : '') +
      `; process CPU ${fmt(cpu)} s (${fmt((100 * cpu) / (wall * threads), 0)} % of ${threads} cores) → ${fmt(rays / cpu / 1e6)} Mrays per CPU-second` +
      ` (the per-core rate on idle cores; projected wall on ${threads} idle cores ${fmt(cpu / threads)} s)`);
  }

  // Same rays through three-mesh-bvh raycastFirst and through our kernel, single thread.
  const subsetVertices = 300, samples = 1024;
  const rays = sampleRays(bunny, subsetVertices, samples);
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(bunny.positions.slice(), 3));
  geometry.setIndex(new BufferAttribute(bunny.indices.slice(), 1));
  const reference = new MeshBVH(geometry);
  const ray = new Ray();
  const cpuSeconds = (since: NodeJS.CpuUsage): number => { const u = process.cpuUsage(since); return (u.user + u.system) / 1e6; };
  // Each side runs once untimed (JIT warm-up), then timed in process CPU time, which a busy
  // machine inflates less than wall time (only this thread is running here).
  const runTheirs = (): number => {
    let hitCount = 0;
    for (let i = 0; i < subsetVertices; i++) {
      ray.origin.set(rays.origins[3 * i], rays.origins[3 * i + 1], rays.origins[3 * i + 2]);
      for (let k = i * samples; k < (i + 1) * samples; k++) {
        ray.direction.set(rays.dirs[0][k], rays.dirs[1][k], rays.dirs[2][k]);
        if (reference.raycastFirst(ray, DoubleSide, 1e-7, Infinity)) hitCount++;
      }
    }
    return hitCount;
  };
  const kernel = new OcclusionKernel(bvh);
  const open = new Uint8Array(samples);
  const runOurs = (): number => {
    let hitCount = 0;
    for (let i = 0; i < subsetVertices; i++) {
      open.fill(1);
      const s = i * samples;
      hitCount += samples - kernel.occlude({
        ox: rays.origins[3 * i], oy: rays.origins[3 * i + 1], oz: rays.origins[3 * i + 2],
        dirX: rays.dirs[0].subarray(s, s + samples), dirY: rays.dirs[1].subarray(s, s + samples), dirZ: rays.dirs[2].subarray(s, s + samples), count: samples,
        cullNormal: { x: rays.normals[3 * i], y: rays.normals[3 * i + 1], z: rays.normals[3 * i + 2] }, excludeVertex: rays.vertex[i],
      }, open);
    }
    return hitCount;
  };
  runTheirs();
  let c0 = process.cpuUsage();
  const theirHits = runTheirs();
  const theirs = (subsetVertices * samples) / cpuSeconds(c0) / 1e6;
  runOurs();
  c0 = process.cpuUsage();
  const ourHits = runOurs();
  const ours = (subsetVertices * samples) / cpuSeconds(c0) / 1e6;
  log(`same ${subsetVertices * samples} rays, one thread, per CPU-second: three-mesh-bvh raycastFirst ${fmt(theirs, 3)} Mrays/s (${fmt((100 * theirHits) / (subsetVertices * samples), 1)} % hit); ` +
    `our any-hit kernel ${fmt(ours, 3)} Mrays/s (${fmt((100 * ourHits) / (subsetVertices * samples), 1)} % hit; own faces excluded) → ${fmt(ours / theirs, 1)}×`);
  log(`precompute per CPU-second (1024 samples, all included) vs three-mesh-bvh: ${fmt(perCore1024 / theirs, 1)}×; vs Embree ~${EMBREE_MRAYS_PER_CORE} Mrays/s/core: ${fmt(perCore1024 / EMBREE_MRAYS_PER_CORE, 2)}×; kernel alone vs Embree: ${fmt(ours / EMBREE_MRAYS_PER_CORE, 2)}×`);
  log(`load average after: ${os.loadavg().map((x) => fmt(x)).join(' ')} (2 shared cores: other engineers' jobs may be running)`);
}

/** Child-process part: subdivide to ≥ 1M vertices, precompute, report memory as one JSON line. */
async function memoryChild(bands: number): Promise<void> {
  const subdivisionStart = performance.now();
  let mesh = loadBunny();
  while (mesh.positions.length / 3 < MEMORY_VERTICES) mesh = subdivide(mesh);
  const subdivisionSeconds = (performance.now() - subdivisionStart) / 1000;
  (globalThis as { gc?: () => void }).gc?.();
  const before = process.memoryUsage();
  let peakRss = before.rss, peakHeap = before.heapUsed, peakExternal = before.external + before.arrayBuffers;
  const timer = setInterval(() => {
    const m = process.memoryUsage();
    peakRss = Math.max(peakRss, m.rss);
    peakHeap = Math.max(peakHeap, m.heapUsed);
    peakExternal = Math.max(peakExternal, m.external + m.arrayBuffers);
  }, 25);
  const pool = new NodeTransferPool(os.availableParallelism());
  const cpuStart = process.cpuUsage();
  const start = performance.now();
  const transfer = await pool.compute(mesh, { bands, samples: MEMORY_SAMPLES, shadows: true });
  const seconds = (performance.now() - start) / 1000;
  const cpuUsed = process.cpuUsage(cpuStart);
  pool.dispose();
  clearInterval(timer);
  const meshBytes = mesh.positions.byteLength + mesh.normals.byteLength + mesh.indices.byteLength;
  console.log(JSON.stringify({
    vertices: mesh.positions.length / 3, triangles: mesh.indices.length / 3, bands, seconds, cpuSeconds: (cpuUsed.user + cpuUsed.system) / 1e6, subdivisionSeconds,
    meshBytes, transferBytes: transfer.byteLength, rssBefore: before.rss, peakRss, peakHeap, peakExternal,
    maxRss: process.resourceUsage().maxRSS * 1024,
  }));
}

async function memory(log: (line: string) => void): Promise<void> {
  for (const bands of [3, 8]) {
    const self = fileURLToPath(import.meta.url);
    const child = spawn(process.execPath, ['--expose-gc', '--import', 'tsx', self, '--memory-child', String(bands)], { stdio: ['ignore', 'pipe', 'inherit'] });
    let text = '';
    child.stdout.on('data', (d) => { text += d; });
    const code = await new Promise<number>((resolve) => child.on('close', (c) => resolve(c ?? 1)));
    const line = text.trim().split('\n').pop() ?? '';
    if (code !== 0 || !line.startsWith('{')) { log(`memory, ${bands} bands: child failed (exit ${code}) ${line}`); continue; }
    const r = JSON.parse(line);
    log(`memory, ${r.vertices} vertices / ${r.triangles} triangles (bunny ×3 midpoint subdivisions), ${bands} bands, ${MEMORY_SAMPLES} samples, ` +
      `${os.availableParallelism()} workers: precompute ${fmt(r.seconds, 1)} s wall, ${fmt(r.cpuSeconds, 1)} s CPU (subdivision before it ${fmt(r.subdivisionSeconds, 1)} s); transfer array ${fmt(r.transferBytes / MB, 0)} MiB, mesh ${fmt(r.meshBytes / MB, 0)} MiB; ` +
      `RSS ${fmt(r.rssBefore / MB, 0)} MiB before → peak ${fmt(r.peakRss / MB, 0)} MiB during precompute (+${fmt((r.peakRss - r.rssBefore) / MB, 0)} MiB; ` +
      `process maxRSS ${fmt(r.maxRss / MB, 0)} MiB), main-thread JS heap high-water ${fmt(r.peakHeap / MB, 0)} MiB, main-isolate ArrayBuffer high-water ${fmt(r.peakExternal / MB, 0)} MiB (allocated, not all resident)`);
  }
}

export async function prtBench(log: (line: string) => void): Promise<void> {
  const started = performance.now();
  await throughput(log, loadBunny());
  await memory(log);
  log(`prt bench total ${fmt((performance.now() - started) / 1000, 1)} s`);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const at = process.argv.indexOf('--memory-child');
  if (at >= 0) await memoryChild(Number(process.argv[at + 1]));
  else await prtBench((line) => console.log(line));
}
