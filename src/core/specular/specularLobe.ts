// The reflection lobes, shared by the inversion (SpecularDesign), the shading (specularShading)
// and — ported to GLSL — the viewport, so that painting is exact.
//
// Both models shade a point x seen from the eye e as
//   S(x, e) = k_s ⊙ g(n·v) ⊙ P(r),   P(r) = ∫ L(ω) K(r·ω) dω,   r = 2(n·v)n − v,
// v the unit vector from x towards e, and S = 0 where n·v ≤ 0 (the eye is behind the surface).
// K is a normalised lobe about the mirror direction r (∫ K dω = 1, so a uniform environment of
// radiance 1 reflects k_s·g). Shading from a cube prefiltered with K is exactly what K-lobe
// shaders do in real time.
//
// Phong (the paper, §4.2): K(c) = (s + 1)/(2π) · cˢ for c = r·ω > 0, else 0, and g = 1 — the
// normalised Phong lobe about the reflection vector (Lafortune & Willems 1994).
//
// GGX (the paper's future work, "arbitrary BRDFs"): the split-sum form of a microfacet BRDF
// (Karis 2013, "Real Shading in Unreal Engine 4") with F = 1 (k_s tints it, like Phong's):
//   K(c) = D(h)·c / N_α for c > 0,  D(h) = α² / (π ((α² − 1) cos²θ_h + 1)²),  cos²θ_h = (1 + c)/2,
// i.e. the prefilter lobe of the split sum (n = v = r, light weighted by n·l), normalised by
//   N_α = ∫ D(h) max(0, r·ω) dω = 8a/(a − 1)² · ln(2a/(a + 1)) − 4/(a − 1),   a = α²
// (the integral in c of α² c / (π((a − 1)(1 + c)/2 + 1)²) over the hemisphere, done by parts;
// N = 1 at a = 1). g(μ) = E(μ), the directional albedo ∫ f(v, l)(n·l) dl of the GGX BRDF
// f = D G₂ / (4 (n·l)(n·v)) with Smith's height-correlated G₂ = 1/(1 + Λ(v) + Λ(l)),
// Λ(μ) = (√(1 + α² (1 − μ²)/μ²) − 1)/2 (Heitz 2014), tabulated at 32 values of μ and read
// with linear interpolation — the table is the definition, so the shader uploads the same table.

import type { SpecularLobe } from './SpecularMaterial.ts';
import { gaussLegendre } from '../sh/quadrature.ts';

/** K's closed form, for loops that evaluate it inline (kernelAt). */
export type KernelForm = { kind: 'phong'; scale: number; exponent: number } | { kind: 'ggx'; scale: number; half: number };

export type LobeKernel = ((cosAngle: number) => number) & { form?: KernelForm };

export function ggxAlpha(roughness: number): number {
  return roughness * roughness;
}

/** N_α of the header, with its Taylor series 1 − 2b/3 + 11b²/24 (b = a − 1) near a = 1. */
export function ggxLobeNormalization(alpha: number): number {
  const a = alpha * alpha;
  const b = a - 1;
  if (Math.abs(b) < 1e-3) return 1 - (2 * b) / 3 + (11 * b * b) / 24;
  return ((8 * a) / (b * b)) * Math.log((2 * a) / (a + 1)) - 4 / b;
}

/**
 * K(c) of the lobe: its value at cos c between r and ω, per steradian. The closure carries its
 * closed form (`form`), so loops over many directions (kernelAt) can evaluate it inline.
 */
export function lobeKernel(lobe: SpecularLobe): LobeKernel {
  if (lobe.model === 'phong') {
    const s = lobe.shininess;
    const scale = (s + 1) / (2 * Math.PI);
    if (Number.isInteger(s) && s >= 0 && s <= 1 << 20) {
      // Whole exponents (the usual case) by repeated squaring: the solve evaluates K tens of
      // millions of times, and this is ~8× faster than Math.pow, equal to it within a few ulps.
      const kernel: LobeKernel = (c) => {
        if (!(c > 0)) return 0;
        let power = 1, base = c;
        for (let e = s; e > 0; e >>>= 1) {
          if (e & 1) power *= base;
          base *= base;
        }
        return scale * power;
      };
      kernel.form = { kind: 'phong', scale, exponent: s };
      return kernel;
    }
    return (c) => (c > 0 ? scale * Math.pow(c, s) : 0);
  }
  const alpha = ggxAlpha(lobe.roughness);
  const a = alpha * alpha;
  const scale = a / (Math.PI * ggxLobeNormalization(alpha));
  const half = 0.5 * (a - 1);
  const kernel: LobeKernel = (c) => {
    if (!(c > 0)) return 0;
    const d = half * (1 + c) + 1; // (α² − 1) cos²θ_h + 1
    return (scale * c) / (d * d);
  };
  kernel.form = { kind: 'ggx', scale, half };
  return kernel;
}

/**
 * out[k] = K(ρ · d_t) for k < count and each direction t = list[k] of `dirs` (3 per direction), or
 * t = first + k when `list` is null — the same values as kernel(ρ · d_t), with the lobe's closed
 * form written out in the loop when it has one.
 */
export function kernelAt(kernel: LobeKernel, x: number, y: number, z: number, dirs: Float64Array, list: Int32Array | null, first: number, count: number, out: Float64Array): void {
  const form = kernel.form;
  if (form?.kind === 'phong') {
    const { scale, exponent } = form;
    for (let k = 0; k < count; k++) {
      const t = 3 * (list ? list[k] : first + k);
      const c = x * dirs[t] + y * dirs[t + 1] + z * dirs[t + 2];
      if (!(c > 0)) { out[k] = 0; continue; }
      let power = 1, base = c;
      for (let e = exponent; e > 0; e >>>= 1) {
        if (e & 1) power *= base;
        base *= base;
      }
      out[k] = scale * power;
    }
  } else if (form?.kind === 'ggx') {
    const { scale, half } = form;
    for (let k = 0; k < count; k++) {
      const t = 3 * (list ? list[k] : first + k);
      const c = x * dirs[t] + y * dirs[t + 1] + z * dirs[t + 2];
      if (!(c > 0)) { out[k] = 0; continue; }
      const d = half * (1 + c) + 1;
      out[k] = (scale * c) / (d * d);
    }
  } else {
    for (let k = 0; k < count; k++) {
      const t = 3 * (list ? list[k] : first + k);
      out[k] = kernel(x * dirs[t] + y * dirs[t + 1] + z * dirs[t + 2]);
    }
  }
}

/** Angle from r at which the lobe falls to half its peak K(1) (radians). */
export function lobeHalfMaxAngle(lobe: SpecularLobe): number {
  if (lobe.model === 'phong') return Math.acos(Math.pow(0.5, 1 / lobe.shininess));
  const k = lobeKernel(lobe);
  const target = 0.5 * k(1);
  // K decreases monotonically from c = 1 to 0 (both D and c do): bisect on c.
  let lo = 0, hi = 1;
  for (let it = 0; it < 100; it++) {
    const mid = 0.5 * (lo + hi);
    if (k(mid) > target) hi = mid;
    else lo = mid;
  }
  return Math.acos(0.5 * (lo + hi));
}

export const GGX_VIEW_TABLE_SIZE = 32;

/** Smith Λ for GGX at cos θ = mu (Heitz 2014, eq. 72). */
function smithLambda(a: number, mu: number): number {
  const mu2 = mu * mu;
  return 0.5 * (Math.sqrt(1 + (a * (1 - mu2)) / mu2) - 1);
}

/**
 * E(μ) = ∫ f(v, l)(n·l) dl of the GGX BRDF with F = 1 (header). Written over half vectors
 * h drawn with density D(h)(n·h) — cos²θ_h = (1 − ξ)/(1 + (a − 1)ξ), φ uniform, the standard
 * GGX sampling map — E = ∫∫ G₂ (v·h) / ((n·v)(n·h)) dξ dφ/2π, integrated by Gauss–Legendre in ξ
 * and the midpoint rule in φ over [0, π] (the integrand is even in φ).
 */
export function ggxDirectionalAlbedo(alpha: number, mu: number, nodes = 64): number {
  const a = alpha * alpha;
  const { nodes: x, weights: wx } = gaussLegendre(nodes);
  const vx = Math.sqrt(Math.max(0, 1 - mu * mu)), vz = mu;
  const lambdaV = smithLambda(a, mu);
  const nPhi = 2 * nodes;
  let sum = 0;
  for (let p = 0; p < nodes; p++) {
    const xi = 0.5 * (x[p] + 1);
    const cos2 = (1 - xi) / (1 + (a - 1) * xi);
    const cosH = Math.sqrt(cos2), sinH = Math.sqrt(Math.max(0, 1 - cos2));
    let inner = 0;
    for (let q = 0; q < nPhi; q++) {
      const phi = (Math.PI * (q + 0.5)) / nPhi;
      const hx = sinH * Math.cos(phi);
      const vh = vx * hx + vz * cosH;
      if (vh <= 0) continue;
      const lz = 2 * vh * cosH - vz;
      if (lz <= 0) continue;
      const g2 = 1 / (1 + lambdaV + smithLambda(a, lz));
      inner += (g2 * vh) / (mu * cosH);
    }
    sum += 0.5 * wx[p] * (inner / nPhi);
  }
  return sum;
}

const viewTables = new Map<number, Float64Array>();

/**
 * The GGX view factor table for a roughness: E at μ_k = (k + ½)/32, k = 0…31 — the texel centres
 * of a 32-texel texture over μ ∈ [0, 1], so a LINEAR, CLAMP_TO_EDGE texture lookup at μ reads
 * exactly what ggxViewScale computes. Cached per roughness.
 */
export function ggxViewScaleTable(roughness: number): Float64Array {
  let table = viewTables.get(roughness);
  if (!table) {
    const alpha = ggxAlpha(roughness);
    table = new Float64Array(GGX_VIEW_TABLE_SIZE);
    for (let k = 0; k < GGX_VIEW_TABLE_SIZE; k++) table[k] = ggxDirectionalAlbedo(alpha, (k + 0.5) / GGX_VIEW_TABLE_SIZE);
    if (viewTables.size > 64) viewTables.clear();
    viewTables.set(roughness, table);
  }
  return table;
}

/** Linear interpolation in a table of texel centres (k + ½)/T, clamped at both ends. */
export function interpolateTable(table: ArrayLike<number>, mu: number): number {
  const u = mu * table.length - 0.5;
  if (u <= 0) return table[0];
  const last = table.length - 1;
  if (u >= last) return table[last];
  const k = Math.floor(u);
  const f = u - k;
  return table[k] + f * (table[k + 1] - table[k]);
}

/** g(n·v): 1 for Phong; the interpolated E table for GGX (header). */
export function viewScaleFunction(lobe: SpecularLobe): (mu: number) => number {
  if (lobe.model === 'phong') return () => 1;
  const table = ggxViewScaleTable(lobe.roughness);
  return (mu) => interpolateTable(table, mu);
}
