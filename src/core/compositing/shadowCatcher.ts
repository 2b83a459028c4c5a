// The shadow catcher: an invisible ground plane under the model that darkens the photograph where
// the model shadows it — differential rendering (Debevec, "Rendering synthetic objects into real
// scenes", SIGGRAPH 1998) with the design's own light. The plate already shows the real ground lit
// by the real scene; what the model changes is the ratio of the irradiance the ground receives with
// the model to what it received without it,
//   r(x) = E_shadowed(x) / E_unshadowed(x) = (T_s(x) · L) / (T_u · L),
// T_s the ground vertex's shadowed transfer with the model as occluder (the same PRT as the
// model's own, src/core/prt) and T_u the open plane's (the clamped cosine lobe of its normal,
// cosineLobe.ts). The plate's linear radiance under the model is multiplied by r, clamped to 0…1
// (the model can only take light away from the ground: its own interreflection onto it is not
// modelled).

import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import { boundsDiagonal, meshBounds } from '../mesh/meshBounds.ts';
import { planeGrid } from '../mesh/primitives.ts';
import { computeTransferWithContext, createTransferContext, type TransferOptions } from '../prt/computeTransfer.ts';
import { unshadowedTransfer } from '../sh/cosineLobe.ts';

export interface GroundPlaneOptions {
  /** Height of the ground above the model's lowest point (y, model units; default 0). */
  height?: number;
  /** Tilt of the ground, degrees: +Y turned by `roll` about Z, then by `pitch` about X (default level). */
  pitch?: number;
  roll?: number;
  /** Half the plane's side, in bounding-sphere radii of the model (default 3). */
  extent?: number;
  /** Quads along a side (default 48). */
  cells?: number;
}

/** The ground's unit normal for a tilt (degrees): R_x(pitch) · R_z(roll) · +Y. */
export function groundNormal(pitch = 0, roll = 0): [number, number, number] {
  const p = pitch * Math.PI / 180, r = roll * Math.PI / 180;
  return [-Math.sin(r), Math.cos(r) * Math.cos(p), Math.cos(r) * Math.sin(p)];
}

/**
 * A square grid under the model, normals all `groundNormal(pitch, roll)` (the ground, seen from
 * above): the level grid centred under the model's box, at `height` above its lowest point, turned
 * by the tilt about that centre point.
 */
export function groundPlane(model: TriangleMesh, options: GroundPlaneOptions = {}): TriangleMesh {
  const bounds = meshBounds(model), { lo, hi } = bounds;
  if (!(lo[0] <= hi[0])) throw new RangeError('shadow catcher: the model has no vertices');
  const radius = Math.max(1e-9, boundsDiagonal(bounds) / 2);
  const grid = planeGrid(2 * (options.extent ?? 3) * radius, options.cells ?? 48);
  const centre = [(lo[0] + hi[0]) / 2, lo[1] + (options.height ?? 0), (lo[2] + hi[2]) / 2];
  const pitch = (options.pitch ?? 0) * Math.PI / 180, roll = (options.roll ?? 0) * Math.PI / 180;
  const cp = Math.cos(pitch), sp = Math.sin(pitch), cr = Math.cos(roll), sr = Math.sin(roll);
  const positions = new Float32Array(grid.positions.length);
  for (let v = 0; v < positions.length / 3; v++) {
    // The level grid point (x, 0, z) about the centre, through R_z(roll) then R_x(pitch).
    const x = grid.positions[3 * v], z = grid.positions[3 * v + 2];
    const rx = cr * x, ry = sr * x;
    positions[3 * v] = centre[0] + rx;
    positions[3 * v + 1] = centre[1] + cp * ry - sp * z;
    positions[3 * v + 2] = centre[2] + sp * ry + cp * z;
  }
  const [nx, ny, nz] = groundNormal(options.pitch, options.roll);
  const normals = new Float32Array(positions.length);
  for (let v = 0; v < positions.length / 3; v++) { normals[3 * v] = nx; normals[3 * v + 1] = ny; normals[3 * v + 2] = nz; }
  return { positions, normals, indices: grid.indices };
}

/**
 * The ground's shadowed transfer (vertex-major, bands² a vertex), the model as occluder: the PRT of
 * the model and the plane together, for the plane's vertices only.
 */
export function groundTransfer(model: TriangleMesh, ground: TriangleMesh, options: TransferOptions): Float32Array {
  const V = model.positions.length / 3, G = ground.positions.length / 3;
  const positions = new Float32Array(3 * (V + G)), normals = new Float32Array(3 * (V + G));
  positions.set(model.positions);
  positions.set(ground.positions, 3 * V);
  normals.set(model.normals);
  normals.set(ground.normals, 3 * V);
  const indices = new Uint32Array(model.indices.length + ground.indices.length);
  indices.set(model.indices);
  for (let k = 0; k < ground.indices.length; k++) indices[model.indices.length + k] = ground.indices[k] + V;
  return computeTransferWithContext(createTransferContext({ positions, normals, indices }), { ...options, shadows: true }, { start: V, end: V + G });
}

/**
 * r = (T_s · L) / (T_u · L) per ground vertex and channel (RGB, clamped to 0…1; 1 where the open
 * ground receives no light), for the lighting's SH coefficients (coefficient-major RGB, `bands`).
 * `stride`: the transfer's coefficients a vertex (default bands²; more when it was computed at
 * more bands — its first bands² are those of `bands` bands).
 */
export function shadowRatio(transfer: Float32Array, bands: number, coefficients: ArrayLike<number>, normal: readonly [number, number, number] = [0, 1, 0], stride = bands * bands): Float32Array {
  const n = bands * bands;
  if (stride < n) throw new RangeError(`shadow catcher: ${stride} transfer coefficients a vertex for ${bands} bands`);
  const open = new Float64Array(n);
  unshadowedTransfer(bands, normal[0], normal[1], normal[2], open);
  const unshadowed = [0, 0, 0];
  for (let i = 0; i < n; i++) for (let c = 0; c < 3; c++) unshadowed[c] += open[i] * coefficients[3 * i + c];
  const count = transfer.length / stride;
  const out = new Float32Array(3 * count);
  for (let v = 0; v < count; v++) {
    for (let c = 0; c < 3; c++) {
      let shadowed = 0;
      for (let i = 0; i < n; i++) shadowed += transfer[v * stride + i] * coefficients[3 * i + c];
      out[3 * v + c] = unshadowed[c] > 0 ? Math.min(1, Math.max(0, shadowed / unshadowed[c])) : 1;
    }
  }
  return out;
}
