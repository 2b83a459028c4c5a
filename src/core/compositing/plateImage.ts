// A background plate's pixels as linear radiance (docs/conventions.md "Colour and radiance"): an
// 8-bit photograph is sRGB-decoded (IEC 61966-2-1), an HDR or EXR plate is linear already; the
// session's `background.exposure` then scales it by 2^exposure. The viewport shows the plate
// through the same display transform as the model, so a plate pixel and a model pixel of the same
// radiance look the same, and the colour picked from it is that radiance.

import { srgbToLinear } from '../color/colorPick.ts';
import type { Vec3 } from '../math/geometry.ts';
import type { RGBImage } from '../specular/cubeLayouts.ts';

/** The 256 linear values of the sRGB code values 0…255. */
const SRGB_TO_LINEAR = Float32Array.from({ length: 256 }, (_, k) => srgbToLinear(k / 255));

/** RGBA 8-bit sRGB pixels (row 0 at the top, as ImageData has them) → linear RGB; alpha is ignored (a plate is opaque). */
export function linearFromSrgb8(rgba: ArrayLike<number>, width: number, height: number): RGBImage {
  if (rgba.length !== 4 * width * height) throw new RangeError(`plate: ${rgba.length} bytes for ${width} × ${height} RGBA pixels`);
  const data = new Float32Array(3 * width * height);
  for (let p = 0; p < width * height; p++) {
    data[3 * p] = SRGB_TO_LINEAR[rgba[4 * p]];
    data[3 * p + 1] = SRGB_TO_LINEAR[rgba[4 * p + 1]];
    data[3 * p + 2] = SRGB_TO_LINEAR[rgba[4 * p + 2]];
  }
  return { width, height, data };
}

/**
 * The mean linear value over the pixels whose centres lie within `radius` pixels of (x, y) (pixel
 * coordinates, x right and y down from the top-left corner, as CSS) — at least the pixel under the
 * point; null outside the image.
 */
export function meanRadiance(image: RGBImage, x: number, y: number, radius: number): Vec3 | null {
  const { width, height, data } = image;
  if (!(x >= 0 && y >= 0 && x < width && y < height)) return null;
  const sum: Vec3 = [0, 0, 0];
  let count = 0;
  const r = Math.max(0, radius);
  for (let j = Math.max(0, Math.floor(y - r)); j <= Math.min(height - 1, Math.floor(y + r)); j++) {
    for (let i = Math.max(0, Math.floor(x - r)); i <= Math.min(width - 1, Math.floor(x + r)); i++) {
      if (Math.hypot(i + 0.5 - x, j + 0.5 - y) > r) continue;
      const at = 3 * (j * width + i);
      sum[0] += data[at]; sum[1] += data[at + 1]; sum[2] += data[at + 2];
      count++;
    }
  }
  if (count === 0) {
    const at = 3 * (Math.floor(y) * width + Math.floor(x));
    return [data[at], data[at + 1], data[at + 2]];
  }
  return [sum[0] / count, sum[1] / count, sum[2] / count];
}

/**
 * The image shrunk by a whole `factor` (box filter: each output pixel the mean of factor × factor
 * input pixels, the last row and column of blocks cut where the size does not divide), for a plate
 * larger than the GPU's texture limit.
 */
export function downscale(image: RGBImage, factor: number): RGBImage {
  if (!Number.isInteger(factor) || factor < 1) throw new RangeError(`plate: downscale factor must be a whole number ≥ 1, got ${factor}`);
  if (factor === 1) return image;
  const width = Math.max(1, Math.floor(image.width / factor)), height = Math.max(1, Math.floor(image.height / factor));
  const data = new Float32Array(3 * width * height);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      let r = 0, g = 0, b = 0, count = 0;
      for (let y = j * factor; y < Math.min(image.height, (j + 1) * factor); y++) {
        for (let x = i * factor; x < Math.min(image.width, (i + 1) * factor); x++) {
          const at = 3 * (y * image.width + x);
          r += image.data[at]; g += image.data[at + 1]; b += image.data[at + 2];
          count++;
        }
      }
      const out = 3 * (j * width + i);
      data[out] = r / count; data[out + 1] = g / count; data[out + 2] = b / count;
    }
  }
  return { width, height, data };
}
