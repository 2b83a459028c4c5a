// Eigenvalues of a small dense symmetric matrix (the numerical rank of the painted data needs
// them, ≤ 64×64). Two methods:
// - symmetricEigenvalues: Householder reduction to tridiagonal form, then the implicit QL
//   iteration with Wilkinson shifts (Golub & Van Loan, "Matrix Computations", §8.3; the
//   tred2/tqli pair of Numerical Recipes, eigenvalues only). ~(4/3)k³ flops: ≈ 0.3 ms at 64×64.
// - symmetricEigenvaluesJacobi: the cyclic Jacobi method (ibid. §8.5), plane rotations zeroing one
//   off-diagonal pair at a time; simple and robust, ~10× slower; kept as the test oracle.
// Both give every eigenvalue to within a small multiple of ε · ‖S‖, far below the rank threshold.

/**
 * Eigenvalues (ascending) of the leading k×k block of the symmetric row-major matrix S with row
 * stride `stride` (defaults to k). S is not modified.
 */
export function symmetricEigenvaluesJacobi(S: ArrayLike<number>, k: number, stride = k): Float64Array {
  const a = new Float64Array(k * k);
  for (let i = 0; i < k; i++) for (let j = 0; j < k; j++) a[i * k + j] = 0.5 * (S[i * stride + j] + S[j * stride + i]);
  let total = 0;
  for (let i = 0; i < k * k; i++) total += a[i] * a[i];
  if (!Number.isFinite(total)) throw new RangeError('solve: eigenvalues of a matrix with non-finite entries');
  for (let sweep = 0; sweep < 60; sweep++) {
    let off = 0;
    for (let i = 0; i < k; i++) for (let j = i + 1; j < k; j++) off += a[i * k + j] * a[i * k + j];
    if (off <= 1e-30 * total) break;
    for (let p = 0; p < k - 1; p++) {
      for (let q = p + 1; q < k; q++) {
        const apq = a[p * k + q];
        if (apq === 0) continue;
        const app = a[p * k + p], aqq = a[q * k + q];
        // Rotation angle from cot 2θ = (a_qq − a_pp) / (2 a_pq), the smaller root for stability.
        const theta = (aqq - app) / (2 * apq);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let r = 0; r < k; r++) {
          const arp = a[r * k + p], arq = a[r * k + q];
          a[r * k + p] = c * arp - s * arq;
          a[r * k + q] = s * arp + c * arq;
        }
        for (let r = 0; r < k; r++) {
          const apr = a[p * k + r], aqr = a[q * k + r];
          a[p * k + r] = c * apr - s * aqr;
          a[q * k + r] = s * apr + c * aqr;
        }
        a[p * k + q] = 0;
        a[q * k + p] = 0;
      }
    }
  }
  const values = new Float64Array(k);
  for (let i = 0; i < k; i++) values[i] = a[i * k + i];
  return values.sort();
}

/**
 * Eigenvalues (ascending) of the leading k×k block of the symmetric row-major matrix S with row
 * stride `stride` (defaults to k), by tridiagonalisation and implicit QL. S is not modified.
 */
export function symmetricEigenvalues(S: ArrayLike<number>, k: number, stride = k): Float64Array {
  const a = new Float64Array(k * k);
  for (let i = 0; i < k; i++) for (let j = 0; j < k; j++) a[i * k + j] = 0.5 * (S[i * stride + j] + S[j * stride + i]);
  for (let i = 0; i < k * k; i++) if (!Number.isFinite(a[i])) throw new RangeError('solve: eigenvalues of a matrix with non-finite entries');
  const d = new Float64Array(k);
  const e = new Float64Array(k);
  // Householder: for i = k−1 … 1, reflect row i's entries left of the subdiagonal to zero.
  for (let i = k - 1; i > 0; i--) {
    const l = i - 1;
    let h = 0;
    if (l > 0) {
      let scale = 0;
      for (let c = 0; c <= l; c++) scale += Math.abs(a[i * k + c]);
      if (scale === 0) {
        e[i] = a[i * k + l];
      } else {
        for (let c = 0; c <= l; c++) {
          a[i * k + c] /= scale;
          h += a[i * k + c] * a[i * k + c];
        }
        let f = a[i * k + l];
        let g = f >= 0 ? -Math.sqrt(h) : Math.sqrt(h);
        e[i] = scale * g;
        h -= f * g;
        a[i * k + l] = f - g;
        f = 0;
        for (let j = 0; j <= l; j++) {
          g = 0;
          for (let c = 0; c <= j; c++) g += a[j * k + c] * a[i * k + c];
          for (let c = j + 1; c <= l; c++) g += a[c * k + j] * a[i * k + c];
          e[j] = g / h;
          f += e[j] * a[i * k + j];
        }
        const hh = f / (h + h);
        for (let j = 0; j <= l; j++) {
          f = a[i * k + j];
          g = e[j] - hh * f;
          e[j] = g;
          for (let c = 0; c <= j; c++) a[j * k + c] -= f * e[c] + g * a[i * k + c];
        }
      }
    } else {
      e[i] = a[i * k + l];
    }
    d[i] = h;
  }
  for (let i = 0; i < k; i++) d[i] = a[i * k + i];
  // e[i] now couples i−1 and i; shift so that e[i] couples i and i+1.
  for (let i = 1; i < k; i++) e[i - 1] = e[i];
  if (k > 0) e[k - 1] = 0;
  // Implicit QL with Wilkinson-like shift on the tridiagonal (d, e).
  for (let l = 0; l < k; l++) {
    for (let iter = 0; ; iter++) {
      let m = l;
      for (; m < k - 1; m++) {
        const dd = Math.abs(d[m]) + Math.abs(d[m + 1]);
        if (Math.abs(e[m]) <= Number.EPSILON * dd) break;
      }
      if (m === l) break;
      if (iter >= 60) throw new Error('solve: symmetric eigenvalue iteration did not converge');
      let g = (d[l + 1] - d[l]) / (2 * e[l]);
      let r = Math.hypot(g, 1);
      g = d[m] - d[l] + e[l] / (g + (g >= 0 ? r : -r));
      let s = 1, c = 1, p = 0;
      let i = m - 1;
      let deflated = false;
      for (; i >= l; i--) {
        const f = s * e[i];
        const b = c * e[i];
        r = Math.hypot(f, g);
        e[i + 1] = r;
        if (r === 0) {
          d[i + 1] -= p;
          e[m] = 0;
          deflated = true;
          break;
        }
        s = f / r;
        c = g / r;
        g = d[i + 1] - p;
        r = (d[i] - g) * s + 2 * c * b;
        p = s * r;
        d[i + 1] = g + p;
        g = c * r - b;
      }
      if (deflated) continue;
      d[l] -= p;
      e[l] = g;
      e[m] = 0;
    }
  }
  return d.sort();
}
