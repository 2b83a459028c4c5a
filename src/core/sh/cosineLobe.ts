// The clamped cosine lobe max(0, n·ω) in SH, by the Funk–Hecke theorem (Ramamoorthi & Hanrahan,
// "An Efficient Representation for Irradiance Environment Maps", SIGGRAPH 2001, eq. 8):
// ∫ max(0, n·ω) Yₗᵐ(ω) dω = Âₗ Yₗᵐ(n), with
//   Â₀ = π,  Â₁ = 2π/3,  Âₗ = 0 for odd l > 1,
//   Âₗ = 2π (−1)^{l/2−1} / ((l + 2)(l − 1)) · l! / (2ˡ ((l/2)!)²) for even l.
// It is the exact unshadowed transfer, and the oracle the ray-sampled transfer is tested against.

import { evalSH } from './basis.ts';

function factorial(n: number): number {
  let f = 1;
  for (let k = 2; k <= n; k++) f *= k;
  return f;
}

/** Âₗ for l = 0 … bands − 1. */
export function cosineLobeBandFactors(bands: number): Float64Array {
  const a = new Float64Array(bands);
  for (let l = 0; l < bands; l++) {
    if (l === 0) a[l] = Math.PI;
    else if (l === 1) a[l] = (2 * Math.PI) / 3;
    else if (l % 2 === 1) a[l] = 0;
    else {
      const half = l / 2;
      a[l] = ((2 * Math.PI * (half % 2 === 1 ? 1 : -1)) / ((l + 2) * (l - 1))) * (factorial(l) / (2 ** l * factorial(half) ** 2));
    }
  }
  return a;
}

/**
 * Unshadowed diffuse transfer of a point with unit normal n, without albedo:
 * Tᵢ = (1/π) ∫ max(0, n·ω) Yᵢ(ω) dω = (Âₗ / π) Yᵢ(n). Written into out[offset …].
 */
export function unshadowedTransfer(bands: number, nx: number, ny: number, nz: number, out: Float32Array | Float64Array, offset = 0): void {
  const factors = cosineLobeBandFactors(bands);
  evalSH(bands, nx, ny, nz, out, offset);
  for (let l = 0; l < bands; l++) {
    const k = factors[l] / Math.PI;
    for (let i = l * l; i < (l + 1) * (l + 1); i++) out[offset + i] *= k;
  }
}
