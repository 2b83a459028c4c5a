import { describe, expect, test } from 'vitest';
import { SphericalHarmonics3, Vector3 } from 'three';
import { evalSH, shCount, shIndex, MAX_SH_BANDS } from '../src/core/sh/basis.ts';
import { sphereQuadrature } from '../src/core/sh/quadrature.ts';

describe('SH basis', () => {
  test('orthonormal up to 8 bands under an exact quadrature', () => {
    const bands = MAX_SH_BANDS;
    const n = shCount(bands);
    const q = sphereQuadrature(bands + 1); // exact to degree 2·bands + 1 ≥ 2(bands − 1)
    const y = new Float64Array(n);
    const gram = new Float64Array(n * n);
    for (let k = 0; k < q.count; k++) {
      evalSH(bands, q.directions[3 * k], q.directions[3 * k + 1], q.directions[3 * k + 2], y);
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) gram[i * n + j] += q.weights[k] * y[i] * y[j];
    }
    let worst = 0;
    for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) worst = Math.max(worst, Math.abs(gram[i * n + j] - (i === j ? 1 : 0)));
    expect(worst).toBeLessThan(1e-12);
  });

  test('equals three.js SphericalHarmonics3 basis for l ≤ 2', () => {
    const ours = new Float64Array(9);
    const threeBasis = new Array<number>(9);
    for (const d of [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.3, -0.5, 0.81], [-0.7, 0.2, -0.3]]) {
      const v = new Vector3(d[0], d[1], d[2]).normalize();
      SphericalHarmonics3.getBasisAt(v, threeBasis);
      evalSH(3, v.x, v.y, v.z, ours);
      for (let i = 0; i < 9; i++) expect(ours[i]).toBeCloseTo(threeBasis[i], 5);
    }
  });

  test('Y_l^0 at the +z pole is √((2l+1)/4π) and m ≠ 0 vanish there', () => {
    const y = new Float64Array(64);
    evalSH(8, 0, 0, 1, y);
    for (let l = 0; l < 8; l++) {
      for (let m = -l; m <= l; m++) {
        const expected = m === 0 ? Math.sqrt((2 * l + 1) / (4 * Math.PI)) : 0;
        expect(y[shIndex(l, m)]).toBeCloseTo(expected, 12);
      }
    }
  });
});
