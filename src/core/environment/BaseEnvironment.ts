// A captured environment as the design's base lighting (docs/contract.md `environment`): strokes
// paint corrections to it (envyLight's premise, Pellacini, SIGGRAPH 2010: edit a natural light, do
// not start from black). The correction is a gain field: the designed light is g(ω) · base(ω)
// (plus the specular brush's lights), g smooth — an SH function at the solve's bands — and ≥ 0
// on the non-negativity directions, so a darkening goes down to zero light and never below, at
// every pixel of the map, and an unpainted design (g ≡ 1) is the base itself. What the solve
// needs of the base:
//   - its SH projection L₀ (its diffuse light through the same transfer as the paint);
//   - per channel the Gram matrix of the base as a weight, Γᵢⱼ = ∫ base(ω) Yᵢ(ω) Yⱼ(ω) dω: the SH
//     projection of g · base is Γ g exactly, for g within the bands (Sloan, Kautz & Snyder 2002,
//     §6, the product of SH functions as a matrix), so the diffuse light of a gain is linear in it.
// g = 1 is the constant 1/Y₀₀ · Y₀, and Γ (1/Y₀₀) e₀ = L₀.
// The map is kept as read (× strength), in the design frame: the session rotation turns base and
// corrections together.

import { ImageError } from '../formats/ImageError.ts';
import { latLongDirection, latLongPixelSolidAngle, projectLatLong } from '../sh/latlong.ts';
import { evalSH, MAX_SH_BANDS, shCount } from '../sh/basis.ts';
import type { RGBImage } from '../specular/cubeLayouts.ts';
import type { CubeMap } from '../specular/CubeMap.ts';
import { latLongToCube } from '../specular/cubeLatLong.ts';

/** The SH projection reads the map at most this wide (area-averaged down to it: bands ≤ 8 do not see finer detail). */
const PROJECTION_WIDTH = 1024;
/**
 * The Gram matrices read the map at most this wide: their integrands reach 2 · 8 − 1 = 15 bands, a
 * 24° wavelength, which 1.4° pixels resolve (test/base-environment.test.ts: within 0.5 % of c₀ of the full map's).
 */
const GRAM_WIDTH = 256;
/** The cube the base is resampled into for the highlights (the app's default cube size). */
const BASE_CUBE_SIZE = 128;
/** Coefficients of the Gram matrices: MAX_SH_BANDS bands. */
export const GAIN_COEFFICIENTS = shCount(MAX_SH_BANDS);

export interface BaseEnvironment {
  /** The map as read × strength: lat-long (docs/conventions.md), design frame, radiance. */
  readonly image: RGBImage;
  /** Its SH projection L₀ at MAX_SH_BANDS bands, coefficient-major RGB. */
  readonly sh: Float64Array;
  /** Γ per channel, channel-major: gram[c·N² + i·N + j], N = GAIN_COEFFICIENTS (a solve at fewer bands reads its leading block). */
  readonly gram: Float64Array;
  /** The map resampled into a cube (area-averaged), from which the highlights take it (baseHighlight.ts). */
  readonly cube: CubeMap;
}

/** The base light of a lat-long map (`name` for messages); the map must be twice as wide as high, finite. */
export function baseEnvironment(map: RGBImage, strength: number, name: string): BaseEnvironment {
  const { width, height, data } = map;
  if (!(strength >= 0) || !Number.isFinite(strength)) throw new RangeError(`environment: strength must be a finite number ≥ 0, got ${strength}`);
  if (width !== 2 * height || height < 1) throw new ImageError(name, `is ${width} × ${height}: a lat-long environment is twice as wide as it is high`);
  for (let k = 0; k < data.length; k++) {
    if (!Number.isFinite(data[k])) {
      const p = Math.floor(k / 3);
      throw new ImageError(name, `has a non-finite value at pixel (${p % width}, ${Math.floor(p / width)})`);
    }
  }
  let pixels = data;
  if (strength !== 1) {
    pixels = new Float32Array(data.length);
    for (let k = 0; k < data.length; k++) pixels[k] = data[k] * strength;
  } else if (data.buffer.byteLength > data.byteLength) {
    pixels = data.slice(); // (pixels packed into a larger buffer, as the EXR reader leaves them: 3 floats kept a pixel)
  }
  const image: RGBImage = { width, height, data: pixels };
  const factor = Math.max(1, Math.ceil(width / PROJECTION_WIDTH));
  const coarse = factor > 1 ? areaDownscale(image, factor) : image;
  const gramFactor = Math.max(1, Math.ceil(coarse.width / GRAM_WIDTH));
  return {
    image,
    sh: projectLatLong(coarse.data, coarse.width, coarse.height, MAX_SH_BANDS),
    gram: gramMatrices(gramFactor > 1 ? areaDownscale(coarse, gramFactor) : coarse),
    // (from the projection's map: 1024 wide is finer than the cube's 0.7° texels)
    cube: latLongToCube(coarse.data, coarse.width, coarse.height, BASE_CUBE_SIZE),
  };
}

/** Γ per channel of a lat-long map, by pixel-solid-angle quadrature (both triangles filled). */
export function gramMatrices(image: RGBImage): Float64Array {
  const { width, height, data } = image, N = GAIN_COEFFICIENTS;
  const gram = new Float64Array(3 * N * N), basis = new Float64Array(N), d = new Float64Array(3);
  for (let j = 0; j < height; j++) {
    const omega = latLongPixelSolidAngle(j, width, height);
    for (let i = 0; i < width; i++) {
      latLongDirection(i, j, width, height, d);
      evalSH(MAX_SH_BANDS, d[0], d[1], d[2], basis);
      const p = 3 * (j * width + i);
      for (let c = 0; c < 3; c++) {
        const w = omega * data[p + c];
        if (w === 0) continue;
        const block = c * N * N;
        for (let a = 0; a < N; a++) {
          const wa = w * basis[a];
          for (let b = a; b < N; b++) gram[block + a * N + b] += wa * basis[b];
        }
      }
    }
  }
  for (let c = 0; c < 3; c++) for (let a = 0; a < N; a++) for (let b = 0; b < a; b++) gram[c * N * N + a * N + b] = gram[c * N * N + b * N + a];
  return gram;
}

/**
 * The lat-long map shrunk by a whole `factor` (width and height divisible by it, or the last
 * block partial), each pixel the solid-angle-weighted mean of its block, so that value × solid
 * angle, the integral SH projection sums, is kept block by block.
 */
export function areaDownscale(image: RGBImage, factor: number): RGBImage {
  const { width, height, data } = image;
  const w = Math.ceil(width / factor), h = Math.ceil(height / factor);
  const out = new Float32Array(3 * w * h);
  const sum = new Float64Array(3 * w);
  for (let J = 0; J < h; J++) {
    sum.fill(0);
    let weight = 0;
    for (let j = J * factor; j < Math.min(height, (J + 1) * factor); j++) {
      const omega = latLongPixelSolidAngle(j, width, height);
      weight += omega;
      for (let i = 0; i < width; i++) {
        const I = Math.floor(i / factor), p = 3 * (j * width + i);
        for (let c = 0; c < 3; c++) sum[3 * I + c] += omega * data[p + c];
      }
    }
    for (let I = 0; I < w; I++) {
      const columns = Math.min(width, (I + 1) * factor) - I * factor;
      for (let c = 0; c < 3; c++) out[3 * (J * w + I) + c] = sum[3 * I + c] / (weight * columns);
    }
  }
  return { width: w, height: h, data: out };
}
