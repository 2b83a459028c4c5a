// Per-vertex diffuse precomputed radiance transfer (Sloan, Kautz & Snyder, "Precomputed radiance
// transfer for real-time rendering in dynamic, low-frequency lighting environments", SIGGRAPH
// 2002, §5), without albedo:
//   Tᵢ(x) = (1/π) ∫_H V(x, ω) max(0, n·ω) Yᵢ(ω) dω.
// Importance-sampling ω with pdf cos θ / π cancels both the cosine and the 1/π:
//   Tᵢ ≈ (1/N) Σₖ V(x, ωₖ) Yᵢ(ωₖ),
// with ωₖ the vertex's randomised Hammersley directions (hemisphereSampling.ts) and V from
// any-hit shadow rays (occlusion.ts). With shadows off V ≡ 1 and this is a quadrature of the
// exact unshadowed transfer (cosineLobe.ts), which the tests use as the oracle.
//
// Self-occlusion: a ray starting exactly on the surface meets the vertex's own faces at t = 0,
// and float rounding then decides at random. Two measures, both cheap:
//  1. faces that have the vertex as a corner (its one-ring) are ignored — they meet the ray only
//     at its origin, or, at a concave vertex, graze it just above the interpolated tangent plane;
//  2. the ray origin is lifted along the normal by ORIGIN_OFFSET × the bounding-box diagonal, so
//     faces through coincident vertices (split seams) or in the vertex's tangent plane (flat
//     regions) lie strictly below the origin and are culled by the tangent-plane test.
// The lift is far below any feature size (1e-5 of the model), so real occluders are not missed.

import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import { buildBvh4 } from './buildBvh.ts';
import { boundsDiagonal, meshBounds } from '../mesh/meshBounds.ts';
import { OcclusionKernel, type OcclusionQuery } from './occlusion.ts';
import { SHAccumulator } from './shAccumulate.ts';
import { cosineHemisphereDirections, hammersleySet, vertexRotation, type HammersleySet } from './hemisphereSampling.ts';
import { abortError, validateTransferOptions, type TransferOptions } from './transferOptions.ts';

export type { TransferOptions } from './transferOptions.ts';

/** Ray-origin lift along the normal, as a fraction of the bounding-box diagonal. */
export const ORIGIN_OFFSET = 1e-5;

/** A mesh prepared for repeated transfer computations (the hierarchy is built on first need). */
export interface TransferContext {
  readonly mesh: TriangleMesh;
  /** Ray-origin lift in model units. */
  readonly originOffset: number;
  kernel: OcclusionKernel | undefined;
}

function validateMesh(mesh: TriangleMesh): void {
  if (!mesh || !(mesh.positions instanceof Float32Array) || !(mesh.normals instanceof Float32Array) || !(mesh.indices instanceof Uint32Array)) {
    throw new Error('prt: mesh must have Float32Array positions and normals and Uint32Array indices');
  }
  if (mesh.positions.length % 3 !== 0) throw new Error(`prt: mesh positions length ${mesh.positions.length} is not a multiple of 3`);
  if (mesh.normals.length !== mesh.positions.length) throw new Error(`prt: mesh has ${mesh.normals.length / 3} normals for ${mesh.positions.length / 3} vertices`);
  if (mesh.indices.length % 3 !== 0) throw new Error(`prt: mesh index count ${mesh.indices.length} is not a multiple of 3`);
}

export function createTransferContext(mesh: TriangleMesh): TransferContext {
  validateMesh(mesh);
  return { mesh, originOffset: ORIGIN_OFFSET * boundsDiagonal(meshBounds(mesh)), kernel: undefined };
}

/** The occlusion kernel of a context, building its hierarchy on first use. */
export function contextKernel(context: TransferContext): OcclusionKernel {
  if (!context.kernel) context.kernel = new OcclusionKernel(buildBvh4(context.mesh.positions, context.mesh.indices));
  return context.kernel;
}

const hammersleyCache = new Map<number, HammersleySet>();
function cachedHammersley(count: number): HammersleySet {
  let set = hammersleyCache.get(count);
  if (!set) {
    if (hammersleyCache.size > 8) hammersleyCache.clear();
    set = hammersleySet(count);
    hammersleyCache.set(count, set);
  }
  return set;
}

/**
 * Transfer of the vertices [range.start, range.end) (all by default): (end − start)·bands²
 * floats, vertex-major. `progress(verticesDone)` is called now and then and at the end;
 * returning false cancels with an Error named 'AbortError'.
 */
export function computeTransfer(
  mesh: TriangleMesh,
  options: TransferOptions,
  range?: { start: number; end: number },
  progress?: (verticesDone: number) => boolean | void,
): Float32Array {
  validateTransferOptions(options);
  return computeTransferWithContext(createTransferContext(mesh), options, range, progress);
}

export function computeTransferWithContext(
  context: TransferContext,
  options: TransferOptions,
  range?: { start: number; end: number },
  progress?: (verticesDone: number) => boolean | void,
): Float32Array {
  const { bands, samples, shadows, seed } = validateTransferOptions(options);
  const { mesh, originOffset } = context;
  const vertexTotal = mesh.positions.length / 3;
  const start = range?.start ?? 0, end = range?.end ?? vertexTotal;
  if (!Number.isInteger(start) || !Number.isInteger(end) || start < 0 || end > vertexTotal || start > end) {
    throw new Error(`prt: vertex range [${start}, ${end}) is not inside [0, ${vertexTotal})`);
  }
  const n = bands * bands;
  const out = new Float32Array((end - start) * n);
  const kernel = shadows && mesh.indices.length > 0 ? contextKernel(context) : undefined;
  const set = cachedHammersley(samples);
  const dirX = new Float64Array(samples), dirY = new Float64Array(samples), dirZ = new Float64Array(samples);
  const open = new Uint8Array(samples);
  const visibleX = new Float64Array(samples), visibleY = new Float64Array(samples), visibleZ = new Float64Array(samples);
  const projector = new SHAccumulator();
  const sum = new Float64Array(n);
  const rho = new Float64Array(2);
  const cullNormal = { x: 0, y: 0, z: 1 };
  const query: OcclusionQuery = { ox: 0, oy: 0, oz: 0, dirX, dirY, dirZ, count: samples, cullNormal, excludeVertex: -1 };
  const positions = mesh.positions, normals = mesh.normals;
  // Report about every 32k rays, so a cancel is noticed within milliseconds.
  const reportEvery = Math.max(1, Math.floor(32768 / samples));
  const inverseCount = 1 / samples;

  for (let v = start; v < end; v++) {
    if (progress && (v - start) % reportEvery === 0 && v > start && progress(v - start) === false) throw abortError();
    let nx = normals[3 * v], ny = normals[3 * v + 1], nz = normals[3 * v + 2];
    const length = Math.sqrt(nx * nx + ny * ny + nz * nz);
    if (!(length > 0)) continue; // unreferenced vertex: transfer stays zero
    nx /= length; ny /= length; nz /= length;
    vertexRotation(v, seed, rho);
    cosineHemisphereDirections(set, nx, ny, nz, rho[0], rho[1], dirX, dirY, dirZ);
    open.fill(1);
    if (kernel) {
      query.ox = positions[3 * v] + originOffset * nx;
      query.oy = positions[3 * v + 1] + originOffset * ny;
      query.oz = positions[3 * v + 2] + originOffset * nz;
      cullNormal.x = nx; cullNormal.y = ny; cullNormal.z = nz;
      query.excludeVertex = v;
      kernel.occlude(query, open);
    }
    sum.fill(0);
    let visible = 0;
    for (let k = 0; k < samples; k++) {
      if (open[k] === 0) continue;
      visibleX[visible] = dirX[k]; visibleY[visible] = dirY[k]; visibleZ[visible] = dirZ[k];
      visible++;
    }
    projector.accumulate(bands, visibleX, visibleY, visibleZ, visible, sum);
    const o = (v - start) * n;
    for (let i = 0; i < n; i++) out[o + i] = sum[i] * inverseCount;
  }
  if (progress && progress(end - start) === false) throw abortError();
  return out;
}
