// The gain field's algebra (BaseEnvironment.ts): with Γ the base's Gram matrix of a channel, the
// diffuse light of a gain g = 1 + γ is L₀ + Γ γ, so a least-squares problem ½cᵀHc − gᵀc in the
// light's correction c = Γ γ is, in γ, ½γᵀ(Γ H Γ)γ − (Γ g)ᵀγ (Γ is symmetric).

import { GAIN_COEFFICIENTS, type BaseEnvironment } from './BaseEnvironment.ts';

/** Γ of `channel`, its leading n × n block (row-major). */
export function gramBlock(base: BaseEnvironment, channel: number, n: number): Float64Array {
  const N = GAIN_COEFFICIENTS, out = new Float64Array(n * n), from = channel * N * N;
  for (let i = 0; i < n; i++) out.set(base.gram.subarray(from + i * N, from + i * N + n), i * n);
  return out;
}

/** Γ H Γ for symmetric n × n Γ and H (row-major). */
export function congruence(gram: Float64Array, H: ArrayLike<number>, n: number): Float64Array {
  const HG = new Float64Array(n * n), out = new Float64Array(n * n);
  for (let i = 0; i < n; i++) for (let k = 0; k < n; k++) {
    const h = H[i * n + k];
    if (h === 0) continue;
    for (let j = 0; j < n; j++) HG[i * n + j] += h * gram[k * n + j];
  }
  for (let i = 0; i < n; i++) for (let k = 0; k < n; k++) {
    const g = gram[i * n + k];
    if (g === 0) continue;
    for (let j = 0; j < n; j++) out[i * n + j] += g * HG[k * n + j];
  }
  return out;
}

/** Γ v for the first `count` entries of v (the rest taken as 0): n values. */
export function gramTimes(gram: Float64Array, n: number, v: ArrayLike<number>, count = n, stride = 1, offset = 0): Float64Array {
  const out = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    let s = 0;
    for (let k = 0; k < count; k++) s += gram[i * n + k] * v[offset + k * stride];
    out[i] = s;
  }
  return out;
}
