// Rotating designed lighting: L′(ω) = L(R⁻¹ω) (CONVENTIONS.md). The SH rotation matrices come
// from the quadrature projection for now; a recursion (Ivanic–Ruedenberg) replaces it later.

import type { Quaternion } from '../formats/Session.ts';
import type { DesignLighting } from './DesignLighting.ts';
import { shRotationMatrixByQuadrature, applySHRotation } from '../sh/rotationByQuadrature.ts';

export function isIdentityRotation(q: Quaternion): boolean {
  return Math.abs(q[3]) >= 1 - 1e-12;
}

const cache = new Map<string, Float64Array>();
const CACHE_LIMIT = 32;

/** n×n row-major SH rotation for `bands` bands; c′ = M c. Recent matrices are cached. */
export function shRotation(bands: number, q: Quaternion): Float64Array {
  const key = `${bands}:${q.join(',')}`;
  let m = cache.get(key);
  if (!m) {
    m = shRotationMatrixByQuadrature(bands, q);
    if (cache.size >= CACHE_LIMIT) cache.delete(cache.keys().next().value!);
    cache.set(key, m);
  }
  return m;
}

export function rotateLighting(lighting: DesignLighting, q: Quaternion): DesignLighting {
  const m = shRotation(lighting.bands, q);
  return { bands: lighting.bands, coefficients: applySHRotation(m, lighting.coefficients, lighting.bands) };
}
