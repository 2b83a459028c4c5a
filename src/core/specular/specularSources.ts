// From a specular cube map to what shading sums over, and the prefiltered radiance P(r).
//
// The shading integral P(r) = ∫ L(ω) K(r·ω) dω (specularLobe.ts) is evaluated on the "source
// level" of the cube: the mip level whose texels are at most a quarter of the lobe's
// half-maximum angle across, with each texel's power E_u = Ω_u L_u = Σ over its children of
// Ω_c L_c (cubeTexelPower), placed at the texel's centre direction d_u:
//   P(r) = Σ_u K(r · d_u) E_u.
// This midpoint rule is the definition the design inverts and the viewport must reproduce (the
// GLSL port sums the same list, or samples a cube prefiltered at its texel centres with
// prefilterCube — an approximation of this sum by bilinear interpolation). Only texels with
// power are listed, so a cube of a few painted lights is a short list.

import { addGlossy, type GlossySH } from './lobeBandFactors.ts';
import type { SpecularLobe } from './SpecularMaterial.ts';
import { cubeTexelDirections, createCubeMap, faceSolidAngles, faceDirection, type CubeMap } from './CubeMap.ts';
import { cubeTexelPower } from './cubeLayouts.ts';
import { lobeHalfMaxAngle, lobeKernel, type LobeKernel } from './specularLobe.ts';

/** Source texels across the lobe's half-maximum angle (see the header). */
export const SOURCE_TEXELS_PER_HALF_MAX = 4;

/**
 * Face size of the source level for a lobe: the coarsest level N/2ᵏ whose face-centre texel
 * angle 2·atan(1/M) is at most half-max/4, i.e. M ≥ 1/tan(half-max/8); the full face size if
 * even that is too coarse (then lobes sharper than the cube's texels alias: use a larger cube).
 */
export function sourceLevelSize(faceSize: number, lobe: SpecularLobe): number {
  const needed = 1 / Math.tan(lobeHalfMaxAngle(lobe) / (2 * SOURCE_TEXELS_PER_HALF_MAX));
  let m = faceSize;
  while (m % 2 === 0 && m / 2 >= needed) m /= 2;
  return m;
}

/** The face size (a power of two from `minimum` up to 512) whose source level resolves the lobe. */
export function recommendedFaceSize(lobe: SpecularLobe, minimum = 128): number {
  const needed = 1 / Math.tan(lobeHalfMaxAngle(lobe) / (2 * SOURCE_TEXELS_PER_HALF_MAX));
  let n = minimum;
  while (n < needed && n < 512) n *= 2;
  return n;
}

export interface SpecularSources {
  /** Face size of the source level. */
  levelSize: number;
  count: number;
  /** Unit texel-centre directions d_u (design frame), 3 per source. */
  directions: Float64Array;
  /** Power E_u = Ω_u L_u per source, RGB. */
  power: Float64Array;
}

/** The source level of `cube` for a lobe, as the list of its texels that carry power. */
export function specularSources(cube: CubeMap, lobe: SpecularLobe): SpecularSources {
  const levelSize = sourceLevelSize(cube.size, lobe);
  const power = cubeTexelPower(cube, levelSize);
  const dirs = cubeTexelDirections(levelSize);
  const total = 6 * levelSize * levelSize;
  let count = 0;
  for (let t = 0; t < total; t++) if (power[3 * t] !== 0 || power[3 * t + 1] !== 0 || power[3 * t + 2] !== 0) count++;
  const directions = new Float64Array(3 * count);
  const listed = new Float64Array(3 * count);
  let k = 0;
  for (let t = 0; t < total; t++) {
    if (power[3 * t] === 0 && power[3 * t + 1] === 0 && power[3 * t + 2] === 0) continue;
    for (let c = 0; c < 3; c++) {
      directions[3 * k + c] = dirs[3 * t + c];
      listed[3 * k + c] = power[3 * t + c];
    }
    k++;
  }
  return { levelSize, count, directions, power: listed };
}

/** P(r) = Σ_u K(r·d_u) E_u for a unit design-frame direction r, RGB into out[offset…]. */
export function prefilteredRadiance(sources: SpecularSources, lobe: SpecularLobe | LobeKernel, x: number, y: number, z: number, out: Float32Array | Float64Array | number[], offset = 0): void {
  const kernel = typeof lobe === 'function' ? lobe : lobeKernel(lobe);
  const { count, directions: d, power: e } = sources;
  let r = 0, g = 0, b = 0;
  for (let u = 0; u < count; u++) {
    const c = x * d[3 * u] + y * d[3 * u + 1] + z * d[3 * u + 2];
    if (c <= 0) continue;
    const k = kernel(c);
    r += k * e[3 * u];
    g += k * e[3 * u + 1];
    b += k * e[3 * u + 2];
  }
  out[offset] = r;
  out[offset + 1] = g;
  out[offset + 2] = b;
}

/**
 * P at the texel centres of a size-M cube: the prefiltered cube a GPU can sample bilinearly
 * (design frame). Sampling it between texel centres approximates prefilteredRadiance.
 */
export function prefilterCube(sources: SpecularSources, lobe: SpecularLobe, size: number, glossy?: GlossySH): CubeMap {
  const cube = createCubeMap(size);
  const kernel = lobeKernel(lobe);
  const dirs = cubeTexelDirections(size);
  const out = new Float64Array(3);
  const y = glossy ? new Float64Array(glossy.bands * glossy.bands) : null;
  for (let t = 0; t < 6 * size * size; t++) {
    prefilteredRadiance(sources, kernel, dirs[3 * t], dirs[3 * t + 1], dirs[3 * t + 2], out);
    if (glossy && y) addGlossy(glossy, dirs[3 * t], dirs[3 * t + 1], dirs[3 * t + 2], out, y); // the SH part's (SpecularLighting.glossy)
    cube.data[3 * t] = out[0];
    cube.data[3 * t + 1] = out[1];
    cube.data[3 * t + 2] = out[2];
  }
  return cube;
}

/**
 * Test oracle: ∫ L(ω) K(r·ω) dω over the full-resolution cube taken as piecewise constant,
 * each texel split into sub × sub parts with their exact solid angles — an independent, much
 * finer quadrature than the source-level sum.
 */
export function prefilteredRadianceByQuadrature(cube: CubeMap, lobe: SpecularLobe, x: number, y: number, z: number, out: Float64Array | number[], sub = 3): void {
  const { size, data } = cube;
  const kernel = lobeKernel(lobe);
  const fine = size * sub;
  const omega = faceSolidAngles(fine);
  const d = new Float64Array(3);
  let r = 0, g = 0, b = 0;
  for (let f = 0; f < 6; f++) {
    for (let j = 0; j < size; j++) {
      for (let i = 0; i < size; i++) {
        const p = 3 * ((f * size + j) * size + i);
        if (data[p] === 0 && data[p + 1] === 0 && data[p + 2] === 0) continue;
        let k = 0;
        for (let bj = 0; bj < sub; bj++) {
          for (let bi = 0; bi < sub; bi++) {
            const fi = i * sub + bi, fj = j * sub + bj;
            faceDirection(f, (2 * (fi + 0.5)) / fine - 1, (2 * (fj + 0.5)) / fine - 1, d);
            const len = Math.hypot(d[0], d[1], d[2]);
            k += omega[fj * fine + fi] * kernel((x * d[0] + y * d[1] + z * d[2]) / len);
          }
        }
        r += k * data[p];
        g += k * data[p + 1];
        b += k * data[p + 2];
      }
    }
  }
  out[0] = r;
  out[1] = g;
  out[2] = b;
}

/** Two source lists as one, summed as one (directions and powers end to end; `levelSize` the first's). */
export function joinSources(a: SpecularSources, b: SpecularSources): SpecularSources {
  const directions = new Float64Array(3 * (a.count + b.count)), power = new Float64Array(3 * (a.count + b.count));
  directions.set(a.directions.subarray(0, 3 * a.count));
  directions.set(b.directions.subarray(0, 3 * b.count), 3 * a.count);
  power.set(a.power.subarray(0, 3 * a.count));
  power.set(b.power.subarray(0, 3 * b.count), 3 * a.count);
  return { levelSize: a.levelSize, count: a.count + b.count, directions, power };
}
