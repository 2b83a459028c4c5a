// The directions ωⱼ at which the solved light must be non-negative (Okabe et al. 2006, eq. 3:
// Σᵢ cᵢ Yᵢ(ωⱼ) ≥ 0). The paper asks for "every point"; a finite, near-uniform set stands in for
// it, dense enough that an 8-band light which is ≥ 0 on the set dips only negligibly below zero
// between its points: solved lights pressed against zero dip to about −2e-4 of their maximum at
// 6–8 bands, −2e-5 at 3 bands (test/solve-lighting.test.ts bounds it on an 8× denser set).
//
// The set is a spherical Fibonacci lattice (Swinbank & Purser 2006; González 2010):
// zₖ = 1 − (2k + 1)/N, φₖ = k · π(3 − √5) (the golden angle), which is near-uniform, has no
// clustering at the poles and exists for any N.

import { evalSH, MAX_SH_BANDS, shCount } from '../sh/basis.ts';

/** Size of the non-negativity set: mean spacing √(4π/N) ≈ 4.0°, about a twelfth of band 7's half-wavelength. */
export const NON_NEGATIVITY_DIRECTION_COUNT = 2562;

const GOLDEN_ANGLE = Math.PI * (3 - Math.sqrt(5));

/** N unit directions of the spherical Fibonacci lattice, xyz interleaved. */
export function fibonacciDirections(count: number): Float64Array {
  if (!Number.isInteger(count) || count < 1) throw new RangeError(`solve: direction count must be a positive integer, got ${count}`);
  const out = new Float64Array(3 * count);
  for (let k = 0; k < count; k++) {
    const z = 1 - (2 * k + 1) / count;
    const s = Math.sqrt(Math.max(0, 1 - z * z));
    const phi = k * GOLDEN_ANGLE;
    out[3 * k] = s * Math.cos(phi);
    out[3 * k + 1] = s * Math.sin(phi);
    out[3 * k + 2] = z;
  }
  return out;
}

let directionsCache: Float64Array | undefined;

/** The non-negativity directions (shared, do not modify). */
export function constraintDirections(): Float64Array {
  directionsCache ??= fibonacciDirections(NON_NEGATIVITY_DIRECTION_COUNT);
  return directionsCache;
}

export interface ConstraintMatrix {
  /** m × k row-major: row j holds Y₀ … Y_{k−1} at direction j, so (A c)ⱼ = L(ωⱼ). */
  A: Float64Array;
  /** Number of constraints (directions). */
  m: number;
  /** Number of coefficients (bands²). */
  k: number;
  /** ‖row‖, the same for every row: Σᵢ Yᵢ(ω)² = bands²/(4π) by the addition theorem. */
  rowNorm: number;
}

const matrixCache = new Map<number, ConstraintMatrix>();

/** The constraint matrix for a solve with `bands` bands (cached; shared, do not modify). */
export function constraintMatrix(bands: number): ConstraintMatrix {
  if (!Number.isInteger(bands) || bands < 1 || bands > MAX_SH_BANDS) throw new RangeError(`solve: bands must be 1…${MAX_SH_BANDS}, got ${bands}`);
  let cached = matrixCache.get(bands);
  if (!cached) {
    const dirs = constraintDirections();
    const m = dirs.length / 3;
    const k = shCount(bands);
    const A = new Float64Array(m * k);
    for (let j = 0; j < m; j++) evalSH(bands, dirs[3 * j], dirs[3 * j + 1], dirs[3 * j + 2], A, j * k);
    cached = { A, m, k, rowNorm: Math.sqrt(k / (4 * Math.PI)) };
    matrixCache.set(bands, cached);
  }
  return cached;
}
