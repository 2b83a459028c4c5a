// Specular radiance towards an eye — the forward model the design inverts and the viewport
// reproduces (formulas in specularLobe.ts). Per vertex x with unit normal n:
//   v = (e − x)/|e − x|,  μ = n·v,  S = 0 if μ ≤ 0,
//   r = 2μ n − v (reflect(−v, n)),  r_d = R⁻¹ r (R the session rotation: the shown lighting is
//   L′(ω) = L(R⁻¹ω), so the design-frame cube is read along R⁻¹ r),
//   S = k_s ⊙ g(μ) ⊙ Σ_u K(r_d · d_u) E_u   (the source list of specularSources.ts),
// plus, for a coupled design, the lobe's view of its SH part (SpecularLighting.glossy).
// Environment lighting has no visibility term here (as in real-time cube-map shading).

import type { Vec3 } from '../math/geometry.ts';
import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import type { CubeMap } from './CubeMap.ts';
import type { SpecularMaterial } from './SpecularMaterial.ts';
import { lobeKernel, viewScaleFunction } from './specularLobe.ts';
import { prefilteredRadiance, specularSources, type SpecularSources } from './specularSources.ts';
import { IDENTITY_QUATERNION, isIdentityQuaternion, rotateVector, type QuaternionLike } from '../rotation/quaternion.ts';
import { addGlossy, lobeBandFactors, lobeViewOfSH, type GlossySH } from './lobeBandFactors.ts';

/**
 * Mirror direction of the unit view vector v (surface → eye) about unit n: r = 2(n·v)n − v,
 * written to out; returns μ = n·v (the caller treats μ ≤ 0 as unlit).
 */
export function mirrorDirection(nx: number, ny: number, nz: number, vx: number, vy: number, vz: number, out: Float64Array | number[]): number {
  const mu = nx * vx + ny * vy + nz * vz;
  out[0] = 2 * mu * nx - vx;
  out[1] = 2 * mu * ny - vy;
  out[2] = 2 * mu * nz - vz;
  return mu;
}

/**
 * View vector, μ and design-frame mirror direction of vertex `v` seen from `eye`: writes
 * r_d into out and returns μ, or 0 where the vertex cannot be lit (no normal, eye on it or
 * behind it).
 */
export function vertexMirror(mesh: TriangleMesh, v: number, eye: Vec3, rotation: QuaternionLike | null, out: Float64Array): number {
  const { positions: p, normals: n } = mesh;
  return pointMirror(p[3 * v], p[3 * v + 1], p[3 * v + 2], n[3 * v], n[3 * v + 1], n[3 * v + 2], eye, rotation, out);
}

/** vertexMirror of a surface point at (px, py, pz) with normal (nx, ny, nz) (not necessarily unit). */
export function pointMirror(px: number, py: number, pz: number, nx: number, ny: number, nz: number, eye: Vec3, rotation: QuaternionLike | null, out: Float64Array): number {
  const nl = Math.hypot(nx, ny, nz);
  if (!(nl > 0)) return 0;
  nx /= nl; ny /= nl; nz /= nl;
  let vx = eye[0] - px, vy = eye[1] - py, vz = eye[2] - pz;
  const vl = Math.hypot(vx, vy, vz);
  if (!(vl > 0)) return 0;
  vx /= vl; vy /= vl; vz /= vl;
  const mu = mirrorDirection(nx, ny, nz, vx, vy, vz, out);
  if (!(mu > 0)) return 0;
  if (rotation) rotateVector(rotation, out[0], out[1], out[2], out, true);
  return mu;
}

/**
 * V·3 specular radiance towards `eye` from a source list (see the header), plus the lobe's view of
 * an SH part when `glossy` is given (SpecularLighting.glossy, design frame).
 */
export function specularRadianceFromSources(mesh: TriangleMesh, sources: SpecularSources, material: SpecularMaterial, eye: Vec3,
  rotation: QuaternionLike = IDENTITY_QUATERNION, glossy?: GlossySH): Float32Array {
  const count = mesh.positions.length / 3;
  const out = new Float32Array(3 * count);
  if (sources.count === 0 && !glossy) return out;
  const y = glossy ? new Float64Array(glossy.bands * glossy.bands) : null;
  const kernel = lobeKernel(material);
  const viewScale = viewScaleFunction(material);
  const ks = material.specular;
  const q = isIdentityQuaternion(rotation) ? null : rotation;
  const r = new Float64Array(3);
  const radiance = new Float64Array(3);
  for (let v = 0; v < count; v++) {
    const mu = vertexMirror(mesh, v, eye, q, r);
    if (mu === 0) continue;
    prefilteredRadiance(sources, kernel, r[0], r[1], r[2], radiance);
    if (glossy && y) addGlossy(glossy, r[0], r[1], r[2], radiance, y);
    const g = viewScale(mu);
    out[3 * v] = ks[0] * g * radiance[0];
    out[3 * v + 1] = ks[1] * g * radiance[1];
    out[3 * v + 2] = ks[2] * g * radiance[2];
  }
  return out;
}

/** V·3 specular radiance towards `eye` of the design-frame `cube` shown with `rotation`. */
export function specularRadianceTowardEye(mesh: TriangleMesh, cube: CubeMap, material: SpecularMaterial, eye: Vec3, rotation: QuaternionLike = IDENTITY_QUATERNION): Float32Array {
  return specularRadianceFromSources(mesh, specularSources(cube, material), material, eye, rotation);
}

/**
 * V·3 highlight towards `eye` from an SH light given as lighting.json has it (coefficient-major RGB,
 * the frame the viewer sees; tests check `shade` against it):
 * S = k_s ⊙ g(μ) ⊙ Σᵢ K̂_{l(i)} cᵢ Yᵢ(r) — the lobe's view of it by Funk–Hecke (lobeBandFactors.ts),
 * the SH part of a coupled design's environment seen in its highlights.
 */
export function specularRadianceFromSH(mesh: TriangleMesh, sh: { bands: number; coefficients: ArrayLike<number> }, material: SpecularMaterial, eye: Vec3): Float32Array {
  const count = mesh.positions.length / 3;
  const out = new Float32Array(3 * count);
  const factors = lobeBandFactors(lobeKernel(material), sh.bands);
  const viewScale = viewScaleFunction(material);
  const ks = material.specular;
  const r = new Float64Array(3), radiance = new Float64Array(3);
  for (let v = 0; v < count; v++) {
    const mu = vertexMirror(mesh, v, eye, null, r);
    if (mu === 0) continue;
    lobeViewOfSH(factors, sh.coefficients, sh.bands, r, 1, radiance);
    const g = viewScale(mu);
    for (let c = 0; c < 3; c++) out[3 * v + c] = ks[c] * g * radiance[c];
  }
  return out;
}
