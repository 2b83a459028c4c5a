// Real orthonormal spherical harmonics in the basis fixed by docs/conventions.md:
// flat index i = l² + l + m, θ from +z, φ = atan2(y, x), no Condon–Shortley phase.
//
// Evaluation follows Sloan, "Efficient Spherical Harmonic Evaluation" (JCGT 2013): with
// P̂ₗᵐ(z) = Pₗᵐ(cos θ) / sinᵐθ (a polynomial in z) and (x + iy)ᵐ = sinᵐθ · e^{imφ},
//   Yₗᵐ = √2 Kₗᵐ Re((x+iy)^m) P̂ₗᵐ(z)   (m > 0),   √2 Kₗ^|m| Im((x+iy)^|m|) P̂ₗ^|m|(z)   (m < 0),
// so no trigonometry is needed and the poles are not special. The recurrences for P̂:
//   P̂ₘᵐ = (2m − 1)!!,  P̂ₘ₊₁ᵐ = (2m + 1) z P̂ₘᵐ,  P̂ₗᵐ = ((2l − 1) z P̂ₗ₋₁ᵐ − (l + m − 1) P̂ₗ₋₂ᵐ) / (l − m).

/** The largest number of bands any part of the project supports (64 coefficients). */
export const MAX_SH_BANDS = 8;

/** Number of coefficients of an SH expansion with `bands` bands (l = 0 … bands − 1). */
export function shCount(bands: number): number {
  return bands * bands;
}

/** Flat index of (l, m). */
export function shIndex(l: number, m: number): number {
  return l * l + l + m;
}

/** Band l of flat index i. */
export function shBandOf(i: number): number {
  return Math.floor(Math.sqrt(i));
}

function factorial(n: number): number {
  let f = 1;
  for (let k = 2; k <= n; k++) f *= k;
  return f;
}

/** Kₗᵐ = √((2l+1)/(4π) · (l−|m|)!/(l+|m|)!), times √2 for m ≠ 0; indexed [l][m ≥ 0]. */
const NORMALISATION: Float64Array[] = [];
for (let l = 0; l < 2 * MAX_SH_BANDS; l++) {
  const row = new Float64Array(l + 1);
  for (let m = 0; m <= l; m++) {
    const k = Math.sqrt(((2 * l + 1) / (4 * Math.PI)) * (factorial(l - m) / factorial(l + m)));
    row[m] = m === 0 ? k : Math.SQRT2 * k;
  }
  NORMALISATION.push(row);
}

/** Bands supported by `evalSH` (more than MAX_SH_BANDS so tests can probe beyond it). */
export const EVAL_SH_BANDS_LIMIT = NORMALISATION.length;

/**
 * Writes Y₀ … Y_{bands²−1} at the unit direction (x, y, z) into out[offset …].
 * The direction must be normalised; nothing here renormalises it.
 */
export function evalSH(
  bands: number,
  x: number,
  y: number,
  z: number,
  out: Float64Array | Float32Array | number[],
  offset = 0,
): void {
  if (bands < 1 || bands > EVAL_SH_BANDS_LIMIT) throw new RangeError(`sh: bands must be 1…${EVAL_SH_BANDS_LIMIT}, got ${bands}`);
  // Re/Im of (x + iy)^m, advanced one m at a time.
  let cosTerm = 1;
  let sinTerm = 0;
  let pmm = 1; // P̂ₘᵐ = (2m − 1)!!
  for (let m = 0; m < bands; m++) {
    if (m > 0) {
      const c = cosTerm * x - sinTerm * y;
      sinTerm = cosTerm * y + sinTerm * x;
      cosTerm = c;
      pmm *= 2 * m - 1;
    }
    let pPrev = 0; // P̂ₗ₋₂ᵐ
    let pCur = pmm; // P̂ₗ₋₁ᵐ, starting at l = m
    for (let l = m; l < bands; l++) {
      if (l === m + 1) {
        pPrev = pCur;
        pCur = (2 * m + 1) * z * pmm;
      } else if (l > m + 1) {
        const next = ((2 * l - 1) * z * pCur - (l + m - 1) * pPrev) / (l - m);
        pPrev = pCur;
        pCur = next;
      }
      const k = NORMALISATION[l][m] * pCur;
      const base = offset + l * l + l;
      if (m === 0) out[base] = k;
      else {
        out[base + m] = k * cosTerm;
        out[base - m] = k * sinTerm;
      }
    }
  }
}

/** Σ cᵢ Yᵢ(d) for one channel; `coeffs` holds at least bands² values (scratch is reused). */
export function evalSHSum(bands: number, coeffs: ArrayLike<number>, x: number, y: number, z: number, scratch?: Float64Array): number {
  const n = bands * bands;
  const basis = scratch && scratch.length >= n ? scratch : new Float64Array(n);
  evalSH(bands, x, y, z, basis);
  let s = 0;
  for (let i = 0; i < n; i++) s += coeffs[i] * basis[i];
  return s;
}
