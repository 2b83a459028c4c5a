// Adaptive number of SH bands (Okabe et al. 2006, §4.1, after Sato et al. 2003): estimate only
// as many coefficients as the painted data determines — the largest k ≤ rank(P), k ≤ n. We keep
// complete bands (k = L²), so that a solve never mixes the orders of a band unevenly.
//
// rank(P) is the numerical rank: the number of singular values σ > RANK_TOLERANCE · σ_max. The σ
// come from the eigenvalues of H = PᵀP (σ² = λ, symmetricEigenvalues.ts), so the test is
// λ > RANK_TOLERANCE² · λ_max.
// RANK_TOLERANCE = 1e-2 is an effective rank, not a rounding threshold: it sits below the weakest
// band a full painting genuinely determines (unshadowed transfer scales band l by Âₗ/π, whose
// smallest non-zero value below 8 bands is Â₆/π = 1/64), and above the directions a single
// stroke on a curved patch only pretends to determine. With 1e-4 one stroke on the bunny's back
// was fitted with 3 bands whose light swung 0.8 … 5.5 around the model; at 1e-2 it takes 2 bands
// and a calm 1.1 … 1.8 — the paper's intent: few strokes, only low frequencies. It is far above
// the rounding of Float32 transfer (~1e-7) and of the incremental H.

import { MAX_SH_BANDS } from '../sh/basis.ts';
import { symmetricEigenvalues } from './symmetricEigenvalues.ts';

/** Singular values of P below this fraction of the largest do not count towards its rank. */
export const RANK_TOLERANCE = 1e-2;

/** Numerical rank of P from H = PᵀP: its leading k×k block (row stride `stride`). */
export function numericalRank(H: ArrayLike<number>, k: number, stride = k, tolerance = RANK_TOLERANCE): number {
  const eigenvalues = symmetricEigenvalues(H, k, stride);
  const largest = eigenvalues[k - 1];
  if (!(largest > 0)) return 0;
  const threshold = tolerance * tolerance * largest;
  let rank = 0;
  for (let i = 0; i < k; i++) if (eigenvalues[i] > threshold) rank++;
  return rank;
}

/** The largest band count L ≤ maxBands with L² ≤ rank, and at least 1 (the constant term). */
export function adaptiveBands(rank: number, maxBands: number): number {
  if (!Number.isInteger(maxBands) || maxBands < 1 || maxBands > MAX_SH_BANDS) throw new RangeError(`solve: maxBands must be 1…${MAX_SH_BANDS}, got ${maxBands}`);
  if (!Number.isInteger(rank) || rank < 0) throw new RangeError(`solve: rank must be a non-negative integer, got ${rank}`);
  const bands = Math.floor(Math.sqrt(rank));
  return Math.max(1, Math.min(maxBands, bands));
}
