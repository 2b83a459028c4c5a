// Normal equations of the per-channel least-squares lighting fit (Okabe et al. 2006, §4.1, eq. 2):
// E_c = ‖b_c − P C_c‖² is minimised where PᵀP C_c = Pᵀ b_c. PᵀP is shared by the three colour
// channels and both sides are sums of one term per painted vertex, so painting (or un-painting) a
// vertex updates them in O(n²) without revisiting the other vertices — what keeps live painting
// cheap however many vertices are painted. E_c = C_cᵀ H C_c − 2 C_cᵀ rhs_c + bb_c, so the
// residual is available too without the rows.

export class NormalEquations {
  /** Number of SH coefficients of the fit (bands²). */
  readonly n: number;
  /** Number of rows (painted vertices) currently in the sums. */
  rows = 0;
  /** n×n row-major H = Σ w · p pᵀ = PᵀWP (symmetric; both triangles kept). */
  readonly H: Float64Array;
  /** 3·n channel-major: rhs[c·n + i] = Σ w · b_c · pᵢ = (PᵀW b_c)ᵢ. */
  readonly rhs: Float64Array;
  /** Σ w · b_c² per channel (c = 0, 1, 2), for residuals. */
  readonly bb: Float64Array;
  private readonly scratch: Float64Array;

  constructor(n: number) {
    if (!Number.isInteger(n) || n < 1) throw new RangeError(`solve: NormalEquations size must be a positive integer, got ${n}`);
    this.n = n;
    this.H = new Float64Array(n * n);
    this.rhs = new Float64Array(3 * n);
    this.bb = new Float64Array(3);
    this.scratch = new Float64Array(n);
  }

  /**
   * Adds the row row[offset … offset + n) (a vertex's first n transfer values; its transfer may
   * have more bands than the solve) with target radiance (r, g, b) and weight w ≥ 0.
   */
  add(row: ArrayLike<number>, offset: number, r: number, g: number, b: number, weight = 1): void {
    this.accumulate(row, offset, r, g, b, weight, 'add');
    this.rows++;
  }

  /** Undoes an earlier add() with the same arguments (up to rounding). */
  remove(row: ArrayLike<number>, offset: number, r: number, g: number, b: number, weight = 1): void {
    if (this.rows === 0) throw new RangeError('solve: NormalEquations.remove() with no rows left');
    this.accumulate(row, offset, r, g, b, -weight, 'remove');
    this.rows--;
    // With no rows left the sums are exactly zero; drop the rounding left by add/remove pairs.
    if (this.rows === 0) this.clear();
  }

  clear(): void {
    this.H.fill(0);
    this.rhs.fill(0);
    this.bb.fill(0);
    this.rows = 0;
  }

  clone(): NormalEquations {
    const copy = new NormalEquations(this.n);
    copy.H.set(this.H);
    copy.rhs.set(this.rhs);
    copy.bb.set(this.bb);
    copy.rows = this.rows;
    return copy;
  }

  /**
   * The equations for the change Δ = C − C₀ (C₀ coefficient-major RGB, at least n coefficients):
   * ‖b − P(C₀ + Δ)‖² has rhs_c − H C₀_c and bb_c − 2 C₀_c·rhs_c + C₀_cᵀ H C₀_c (a base light's
   * correction, BaseEnvironment.ts).
   */
  shiftedBy(base: ArrayLike<number>): NormalEquations {
    const n = this.n, out = this.clone();
    for (let c = 0; c < 3; c++) {
      let linear = 0, quadratic = 0;
      for (let i = 0; i < n; i++) {
        let h = 0;
        for (let j = 0; j < n; j++) h += this.H[i * n + j] * base[3 * j + c];
        out.rhs[c * n + i] -= h;
        linear += base[3 * i + c] * this.rhs[c * n + i];
        quadratic += base[3 * i + c] * h;
      }
      out.bb[c] += quadratic - 2 * linear;
    }
    return out;
  }

  private accumulate(row: ArrayLike<number>, offset: number, r: number, g: number, b: number, weight: number, what: string): void {
    const n = this.n;
    if (!Number.isInteger(offset) || offset < 0 || offset + n > row.length) {
      throw new RangeError(`solve: NormalEquations.${what}() row offset ${offset} + ${n} values exceeds the row's length ${row.length}`);
    }
    if (!Number.isFinite(r) || !Number.isFinite(g) || !Number.isFinite(b)) {
      throw new RangeError(`solve: NormalEquations.${what}() target radiance must be finite, got (${r}, ${g}, ${b})`);
    }
    const given = what === 'add' ? weight : -weight;
    if (!Number.isFinite(given) || given < 0) throw new RangeError(`solve: NormalEquations.${what}() weight must be finite and ≥ 0, got ${given}`);
    const p = this.scratch;
    for (let i = 0; i < n; i++) {
      const v = row[offset + i];
      if (!Number.isFinite(v)) throw new RangeError(`solve: NormalEquations.${what}() transfer value ${i} is not finite (${v})`);
      p[i] = v;
    }
    const H = this.H;
    for (let i = 0; i < n; i++) {
      const wpi = weight * p[i];
      if (wpi === 0) continue;
      const rowI = i * n;
      H[rowI + i] += wpi * p[i];
      for (let j = i + 1; j < n; j++) {
        const v = wpi * p[j];
        H[rowI + j] += v;
        H[j * n + i] += v;
      }
    }
    const rhs = this.rhs;
    const wr = weight * r, wg = weight * g, wb = weight * b;
    for (let i = 0; i < n; i++) {
      rhs[i] += wr * p[i];
      rhs[n + i] += wg * p[i];
      rhs[2 * n + i] += wb * p[i];
    }
    this.bb[0] += wr * r;
    this.bb[1] += wg * g;
    this.bb[2] += wb * b;
  }
}
