// Low-discrepancy cosine-weighted directions on the hemisphere around a vertex normal.
//
// Point set: the N-point Hammersley set (uₖ, vₖ) = ((k + ½)/N, Φ₂(k)), Φ₂ the base-2 radical
// inverse (van der Corput); for N = 2ᵐ it is a (0, m, 2)-net, so every elementary interval of
// area 1/N holds exactly one point. Each vertex gets its own Cranley–Patterson rotation
// (u, v) → ((u + ρ₁) mod 1, (v + ρ₂) mod 1) with ρ from a hash of (vertex, seed) (Cranley &
// Patterson 1976): every vertex is then an unbiased randomised-QMC estimate, neighbouring
// vertices do not share a pattern (no banding), and the result depends on nothing but the
// vertex index and the seed, so any split of the vertex range gives bit-identical output.
//
// Mapping: Malley's method. A uniform point on the unit disk, lifted to the hemisphere, has pdf
// cos θ / π. With r = √u, φ = 2πv: direction (r cos φ, r sin φ, √(1 − u)) in the frame (t, b, n).
// Shifting v by ρ₂ turns φ by 2πρ₂, which is the same as turning the tangent frame, so the per-
// vertex rotation costs no trigonometry per ray: cos/sin φₖ are precomputed once per N.

/** 32-bit integer finaliser ("lowbias32", C. Wellons' hash prospector): a good avalanche mix. */
export function hash32(x: number): number {
  x = (x ^ (x >>> 16)) >>> 0;
  x = Math.imul(x, 0x7feb352d);
  x = (x ^ (x >>> 15)) >>> 0;
  x = Math.imul(x, 0x846ca68b);
  x = (x ^ (x >>> 16)) >>> 0;
  return x;
}

/** Base-2 radical inverse of a 32-bit integer (bit reversal / 2³²). */
export function radicalInverse2(k: number): number {
  let x = k >>> 0;
  x = ((x >>> 1) & 0x55555555) | ((x & 0x55555555) << 1);
  x = ((x >>> 2) & 0x33333333) | ((x & 0x33333333) << 2);
  x = ((x >>> 4) & 0x0f0f0f0f) | ((x & 0x0f0f0f0f) << 4);
  x = ((x >>> 8) & 0x00ff00ff) | ((x & 0x00ff00ff) << 8);
  x = ((x >>> 16) | (x << 16)) >>> 0;
  return x / 4294967296; // 2³²
}

/** The per-N part of the point set, shared by all vertices. */
export interface HammersleySet {
  count: number;
  /** uₖ = (k + ½)/N: the squared disk radius before rotation. */
  u: Float64Array;
  /** cos 2πvₖ and sin 2πvₖ. */
  cosPhi: Float64Array;
  sinPhi: Float64Array;
}

export function hammersleySet(count: number): HammersleySet {
  const u = new Float64Array(count), cosPhi = new Float64Array(count), sinPhi = new Float64Array(count);
  for (let k = 0; k < count; k++) {
    u[k] = (k + 0.5) / count;
    const phi = 2 * Math.PI * radicalInverse2(k);
    cosPhi[k] = Math.cos(phi);
    sinPhi[k] = Math.sin(phi);
  }
  return { count, u, cosPhi, sinPhi };
}

/** The Cranley–Patterson shift (ρ₁, ρ₂) ∈ [0, 1)² of a vertex, from (vertex, seed). */
export function vertexRotation(vertex: number, seed: number, out: Float64Array): void {
  const seedLow = seed >>> 0;
  const seedHigh = Math.floor(seed / 4294967296) >>> 0; // seed / 2³², for seeds above 32 bits
  const h = hash32(hash32(vertex >>> 0) ^ hash32(seedLow ^ 0x9e3779b9) ^ hash32(seedHigh + 0x85ebca6b));
  out[0] = h / 4294967296;
  out[1] = hash32(h ^ 0x27d4eb2f) / 4294967296;
}

/**
 * Writes the N cosine-weighted directions of one vertex (unit normal n, shift ρ) as SoA into
 * dirX/dirY/dirZ. All have n·d > 0.
 */
export function cosineHemisphereDirections(
  set: HammersleySet,
  nx: number, ny: number, nz: number,
  rho1: number, rho2: number,
  dirX: Float64Array, dirY: Float64Array, dirZ: Float64Array,
): void {
  // Orthonormal tangent frame without a branch on the normal's direction (Duff et al.,
  // "Building an orthonormal basis, revisited", JCGT 2017).
  const sign = nz >= 0 ? 1 : -1;
  const a = -1 / (sign + nz);
  const b = nx * ny * a;
  let tx = 1 + sign * nx * nx * a, ty = sign * b, tz = -sign * nx;
  let bx = b, by = sign + ny * ny * a, bz = -ny;
  // Turn the frame by 2πρ₂ about n (the azimuthal half of the rotation).
  const c = Math.cos(2 * Math.PI * rho2), s = Math.sin(2 * Math.PI * rho2);
  const rtx = c * tx + s * bx, rty = c * ty + s * by, rtz = c * tz + s * bz;
  bx = c * bx - s * tx; by = c * by - s * ty; bz = c * bz - s * tz;
  tx = rtx; ty = rty; tz = rtz;
  const { u, cosPhi, sinPhi, count } = set;
  for (let k = 0; k < count; k++) {
    let w = u[k] + rho1;
    if (w >= 1) w -= 1;
    const r = Math.sqrt(w);
    const h = Math.sqrt(1 - w); // > 0 since w < 1
    const lx = r * cosPhi[k], ly = r * sinPhi[k];
    dirX[k] = lx * tx + ly * bx + h * nx;
    dirY[k] = lx * ty + ly * by + h * ny;
    dirZ[k] = lx * tz + ly * bz + h * nz;
  }
}
