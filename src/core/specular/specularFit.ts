// How far the solved highlights are from the paint, seen from the painting eyes, at every painted
// vertex: S_i = k_s ⊙ g(μ_i) Σ_u K(ρ_i · d_u) E_u (the shading of specularShading.ts, on the
// lights' source-level powers E_u in double precision, so an exact solve reports an error at
// rounding level), against the painted colour. K is 0 behind a direction, so the sources are
// grouped by cube-face block and a block wholly behind a point is skipped (exactly: every one of
// its terms is 0).

import type { SpecularFit } from './SpecularLighting.ts';
import { kernelAt, type LobeKernel } from './specularLobe.ts';
import { directionToTexel } from './CubeMap.ts';

export interface PaintedPoints {
  count: number;
  /** Unit design-frame mirror directions, 3 per point. */
  rho: Float64Array;
  /** View factors g(μ). */
  g: Float64Array;
  /** Painted colours (linear RGB radiance), 3 per point. */
  color: Float64Array;
}

export interface SourcePowers {
  count: number;
  /** Unit source-texel centre directions, 3 per source. */
  directions: Float64Array;
  /** Power E_u per unit of k_s, RGB. */
  power: Float64Array;
}

/** Source blocks a cube face edge. */
const BLOCKS = 4;

/** The sources in blocks, each with a cone (unit axis, −sin of its half-angle, less a margin) holding them. */
function blocked(sources: SourcePowers) {
  const { count, directions, power } = sources;
  const blockOf = new Int32Array(count);
  const start = new Int32Array(6 * BLOCKS * BLOCKS + 1);
  for (let u = 0; u < count; u++) {
    blockOf[u] = directionToTexel(BLOCKS, directions[3 * u], directions[3 * u + 1], directions[3 * u + 2]);
    start[blockOf[u] + 1]++;
  }
  for (let k = 0; k + 1 < start.length; k++) start[k + 1] += start[k];
  const fill = start.slice(0, -1);
  const d = new Float64Array(3 * count), e = new Float64Array(3 * count);
  for (let u = 0; u < count; u++) {
    const at = fill[blockOf[u]]++;
    for (let c = 0; c < 3; c++) { d[3 * at + c] = directions[3 * u + c]; e[3 * at + c] = power[3 * u + c]; }
  }
  const blocks = start.length - 1;
  const axis = new Float64Array(3 * blocks), behind = new Float64Array(blocks);
  for (let k = 0; k < blocks; k++) {
    let x = 0, y = 0, z = 0;
    for (let u = start[k]; u < start[k + 1]; u++) { x += d[3 * u]; y += d[3 * u + 1]; z += d[3 * u + 2]; }
    const l = Math.hypot(x, y, z);
    if (!(l > 0)) continue;
    x /= l; y /= l; z /= l;
    let widest = 1;
    for (let u = start[k]; u < start[k + 1]; u++) widest = Math.min(widest, x * d[3 * u] + y * d[3 * u + 1] + z * d[3 * u + 2]);
    axis[3 * k] = x; axis[3 * k + 1] = y; axis[3 * k + 2] = z;
    // A point at 90° + ε or more from the axis (ε the cone's half-angle) sees every source at c ≤ 0.
    behind[k] = -Math.sqrt(Math.max(0, 1 - widest * widest)) - 1e-9;
  }
  return { d, e, start, axis, behind, blocks };
}

/** P(ρ) = Σ_u K(ρ · d_u) E_u, RGB, at each of `count` directions (3 per point) into out. */
export function shadeDirections(rho: Float64Array, count: number, sources: SourcePowers, kernel: LobeKernel, out: Float64Array): void {
  const { d, e: e3, start, axis, behind, blocks } = blocked(sources);
  const k = new Float64Array(sources.count);
  // The sources a point sees (blocks not wholly behind it), as index ranges.
  const ranges = new Int32Array(2 * blocks);
  for (let i = 0; i < count; i++) {
    const x = rho[3 * i], y = rho[3 * i + 1], z = rho[3 * i + 2];
    let seen = 0;
    for (let q = 0; q < blocks; q++) {
      if (start[q] === start[q + 1] || x * axis[3 * q] + y * axis[3 * q + 1] + z * axis[3 * q + 2] <= behind[q]) continue;
      if (seen > 0 && ranges[2 * seen - 1] === start[q]) ranges[2 * seen - 1] = start[q + 1];
      else { ranges[2 * seen] = start[q]; ranges[2 * seen + 1] = start[q + 1]; seen++; }
    }
    let r = 0, g = 0, b = 0;
    // K written out per closed form (the same arithmetic as kernelAt and the kernel closure).
    const form = kernel.form;
    for (let q = 0; q < seen; q++) {
      const first = ranges[2 * q], end = ranges[2 * q + 1];
      if (form?.kind === 'phong') {
        const { scale, exponent } = form;
        for (let u = first; u < end; u++) {
          const c = x * d[3 * u] + y * d[3 * u + 1] + z * d[3 * u + 2];
          if (!(c > 0)) continue;
          let power = 1, base = c;
          for (let e = exponent; e > 0; e >>>= 1) {
            if (e & 1) power *= base;
            base *= base;
          }
          const w = scale * power;
          r += w * e3[3 * u]; g += w * e3[3 * u + 1]; b += w * e3[3 * u + 2];
        }
      } else if (form?.kind === 'ggx') {
        const { scale, half } = form;
        for (let u = first; u < end; u++) {
          const c = x * d[3 * u] + y * d[3 * u + 1] + z * d[3 * u + 2];
          if (!(c > 0)) continue;
          const t = half * (1 + c) + 1;
          const w = (scale * c) / (t * t);
          r += w * e3[3 * u]; g += w * e3[3 * u + 1]; b += w * e3[3 * u + 2];
        }
      } else {
        kernelAt(kernel, x, y, z, d, null, first, end - first, k);
        for (let u = first, j = 0; u < end; u++, j++) {
          const w = k[j];
          r += w * e3[3 * u]; g += w * e3[3 * u + 1]; b += w * e3[3 * u + 2];
        }
      }
    }
    out[3 * i] = r;
    out[3 * i + 1] = g;
    out[3 * i + 2] = b;
  }
}

/**
 * The fit of painted points to P given per point (`shaded`, 3 per point, from shadeDirections):
 * SpecularFit without the counts.
 */
export function fitOfShading(points: PaintedPoints, shaded: Float64Array, ks: readonly number[]): Pick<SpecularFit, 'rmsError' | 'maxError' | 'maxExcess'> {
  const { count, g, color } = points;
  let sq = 0, maxError = 0, maxExcess = 0;
  for (let i = 0; i < count; i++) {
    for (let c = 0; c < 3; c++) {
      const err = ks[c] * g[i] * shaded[3 * i + c] - (ks[c] > 0 ? color[3 * i + c] : 0);
      sq += err * err;
      if (Math.abs(err) > maxError) maxError = Math.abs(err);
      if (err > maxExcess) maxExcess = err;
    }
  }
  return { rmsError: count > 0 ? Math.sqrt(sq / (3 * count)) : 0, maxError, maxExcess };
}

/** The fit of `sources` to the painted points, each shaded at its own mirror direction. */
export function specularFit(points: PaintedPoints, sources: SourcePowers, kernel: LobeKernel, ks: readonly number[]): Pick<SpecularFit, 'rmsError' | 'maxError' | 'maxExcess'> {
  const shaded = new Float64Array(3 * points.count);
  shadeDirections(points.rho, points.count, sources, kernel, shaded);
  return fitOfShading(points, shaded, ks);
}
