// Product quadrature on the unit sphere: Gauss–Legendre in z = cos θ times the uniform rule in φ.
// With q Gauss nodes and 2q φ-steps it integrates every polynomial in (x, y, z) of degree ≤ 2q − 1
// exactly, so products Yᵢ·Yⱼ up to band q − 1 are exact. Used by projections and test oracles.

export interface SphereQuadrature {
  /** Unit directions, xyz interleaved. */
  directions: Float64Array;
  /** Solid-angle weights; they sum to 4π. */
  weights: Float64Array;
  count: number;
}

/** Gauss–Legendre nodes and weights on [−1, 1] (Newton on Pₙ, Golub–Welsch accuracy for n ≤ 200). */
export function gaussLegendre(n: number): { nodes: Float64Array; weights: Float64Array } {
  const nodes = new Float64Array(n);
  const weights = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    let x = Math.cos((Math.PI * (i + 0.75)) / (n + 0.5));
    let dp = 0;
    for (let iter = 0; iter < 100; iter++) {
      let p0 = 1;
      let p1 = x;
      for (let k = 2; k <= n; k++) {
        const p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const pn = n === 1 ? x : p1;
      const pnm1 = n === 1 ? 1 : p0;
      dp = (n * (x * pn - pnm1)) / (x * x - 1);
      const dx = pn / dp;
      x -= dx;
      if (Math.abs(dx) < 1e-15) break;
    }
    nodes[i] = x;
    weights[i] = 2 / ((1 - x * x) * dp * dp);
  }
  return { nodes, weights };
}

/** A rule exact for polynomial degree ≤ 2q − 1 on the sphere (q·2q points). */
export function sphereQuadrature(q: number): SphereQuadrature {
  const { nodes, weights: wz } = gaussLegendre(q);
  const nPhi = 2 * q;
  const count = q * nPhi;
  const directions = new Float64Array(3 * count);
  const weights = new Float64Array(count);
  let k = 0;
  for (let i = 0; i < q; i++) {
    const z = nodes[i];
    const s = Math.sqrt(Math.max(0, 1 - z * z));
    for (let j = 0; j < nPhi; j++, k++) {
      const phi = (2 * Math.PI * (j + 0.5)) / nPhi;
      directions[3 * k] = s * Math.cos(phi);
      directions[3 * k + 1] = s * Math.sin(phi);
      directions[3 * k + 2] = z;
      weights[k] = (wz[i] * 2 * Math.PI) / nPhi;
    }
  }
  return { directions, weights, count };
}
