// A captured environment as the design's base lighting (docs/contract.md `environment`): strokes
// paint corrections Δ to it, and the designed light is base + Δ (envyLight's premise, Pellacini,
// SIGGRAPH 2010: edit a natural light, do not start from black). What the solve needs of it:
//   - its SH projection L₀ (the base's diffuse light, through the same transfer as the paint):
//     the diffuse solve is for Δ on the targets t − T L₀, regularised towards Δ = 0 (least change);
//   - per non-negativity direction ωⱼ (constraintDirections.ts) and channel, the least radiance the
//     map holds within that direction's cell, mⱼ: the correction may darken down to zero light,
//     L₀-free — Δ(ωⱼ) ≥ −mⱼ keeps base(ω) + Δ(ω) ≥ 0 at every map pixel of the cell, up to Δ's own
//     change across a cell (4°, small beside 8 bands' 22° half-wavelength; the exports clamp that
//     remainder, environmentImages.ts).
// The map is kept as read (× strength), in the design frame: the session rotation turns base and
// corrections together.

import { ImageError } from '../formats/ImageError.ts';
import { latLongPixelSolidAngle, projectLatLong } from '../sh/latlong.ts';
import { MAX_SH_BANDS } from '../sh/basis.ts';
import { constraintDirections, NON_NEGATIVITY_DIRECTION_COUNT } from '../solve/constraintDirections.ts';
import type { RGBImage } from '../specular/cubeLayouts.ts';

/** The SH projection reads the map at most this wide (area-averaged down to it: bands ≤ 8 do not see finer detail). */
const PROJECTION_WIDTH = 1024;
/** The darkening bounds read the map's minimum at most this wide. */
const MINIMUM_WIDTH = 512;
/** A constraint direction's cell: the cap within this angle (the directions' mean spacing, √(4π/N), ≥ the covering radius). */
const CELL_RADIUS = Math.sqrt((4 * Math.PI) / NON_NEGATIVITY_DIRECTION_COUNT);

export interface BaseEnvironment {
  /** The map as read × strength: lat-long (docs/conventions.md), design frame, radiance. */
  readonly image: RGBImage;
  /** Its SH projection L₀ at MAX_SH_BANDS bands, coefficient-major RGB. */
  readonly sh: Float64Array;
  /** m per channel, channel-major (3 · NON_NEGATIVITY_DIRECTION_COUNT, each ≥ 0): how far Δ may darken there. */
  readonly darkening: Float64Array;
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
  }
  const image: RGBImage = { width, height, data: pixels };
  const factor = Math.max(1, Math.ceil(width / PROJECTION_WIDTH));
  const coarse = factor > 1 ? areaDownscale(image, factor) : image;
  return {
    image,
    sh: projectLatLong(coarse.data, coarse.width, coarse.height, MAX_SH_BANDS),
    darkening: cellMinima(image),
  };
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

/**
 * Per constraint direction and channel, the least value (clamped at 0) of the map over the
 * pixels whose area meets the direction's cell: the map min-pooled to at most MINIMUM_WIDTH
 * wide, then each pooled pixel within CELL_RADIUS plus its own half-diagonal of the direction.
 */
function cellMinima(image: RGBImage): Float64Array {
  const pooled = minPool(image, Math.max(1, Math.ceil(image.width / MINIMUM_WIDTH)));
  const { width, height, data } = pooled;
  const directions = constraintDirections(), m = NON_NEGATIVITY_DIRECTION_COUNT;
  const out = new Float64Array(3 * m);
  const dTheta = Math.PI / height, dPhi = (2 * Math.PI) / width;
  for (let j = 0; j < m; j++) {
    const x = directions[3 * j], y = directions[3 * j + 1], z = directions[3 * j + 2];
    const theta = Math.acos(Math.max(-1, Math.min(1, y)));
    const phi = Math.atan2(z, x);
    const low = [Infinity, Infinity, Infinity];
    const rowFrom = Math.max(0, Math.floor((theta - CELL_RADIUS) / dTheta) - 1), rowTo = Math.min(height - 1, Math.floor((theta + CELL_RADIUS) / dTheta) + 1);
    for (let row = rowFrom; row <= rowTo; row++) {
      const rowTheta = (row + 0.5) * dTheta, sinTheta = Math.sin(rowTheta);
      // The pooled pixel's half-diagonal, as an angle (its longitudinal side shrinks towards the poles).
      const half = 0.5 * Math.hypot(dTheta, dPhi * Math.max(sinTheta, Math.sin(rowTheta - 0.5 * dTheta), Math.sin(rowTheta + 0.5 * dTheta)));
      const reach = CELL_RADIUS + half;
      const cosReach = Math.cos(Math.min(Math.PI, reach));
      // The columns that can be within reach: |Δφ| ≤ asin(sin reach / sin θ) away from the poles, all of them near one.
      const edge = Math.min(rowTheta, Math.PI - rowTheta) - 0.5 * dTheta;
      const span = edge > reach ? Math.asin(Math.sin(reach) / Math.sin(edge)) + dPhi : Math.PI;
      const colFrom = span >= Math.PI ? 0 : Math.floor((phi - span) / dPhi + width / 2);
      const colTo = span >= Math.PI ? width - 1 : Math.ceil((phi + span) / dPhi + width / 2);
      for (let step = colFrom; step <= colTo; step++) {
        const col = ((step % width) + width) % width;
        const colPhi = 2 * Math.PI * ((col + 0.5) / width - 0.5);
        const cosAngle = sinTheta * Math.sin(theta) * Math.cos(colPhi - phi) + Math.cos(rowTheta) * y;
        if (cosAngle < cosReach) continue;
        const p = 3 * (row * width + col);
        for (let c = 0; c < 3; c++) if (data[p + c] < low[c]) low[c] = data[p + c];
      }
    }
    for (let c = 0; c < 3; c++) out[c * m + j] = Number.isFinite(low[c]) ? Math.max(0, low[c]) : 0;
  }
  return out;
}

/** Each `factor` × `factor` block's least value per channel. */
function minPool(image: RGBImage, factor: number): RGBImage {
  if (factor === 1) return image;
  const { width, height, data } = image;
  const w = Math.ceil(width / factor), h = Math.ceil(height / factor);
  const out = new Float32Array(3 * w * h).fill(Infinity);
  for (let j = 0; j < height; j++) {
    const J = Math.floor(j / factor);
    for (let i = 0; i < width; i++) {
      const o = 3 * (J * w + Math.floor(i / factor)), p = 3 * (j * width + i);
      for (let c = 0; c < 3; c++) if (data[p + c] < out[o + c]) out[o + c] = data[p + c];
    }
  }
  return { width: w, height: h, data: out };
}
