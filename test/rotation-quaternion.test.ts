import { describe, expect, test } from 'vitest';
import fc from 'fast-check';
import { Euler, Matrix4, Quaternion as ThreeQuaternion, Vector3 } from 'three';
import {
  conjugateQuaternion, environmentLookupDirection, environmentLookupMatrix, matrix3FromQuaternion, multiplyQuaternions, normalizeQuaternion,
  quaternionAngle, quaternionFromAxisAngle, quaternionFromRotationVector, quaternionFromYawPitchRoll, rotateVector,
  rotationVectorFromQuaternion, yawPitchRollFromQuaternion, type Quaternion,
} from '../src/core/rotation/quaternion.ts';
import { quaternionFromUnitVectors, trackballPoint, trackballRotation } from '../src/core/rotation/trackball.ts';
import { mulberry32 as rng } from '../src/core/seededRandom.ts';

const three = (q: ArrayLike<number>) => new ThreeQuaternion(q[0], q[1], q[2], q[3]);
const tuple = (q: ThreeQuaternion): Quaternion => [q.x, q.y, q.z, q.w];
function randomQuaternion(random: () => number): Quaternion {
  return tuple(new ThreeQuaternion(random() - 0.5, random() - 0.5, random() - 0.5, random() - 0.5).normalize());
}
/** Same rotation (q ~ −q). */
function expectSameRotation(a: ArrayLike<number>, b: ArrayLike<number>, digits = 12): void {
  const sign = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1 : 1;
  for (let k = 0; k < 4; k++) expect(a[k]).toBeCloseTo(sign * b[k], digits);
}

describe('quaternion helpers against three.js', () => {
  test('multiply, conjugate, normalise, axis–angle, matrix and rotating vectors (seed 1)', () => {
    const random = rng(1);
    for (let t = 0; t < 20; t++) {
      const a = randomQuaternion(random), b = randomQuaternion(random);
      expectSameRotation(multiplyQuaternions(a, b), tuple(three(a).multiply(three(b))), 14);
      expectSameRotation(conjugateQuaternion(a), tuple(three(a).invert()), 14);
      const raw: Quaternion = [random() - 0.5, random() - 0.5, random() - 0.5, random() - 0.5];
      expectSameRotation(normalizeQuaternion(raw), tuple(three(raw).normalize()), 14);
      const axis = [random() - 0.5, random() - 0.5, random() - 0.5], angle = 6 * random() - 3;
      expectSameRotation(quaternionFromAxisAngle(axis, angle), tuple(new ThreeQuaternion().setFromAxisAngle(new Vector3(...axis).normalize(), angle)), 14);
      const m4 = new Matrix4().makeRotationFromQuaternion(three(a)).elements;
      const m3 = matrix3FromQuaternion(a);
      for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) expect(m3[3 * i + j]).toBeCloseTo(m4[4 * j + i], 14);
      const v = new Vector3(random() - 0.5, random() - 0.5, random() - 0.5);
      const forward = rotateVector(a, v.x, v.y, v.z), back = rotateVector(a, v.x, v.y, v.z, [0, 0, 0], true);
      const f3 = v.clone().applyQuaternion(three(a)), b3 = v.clone().applyQuaternion(three(a).invert());
      expect([forward[0], forward[1], forward[2]].map((x, k) => x - [f3.x, f3.y, f3.z][k]).every((d) => Math.abs(d) < 1e-14)).toBe(true);
      expect([back[0], back[1], back[2]].map((x, k) => x - [b3.x, b3.y, b3.z][k]).every((d) => Math.abs(d) < 1e-14)).toBe(true);
      // the lookup is R⁻¹, as a direction and as a column-major GLSL mat3
      const lookup = environmentLookupDirection(a, v.x, v.y, v.z);
      for (let k = 0; k < 3; k++) expect(lookup[k]).toBeCloseTo(back[k], 14);
      const L = environmentLookupMatrix(a);
      const viaMatrix = new Vector3(v.x, v.y, v.z).applyMatrix3({ elements: Array.from(L) } as never);
      expect(viaMatrix.x).toBeCloseTo(b3.x, 6);
      expect(viaMatrix.y).toBeCloseTo(b3.y, 6);
      expect(viaMatrix.z).toBeCloseTo(b3.z, 6);
    }
  });

  test('rotation vectors: exp and log round trip, small and near-π angles (seed 2)', () => {
    const random = rng(2);
    for (const scale of [1e-9, 1e-5, 0.05, 1, 3.1]) {
      for (let t = 0; t < 10; t++) {
        const v = new Vector3(random() - 0.5, random() - 0.5, random() - 0.5).normalize().multiplyScalar(scale);
        const q = quaternionFromRotationVector(v.x, v.y, v.z);
        expectSameRotation(q, tuple(new ThreeQuaternion().setFromAxisAngle(v.clone().normalize(), scale)), 14);
        const back = rotationVectorFromQuaternion(q);
        expect(back[0]).toBeCloseTo(v.x, 12);
        expect(back[1]).toBeCloseTo(v.y, 12);
        expect(back[2]).toBeCloseTo(v.z, 12);
      }
    }
    expect(quaternionFromRotationVector(0, 0, 0)).toEqual([0, 0, 0, 1]);
    expect(quaternionAngle([0, 0, 0, 1], quaternionFromAxisAngle([1, 2, 3], 0.7))).toBeCloseTo(0.7, 12);
    expect(quaternionAngle([0, 0, 0, 1], [0, 0, 0, -1])).toBe(0);
  });

  test('yaw/pitch/roll is three.js Euler(pitch, yaw, roll, "YXZ"): both ways, round trip (fast-check, seed 3)', () => {
    fc.assert(
      fc.property(
        fc.double({ min: -Math.PI + 1e-6, max: Math.PI, noNaN: true }),
        fc.double({ min: -Math.PI / 2 + 1e-3, max: Math.PI / 2 - 1e-3, noNaN: true }),
        fc.double({ min: -Math.PI + 1e-6, max: Math.PI, noNaN: true }),
        (yaw, pitch, roll) => {
          const q = quaternionFromYawPitchRoll(yaw, pitch, roll);
          expectSameRotation(q, tuple(new ThreeQuaternion().setFromEuler(new Euler(pitch, yaw, roll, 'YXZ'))), 13);
          const [y2, p2, r2] = yawPitchRollFromQuaternion(q);
          expect(y2).toBeCloseTo(yaw, 8);
          expect(p2).toBeCloseTo(pitch, 8);
          expect(r2).toBeCloseTo(roll, 8);
          const e = new Euler().setFromQuaternion(three(q), 'YXZ');
          expect(e.y).toBeCloseTo(y2, 8);
          expect(e.x).toBeCloseTo(p2, 8);
          expect(e.z).toBeCloseTo(r2, 8);
        },
      ),
      { seed: 3, numRuns: 200 },
    );
  });

  test('yaw/pitch/roll at the gimbal poles still reproduce the rotation', () => {
    for (const pitch of [Math.PI / 2, -Math.PI / 2]) {
      for (const [yaw, roll] of [[0.3, 0.9], [-2, 1], [0, 0]]) {
        const q = quaternionFromYawPitchRoll(yaw, pitch, roll);
        const angles = yawPitchRollFromQuaternion(q);
        expect(Math.abs(angles[1])).toBeCloseTo(Math.PI / 2, 5);
        expect(angles[2]).toBe(0);
        expect(quaternionAngle(quaternionFromYawPitchRoll(...angles), q)).toBeLessThan(1e-6);
      }
    }
    // the axes: yaw about +Y, pitch about +X, roll about +Z
    expectSameRotation(quaternionFromYawPitchRoll(0.4, 0, 0), quaternionFromAxisAngle([0, 1, 0], 0.4), 15);
    expectSameRotation(quaternionFromYawPitchRoll(0, 0.4, 0), quaternionFromAxisAngle([1, 0, 0], 0.4), 15);
    expectSameRotation(quaternionFromYawPitchRoll(0, 0, 0.4), quaternionFromAxisAngle([0, 0, 1], 0.4), 15);
  });

  test('errors name what was wrong', () => {
    expect(() => normalizeQuaternion([0, 0, 0, 0])).toThrow(/quaternion: quaternion must be finite and non-zero/);
    expect(() => matrix3FromQuaternion([1, 2, 3])).toThrow(/needs 4 numbers/);
    expect(() => quaternionFromAxisAngle([0, 0, 0], 1)).toThrow(/non-zero axis/);
    expect(() => quaternionFromYawPitchRoll(NaN, 0, 0)).toThrow(/yaw, pitch and roll must be finite/);
    expect(() => trackballPoint(0, 0, 0)).toThrow(/trackball: radius must be positive/);
    expect(() => trackballPoint(Infinity, 0)).toThrow(/trackball: screen point must be finite/);
  });
});

describe('corner-sphere trackball', () => {
  test('the sphere point under the cursor follows it (seed 4)', () => {
    const random = rng(4);
    for (let t = 0; t < 30; t++) {
      const from = [1.4 * random() - 0.7, 1.4 * random() - 0.7], to = [1.4 * random() - 0.7, 1.4 * random() - 0.7];
      const q = trackballRotation(from, to);
      const a = trackballPoint(from[0], from[1]), b = trackballPoint(to[0], to[1]);
      const moved = rotateVector(q, a[0], a[1], a[2]);
      for (let k = 0; k < 3; k++) expect(moved[k]).toBeCloseTo(b[k], 12);
      // and by the smallest turn: the rotation angle is the angle between the two points
      expect(quaternionAngle([0, 0, 0, 1], q)).toBeCloseTo(Math.acos(Math.min(1, a[0] * b[0] + a[1] * b[1] + a[2] * b[2])), 7);
    }
  });

  test('the trackball surface: the sphere inside r/√2, the hyperbolic sheet outside, continuous', () => {
    const p = trackballPoint(0, 0);
    expect(p).toEqual([0, 0, 1]);
    const inside = trackballPoint(0.6, 0, 1);
    expect(inside[0]).toBeCloseTo(0.6, 14);
    expect(inside[2]).toBeCloseTo(0.8, 14);
    const just = Math.SQRT1_2;
    const a = trackballPoint(just - 1e-9, 0), b = trackballPoint(just + 1e-9, 0);
    expect(Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2])).toBeLessThan(1e-8);
    // far outside the ball still turns it, towards 90°
    const far = trackballPoint(50, 0);
    expect(far[2]).toBeGreaterThan(0);
    expect(far[2]).toBeLessThan(0.001);
    // a horizontal drag to the right turns about +Y (the top of the screen stays put)
    const q = trackballRotation([-0.2, 0], [0.2, 0]);
    expect(q[1]).toBeGreaterThan(0);
    expect(Math.abs(q[0]) + Math.abs(q[2])).toBeLessThan(1e-14);
  });

  test('view axes are carried into world axes by the camera orientation', () => {
    const camera = quaternionFromAxisAngle([0.2, 1, 0.1], 1.2); // view → world
    const from = [0.1, 0.3], to = [-0.25, 0.05];
    const world = trackballRotation(from, to, 1, camera);
    const a = trackballPoint(from[0], from[1]), b = trackballPoint(to[0], to[1]);
    const aw = rotateVector(camera, a[0], a[1], a[2]), bw = rotateVector(camera, b[0], b[1], b[2]);
    const moved = rotateVector(world, aw[0], aw[1], aw[2]);
    for (let k = 0; k < 3; k++) expect(moved[k]).toBeCloseTo(bw[k], 12);
  });

  test('unit-vector arcs, including opposite vectors', () => {
    const q = quaternionFromUnitVectors([1, 0, 0], [0, 1, 0]);
    expectSameRotation(q, quaternionFromAxisAngle([0, 0, 1], Math.PI / 2), 14);
    for (const a of [[1, 0, 0], [0, 0, 1], [0.6, 0.8, 0]]) {
      const half = quaternionFromUnitVectors(a, a.map((x) => -x));
      const moved = rotateVector(half, a[0], a[1], a[2]);
      for (let k = 0; k < 3; k++) expect(moved[k]).toBeCloseTo(-a[k], 14);
    }
    const q3 = quaternionFromUnitVectors([0, 0, 1], [0, 0, 1]);
    expect(q3).toEqual([0, 0, 0, 1]);
  });
});
