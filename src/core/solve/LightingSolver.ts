// The diffuse lighting solve of Okabe et al. 2006, §4.1: per colour channel c, minimise
// ‖b_c − P C_c‖² (the normal equations H = PᵀP, rhs_c = Pᵀb_c come in a NormalEquations),
// optionally subject to the light being non-negative at every direction of a dense set
// (Σᵢ cᵢ Yᵢ(ωⱼ) ≥ 0, eq. 3), solved exactly by the dual active-set QP; with `adaptive`, the number
// of bands follows the numerical rank of P (adaptiveBands.ts).
//
// Conditioning. The problem is solved scaled, H̃ = H / (tr H_k / k) + RIDGE · I and
// g̃ = rhs_k / max|rhs_k|, and the answer scaled back: both the least-squares and the cone-
// constrained problem are positively homogeneous in (H, g), so this changes nothing but makes
// every painted magnitude (1e-30 … 1e30) look the same to the tolerances. The ridge (Tikhonov
// term μ‖C‖², μ = RIDGE · mean eigenvalue of H_k) makes H̃ positive definite when few vertices are
// painted or the transfer lacks some bands (rank-deficient P): coefficients P does not see are
// then held at the smallest values the constraints allow, instead of being undetermined. For a
// well-posed fit it scales the solution's component along each eigenvector of H by λ/(λ + μ),
// a relative change of about −μ/λ: below 1e-7 for every eigenvalue above 1% of the mean (full
// paintings: the weakest band of unshadowed transfer at 3 bands is ~15% of the mean), and far
// below what a painted target means. μ is not smaller because the unseen directions are pinned
// only by μ: the regularised matrix has condition ~1/RIDGE, and rounding there grows as ε/RIDGE
// (≈ 1e-7 relative with 1e-9; 1e-10 let warm and cold solves differ by 2e-6).

import { MAX_SH_BANDS, shCount } from '../sh/basis.ts';
import { adaptiveBands, numericalRank } from './adaptiveBands.ts';
import { choleskyFactor, choleskySolve } from './cholesky.ts';
import { constraintMatrix } from './constraintDirections.ts';
import { DualActiveSetQP } from './activeSetQP.ts';
import type { NormalEquations } from './NormalEquations.ts';

export interface SolveOptions {
  /** Largest number of SH bands (1…8); bands² must not exceed the normal equations' n. */
  maxBands: number;
  /** Constrain the light to be ≥ 0 in every direction (else plain ridge-regularised least squares). */
  nonNegative: boolean;
  /** Adapt the band count to the rank of the painted data (else use maxBands). */
  adaptive: boolean;
  /**
   * With nonNegative: the least the solved function may be at each constraint direction (≤ 0;
   * default 0). A gain correction g = 1 + γ to a base light solves for γ ≥ −1 (BaseEnvironment.ts).
   */
  floor?: number;
}

export interface SolveResult {
  /** Bands actually used. */
  bands: number;
  /** bands²·3 coefficient-major RGB: [r₀, g₀, b₀, r₁, …]; incident radiance L(ω) = Σ cᵢ Yᵢ(ω). */
  coefficients: Float64Array;
  /** Numerical rank of P over the first maxBands² coefficients. */
  rank: number;
  /** QP add/drop steps, all channels together (0 for least squares). */
  iterations: number;
}

/** Tikhonov weight relative to H's mean eigenvalue (see the header). */
export const RIDGE = 1e-9;

const Y00 = 0.28209479177387814; // 1 / (2√π)

export class LightingSolver {
  private qp: DualActiveSetQP | undefined;
  private warmKey = '';
  private readonly warmActive: (Int32Array | undefined)[] = [undefined, undefined, undefined];

  /** Solves all three channels; warm-starts from the previous call's active sets when n and bands agree. */
  solve(ne: NormalEquations, options: SolveOptions): SolveResult {
    const { maxBands, nonNegative, adaptive } = options;
    const floor = options.floor ?? 0;
    if (!(floor <= 0)) throw new RangeError(`solve: floor must be ≤ 0, got ${floor}`);
    if (!Number.isInteger(maxBands) || maxBands < 1 || maxBands > MAX_SH_BANDS) {
      throw new RangeError(`solve: maxBands must be an integer 1…${MAX_SH_BANDS}, got ${maxBands}`);
    }
    const n = ne.n;
    const nMax = shCount(maxBands);
    if (nMax > n) throw new RangeError(`solve: maxBands ${maxBands} needs ${nMax} coefficients, the normal equations have ${n}`);
    const H = ne.H, rhs = ne.rhs;
    for (let i = 0; i < nMax; i++) {
      for (let j = 0; j < nMax; j++) if (!Number.isFinite(H[i * n + j])) throw new RangeError('solve: normal equations are not finite (painted values too large?)');
      for (let c = 0; c < 3; c++) if (!Number.isFinite(rhs[c * n + i])) throw new RangeError('solve: normal equations are not finite (painted values too large?)');
    }
    let traceMax = 0;
    for (let i = 0; i < nMax; i++) traceMax += H[i * n + i];
    if (ne.rows === 0 || !(traceMax > 0)) return { bands: 1, coefficients: new Float64Array(3), rank: 0, iterations: 0 };

    const rank = numericalRank(H, nMax, n);
    const bands = adaptive ? adaptiveBands(rank, maxBands) : maxBands;
    const k = shCount(bands);
    const coefficients = new Float64Array(3 * k);
    let trace = 0;
    for (let i = 0; i < k; i++) trace += H[i * n + i];
    // The rows can be zero on the leading block only (transfer with nothing in the low bands).
    if (!(trace > 0)) return { bands, coefficients, rank, iterations: 0 };

    const scaleH = trace / k;
    const Hs = new Float64Array(k * k);
    for (let i = 0; i < k; i++) {
      for (let j = 0; j < k; j++) Hs[i * k + j] = H[i * n + j] / scaleH;
      Hs[i * k + i] += RIDGE;
    }

    const key = `${n}:${bands}`;
    if (key !== this.warmKey) {
      this.warmKey = key;
      this.warmActive.fill(undefined);
    }
    let iterations = 0;
    const g = new Float64Array(k);
    const x = new Float64Array(k);
    let L: Float64Array | undefined;
    let qp: DualActiveSetQP | undefined;
    if (nonNegative) {
      if (!this.qp || this.qp.n !== k) this.qp = new DualActiveSetQP(k);
      qp = this.qp;
      qp.setHessian(Hs);
    } else {
      L = new Float64Array(k * k);
      if (!choleskyFactor(Hs, k, L)) throw new Error('solve: regularised normal matrix is not positive definite');
    }
    const constraints = nonNegative ? constraintMatrix(bands) : undefined;
    const lower = floor < 0 && constraints ? new Float64Array(constraints.m) : undefined;

    for (let c = 0; c < 3; c++) {
      let scaleG = 0;
      for (let i = 0; i < k; i++) scaleG = Math.max(scaleG, Math.abs(rhs[c * n + i]));
      if (scaleG === 0) { this.warmActive[c] = undefined; continue; }
      for (let i = 0; i < k; i++) g[i] = rhs[c * n + i] / scaleG;
      if (qp && constraints) {
        // (x is the answer × scaleH / scaleG: so are its bounds)
        lower?.fill(floor * (scaleH / scaleG));
        const result = qp.solve(g, constraints.A, constraints.m, { warmStart: this.warmActive[c], rowNorm: constraints.rowNorm, lower });
        iterations += result.iterations;
        this.warmActive[c] = result.active;
        x.set(result.x);
        if (!result.converged) liftToFeasible(x, constraints.A, constraints.m, k, lower);
      } else {
        choleskySolve(L!, k, g, x);
      }
      const scale = scaleG / scaleH;
      for (let i = 0; i < k; i++) coefficients[3 * i + c] = x[i] * scale;
    }
    return { bands, coefficients, rank, iterations };
  }

  /** Forget the warm-start state (the next solve starts cold). */
  reset(): void {
    this.warmKey = '';
    this.warmActive.fill(undefined);
  }
}

/**
 * Safety net for a QP stopped by its iteration cap: raise the light uniformly (c₀ += δ / Y₀₀
 * adds δ in every direction) by the largest violation, so the answer is still non-negative (or
 * above its `lower` bounds).
 */
function liftToFeasible(x: Float64Array, A: Float64Array, m: number, k: number, lower?: Float64Array): void {
  let lowest = 0;
  for (let j = 0; j < m; j++) {
    let s = lower ? -lower[j] : 0;
    for (let i = 0; i < k; i++) s += A[j * k + i] * x[i];
    lowest = Math.min(lowest, s);
  }
  if (lowest < 0) x[0] -= lowest / Y00;
}

/** A cold solve (no warm-start state kept). */
export function solveLighting(ne: NormalEquations, options: SolveOptions): SolveResult {
  return new LightingSolver().solve(ne, options);
}
