// The specular lobe's view of an SH light, by the Funk–Hecke theorem: for a kernel K(ρ·ω) that
// depends only on the angle to ρ,
//   ∫ K(ρ·ω) Yₗᵐ(ω) dω = K̂ₗ Yₗᵐ(ρ),   K̂ₗ = 2π ∫₋₁¹ K(t) Pₗ(t) dt
// (Ramamoorthi & Hanrahan, "A Signal-Processing Framework for Inverse Rendering", SIGGRAPH 2001,
// §2.3; the clamped cosine of cosineLobe.ts is the case K(t) = max(t, 0)). So the highlight an
// SH light L = Σ cᵢ Yᵢ gives along mirror direction ρ is P(ρ) = Σᵢ K̂_{l(i)} cᵢ Yᵢ(ρ) — the same P
// the cube's sources give by Σ_u K(ρ · d_u) E_u (specularShading.ts).

import type { LobeKernel } from './specularLobe.ts';
import { gaussLegendre } from '../sh/quadrature.ts';
import { evalSH } from '../sh/basis.ts';

/**
 * Gauss–Legendre nodes on [0, 1] (K is 0 behind ρ): 256 resolve a Phong lobe of exponent ~10⁴,
 * whose width in t is ~1e-4, against node spacing ~4e-5 near t = 1.
 */
const NODES = 256;

/** K̂ₗ for l = 0 … bands − 1. */
export function lobeBandFactors(kernel: LobeKernel, bands: number): Float64Array {
  const { nodes, weights } = gaussLegendre(NODES);
  const out = new Float64Array(bands);
  for (let q = 0; q < NODES; q++) {
    const t = 0.5 * (nodes[q] + 1), w = 0.5 * weights[q] * 2 * Math.PI * kernel(t);
    // Legendre polynomials by Bonnet's recursion, (l + 1) P_{l+1} = (2l + 1) t P_l − l P_{l−1}.
    let previous = 1, current = t;
    for (let l = 0; l < bands; l++) {
      const p = l === 0 ? 1 : current;
      out[l] += w * p;
      if (l >= 1) {
        const next = ((2 * l + 1) * t * current - l * previous) / (l + 1);
        previous = current;
        current = next;
      }
    }
  }
  return out;
}

/**
 * The lobe's view of SH lights at `count` directions (3 per point): out[3k + c] = Σᵢ K̂ᵢ cᵢ,c Yᵢ(ρ_k),
 * coefficients coefficient-major RGB at `bands`.
 */
export function lobeViewOfSH(factors: Float64Array, coefficients: ArrayLike<number>, bands: number, directions: ArrayLike<number>, count: number, out: Float64Array): void {
  const n = bands * bands, y = new Float64Array(n);
  for (let k = 0; k < count; k++) {
    evalSH(bands, directions[3 * k], directions[3 * k + 1], directions[3 * k + 2], y);
    let r = 0, g = 0, b = 0;
    for (let l = 0, i = 0; l < bands; l++) {
      for (; i < (l + 1) * (l + 1); i++) {
        const v = factors[l] * y[i];
        r += v * coefficients[3 * i]; g += v * coefficients[3 * i + 1]; b += v * coefficients[3 * i + 2];
      }
    }
    out[3 * k] = r; out[3 * k + 1] = g; out[3 * k + 2] = b;
  }
}

/** SH already convolved with the lobe (SpecularLighting.glossy): coefficient-major RGB K̂ₗ cᵢ. */
export interface GlossySH {
  bands: number;
  coefficients: ArrayLike<number>;
}

/** out += Σᵢ glossyᵢ Yᵢ(x, y, z) (RGB), `scratch` at least bands² long. */
export function addGlossy(glossy: GlossySH, x: number, y: number, z: number, out: Float64Array | number[], scratch: Float64Array): void {
  const n = glossy.bands * glossy.bands, c = glossy.coefficients;
  evalSH(glossy.bands, x, y, z, scratch);
  for (let i = 0; i < n; i++) {
    out[0] += c[3 * i] * scratch[i];
    out[1] += c[3 * i + 1] * scratch[i];
    out[2] += c[3 * i + 2] * scratch[i];
  }
}
