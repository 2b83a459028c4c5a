// Dense Cholesky factorisation H = L Lᵀ of a symmetric positive definite matrix (Golub & Van Loan,
// "Matrix Computations", alg. 4.2.1), on row-major Float64Arrays. Used for the ridge-regularised
// least-squares solve and for the initial factor of the dual active-set QP.

/**
 * Writes the lower-triangular factor L of the n×n matrix H (row-major) into L (row-major, upper
 * triangle zeroed). Returns false when H is not numerically positive definite.
 */
export function choleskyFactor(H: ArrayLike<number>, n: number, L: Float64Array): boolean {
  L.fill(0, 0, n * n);
  for (let j = 0; j < n; j++) {
    let d = H[j * n + j];
    for (let k = 0; k < j; k++) d -= L[j * n + k] * L[j * n + k];
    if (!(d > 0)) return false;
    const ljj = Math.sqrt(d);
    L[j * n + j] = ljj;
    for (let i = j + 1; i < n; i++) {
      let s = H[i * n + j];
      for (let k = 0; k < j; k++) s -= L[i * n + k] * L[j * n + k];
      L[i * n + j] = s / ljj;
    }
  }
  return true;
}

/** Solves L Lᵀ x = b given the factor L; x may alias b. */
export function choleskySolve(L: Float64Array, n: number, b: ArrayLike<number>, x: Float64Array): void {
  for (let i = 0; i < n; i++) {
    let s = b[i];
    for (let k = 0; k < i; k++) s -= L[i * n + k] * x[k];
    x[i] = s / L[i * n + i];
  }
  for (let i = n - 1; i >= 0; i--) {
    let s = x[i];
    for (let k = i + 1; k < n; k++) s -= L[k * n + i] * x[k];
    x[i] = s / L[i * n + i];
  }
}
