// Rotating directions by the lighting's unit quaternion [x, y, z, w] (three.js order, v ↦ q v q*).
// The shown lighting is L′(ω) = L(R⁻¹ω) (CONVENTIONS.md), so a lookup of the rotated lighting
// along a world direction ω reads the design-frame lighting along R⁻¹ω: rotate the lookup
// direction, never the texels.

import type { Quaternion } from '../formats/Session.ts';

export const IDENTITY_ROTATION: Quaternion = [0, 0, 0, 1];

export function isIdentityQuaternion(q: Quaternion): boolean {
  return Math.abs(q[3]) >= 1 - 1e-12;
}

/**
 * out = R v (inverse = false) or R⁻¹ v (inverse = true) for the rotation R of q (normalised
 * here). v′ = v + w t + q⃗ × t with t = 2 q⃗ × v, the expansion of q v q*.
 */
export function rotateDirection(q: Quaternion, x: number, y: number, z: number, out: Float64Array | number[], inverse = false): void {
  const len = Math.hypot(q[0], q[1], q[2], q[3]);
  const s = inverse ? -1 / len : 1 / len;
  const qx = q[0] * s, qy = q[1] * s, qz = q[2] * s, qw = q[3] / len;
  const tx = 2 * (qy * z - qz * y), ty = 2 * (qz * x - qx * z), tz = 2 * (qx * y - qy * x);
  out[0] = x + qw * tx + (qy * tz - qz * ty);
  out[1] = y + qw * ty + (qz * tx - qx * tz);
  out[2] = z + qw * tz + (qx * ty - qy * tx);
}
