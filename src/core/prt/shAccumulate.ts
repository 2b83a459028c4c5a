// Σₖ Yᵢ(ωₖ) over a batch of unit directions, for every i < bands², in the basis of
// docs/conventions.md — the projection step of the transfer estimator.
//
// Same recurrences as core/sh/basis.ts evalSH (Sloan, "Efficient spherical harmonic evaluation",
// JCGT 2013): Yₗᵐ = Kₗᵐ·P̂ₗᵐ(z)·Re/Im((x + iy)^m) with the polynomial P̂ₗᵐ = Pₗᵐ(cos θ)/sinᵐθ,
//   P̂ₘᵐ = (2m − 1)!!,  P̂ₘ₊₁ᵐ = (2m + 1) z P̂ₘᵐ,  P̂ₗᵐ = ((2l − 1) z P̂ₗ₋₁ᵐ − (l + m − 1) P̂ₗ₋₂ᵐ)/(l − m),
// but turned inside out: the loops run over the directions innermost (one tight loop per (l, m)
// over arrays of the batch), and the constants Kₗᵐ are applied once to the sums instead of to
// every direction. evalSH per ray costs ~7× more at 8 bands (it branches per term and writes 64
// values that are then added); here each (l, |m|) is one multiply-add recurrence and two sums.

import { MAX_SH_BANDS } from '../sh/basis.ts';

function factorial(n: number): number {
  let f = 1;
  for (let k = 2; k <= n; k++) f *= k;
  return f;
}

/** Kₗᵐ (times √2 for m > 0), flat [l·MAX + m]. */
const K = new Float64Array(MAX_SH_BANDS * MAX_SH_BANDS);
for (let l = 0; l < MAX_SH_BANDS; l++) {
  for (let m = 0; m <= l; m++) {
    const k = Math.sqrt(((2 * l + 1) / (4 * Math.PI)) * (factorial(l - m) / factorial(l + m)));
    K[l * MAX_SH_BANDS + m] = m === 0 ? k : Math.SQRT2 * k;
  }
}

export class SHAccumulator {
  private cosM = new Float64Array(0);
  private sinM = new Float64Array(0);
  private pA = new Float64Array(0);
  private pB = new Float64Array(0);

  private reserve(count: number): void {
    if (this.cosM.length >= count) return;
    this.cosM = new Float64Array(count);
    this.sinM = new Float64Array(count);
    this.pA = new Float64Array(count);
    this.pB = new Float64Array(count);
  }

  /** sum[i] += Σₖ Yᵢ(x[k], y[k], z[k]) for k < count, i < bands² (1 ≤ bands ≤ 8). */
  accumulate(bands: number, x: Float64Array, y: Float64Array, z: Float64Array, count: number, sum: Float64Array): void {
    if (!(bands >= 1 && bands <= MAX_SH_BANDS)) throw new Error(`prt: bands must be 1…${MAX_SH_BANDS}, got ${bands}`);
    if (count === 0) return;
    this.reserve(count);
    const cosM = this.cosM, sinM = this.sinM;
    let pPrev = this.pA, pCur = this.pB;

    // m = 0: Yₗ⁰ = Kₗ⁰ P̂ₗ⁰(z), P̂₀⁰ = 1, P̂₁⁰ = z (Legendre polynomials).
    sum[0] += K[0] * count;
    if (bands > 1) {
      let s = 0;
      for (let k = 0; k < count; k++) { const zk = z[k]; pPrev[k] = 1; pCur[k] = zk; s += zk; }
      sum[2] += K[MAX_SH_BANDS] * s; // index of (1, 0)
      for (let l = 2; l < bands; l++) {
        const a = (2 * l - 1) / l, b = (l - 1) / l;
        let t = 0;
        for (let k = 0; k < count; k++) {
          const p = a * z[k] * pCur[k] - b * pPrev[k];
          pPrev[k] = p; // becomes pCur after the swap
          t += p;
        }
        const swap = pPrev; pPrev = pCur; pCur = swap;
        sum[l * l + l] += K[l * MAX_SH_BANDS] * t;
      }
    }

    // m ≥ 1: (cosM, sinM) = Re/Im (x + iy)^m, advanced one m at a time.
    let pmm = 1; // (2m − 1)!!
    for (let m = 1; m < bands; m++) {
      pmm *= 2 * m - 1;
      const hasNext = m + 1 < bands;
      const c1 = (2 * m + 1) * pmm;
      let sc = 0, ss = 0, sc1 = 0, ss1 = 0;
      for (let k = 0; k < count; k++) {
        let c: number, s: number;
        if (m === 1) { c = x[k]; s = y[k]; }
        else {
          const cp = cosM[k], sp = sinM[k];
          c = cp * x[k] - sp * y[k];
          s = cp * y[k] + sp * x[k];
        }
        cosM[k] = c; sinM[k] = s;
        sc += c; ss += s;
        // l = m + 1: P̂ = (2m + 1) z P̂ₘᵐ; keep P̂ₘᵐ (a constant) and P̂ₘ₊₁ᵐ for the recurrence.
        const p1 = c1 * z[k];
        pPrev[k] = pmm;
        pCur[k] = p1;
        sc1 += p1 * c; ss1 += p1 * s;
      }
      const base = m * m + m;
      sum[base + m] += K[m * MAX_SH_BANDS + m] * pmm * sc;
      sum[base - m] += K[m * MAX_SH_BANDS + m] * pmm * ss;
      if (!hasNext) continue;
      const base1 = (m + 1) * (m + 1) + (m + 1);
      sum[base1 + m] += K[(m + 1) * MAX_SH_BANDS + m] * sc1;
      sum[base1 - m] += K[(m + 1) * MAX_SH_BANDS + m] * ss1;
      for (let l = m + 2; l < bands; l++) {
        const a = (2 * l - 1) / (l - m), b = (l + m - 1) / (l - m);
        let tc = 0, ts = 0;
        for (let k = 0; k < count; k++) {
          const p = a * z[k] * pCur[k] - b * pPrev[k];
          pPrev[k] = p;
          tc += p * cosM[k];
          ts += p * sinM[k];
        }
        const swap = pPrev; pPrev = pCur; pCur = swap;
        const bl = l * l + l, kl = K[l * MAX_SH_BANDS + m];
        sum[bl + m] += kl * tc;
        sum[bl - m] += kl * ts;
      }
    }
  }
}
