// The lighting rotation as the panel's Yaw / Pitch / Roll fields show it: degrees of the core's
// intrinsic Y-X-Z angles (src/core/rotation/quaternion.ts: yaw about +Y, pitch about +X, roll
// about +Z). Editing one field keeps the other two angles exactly as the fields hold them (not as
// rounded on screen), so typing a yaw never nudges the pitch or roll; and the fields keep what
// was typed (pitch 120 stays 120, not the canonical yaw 180, pitch 60, roll 180 of the same turn).

import type { Quaternion } from '../core/math/geometry.ts';
import { canonicalRotation, quaternionFromYawPitchRoll, yawPitchRollFromQuaternion } from '../core/rotation/quaternion.ts';

export { canonicalRotation };

export const ROTATION_AXES = ['yaw', 'pitch', 'roll'] as const;
export type RotationAxis = (typeof ROTATION_AXES)[number];

const DEGREES = 180 / Math.PI;

/** [yaw, pitch, roll] of q in degrees (pitch in [−90, 90], yaw and roll in (−180, 180]). */
export function anglesInDegrees(q: Quaternion): [number, number, number] {
  const [yaw, pitch, roll] = yawPitchRollFromQuaternion(q);
  return [yaw * DEGREES, pitch * DEGREES, roll * DEGREES];
}

/** The canonical rotation of [yaw, pitch, roll] in degrees (any values: pitch 120 is a valid angle). */
export function rotationFromDegrees(degrees: readonly [number, number, number]): Quaternion {
  degrees.forEach((d, k) => {
    if (!Number.isFinite(d)) throw new RangeError(`rotation: ${ROTATION_AXES[k]} must be a finite number of degrees, got ${d}`);
  });
  return canonicalRotation(quaternionFromYawPitchRoll(degrees[0] / DEGREES, degrees[1] / DEGREES, degrees[2] / DEGREES));
}

/** q with one angle replaced by `degrees` (the other two kept exactly), canonical. */
export function withAngle(q: Quaternion, axis: RotationAxis, degrees: number): Quaternion {
  const angles = anglesInDegrees(q);
  angles[ROTATION_AXES.indexOf(axis)] = degrees;
  return rotationFromDegrees(angles);
}

/** Whether two rotations are written the same (an edit that changes nothing records nothing). */
export function sameRotation(a: readonly number[], b: readonly number[]): boolean {
  return a.length === b.length && a.every((x, k) => x === b[k]);
}

/** An angle as a field shows it: at most one decimal, never "-0". */
export function formatDegrees(degrees: number): string {
  const rounded = Math.round(degrees * 10) / 10;
  return String(rounded === 0 ? 0 : rounded);
}
