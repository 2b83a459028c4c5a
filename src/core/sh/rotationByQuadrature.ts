// SH rotation by brute-force projection — the reference the fast recursive rotation is tested
// against. Rotating the environment, L′(ω) = L(R⁻¹ω) (docs/conventions.md), maps each band onto
// itself, so with L = Σⱼ cⱼ Yⱼ the rotated coefficients are
//   c′ᵢ = ∫ Yᵢ(ω) L(R⁻¹ω) dω = Σⱼ Mᵢⱼ cⱼ,   Mᵢⱼ = ∫ Yᵢ(ω) Yⱼ(R⁻¹ω) dω.
// The integrand is a polynomial of degree ≤ 2(bands − 1) in ω, so sphereQuadrature(bands) (exact
// to degree 2·bands − 1) computes M exactly up to rounding. Cost O(bands² · n²) — fine for an
// oracle and for occasional use, not for dragging at 8 bands.

import { evalSH, MAX_SH_BANDS, shCount } from './basis.ts';
import { sphereQuadrature } from './quadrature.ts';

/** Unit quaternion [x, y, z, w] (three.js order). */
export type QuaternionXYZW = readonly [number, number, number, number];

/**
 * n×n row-major M (n = bands²) with c′ = M c giving L′(ω) = L(R⁻¹ω), R the rotation of the unit
 * quaternion q (three.js convention: v ↦ q v q*). q is normalised; a zero or non-finite q throws.
 */
export function shRotationMatrixByQuadrature(bands: number, q: QuaternionXYZW): Float64Array {
  if (!Number.isInteger(bands) || bands < 1 || bands > MAX_SH_BANDS) throw new RangeError(`sh: rotation bands must be 1…${MAX_SH_BANDS}, got ${bands}`);
  const length = Math.hypot(q[0], q[1], q[2], q[3]);
  if (!Number.isFinite(length) || length === 0) throw new RangeError(`sh: rotation quaternion must be finite and non-zero, got [${q.join(', ')}]`);
  // R⁻¹ is the rotation of the conjugate quaternion.
  const qx = -q[0] / length, qy = -q[1] / length, qz = -q[2] / length, qw = q[3] / length;
  const n = shCount(bands);
  const quad = sphereQuadrature(bands);
  const yAt = new Float64Array(n);
  const yFrom = new Float64Array(n);
  const M = new Float64Array(n * n);
  for (let k = 0; k < quad.count; k++) {
    const x = quad.directions[3 * k], y = quad.directions[3 * k + 1], z = quad.directions[3 * k + 2];
    // v′ = v + w t + q⃗ × t with t = 2 q⃗ × v (the expansion of q v q*).
    const tx = 2 * (qy * z - qz * y), ty = 2 * (qz * x - qx * z), tz = 2 * (qx * y - qy * x);
    let rx = x + qw * tx + (qy * tz - qz * ty);
    let ry = y + qw * ty + (qz * tx - qx * tz);
    let rz = z + qw * tz + (qx * ty - qy * tx);
    const rl = Math.hypot(rx, ry, rz);
    rx /= rl; ry /= rl; rz /= rl;
    evalSH(bands, x, y, z, yAt);
    evalSH(bands, rx, ry, rz, yFrom);
    const w = quad.weights[k];
    // Only same-band pairs can be non-zero; the other entries stay exactly 0.
    for (let l = 0; l < bands; l++) {
      const lo = l * l, hi = (l + 1) * (l + 1);
      for (let i = lo; i < hi; i++) {
        const wy = w * yAt[i];
        for (let j = lo; j < hi; j++) M[i * n + j] += wy * yFrom[j];
      }
    }
  }
  return M;
}

/** c′ = M c for bands²·3 coefficient-major RGB coefficients (a new array). */
export function applySHRotation(M: Float64Array, coefficients: ArrayLike<number>, bands: number): Float64Array {
  const n = shCount(bands);
  if (M.length !== n * n) throw new RangeError(`sh: rotation matrix has ${M.length} entries, ${bands} bands need ${n * n}`);
  if (coefficients.length !== 3 * n) throw new RangeError(`sh: ${bands}-band RGB lighting needs ${3 * n} coefficients, got ${coefficients.length}`);
  const out = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    let r = 0, g = 0, b = 0;
    for (let j = 0; j < n; j++) {
      const mij = M[i * n + j];
      if (mij === 0) continue;
      r += mij * coefficients[3 * j];
      g += mij * coefficients[3 * j + 1];
      b += mij * coefficients[3 * j + 2];
    }
    out[3 * i] = r;
    out[3 * i + 1] = g;
    out[3 * i + 2] = b;
  }
  return out;
}
