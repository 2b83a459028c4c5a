// Non-negative least squares, min ‖A x − b‖² subject to x ≥ 0, by the active-set algorithm of
// Lawson & Hanson ("Solving Least Squares Problems", 1974, ch. 23, algorithm NNLS), in the
// normal-equation form of Bro & De Jong ("A fast non-negativity-constrained least squares
// algorithm", J. Chemometrics 1997): each step needs the gradient f − Hx and, for a variable
// entering the passive set P, its column of H = AᵀA on P. Two front ends share the algorithm:
// `nnls(H, f, n)` for a given H = AᵀA and f = Aᵀb, and `nnlsColumns(A, m, n, b)` which works
// from A's columns and forms only the entries of H it needs (|P| dot products per entering
// variable, plus Aᵀ(b − Ax) per step) — far cheaper when the solution is sparse.
// The passive-set systems H_PP z = f_P are solved with a Cholesky factor kept up to date as
// variables enter (a new row, O(|P|²)) and leave (the row deleted and the factor
// re-triangulated by Givens rotations, O(|P|²)).
// A variable whose column is numerically dependent on the passive ones (its new pivot below
// 1e-12 of its diagonal, i.e. less than 1e-6 of its column's norm outside their span) is held
// at zero: the fit it could add is already available.
// A warm start (the previous solution) begins with its positive entries passive, which is what
// makes re-solving after a few more painted points cheap.
// `batch` > 1 brings in up to that many variables per gradient evaluation (the largest gradients,
// skipping any the problem says conflict with one already chosen), for problems whose gradient
// is the expensive part; entering variables whose passive solution is not positive are dropped
// again before the usual step, so every accepted step still lowers the objective and the result
// meets the same optimality test.

export interface NNLSOptions {
  /** A feasible starting point (entries ≤ 0 are taken as 0); its positive entries start passive. */
  initial?: ArrayLike<number>;
  /** Stop when no zero variable has gradient f − Hx above this (default 1e-11 · max |f|). */
  tolerance?: number;
  maxIterations?: number;
  /** Most variables brought in per gradient evaluation (default 1, Lawson–Hanson's rule). */
  batch?: number;
}

export interface NNLSResult {
  x: Float64Array;
  /** Outer iterations (variables brought in). */
  iterations: number;
  /** False only if maxIterations ran out. */
  converged: boolean;
  /** Variables held out as dependent on the passive ones (counted each time). */
  rejected: number;
}

/** What the algorithm needs of the problem. */
export interface NormalSystem {
  n: number;
  /** f = Aᵀb. */
  f: ArrayLike<number>;
  /** H_ij. */
  entry(i: number, j: number): number;
  /** w = f − H x. */
  gradient(x: Float64Array, w: Float64Array): void;
  /** With `batch`: true when i and j should not enter in the same step (e.g. nearly the same column). */
  conflicts?(i: number, j: number): boolean;
}

const DEPENDENT_PIVOT = 1e-12;

/** Cholesky factor L Lᵀ = H_PP of the passive variables, in the order they entered. */
class PassiveFactor {
  /** Row r at L[r·stride …], entries 0…r; the stride grows with the passive set. */
  private L: Float64Array;
  private stride: number;
  readonly order: Int32Array;
  k = 0;
  private readonly y: Float64Array;

  constructor(private readonly system: NormalSystem) {
    const n = system.n;
    this.stride = Math.max(1, Math.min(n, 64));
    this.L = new Float64Array(this.stride * this.stride);
    this.order = new Int32Array(n);
    this.y = new Float64Array(n);
  }

  private widen(): void {
    const stride = Math.min(this.system.n, 2 * this.stride);
    const L = new Float64Array(stride * stride);
    for (let r = 0; r < this.k; r++) L.set(this.L.subarray(r * this.stride, r * this.stride + r + 1), r * stride);
    this.L = L;
    this.stride = stride;
  }

  /** Adds variable j; false (and nothing changes) if its column is numerically dependent. */
  append(j: number): boolean {
    const { order, y, system } = this;
    const k = this.k;
    if (k === this.stride) this.widen();
    const L = this.L, n = this.stride;
    const diagonal = system.entry(j, j);
    let d = diagonal;
    for (let r = 0; r < k; r++) {
      let s = system.entry(order[r], j);
      const row = r * n;
      for (let c = 0; c < r; c++) s -= L[row + c] * y[c];
      y[r] = s / L[row + r];
      d -= y[r] * y[r];
    }
    if (!(d > DEPENDENT_PIVOT * diagonal)) return false;
    const row = k * n;
    for (let c = 0; c < k; c++) L[row + c] = y[c];
    L[row + k] = Math.sqrt(d);
    order[k] = j;
    this.k = k + 1;
    return true;
  }

  /** Removes the variable at position p: delete row p, then rotate columns back to triangular. */
  remove(p: number): void {
    const { L, order } = this;
    const n = this.stride;
    const k = this.k;
    for (let r = p; r < k - 1; r++) {
      order[r] = order[r + 1];
      L.copyWithin(r * n, (r + 1) * n, (r + 1) * n + k);
    }
    // Rows p…k−2 now reach one column past the diagonal; a Givens rotation of columns (r, r+1)
    // from the right clears L[r][r+1] without changing L Lᵀ.
    for (let r = p; r < k - 1; r++) {
      const a = L[r * n + r], b = L[r * n + r + 1];
      const h = Math.hypot(a, b);
      const c = a / h, s = b / h;
      for (let q = r; q < k - 1; q++) {
        const x = L[q * n + r], z = L[q * n + r + 1];
        L[q * n + r] = c * x + s * z;
        L[q * n + r + 1] = -s * x + c * z;
      }
      L[r * n + r + 1] = 0;
    }
    this.k = k - 1;
  }

  /** z (by position) solving H_PP z = f_P. */
  solve(f: ArrayLike<number>, z: Float64Array): void {
    const { L, order } = this;
    const n = this.stride;
    const k = this.k;
    for (let r = 0; r < k; r++) {
      let s = f[order[r]];
      const row = r * n;
      for (let c = 0; c < r; c++) s -= L[row + c] * z[c];
      z[r] = s / L[row + r];
    }
    for (let r = k - 1; r >= 0; r--) {
      let s = z[r];
      for (let q = r + 1; q < k; q++) s -= L[q * n + r] * z[q];
      z[r] = s / L[r * n + r];
    }
  }
}

function solveNormalSystem(system: NormalSystem, options: NNLSOptions): NNLSResult {
  const { n, f } = system;
  let fMax = 0;
  for (let i = 0; i < n; i++) fMax = Math.max(fMax, Math.abs(f[i]));
  const tolerance = options.tolerance ?? 1e-11 * fMax;
  const maxIterations = options.maxIterations ?? 3 * n + 30;
  const batch = Math.max(1, Math.floor(options.batch ?? 1));
  const x = new Float64Array(n);
  if (n === 0 || fMax === 0) return { x, iterations: 0, converged: true, rejected: 0 };
  const passive = new Uint8Array(n);
  const blocked = new Uint8Array(n);
  const factor = new PassiveFactor(system);
  const z = new Float64Array(n);
  const w = new Float64Array(n);

  // Warm start: the positive entries of the initial point, as far as they are independent.
  if (options.initial) {
    for (let i = 0; i < n; i++) {
      const v = options.initial[i];
      if (v > 0 && factor.append(i)) {
        x[i] = v;
        passive[i] = 1;
      }
    }
  }

  /**
   * From feasible x, move to the passive least-squares solution, dropping what would go negative.
   * `best` is the entering variable with the largest gradient (−1: none entered).
   */
  const settle = (best: number): void => {
    for (let guard = 0; guard <= 2 * n + 2; guard++) {
      const k = factor.k;
      if (k === 0) return;
      factor.solve(f, z);
      // Entering variables (still at 0) whose passive solution is not positive cannot enter with
      // the others: drop them. If that would drop every one of them, keep the best alone first
      // (on its own its value is positive, up to rounding: Lawson & Hanson, lemma 23.17).
      let entering = 0, failing = 0, bestFails = false;
      for (let p = 0; p < k; p++) {
        const i = factor.order[p];
        if (x[i] !== 0) continue;
        entering++;
        if (z[p] <= 0) { failing++; if (i === best) bestFails = true; }
      }
      if (failing > 0) {
        const keepBest = failing === entering && entering > 1 && bestFails;
        for (let p = k - 1; p >= 0; p--) {
          const i = factor.order[p];
          if (x[i] !== 0) continue;
          if (keepBest ? i !== best : z[p] <= 0) {
            factor.remove(p);
            passive[i] = 0;
            // Alone it cannot improve the fit (rounding): held out like a dependent column. With
            // others, it may enter again at the next gradient.
            if (entering === 1) blocked[i] = 1;
          }
        }
        continue;
      }
      let alpha = Infinity;
      let leaving = -1;
      for (let p = 0; p < k; p++) {
        if (z[p] > 0) continue;
        const i = factor.order[p];
        const step = x[i] / (x[i] - z[p]);
        if (step < alpha) { alpha = step; leaving = p; }
      }
      if (leaving < 0) {
        for (let p = 0; p < k; p++) x[factor.order[p]] = z[p];
        return;
      }
      for (let p = 0; p < k; p++) {
        const i = factor.order[p];
        x[i] += alpha * (z[p] - x[i]);
      }
      x[factor.order[leaving]] = 0;
      for (let p = k - 1; p >= 0; p--) {
        const i = factor.order[p];
        if (x[i] <= 0) {
          x[i] = 0;
          passive[i] = 0;
          factor.remove(p);
        }
      }
      blocked.fill(0); // a smaller passive set may make held-out columns independent again
    }
  };

  settle(-1);
  let iterations = 0, rejected = 0;
  const chosen: number[] = [];
  while (iterations < maxIterations) {
    // The most promising zero variables (largest gradient of −½‖Ax − b‖²) enter.
    system.gradient(x, w);
    chosen.length = 0;
    if (batch === 1) {
      let best = -1, bestW = tolerance;
      for (let j = 0; j < n; j++) {
        if (passive[j] || blocked[j]) continue;
        if (w[j] > bestW) { bestW = w[j]; best = j; }
      }
      if (best >= 0) chosen.push(best);
    } else {
      const open: number[] = [];
      for (let j = 0; j < n; j++) if (!passive[j] && !blocked[j] && w[j] > tolerance) open.push(j);
      open.sort((a, b) => w[b] - w[a] || a - b);
      for (const j of open) {
        if (chosen.length >= batch) break;
        if (system.conflicts && chosen.some((i) => system.conflicts!(i, j))) continue;
        chosen.push(j);
      }
    }
    if (chosen.length === 0) return { x, iterations, converged: true, rejected };
    iterations++;
    let best = -1;
    for (const j of chosen) {
      if (!factor.append(j)) {
        blocked[j] = 1;
        rejected++;
        continue;
      }
      passive[j] = 1;
      if (best < 0) best = j;
    }
    if (best >= 0) settle(best);
  }
  return { x, iterations, converged: false, rejected };
}

/** NNLS in covariance form: H = AᵀA (n×n row-major, symmetric PSD) and f = Aᵀb. */
export function nnls(H: Float64Array, f: ArrayLike<number>, n: number, options: NNLSOptions = {}): NNLSResult {
  if (H.length < n * n || f.length < n) throw new RangeError(`nnls: H must be ${n}×${n} and f ${n} long`);
  return solveNormalSystem({
    n,
    f,
    entry: (i, j) => H[i * n + j],
    gradient(x, w) {
      for (let j = 0; j < n; j++) {
        let s = f[j];
        const row = j * n;
        for (let i = 0; i < n; i++) if (x[i] !== 0) s -= H[row + i] * x[i];
        w[j] = s;
      }
    },
  }, options);
}

/**
 * NNLS from the columns of A: m×n column-major (column j at A[j·m … j·m + m − 1]) and b (m).
 * H is never formed: entries come from column dot products when a variable enters, and the
 * gradient is Aᵀ(b − Ax).
 */
export function nnlsColumns(A: Float64Array, m: number, n: number, b: ArrayLike<number>, options: NNLSOptions = {}): NNLSResult {
  if (A.length < m * n || b.length < m) throw new RangeError(`nnls: A must be ${m}×${n} and b ${m} long`);
  const dot = (i: number, j: number): number => {
    let s = 0;
    const ci = i * m, cj = j * m;
    for (let r = 0; r < m; r++) s += A[ci + r] * A[cj + r];
    return s;
  };
  const f = new Float64Array(n);
  for (let j = 0; j < n; j++) {
    let s = 0;
    const cj = j * m;
    for (let r = 0; r < m; r++) s += A[cj + r] * b[r];
    f[j] = s;
  }
  const residual = new Float64Array(m);
  return solveNormalSystem({
    n,
    f,
    entry: dot,
    gradient(x, w) {
      for (let r = 0; r < m; r++) residual[r] = b[r];
      for (let j = 0; j < n; j++) {
        const xj = x[j];
        if (xj === 0) continue;
        const cj = j * m;
        for (let r = 0; r < m; r++) residual[r] -= A[cj + r] * xj;
      }
      for (let j = 0; j < n; j++) {
        let s = 0;
        const cj = j * m;
        for (let r = 0; r < m; r++) s += A[cj + r] * residual[r];
        w[j] = s;
      }
    },
  }, options);
}

/** NNLS of a problem given by its normal system (entries and gradient on demand), e.g. one too large to form. */
export function nnlsSystem(system: NormalSystem, options: NNLSOptions = {}): NNLSResult {
  if (system.f.length < system.n) throw new RangeError(`nnls: f must be ${system.n} long`);
  return solveNormalSystem(system, options);
}
