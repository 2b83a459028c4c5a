// Rotation matrices of real spherical harmonics by direct recursion: J. Ivanic & K. Ruedenberg,
// "Rotation Matrices for Real Spherical Harmonics. Direct Determination by Recursion",
// J. Phys. Chem. 100 (1996) 6342–6347, with the Additions and Corrections, J. Phys. Chem. A 102
// (1998) 9099–9100 (the one used by the paper's reference, Choi et al. 1999).
//
// Frame. Rotating the environment gives L′(ω) = L(R⁻¹ω) (docs/conventions.md); with L = Σ cⱼ Yⱼ the
// rotated coefficients are c′ = M c, M block-diagonal by band, Mᵢⱼ = ∫ Yᵢ(ω) Yⱼ(R⁻¹ω) dω.
//
// Basis. docs/conventions.md's real SH (no Condon–Shortley phase, i = l² + l + m) is the basis the
// recursion is written for: Yₗᵐ for m > 0 ∝ cos(mφ), m < 0 ∝ sin(|m|φ), all with positive
// normalisation, so band 1 is (Y₁₋₁, Y₁₀, Y₁₁) = √(3/4π)·(y, z, x). For band 1, with ∫ ωₐω_b dω =
// (4π/3) δₐ_b, Mᵢⱼ = (P R Pᵀ)ᵢⱼ where P picks rows (y, z, x) — the recursion's seed
//   R¹ₘₘ′ = R[p(m)][p(m′)],  p(−1) = y, p(0) = z, p(1) = x,
// with R the rotation matrix of q (R v = q v q*). The test suite checks every band up to 8
// against the quadrature projection (src/core/sh/rotationByQuadrature.ts).
//
// Recursion (paper eq. 8.1 and Tables 1–2, the 1998 correction included): for band l ≥ 2,
//   Rˡₘₘ′ = uₘₘ′ Uₘₘ′ + vₘₘ′ Vₘₘ′ + wₘₘ′ Wₘₘ′,
// with d = (l + m′)(l − m′) for |m′| < l and d = 2l(2l − 1) for |m′| = l,
//   u = √((l + m)(l − m) / d),
//   v = ½ √((1 + δₘ₀)(l + |m| − 1)(l + |m|) / d) · (1 − 2δₘ₀),
//   w = −½ √((l − |m| − 1)(l − |m|) / d) · (1 − δₘ₀),
// and, from the bands 1 and l − 1,
//   ᵢPₐ_b = R¹ᵢ₀ Rˡ⁻¹ₐ_b                                   (|b| < l)
//         = R¹ᵢ₁ Rˡ⁻¹ₐ,ₗ₋₁ − R¹ᵢ,₋₁ Rˡ⁻¹ₐ,₋ₗ₊₁                 (b = l)
//         = R¹ᵢ₁ Rˡ⁻¹ₐ,₋ₗ₊₁ + R¹ᵢ,₋₁ Rˡ⁻¹ₐ,ₗ₋₁                 (b = −l)
//   U = ₀Pₘₘ′,
//   V = ₁P₁ₘ′ + ₋₁P₋₁ₘ′                                     (m = 0)
//     = ₁Pₘ₋₁,ₘ′ √(1 + δₘ₁) − ₋₁P₋ₘ₊₁,ₘ′ (1 − δₘ₁)          (m > 0)
//     = ₁Pₘ₊₁,ₘ′ (1 − δₘ,₋₁) + ₋₁P₋ₘ₋₁,ₘ′ √(1 + δₘ,₋₁)       (m < 0; the corrected form)
//   W = ₁Pₘ₊₁,ₘ′ + ₋₁P₋ₘ₋₁,ₘ′  (m > 0),   ₁Pₘ₋₁,ₘ′ − ₋₁P₋ₘ₊₁,ₘ′  (m < 0),   unused for m = 0.
// Each step is bilinear in (R¹, Rˡ⁻¹), which gives the exact derivative by the product rule:
// d Rˡ = step(dR¹, Rˡ⁻¹) + step(R¹, dRˡ⁻¹) — used for the rotation generators below.
// Cost: O(Σ (2l + 1)²) = 680 entries at 8 bands, a few multiplications each.

import { MAX_SH_BANDS, shCount } from '../sh/basis.ts';
import { matrix3FromQuaternion, type QuaternionLike } from './quaternion.ts';

/** Row p(m) of the 3×3 rotation matrix for m = −1, 0, 1: y, z, x. */
const BAND1_AXIS = [1, 2, 0];

function checkBands(bands: number, where: string): void {
  if (!Number.isInteger(bands) || bands < 1 || bands > MAX_SH_BANDS) throw new RangeError(`${where}: bands must be an integer 1…${MAX_SH_BANDS}, got ${bands}`);
}

/** u, v, w of every (l, m, m′), l ≥ 2, packed by band: index base[l] + (m + l)(2l + 1) + (m′ + l). */
interface RecursionCoefficients { u: Float64Array; v: Float64Array; w: Float64Array; base: Int32Array }

const COEFFICIENTS: RecursionCoefficients = (() => {
  const base = new Int32Array(MAX_SH_BANDS + 1);
  let size = 0;
  for (let l = 0; l < MAX_SH_BANDS; l++) { base[l] = size; size += (2 * l + 1) * (2 * l + 1); }
  base[MAX_SH_BANDS] = size;
  const u = new Float64Array(size), v = new Float64Array(size), w = new Float64Array(size);
  for (let l = 2; l < MAX_SH_BANDS; l++) {
    const width = 2 * l + 1;
    for (let m = -l; m <= l; m++) {
      const am = Math.abs(m), m0 = m === 0 ? 1 : 0;
      for (let mp = -l; mp <= l; mp++) {
        const d = Math.abs(mp) < l ? (l + mp) * (l - mp) : 2 * l * (2 * l - 1);
        const k = base[l] + (m + l) * width + (mp + l);
        u[k] = Math.sqrt(((l + m) * (l - m)) / d);
        v[k] = 0.5 * Math.sqrt(((1 + m0) * (l + am - 1) * (l + am)) / d) * (1 - 2 * m0);
        w[k] = -0.5 * Math.sqrt(((l - am - 1) * (l - am)) / d) * (1 - m0);
      }
    }
  }
  return { u, v, w, base };
})();

const pScratch = new Float64Array(3 * (2 * MAX_SH_BANDS - 1));

/**
 * One recursion step, bilinear in its inputs: adds step(a1, aPrev) for band l into out.
 * a1 holds the band-1 block and aPrev the band-(l − 1) block, both inside n×n row-major
 * matrices (a1 and aPrev may be the same array, and out too: band l is only written).
 * Per column m′ it first tabulates ᵢPₐ,ₘ′ for i = −1, 0, 1 and every a of band l − 1, then
 * combines them into U, V, W for each row m.
 */
function recursionStep(l: number, n: number, a1: Float64Array, aPrev: Float64Array, out: Float64Array): void {
  const lp = l - 1, widthPrev = 2 * l - 1;
  const cp = lp * lp + lp; // flat index of (l − 1, 0)
  const cl = l * l + l;
  // R¹ᵢⱼ, i, j ∈ {−1, 0, 1}: rows 1…3, columns 1…3 of a1
  const r1 = (i: number, j: number) => a1[(2 + i) * n + 2 + j];
  const r1m = [r1(-1, -1), r1(-1, 0), r1(-1, 1)];
  const r10 = [r1(0, -1), r1(0, 0), r1(0, 1)];
  const r1p = [r1(1, -1), r1(1, 0), r1(1, 1)];
  const rows = [r1m, r10, r1p];
  // P[(i + 1)·widthPrev + (a + lp)] = ᵢPₐ,ₘ′ for the current column m′
  const P = pScratch;
  const { u, v, w, base } = COEFFICIENTS;
  const width = 2 * l + 1;
  for (let mp = -l; mp <= l; mp++) {
    for (let i = 0; i < 3; i++) {
      const r = rows[i];
      const row = i * widthPrev;
      for (let a = -lp; a <= lp; a++) {
        const prevRow = (cp + a) * n + cp;
        let value: number;
        if (mp === l) value = r[2] * aPrev[prevRow + lp] - r[0] * aPrev[prevRow - lp];
        else if (mp === -l) value = r[2] * aPrev[prevRow - lp] + r[0] * aPrev[prevRow + lp];
        else value = r[1] * aPrev[prevRow + mp];
        P[row + a + lp] = value;
      }
    }
    // ᵢP at a: P[(i + 1)·widthPrev + a + lp]
    const p0 = widthPrev + lp, pPlus = 2 * widthPrev + lp, pMinus = lp;
    for (let m = -l; m <= l; m++) {
      const k = base[l] + (m + l) * width + (mp + l);
      let sum = 0;
      const uk = u[k], vk = v[k], wk = w[k];
      if (uk !== 0) sum += uk * P[p0 + m];
      if (vk !== 0) {
        let V: number;
        if (m === 0) V = P[pPlus + 1] + P[pMinus - 1];
        else if (m > 0) V = m === 1 ? Math.SQRT2 * P[pPlus] : P[pPlus + m - 1] - P[pMinus - m + 1];
        else V = m === -1 ? Math.SQRT2 * P[pMinus] : P[pPlus + m + 1] + P[pMinus - m - 1];
        sum += vk * V;
      }
      if (wk !== 0) sum += wk * (m > 0 ? P[pPlus + m + 1] + P[pMinus - m - 1] : P[pPlus + m - 1] - P[pMinus - m + 1]);
      out[(cl + m) * n + cl + mp] += sum;
    }
  }
}

/** Writes the band-0 and band-1 blocks of the SH rotation of the row-major 3×3 matrix r into M. */
function seedBands(n: number, r: ArrayLike<number>, M: Float64Array, band0: number): void {
  M[0] = band0;
  if (n === 1) return;
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) M[(1 + i) * n + 1 + j] = r[3 * BAND1_AXIS[i] + BAND1_AXIS[j]];
}

/**
 * n×n row-major SH rotation (n = bands²), block-diagonal by band: c′ = M c gives
 * L′(ω) = L(R⁻¹ω) for R the rotation of the unit quaternion q (three.js convention,
 * v ↦ q v q*; q is normalised, a zero or non-finite q throws). `out` (n² floats) is zeroed.
 */
export function shRotationMatrix(bands: number, q: QuaternionLike, out?: Float64Array): Float64Array {
  checkBands(bands, 'rotation');
  return shRotationMatrixFrom3x3(bands, matrix3FromQuaternion(q), out);
}

/** As shRotationMatrix, from a row-major 3×3 rotation matrix R (assumed orthonormal, det +1). */
export function shRotationMatrixFrom3x3(bands: number, r: ArrayLike<number>, out?: Float64Array): Float64Array {
  checkBands(bands, 'rotation');
  const n = shCount(bands);
  if (r.length !== 9) throw new RangeError(`rotation: a 3×3 matrix needs 9 entries, got ${r.length}`);
  const M = out ?? new Float64Array(n * n);
  if (M.length !== n * n) throw new RangeError(`rotation: output for ${bands} bands needs ${n * n} entries, got ${M.length}`);
  if (out) M.fill(0);
  seedBands(n, r, M, 1);
  for (let l = 2; l < bands; l++) recursionStep(l, n, M, M, M);
  return M;
}

let generatorCache: [Float64Array, Float64Array, Float64Array] | undefined;

/**
 * Exact generators of the SH rotation at 8 bands: G_k = d/dt M(exp(t e_k)) at t = 0, k = x, y, z
 * (world axes), each 64×64 row-major, block-diagonal and antisymmetric. By the homomorphism
 * M(a b) = M(a) M(b), d/dt M(exp(t a) q) = (Σ a_k G_k) M(q) for any q. Computed once by
 * differentiating the recursion at the identity (dR¹ = P [e_k]× Pᵀ, R¹ = I). The generators for
 * fewer bands are the leading blocks (use shGeneratorEntry or read with stride 64).
 */
export function shRotationGenerators(): readonly [Float64Array, Float64Array, Float64Array] {
  if (generatorCache) return generatorCache;
  const bands = MAX_SH_BANDS, n = shCount(bands);
  const identity = shRotationMatrixFrom3x3(bands, [1, 0, 0, 0, 1, 0, 0, 0, 1]);
  const make = (k: number): Float64Array => {
    // [e_k]× v = e_k × v, row-major.
    const cross = new Float64Array(9);
    const a = (k + 1) % 3, b = (k + 2) % 3;
    cross[3 * b + a] = 1;
    cross[3 * a + b] = -1;
    const G = new Float64Array(n * n);
    seedBands(n, cross, G, 0);
    // Band l: step(dR¹, I) + step(I, dRˡ⁻¹) — G's band-1 block is dR¹, its band-(l−1) block dRˡ⁻¹.
    for (let l = 2; l < bands; l++) {
      recursionStep(l, n, G, identity, G);
      recursionStep(l, n, identity, G, G);
    }
    return G;
  };
  generatorCache = [make(0), make(1), make(2)];
  return generatorCache;
}

/**
 * c′ = M c for bands²·3 coefficient-major RGB coefficients ([r₀, g₀, b₀, r₁, …]), using only the
 * diagonal blocks of M. M may have more bands than the coefficients (an N×N matrix with N ≥ bands²
 * serves any fewer bands: its leading blocks are their rotation). `out` may alias `coefficients`.
 */
export function rotateSHCoefficients(M: Float64Array, coefficients: ArrayLike<number>, bands: number): Float64Array;
export function rotateSHCoefficients<T extends Float64Array | Float32Array>(M: Float64Array, coefficients: ArrayLike<number>, bands: number, out: T): T;
export function rotateSHCoefficients(M: Float64Array, coefficients: ArrayLike<number>, bands: number, out?: Float64Array | Float32Array): Float64Array | Float32Array {
  checkBands(bands, 'rotation');
  const n = shCount(bands);
  const N = Math.round(Math.sqrt(M.length));
  if (N * N !== M.length || N < n || !Number.isInteger(Math.sqrt(N))) throw new RangeError(`rotation: a ${M.length}-entry matrix cannot rotate ${bands}-band lighting (needs a square band-count matrix of at least ${n}×${n})`);
  if (coefficients.length !== 3 * n) throw new RangeError(`rotation: ${bands}-band RGB lighting needs ${3 * n} coefficients, got ${coefficients.length}`);
  const target = out ?? new Float64Array(3 * n);
  if (target.length !== 3 * n) throw new RangeError(`rotation: output for ${bands}-band RGB lighting needs ${3 * n} entries, got ${target.length}`);
  const source = (target as ArrayLike<number>) === coefficients ? Float64Array.from(coefficients) : coefficients;
  for (let l = 0; l < bands; l++) {
    const lo = l * l, hi = lo + 2 * l + 1;
    for (let i = lo; i < hi; i++) {
      let r = 0, g = 0, b = 0;
      const row = i * N;
      for (let j = lo; j < hi; j++) {
        const mij = M[row + j];
        r += mij * source[3 * j];
        g += mij * source[3 * j + 1];
        b += mij * source[3 * j + 2];
      }
      target[3 * i] = r;
      target[3 * i + 1] = g;
      target[3 * i + 2] = b;
    }
  }
  return target;
}

/** out = Mᵀ t for one SH vector t of bands² values (e.g. rotating a transfer row into the design frame). */
export function rotateSHVectorTransposed(M: Float64Array, vector: ArrayLike<number>, bands: number, offset = 0, out: Float64Array = new Float64Array(shCount(bands))): Float64Array {
  checkBands(bands, 'rotation');
  const n = shCount(bands);
  const N = Math.round(Math.sqrt(M.length));
  if (N * N !== M.length || N < n) throw new RangeError(`rotation: a ${M.length}-entry matrix cannot rotate a ${bands}-band vector`);
  if (vector.length < offset + n) throw new RangeError(`rotation: vector needs ${n} values from offset ${offset}, has ${vector.length}`);
  for (let l = 0; l < bands; l++) {
    const lo = l * l, hi = lo + 2 * l + 1;
    for (let j = lo; j < hi; j++) {
      let s = 0;
      for (let i = lo; i < hi; i++) s += M[i * N + j] * vector[offset + i];
      out[j] = s;
    }
  }
  return out;
}
