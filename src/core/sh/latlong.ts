// Lat-long (equirectangular) images and SH, in the layout of docs/conventions.md:
// width = 2·height, row 0 looks at +Y, pixel (i, j) looks along
// θ = π(j + ½)/H from +Y, φ = 2π((i + ½)/W − ½), d = (sin θ cos φ, cos θ, sin θ sin φ).

import { evalSH, shCount } from './basis.ts';

/** Direction of pixel (i, j) of a W × H lat-long image, written into out[0..2]. */
export function latLongDirection(i: number, j: number, width: number, height: number, out: Float64Array | number[]): void {
  const theta = (Math.PI * (j + 0.5)) / height;
  const phi = 2 * Math.PI * ((i + 0.5) / width - 0.5);
  const s = Math.sin(theta);
  out[0] = s * Math.cos(phi);
  out[1] = Math.cos(theta);
  out[2] = s * Math.sin(phi);
}

/** Solid angle of a pixel in row j of a lat-long image of the given size. */
export function latLongPixelSolidAngle(j: number, width: number, height: number): number {
  const theta0 = (Math.PI * j) / height;
  const theta1 = (Math.PI * (j + 1)) / height;
  return ((2 * Math.PI) / width) * (Math.cos(theta0) - Math.cos(theta1));
}

/**
 * Radiance of SH lighting at every pixel of a lat-long image.
 * `coefficients` is coefficient-major RGB: [r₀, g₀, b₀, r₁, …] for bands² coefficients.
 * Returns width·height·3 floats, row 0 first.
 */
export function shToLatLong(coefficients: ArrayLike<number>, bands: number, width: number): Float32Array {
  const height = width / 2;
  if (!Number.isInteger(height) || height < 1) throw new RangeError(`latlong: width must be even and ≥ 2, got ${width}`);
  const n = shCount(bands);
  const basis = new Float64Array(n);
  const dir = new Float64Array(3);
  const out = new Float32Array(width * height * 3);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      latLongDirection(i, j, width, height, dir);
      evalSH(bands, dir[0], dir[1], dir[2], basis);
      let r = 0, g = 0, b = 0;
      for (let k = 0; k < n; k++) {
        r += coefficients[3 * k] * basis[k];
        g += coefficients[3 * k + 1] * basis[k];
        b += coefficients[3 * k + 2] * basis[k];
      }
      const p = 3 * (j * width + i);
      out[p] = r;
      out[p + 1] = g;
      out[p + 2] = b;
    }
  }
  return out;
}

/** Projects a lat-long RGB image onto SH (pixel-solid-angle quadrature). Coefficient-major RGB. */
export function projectLatLong(pixels: ArrayLike<number>, width: number, height: number, bands: number): Float64Array {
  const n = shCount(bands);
  const basis = new Float64Array(n);
  const dir = new Float64Array(3);
  const coefficients = new Float64Array(3 * n);
  for (let j = 0; j < height; j++) {
    const w = latLongPixelSolidAngle(j, width, height);
    for (let i = 0; i < width; i++) {
      latLongDirection(i, j, width, height, dir);
      evalSH(bands, dir[0], dir[1], dir[2], basis);
      const p = 3 * (j * width + i);
      for (let k = 0; k < n; k++) {
        const wb = w * basis[k];
        coefficients[3 * k] += wb * pixels[p];
        coefficients[3 * k + 1] += wb * pixels[p + 1];
        coefficients[3 * k + 2] += wb * pixels[p + 2];
      }
    }
  }
  return coefficients;
}
