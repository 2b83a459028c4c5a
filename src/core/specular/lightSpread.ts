// The spread prior on a painted region's lights. The paper (§4.2) back-projects the painted
// region into the cube map, so a stroke's light is the region's mirror image: one light. Lights
// whose cells lie closer than the lobe can tell apart have nearly equal columns, so the
// non-negative least-squares fit alone is ill-posed there and picks a sparse answer — a light
// every lobe width or so, which shades the painting eye's view correctly at the vertices but
// shows as beads between them, from any other eye and in the exported map. Between the lights
// that a painted face joins across a hole of its mirror image (SpecularDesign.placeFace: a unit
// no painted vertex is in, and its neighbours), the prior adds
//   Σ_(p,q) λ_pq (w_p − w_q)²,   λ_pq = SPREAD · √(G_pp G_qq)
// (G = AᵀA, so λ is in the fit's own scale whatever the units' weights): first-difference
// Tikhonov regularisation (Tikhonov & Arsenin 1977; wᵀ L w with L the joining graph's weighted
// Laplacian), which takes the jumps out of the region's light without shrinking it as a ridge
// would. Vertex lists and densely painted strokes have no holes: they are solved as before.
//
// SPREAD: on a 3 % dab on the torus (Phong 50), 0.02 lights 53 of the 59 lights of its mirror
// image, all within 0.7 h of each other (one highlight), the fit at the vertices within 2.0 % of
// the paint; 0.1 lights 57 at 4.2 %; 0 (the samples alone) lights 13, in 7 groups: beads again.

/** λ as a fraction of the joined lights' columns' norms (see the header). */
export const SPREAD = 0.02;

/** The Laplacian L of the joined lights' graph, weighted, over canonical positions 0 … n − 1. */
export class LightSpread {
  /** Position p's neighbours are neighbour[start[p]] … neighbour[start[p + 1] − 1], weights alike. */
  private constructor(
    readonly n: number,
    readonly start: Int32Array,
    readonly neighbour: Int32Array,
    readonly weight: Float64Array,
    /** L_pp = Σ_q λ_pq. */
    readonly diagonal: Float64Array,
  ) {}

  static readonly none = new LightSpread(0, new Int32Array(1), new Int32Array(0), new Float64Array(0), new Float64Array(0));

  /** From λ per joined pair, keyed min(p, q) · n + max(p, q); in key order, so sums do not depend on how the pairs were found. */
  static fromPairs(n: number, pairs: Map<number, number>): LightSpread {
    const keys = [...pairs.keys()].sort((a, b) => a - b);
    const start = new Int32Array(n + 1);
    for (const key of keys) {
      const p = Math.floor(key / n), q = key - p * n;
      start[p + 1]++; start[q + 1]++;
    }
    for (let p = 0; p < n; p++) start[p + 1] += start[p];
    const fill = start.slice(0, n);
    const neighbour = new Int32Array(start[n]), weight = new Float64Array(start[n]), diagonal = new Float64Array(n);
    for (const key of keys) {
      const lambda = pairs.get(key)!;
      const p = Math.floor(key / n), q = key - p * n;
      neighbour[fill[p]] = q; weight[fill[p]++] = lambda;
      neighbour[fill[q]] = p; weight[fill[q]++] = lambda;
      diagonal[p] += lambda; diagonal[q] += lambda;
    }
    return new LightSpread(n, start, neighbour, weight, diagonal);
  }

  get empty(): boolean {
    return this.start[this.n] === 0;
  }

  /** L_pq. */
  entry(p: number, q: number): number {
    if (p === q) return this.diagonal[p] ?? 0;
    for (let k = this.start[p]; k < this.start[p + 1]; k++) if (this.neighbour[k] === q) return -this.weight[k];
    return 0;
  }

  /** (L x)_p, x read at x[stride · q + offset]. */
  product(p: number, x: ArrayLike<number>, stride = 1, offset = 0): number {
    let s = this.diagonal[p] * x[stride * p + offset];
    for (let k = this.start[p]; k < this.start[p + 1]; k++) s -= this.weight[k] * x[stride * this.neighbour[k] + offset];
    return s;
  }

  /** xᵀ L x = Σ λ_pq (x_p − x_q)², x read at x[stride · q + offset]. */
  energy(x: ArrayLike<number>, stride = 1, offset = 0): number {
    let e = 0;
    for (let p = 0; p < this.n; p++) {
      const xp = x[stride * p + offset];
      for (let k = this.start[p]; k < this.start[p + 1]; k++) {
        const q = this.neighbour[k];
        if (q < p) continue;
        const d = xp - x[stride * q + offset];
        e += this.weight[k] * d * d;
      }
    }
    return e;
  }
}
