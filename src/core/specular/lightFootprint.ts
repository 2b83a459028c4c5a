// The light one painted point places in the cube map: a small smooth disc around its mirror
// direction ℓ, of angular radius δ tied to the lobe (paper §4.2: "a shininess parameter … is
// used to determine the size of the light source"), so shininess 10, 20, 50 give visibly
// different lights. Its radiance profile is the bump b(ω) = (1 − t)² for
// t = (1 − ω·ℓ)/(1 − cos δ) < 1 (0 outside), normalised on the texels so that Σ_u Ω_u b̂_u = 1:
// a light of intensity w has radiant power ∫ L dω = w exactly, whatever the cube's size.

import type { SpecularLobe } from './SpecularMaterial.ts';
import { cubeTexelDirections, directionToFace, faceSolidAngles, texelAngle, texelIndex } from './CubeMap.ts';
import { seamlessTexelIndex } from './cubeSampling.ts';
import { lobeHalfMaxAngle } from './specularLobe.ts';

/** Footprint radius as a fraction of the lobe's half-maximum angle. */
export const FOOTPRINT_FRACTION = 0.25;
/** … but never narrower than this many face-centre texels, so a light is never a lone texel. */
export const MIN_FOOTPRINT_TEXELS = 1.5;

export function footprintRadius(faceSize: number, lobe: SpecularLobe): number {
  return Math.max(FOOTPRINT_FRACTION * lobeHalfMaxAngle(lobe), MIN_FOOTPRINT_TEXELS * texelAngle(faceSize));
}

export interface LightFootprint {
  /** Full-resolution texel indices (texelIndex order). */
  texels: Int32Array;
  /** b̂ at those texels: radiance per unit of light intensity (Σ Ω b̂ = 1). */
  radiance: Float64Array;
}

const BOUNDARY_SAMPLES = 64;
/** cos, sin of the boundary sample angles 2πk/64. */
const CIRCLE = (() => {
  const t = new Float64Array(2 * BOUNDARY_SAMPLES);
  for (let k = 0; k < BOUNDARY_SAMPLES; k++) {
    const a = (2 * Math.PI * k) / BOUNDARY_SAMPLES;
    t[2 * k] = Math.cos(a);
    t[2 * k + 1] = Math.sin(a);
  }
  return t;
})();
const FACE_AXES = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]];
// (sc, tc) = (d·U / d·A, d·V / d·A) per face, from the selection table of CubeMap.ts.
const FACE_U = [[0, 0, -1], [0, 0, 1], [1, 0, 0], [1, 0, 0], [1, 0, 0], [-1, 0, 0]];
const FACE_V = [[0, -1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1], [0, -1, 0], [0, -1, 0]];

// Scratch for the footprint being built (grown as needed); the result is copied out of it.
const samples = new Float64Array(3 * (BOUNDARY_SAMPLES + 1));
let scratchTexels = new Int32Array(256);
let scratchWeights = new Float64Array(256);

/**
 * The footprint of a light along unit ℓ = (x, y, z) with radius δ on a size-N cube. Texels are
 * looked for in each face's bounding box of the disc's boundary (64 points) and centre
 * projected onto that face, widened by a texel.
 */
export function lightFootprint(faceSize: number, x: number, y: number, z: number, radius: number): LightFootprint {
  const n = faceSize;
  const cosRadius = Math.cos(radius);
  const oneMinusCos = 1 - cosRadius;
  const dirs = cubeTexelDirections(n);
  const omega = faceSolidAngles(n);
  // Orthonormal e1, e2 ⟂ ℓ for the boundary circle.
  const ax = Math.abs(x) < 0.9 ? 1 : 0, ay = ax ? 0 : 1;
  let e1x = ay * z, e1y = -ax * z, e1z = ax * y - ay * x; // (ax, ay, 0) × ℓ
  const l1 = Math.hypot(e1x, e1y, e1z);
  e1x /= l1; e1y /= l1; e1z /= l1;
  const e2x = y * e1z - z * e1y, e2y = z * e1x - x * e1z, e2z = x * e1y - y * e1x;
  const sinRadius = Math.sin(radius);
  samples[0] = x; samples[1] = y; samples[2] = z;
  for (let k = 0; k < BOUNDARY_SAMPLES; k++) {
    const c = CIRCLE[2 * k] * sinRadius, s = CIRCLE[2 * k + 1] * sinRadius;
    samples[3 * (k + 1)] = cosRadius * x + c * e1x + s * e2x;
    samples[3 * (k + 1) + 1] = cosRadius * y + c * e1y + s * e2y;
    samples[3 * (k + 1) + 2] = cosRadius * z + c * e1z + s * e2z;
  }
  let count = 0;
  let norm = 0;
  const margin = 2 / n;
  for (let f = 0; f < 6; f++) {
    const A = FACE_AXES[f], U = FACE_U[f], V = FACE_V[f];
    let minS = Infinity, maxS = -Infinity, minT = Infinity, maxT = -Infinity;
    let touches = false;
    for (let k = 0; k <= BOUNDARY_SAMPLES; k++) {
      const sx = samples[3 * k], sy = samples[3 * k + 1], sz = samples[3 * k + 2];
      const da = sx * A[0] + sy * A[1] + sz * A[2];
      if (da <= 0) continue;
      const sc = (sx * U[0] + sy * U[1] + sz * U[2]) / da;
      const tc = (sx * V[0] + sy * V[1] + sz * V[2]) / da;
      if (Math.abs(sc) <= 1 + margin && Math.abs(tc) <= 1 + margin) touches = true;
      if (sc < minS) minS = sc;
      if (sc > maxS) maxS = sc;
      if (tc < minT) minT = tc;
      if (tc > maxT) maxT = tc;
    }
    if (!touches) continue;
    const i0 = Math.max(0, Math.floor(((Math.max(-1, minS) + 1) / 2) * n) - 1);
    const i1 = Math.min(n - 1, Math.floor(((Math.min(1, maxS) + 1) / 2) * n) + 1);
    const j0 = Math.max(0, Math.floor(((Math.max(-1, minT) + 1) / 2) * n) - 1);
    const j1 = Math.min(n - 1, Math.floor(((Math.min(1, maxT) + 1) / 2) * n) + 1);
    for (let j = j0; j <= j1; j++) {
      for (let i = i0; i <= i1; i++) {
        const t = texelIndex(n, f, i, j);
        const c = dirs[3 * t] * x + dirs[3 * t + 1] * y + dirs[3 * t + 2] * z;
        if (c <= cosRadius) continue;
        const u = 1 - (1 - c) / oneMinusCos;
        const b = u * u;
        if (count === scratchTexels.length) {
          const texels = new Int32Array(2 * count), weights = new Float64Array(2 * count);
          texels.set(scratchTexels); weights.set(scratchWeights);
          scratchTexels = texels; scratchWeights = weights;
        }
        scratchTexels[count] = t;
        scratchWeights[count] = b;
        count++;
        norm += b * omega[j * n + i];
      }
    }
  }
  if (!(norm > 0)) {
    // Cannot happen for radius ≥ MIN_FOOTPRINT_TEXELS texels (footprintRadius); a caller's bug.
    throw new RangeError(`specular: light footprint of radius ${radius} rad holds no texel centre on a ${n}² cube`);
  }
  const radiance = new Float64Array(count);
  for (let q = 0; q < count; q++) radiance[q] = scratchWeights[q] / norm;
  return { texels: scratchTexels.slice(0, count), radiance };
}

export interface SourceFootprint {
  /** Source-level texel indices. */
  texels: Int32Array;
  /** Share of the light's power in each (Σ = 1). */
  fractions: Float64Array;
}

// Scratch for sourceFootprint: the list position of each source texel seen so far (−1: none).
let parentSlot = new Int32Array(0);
let parentTexels = new Int32Array(64);
let parentShares = new Float64Array(64);

/** The footprint on the size-M source level: per source texel, Σ over its children of Ω_c b̂_c. */
export function sourceFootprint(footprint: LightFootprint, faceSize: number, levelSize: number): SourceFootprint {
  const factor = faceSize / levelSize;
  const n = faceSize;
  const omega = faceSolidAngles(n);
  const levelTexels = 6 * levelSize * levelSize;
  if (parentSlot.length < levelTexels) parentSlot = new Int32Array(levelTexels).fill(-1);
  let count = 0;
  for (let k = 0; k < footprint.texels.length; k++) {
    const t = footprint.texels[k];
    const f = Math.floor(t / (n * n));
    const rem = t - f * n * n;
    const j = Math.floor(rem / n), i = rem - j * n;
    const parent = texelIndex(levelSize, f, Math.floor(i / factor), Math.floor(j / factor));
    let slot = parentSlot[parent];
    if (slot < 0) {
      if (count === parentTexels.length) {
        const texels = new Int32Array(2 * count), shares = new Float64Array(2 * count);
        texels.set(parentTexels); shares.set(parentShares);
        parentTexels = texels; parentShares = shares;
      }
      slot = count++;
      parentSlot[parent] = slot;
      parentTexels[slot] = parent;
      parentShares[slot] = 0;
    }
    parentShares[slot] += omega[rem] * footprint.radiance[k];
  }
  for (let q = 0; q < count; q++) parentSlot[parentTexels[q]] = -1;
  return { texels: parentTexels.slice(0, count), fractions: parentShares.slice(0, count) };
}

const faceST = new Float64Array(3);

/**
 * The light of many painted points (a cell of mirror directions, mirrorCells.ts) on the source
 * level: its power shared bilinearly among the four source texels whose centres surround ℓ (as a
 * cube texture lookup would read it, seamless across face edges; at a cube corner the three
 * texels there share it). The shading sums over source texels, so this light is where ℓ is,
 * continuously, at a quarter of the cost of a footprint's dozen texels.
 */
export function bilinearSourceFootprint(levelSize: number, x: number, y: number, z: number): SourceFootprint {
  directionToFace(x, y, z, faceST);
  const face = faceST[0];
  const u = faceST[1] * levelSize - 0.5, v = faceST[2] * levelSize - 0.5;
  const i0 = Math.floor(u), j0 = Math.floor(v);
  const fu = u - i0, fv = v - j0;
  const corners = [
    [i0, j0, (1 - fu) * (1 - fv)], [i0 + 1, j0, fu * (1 - fv)],
    [i0, j0 + 1, (1 - fu) * fv], [i0 + 1, j0 + 1, fu * fv],
  ];
  const texels: number[] = [], shares: number[] = [];
  let sum = 0;
  for (const [i, j, w] of corners) {
    if (w === 0) continue;
    const t = seamlessTexelIndex(levelSize, face, i, j);
    if (t < 0) continue;
    const at = texels.indexOf(t);
    if (at >= 0) shares[at] += w;
    else { texels.push(t); shares.push(w); }
    sum += w;
  }
  return { texels: Int32Array.from(texels), fractions: Float64Array.from(shares, (w) => w / sum) };
}

/**
 * A full-resolution picture of a source-level light: each source texel's share spread over its
 * children with the bump of the header, of radius `radius` about ℓ (the whole texel evenly where
 * the bump misses every child centre), so that Σ over the children of Ω b̂ is the share. Only
 * the source-level sums matter to the shading; this is what exports and the cube view show.
 */
export function sourceLightPicture(source: SourceFootprint, faceSize: number, levelSize: number, x: number, y: number, z: number, radius: number): LightFootprint {
  const n = faceSize, factor = faceSize / levelSize;
  const dirs = cubeTexelDirections(n);
  const omega = faceSolidAngles(n);
  const cosRadius = Math.cos(radius), oneMinusCos = 1 - cosRadius;
  const texels: number[] = [], radiance: number[] = [];
  for (let q = 0; q < source.texels.length; q++) {
    const t = source.texels[q];
    const f = Math.floor(t / (levelSize * levelSize));
    const rest = t - f * levelSize * levelSize;
    const pj = Math.floor(rest / levelSize), pi = rest - pj * levelSize;
    const start = texels.length;
    let norm = 0;
    for (let j = pj * factor; j < (pj + 1) * factor; j++) {
      for (let i = pi * factor; i < (pi + 1) * factor; i++) {
        const c = texelIndex(n, f, i, j);
        const cos = dirs[3 * c] * x + dirs[3 * c + 1] * y + dirs[3 * c + 2] * z;
        if (cos <= cosRadius) continue;
        const u = 1 - (1 - cos) / oneMinusCos;
        texels.push(c);
        radiance.push(u * u);
        norm += u * u * omega[j * n + i];
      }
    }
    if (!(norm > 0)) {
      for (let j = pj * factor; j < (pj + 1) * factor; j++) {
        for (let i = pi * factor; i < (pi + 1) * factor; i++) {
          texels.push(texelIndex(n, f, i, j));
          radiance.push(1);
          norm += omega[j * n + i];
        }
      }
    }
    const scale = source.fractions[q] / norm;
    for (let k = start; k < texels.length; k++) radiance[k] *= scale;
  }
  return { texels: Int32Array.from(texels), radiance: Float64Array.from(radiance) };
}
