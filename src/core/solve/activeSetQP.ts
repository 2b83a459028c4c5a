// Strictly convex QP with inequality constraints,
//   minimise ½ xᵀH x − gᵀx  subject to  A x ≥ b,  b ≤ 0 (homogeneous, b = 0, unless given),
// by the dual active-set method of Goldfarb & Idnani ("A numerically stable dual method for
// solving strictly convex quadratic programs", Math. Programming 27, 1983) — the method of the
// `quadprog` package, rewritten here on typed arrays with a warm start.
//
// The method keeps x optimal for the constraints of an active set W taken as equalities, with
// non-negative multipliers u (dual feasibility), and adds the most violated constraint until none
// is violated (primal feasibility), at which point x solves the QP. It starts from the
// unconstrained minimum H⁻¹g. Its factorisation: with H = L Lᵀ and N the active constraint
// normals (columns), Jᵀ N = [R; 0] where J = L⁻ᵀ Q (Q orthogonal) and R is upper triangular;
// J₁ (the first |W| columns of J) spans the constrained part and J₂ its complement, so
//   x = J₂ J₂ᵀ g + J₁ R⁻ᵀ b_W,  u = R⁻¹ (R⁻ᵀ b_W − J₁ᵀ g)
// (Jᵀ H J = I makes J₁ᵀ H x = R⁻ᵀ b_W; N_Wᵀ J₁ = Rᵀ and N_Wᵀ J₂ = 0 make N_Wᵀ x = b_W),
// and for a new constraint n⁺ (d = Jᵀn⁺) the primal step direction is z = J₂ d₂ and the dual one
// r = R⁻¹ d₁. Adding and dropping constraints update J and R by Givens rotations, O(n²) each.
// b enters only the start and each constraint's slack aⱼ·x − bⱼ; b ≤ 0 keeps x = 0 feasible.
//
// Warm start (for re-solving while painting, where H and g change a little): the previous
// solution's binding constraints are factored in first, then the one with the most negative
// multiplier is dropped until all are ≥ 0; that leaves a dual-feasible start, and the dual method
// proceeds as from a cold start. The answer is the same unique optimum either way (H is positive
// definite), only reached in fewer steps.

import { choleskyFactor } from './cholesky.ts';

export interface QPSolution {
  /** The minimiser (length n). Overwritten by the next solve() of the same solver. */
  x: Float64Array;
  /** Indices of the constraints binding at x (the final active set). */
  active: Int32Array;
  /** Their Lagrange multipliers uⱼ ≥ 0: H x − g = Σⱼ uⱼ aⱼ. */
  multipliers: Float64Array;
  /** Add/drop steps taken (warm-start drops included). */
  iterations: number;
  /** False only if the iteration cap was reached (x is then the last dual-feasible iterate). */
  converged: boolean;
}

export interface QPOptions {
  /** Constraint indices to factor in first (e.g. the previous solution's `active`). */
  warmStart?: ArrayLike<number>;
  /** ‖aⱼ‖ (the largest, if they differ); computed from A when omitted. */
  rowNorm?: number;
  /** Iteration cap (a guard against cycling in degenerate cases); default 50·n + 1000. */
  maxIterations?: number;
  /** b, the constraints' right-hand sides (length m, each ≤ 0): A x ≥ b. Default 0. */
  lower?: ArrayLike<number>;
}

/** A constraint counts as violated when aⱼ·x < −VIOLATION_TOLERANCE · ‖aⱼ‖ ‖x‖ (relative, so scale-free). */
export const VIOLATION_TOLERANCE = 1e-11;
/** A new constraint normal is taken as linearly dependent on the active ones when ‖d₂‖ ≤ this · ‖d‖. */
const DEPENDENCE_TOLERANCE = 1e-10;

export class DualActiveSetQP {
  readonly n: number;
  private readonly L: Float64Array;
  /** L⁻ᵀ, column-major (which is L⁻¹ row-major). */
  private readonly J0: Float64Array;
  /** J, column-major: column j at [j·n, j·n + n). */
  private readonly J: Float64Array;
  /** R, column-major with stride n: R[i][k] at k·n + i. */
  private readonly R: Float64Array;
  private readonly u: Float64Array;
  private readonly act: Int32Array;
  private q = 0;
  private readonly x: Float64Array;
  private readonly d: Float64Array;
  private readonly r: Float64Array;
  private readonly z: Float64Array;
  private flags = new Uint8Array(0);
  private slack = new Float64Array(0);
  private pathAt = new Float64Array(0);
  private factored = false;

  constructor(n: number) {
    if (!Number.isInteger(n) || n < 1) throw new RangeError(`solve: QP size must be a positive integer, got ${n}`);
    this.n = n;
    this.L = new Float64Array(n * n);
    this.J0 = new Float64Array(n * n);
    this.J = new Float64Array(n * n);
    this.R = new Float64Array(n * n);
    this.u = new Float64Array(n);
    this.act = new Int32Array(n);
    this.x = new Float64Array(n);
    this.d = new Float64Array(n);
    this.r = new Float64Array(n);
    this.z = new Float64Array(n);
  }

  /** Factors the n×n row-major H (symmetric positive definite) for the following solves. */
  setHessian(H: ArrayLike<number>): void {
    const n = this.n;
    if (H.length < n * n) throw new RangeError(`solve: QP Hessian needs ${n * n} values, got ${H.length}`);
    this.factored = false;
    if (!choleskyFactor(H, n, this.L)) throw new RangeError('solve: QP Hessian is not positive definite');
    // J₀ = L⁻ᵀ, column-major = L⁻¹ row-major; row c of L⁻¹ by forward substitution on e_c.
    const L = this.L, Y = this.J0;
    Y.fill(0);
    for (let c = 0; c < n; c++) {
      // Column c of L⁻¹ (zero above the diagonal), stored at Y[i·n + c].
      for (let i = c; i < n; i++) {
        let s = i === c ? 1 : 0;
        for (let k = c; k < i; k++) s -= L[i * n + k] * Y[k * n + c];
        Y[i * n + c] = s / L[i * n + i];
      }
    }
    this.factored = true;
  }

  /**
   * Minimises ½xᵀHx − gᵀx s.t. A x ≥ b (b = options.lower, default 0), A the m × n row-major
   * constraint matrix. H is the one given to setHessian().
   */
  solve(g: ArrayLike<number>, A: Float64Array, m: number, options: QPOptions = {}): QPSolution {
    const n = this.n;
    if (!this.factored) throw new Error('solve: QP solve() before setHessian()');
    if (g.length < n) throw new RangeError(`solve: QP linear term needs ${n} values, got ${g.length}`);
    if (A.length < m * n) throw new RangeError(`solve: QP constraint matrix needs ${m}×${n} values, got ${A.length}`);
    const maxIterations = options.maxIterations ?? 50 * n + 1000;
    const lower = options.lower;
    let lowerNorm = 0;
    if (lower) {
      if (lower.length < m) throw new RangeError(`solve: QP lower bounds need ${m} values, got ${lower.length}`);
      for (let j = 0; j < m; j++) {
        if (!(lower[j] <= 0)) throw new RangeError(`solve: QP lower bound ${j} is ${lower[j]}, not ≤ 0 (x = 0 must be feasible)`);
        lowerNorm = Math.max(lowerNorm, -lower[j]);
      }
    }
    const bound = (j: number) => (lower ? lower[j] : 0);
    let rowNorm = options.rowNorm ?? 0;
    if (options.rowNorm === undefined) {
      for (let j = 0; j < m; j++) {
        let s = 0;
        for (let i = 0; i < n; i++) s += A[j * n + i] * A[j * n + i];
        rowNorm = Math.max(rowNorm, Math.sqrt(s));
      }
    }
    if (this.flags.length < m) this.flags = new Uint8Array(m);
    const flags = this.flags;
    flags.fill(0, 0, m);
    const J = this.J, x = this.x, d = this.d, r = this.r, z = this.z, u = this.u, act = this.act;
    J.set(this.J0);
    this.q = 0;
    let iterations = 0;

    // Warm start: factor the given constraints in (skipping dependent ones), then drop negative multipliers.
    const warm = options.warmStart;
    if (warm) {
      for (let w = 0; w < warm.length && this.q < n; w++) {
        const j = warm[w];
        if (!Number.isInteger(j) || j < 0 || j >= m || flags[j]) continue;
        this.projectConstraint(A, j);
        if (this.independentPart() === 0) continue;
        this.addConstraint(j);
        flags[j] = 1;
      }
      for (;;) {
        const q = this.q;
        if (q === 0) break;
        // u = R⁻¹ (R⁻ᵀ b_W − J₁ᵀ g)
        this.activeBoundsThroughR(bound, r);
        for (let i = 0; i < q; i++) {
          let s = 0;
          for (let k = 0; k < n; k++) s += J[i * n + k] * g[k];
          d[i] = r[i] - s;
        }
        this.backSubstitute(d, u);
        let worst = -1, worstValue = 0;
        for (let i = 0; i < q; i++) if (u[i] < worstValue) { worstValue = u[i]; worst = i; }
        if (worst < 0) break;
        flags[act[worst]] = 0;
        this.dropConstraint(worst);
        iterations++;
      }
    }

    // x = J₂ J₂ᵀ g + J₁ R⁻ᵀ b_W (the unconstrained minimum H⁻¹g when nothing is active).
    x.fill(0);
    for (let c = this.q; c < n; c++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += J[c * n + k] * g[k];
      for (let k = 0; k < n; k++) x[k] += s * J[c * n + k];
    }
    if (lower && this.q > 0) {
      this.activeBoundsThroughR(bound, r);
      for (let c = 0; c < this.q; c++) for (let k = 0; k < n; k++) x[k] += r[c] * J[c * n + k];
    }

    // Slack bounds for the search of the most violated constraint: slack[j] = aⱼ·x was exact when
    // the path length Σ‖Δx‖ was pathAt[j], so by Cauchy–Schwarz aⱼ·x ≥ slack[j] − ‖aⱼ‖ (path −
    // pathAt[j]) now, and constraint j needs re-evaluating only when that bound is below the best
    // violation found so far: directions lit well above zero are skipped (most of them at low
    // bands; at 8 bands the light hugs zero over much of the sphere and the saving is small).
    if (this.slack.length < m) { this.slack = new Float64Array(m); this.pathAt = new Float64Array(m); }
    const slack = this.slack, pathAt = this.pathAt;
    pathAt.fill(0, 0, m);
    slack.fill(-Infinity, 0, m); // never evaluated: always re-evaluated
    let path = 0;
    const boundSlope = rowNorm * (1 + 1e-12); // a hair above ‖aⱼ‖ so rounding cannot hide a violation

    // Scale for the violation tolerance: ‖x‖, but never below ‖H⁻¹g‖ — when the answer is x = 0
    // (all constraints pushing back) x is only rounding, and its own norm would make rounding count
    // as violation.
    let unconstrainedNorm = 0;
    for (let c = 0; c < n; c++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += this.J0[c * n + k] * g[k];
      d[c] = s;
    }
    for (let k = 0; k < n; k++) {
      let s = 0;
      for (let c = k; c < n; c++) s += this.J0[c * n + k] * d[c]; // J₀ = L⁻ᵀ is upper triangular
      unconstrainedNorm += s * s;
    }
    // (and never below the bounds' own scale, which x must reach to meet them)
    unconstrainedNorm = Math.max(Math.sqrt(unconstrainedNorm), rowNorm > 0 ? lowerNorm / rowNorm : 0);

    let converged = false;
    outer: for (;;) {
      // Most violated constraint (all rows have comparable norms, so raw slack is the measure).
      let xNorm = 0;
      for (let k = 0; k < n; k++) xNorm += x[k] * x[k];
      const tolerance = -VIOLATION_TOLERANCE * rowNorm * Math.max(Math.sqrt(xNorm), unconstrainedNorm);
      let p = -1, pSlack = tolerance;
      for (let j = 0; j < m; j++) {
        if (flags[j] || slack[j] - boundSlope * (path - pathAt[j]) >= pSlack) continue;
        const row = j * n;
        let s = -bound(j);
        for (let k = 0; k < n; k++) s += A[row + k] * x[k];
        slack[j] = s;
        pathAt[j] = path;
        if (s < pSlack) { pSlack = s; p = j; }
      }
      if (p < 0) { converged = true; break; }

      let uNew = 0; // multiplier of p while it is being added
      for (;;) {
        if (iterations >= maxIterations) break outer;
        iterations++;
        const q = this.q;
        this.projectConstraint(A, p);
        const zn = this.independentPart(); // zᵀn⁺ = ‖d₂‖², or 0 when n⁺ depends on the active normals
        // r = R⁻¹ d₁
        this.backSubstitute(d, r);
        // Partial (dual) step: the largest t keeping the active multipliers ≥ 0.
        let t1 = Infinity, l = -1;
        for (let i = 0; i < q; i++) {
          if (r[i] > 0) {
            const t = u[i] / r[i];
            if (t < t1) { t1 = t; l = i; }
          }
        }
        // Full (primal) step: the t that makes constraint p hold with equality.
        let slack = -bound(p);
        for (let k = 0; k < n; k++) slack += A[p * n + k] * x[k];
        const t2 = zn > 0 ? Math.max(0, -slack / zn) : Infinity;
        if (t1 === Infinity && t2 === Infinity) {
          // Infeasible — impossible in exact arithmetic (x = 0 satisfies A x ≥ b), so p's violation
          // is rounding against a full or degenerate active set: leave p out of this solve.
          flags[p] = 2;
          continue outer;
        }
        if (t2 === Infinity) {
          // n⁺ depends on the active normals: move in the dual only, and drop constraint l.
          for (let i = 0; i < q; i++) u[i] -= t1 * r[i];
          uNew += t1;
          flags[act[l]] = 0;
          this.dropConstraint(l);
          continue;
        }
        const t = Math.min(t1, t2);
        // z = J₂ d₂
        z.fill(0);
        for (let c = q; c < n; c++) {
          const dc = d[c];
          if (dc === 0) continue;
          for (let k = 0; k < n; k++) z[k] += dc * J[c * n + k];
        }
        let zNorm = 0;
        for (let k = 0; k < n; k++) { x[k] += t * z[k]; zNorm += z[k] * z[k]; }
        path += t * Math.sqrt(zNorm);
        for (let i = 0; i < q; i++) u[i] -= t * r[i];
        uNew += t;
        if (t2 <= t1) {
          this.addConstraint(p);
          u[this.q - 1] = uNew;
          flags[p] = 1;
          continue outer;
        }
        flags[act[l]] = 0;
        this.dropConstraint(l);
      }
    }

    const q = this.q;
    // n independent homogeneous constraints held with equality leave only x = 0; make it exact.
    if (q === n && !lower) x.fill(0);
    const multipliers = new Float64Array(q);
    for (let i = 0; i < q; i++) multipliers[i] = Math.max(0, u[i]);
    return { x, active: act.slice(0, q), multipliers, iterations, converged };
  }

  /** d = Jᵀ aⱼ. */
  private projectConstraint(A: Float64Array, j: number): void {
    const n = this.n, J = this.J, d = this.d;
    const row = j * n;
    for (let c = 0; c < n; c++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += J[c * n + k] * A[row + k];
      d[c] = s;
    }
  }

  /** ‖d₂‖² if the constraint in d is independent of the active ones, else 0. */
  private independentPart(): number {
    const n = this.n, d = this.d, q = this.q;
    let all = 0, part = 0;
    for (let c = 0; c < n; c++) {
      const v = d[c] * d[c];
      all += v;
      if (c >= q) part += v;
    }
    return part > DEPENDENCE_TOLERANCE * DEPENDENCE_TOLERANCE * all ? part : 0;
  }

  /** out = R⁻ᵀ b_W, b_W the active constraints' bounds in their order (zero without bounds). */
  private activeBoundsThroughR(bound: (j: number) => number, out: Float64Array): void {
    const n = this.n, R = this.R, act = this.act;
    for (let i = 0; i < this.q; i++) {
      let s = bound(act[i]);
      for (let k = 0; k < i; k++) s -= R[i * n + k] * out[k]; // Rᵀ[i][k] = R[k][i], at i·n + k
      out[i] = s / R[i * n + i];
    }
  }

  /** out = R⁻¹ v for the leading q×q block of R. */
  private backSubstitute(v: Float64Array, out: Float64Array): void {
    const n = this.n, R = this.R;
    for (let i = this.q - 1; i >= 0; i--) {
      let s = v[i];
      for (let k = i + 1; k < this.q; k++) s -= R[k * n + i] * out[k];
      out[i] = s / R[i * n + i];
    }
  }

  /** Appends the constraint whose d = Jᵀn⁺ is in this.d: rotate d₂ onto its first entry. */
  private addConstraint(j: number): void {
    const n = this.n, J = this.J, d = this.d, R = this.R;
    const q = this.q;
    for (let c = n - 1; c > q; c--) {
      const a = d[c - 1], b = d[c];
      if (b === 0) continue;
      const h = Math.hypot(a, b);
      const cos = a / h, sin = b / h;
      d[c - 1] = h;
      d[c] = 0;
      const c0 = (c - 1) * n, c1 = c * n;
      for (let k = 0; k < n; k++) {
        const j0 = J[c0 + k], j1 = J[c1 + k];
        J[c0 + k] = cos * j0 + sin * j1;
        J[c1 + k] = -sin * j0 + cos * j1;
      }
    }
    // Keep R's diagonal positive (flip J's column with it), so multipliers keep their meaning.
    if (d[q] < 0) {
      d[q] = -d[q];
      for (let k = 0; k < n; k++) J[q * n + k] = -J[q * n + k];
    }
    for (let i = 0; i <= q; i++) R[q * n + i] = d[i];
    this.act[q] = j;
    this.q = q + 1;
  }

  /** Removes active constraint l and restores R's triangular form by Givens rotations. */
  private dropConstraint(l: number): void {
    const n = this.n, J = this.J, R = this.R, u = this.u, act = this.act;
    const qOld = this.q;
    for (let k = l; k < qOld - 1; k++) {
      for (let i = 0; i <= k + 1; i++) R[k * n + i] = R[(k + 1) * n + i];
      u[k] = u[k + 1];
      act[k] = act[k + 1];
    }
    const q = qOld - 1;
    this.q = q;
    for (let j = l; j < q; j++) {
      const a = R[j * n + j], b = R[j * n + j + 1];
      if (b === 0) continue;
      const h = Math.hypot(a, b);
      const cos = a / h, sin = b / h;
      for (let k = j; k < q; k++) {
        const rj = R[k * n + j], rj1 = R[k * n + j + 1];
        R[k * n + j] = cos * rj + sin * rj1;
        R[k * n + j + 1] = -sin * rj + cos * rj1;
      }
      R[j * n + j + 1] = 0;
      const c0 = j * n, c1 = (j + 1) * n;
      for (let k = 0; k < n; k++) {
        const j0 = J[c0 + k], j1 = J[c1 + k];
        J[c0 + k] = cos * j0 + sin * j1;
        J[c1 + k] = -sin * j0 + cos * j1;
      }
    }
  }
}

/** Cold one-shot solve (convenience for tests and tools). */
export function solveQP(H: ArrayLike<number>, g: ArrayLike<number>, A: Float64Array, m: number, n: number, options: QPOptions = {}): QPSolution {
  const qp = new DualActiveSetQP(n);
  qp.setHessian(H);
  const result = qp.solve(g, A, m, options);
  return { ...result, x: result.x.slice() };
}
