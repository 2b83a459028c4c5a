// The shadow catcher's ratio (shadowCatcher.ts) against the analytic answer: under uniform light,
// a point of the ground at distance d from where a sphere of radius R touches it loses the sphere's
// cosine-weighted form factor, F = R² cos β / D² = R³ / (d² + R²)^{3/2} (D the distance to the
// centre, β its angle from the normal; the sphere is wholly above the horizon), so r = 1 − F.
import { describe, expect, it } from 'vitest';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { groundNormal, groundPlane, groundTransfer, shadowRatio } from '../src/core/compositing/shadowCatcher.ts';
import { unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';

describe('shadow catcher', () => {
  const R = 0.5;
  const sphere = icosphere(4, R);
  for (let v = 0; v < sphere.positions.length / 3; v++) sphere.positions[3 * v + 1] += R; // resting on y = 0

  it('the ground plane lies under the model at its lowest point, facing up, centred under it', () => {
    const ground = groundPlane(sphere, { cells: 8, extent: 2 });
    const y = new Set(Array.from({ length: ground.positions.length / 3 }, (_, v) => ground.positions[3 * v + 1]));
    expect([...y]).toHaveLength(1);
    expect([...y][0]).toBeCloseTo(0, 6);
    const xs = Array.from({ length: ground.positions.length / 3 }, (_, v) => ground.positions[3 * v]);
    expect(Math.min(...xs) + Math.max(...xs)).toBeCloseTo(0, 5);
    expect(Math.max(...xs)).toBeCloseTo(2 * Math.sqrt(3) * R, 4); // 2 bounding-sphere radii of the sphere's box
    for (let v = 0; v < ground.normals.length / 3; v++) expect([ground.normals[3 * v], ground.normals[3 * v + 1], ground.normals[3 * v + 2]].map((c) => c + 0)).toEqual([0, 1, 0]); // (+ 0: −0 is level too)
    const lowest = Math.min(...Array.from({ length: sphere.positions.length / 3 }, (_, v) => sphere.positions[3 * v + 1]));
    expect(groundPlane(sphere, { height: -0.25, cells: 2 }).positions[1]).toBeCloseTo(lowest - 0.25, 6);
  });

  it('under uniform light the ground keeps 1 − R³/(d² + R²)^{3/2} of its light, d from the contact point (seed-free: Hammersley rays)', () => {
    const bands = 3, n = bands * bands;
    const ground = groundPlane(sphere, { cells: 16, extent: 2 });
    const transfer = groundTransfer(sphere, ground, { bands, samples: 4096, shadows: true });
    // Uniform white light: only the constant coefficient.
    const coefficients = new Float64Array(3 * n);
    coefficients.fill(1, 0, 3);
    const ratio = shadowRatio(transfer, bands, coefficients);
    let checked = 0, worst = 0;
    for (let v = 0; v < ground.positions.length / 3; v++) {
      const d = Math.hypot(ground.positions[3 * v], ground.positions[3 * v + 2]);
      if (d < 0.3 * R || d > 3 * R) continue;
      const expected = 1 - R ** 3 / (d * d + R * R) ** 1.5;
      worst = Math.max(worst, Math.abs(ratio[3 * v] - expected));
      expect(ratio[3 * v + 1]).toBe(ratio[3 * v]);
      checked++;
    }
    console.log(`shadow catcher vs the analytic form factor: ${checked} ground vertices, worst error ${worst.toFixed(4)}`);
    expect(checked).toBeGreaterThan(40);
    expect(worst).toBeLessThan(0.01);
    // Far from the sphere nothing is taken: the plane's corners keep (almost) all their light.
    expect(ratio[0]).toBeGreaterThan(0.98);
  });

  it('a tilted ground is a plane through the point under the centre, its normals the tilt\'s, and the sphere on it shadows it as the form factor says', () => {
    const [pitch, roll] = [20, -12];
    const n = groundNormal(pitch, roll);
    expect(Math.hypot(...n)).toBeCloseTo(1, 12);
    expect(groundNormal(0, 90)[0]).toBeCloseTo(-1, 12); // roll turns +Y towards −X, pitch towards +Z
    expect(groundNormal(90, 0)[2]).toBeCloseTo(1, 12);
    const lowest = Math.min(...Array.from({ length: sphere.positions.length / 3 }, (_, v) => sphere.positions[3 * v + 1]));
    // Height that makes the tilted plane touch the sphere (centre (0, R, 0)): n · (c − p₀) = R.
    const height = R - lowest - R / n[1];
    const ground = groundPlane(sphere, { height, pitch, roll, cells: 16, extent: 2 });
    const pivot = [0, lowest + height, 0];
    for (let v = 0; v < ground.positions.length / 3; v++) {
      const offset = [0, 1, 2].map((k) => ground.positions[3 * v + k] - pivot[k]);
      expect(Math.abs(offset[0] * n[0] + offset[1] * n[1] + offset[2] * n[2])).toBeLessThan(1e-5);
      expect(ground.normals[3 * v + 1]).toBeCloseTo(n[1], 6);
    }
    const bands = 3;
    const transfer = groundTransfer(sphere, ground, { bands, samples: 4096, shadows: true });
    const coefficients = new Float64Array(3 * bands * bands);
    coefficients.fill(1, 0, 3);
    const ratio = shadowRatio(transfer, bands, coefficients, n);
    const contact = [-R * n[0], R - R * n[1], -R * n[2]];
    let checked = 0, worst = 0;
    for (let v = 0; v < ground.positions.length / 3; v++) {
      const d = Math.hypot(...[0, 1, 2].map((k) => ground.positions[3 * v + k] - contact[k]));
      if (d < 0.3 * R || d > 3 * R) continue;
      worst = Math.max(worst, Math.abs(ratio[3 * v] - (1 - R ** 3 / (d * d + R * R) ** 1.5)));
      checked++;
    }
    console.log(`tilted shadow catcher vs the form factor: ${checked} ground vertices, worst error ${worst.toFixed(4)}`);
    expect(checked).toBeGreaterThan(40);
    expect(worst).toBeLessThan(0.01);
  });

  it('with no model in the way the ratio is 1 whatever the light; a dark sky leaves the ground as it is', () => {
    const bands = 2, n = bands * bands;
    const open = new Float32Array(2 * n);
    unshadowedTransfer(bands, 0, 1, 0, open, 0);
    unshadowedTransfer(bands, 0, 1, 0, open, n);
    const light = Float64Array.from({ length: 3 * n }, (_, k) => 0.3 + 0.1 * (k % 5));
    expect(Array.from(shadowRatio(open, bands, light)).every((r) => Math.abs(r - 1) < 1e-6)).toBe(true);
    expect(Array.from(shadowRatio(open, bands, new Float64Array(3 * n)))).toEqual([1, 1, 1, 1, 1, 1]);
    // A transfer computed at more bands serves fewer: its first bands² coefficients.
    const wide = new Float32Array(2 * 9);
    unshadowedTransfer(3, 0, 1, 0, wide, 0);
    unshadowedTransfer(3, 0, 1, 0, wide, 9);
    expect(Array.from(shadowRatio(wide, bands, light, [0, 1, 0], 9)).every((r) => Math.abs(r - 1) < 1e-6)).toBe(true);
  });
});
