// Reading a high-dynamic-range image file: Radiance HDR by this project's reader (rgbe.ts),
// OpenEXR by three.js's EXRLoader (half and float, the compressions OpenEXR writes), after this
// project's layout check (exrLayout.ts: EXRLoader never returns from some truncated files).
// Glue, not a kernel: the one place outside render/ and app/ that imports from three.js.

import { EXRLoader } from 'three/examples/jsm/loaders/EXRLoader.js';
import { FloatType } from 'three';
import { decodeRGBE } from './rgbe.ts';
import { ImageError } from './ImageError.ts';
import { checkEXRLayout } from './exrLayout.ts';
import type { RGBImage } from '../specular/cubeLayouts.ts';

/** True for the file names decodeHDRImageFile reads (.hdr, .exr, any case). */
export function isHDRImageFileName(name: string): boolean {
  const lower = name.toLowerCase();
  return lower.endsWith('.hdr') || lower.endsWith('.exr');
}

/** EXR pixels (RGBA floats, row 0 at the bottom as EXRLoader leaves them) → linear RGB, row 0 at the top. */
export function decodeEXRImage(bytes: Uint8Array, name: string): RGBImage {
  checkEXRLayout(bytes, name);
  let parsed: { width: number; height: number; data: ArrayLike<number> };
  try {
    const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
    parsed = new EXRLoader().setDataType(FloatType).parse(buffer) as typeof parsed;
  } catch (error) {
    throw new ImageError(name, `not a readable OpenEXR file (${(error as Error).message})`);
  }
  const { width, height, data } = parsed;
  const channels = data.length / (width * height);
  if (!(width > 0 && height > 0) || !Number.isInteger(channels) || channels < 1) throw new ImageError(name, `not a readable OpenEXR file (${width} × ${height} pixels, ${data.length} values)`);
  const out = new Float32Array(3 * width * height);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const from = channels * ((height - 1 - y) * width + x), to = 3 * (y * width + x);
      for (let c = 0; c < 3; c++) out[to + c] = data[from + Math.min(c, channels - 1)];
    }
  }
  return { width, height, data: out };
}

/** A .hdr or .exr file's pixels: linear RGB, row 0 at the top. */
export function decodeHDRImageFile(bytes: Uint8Array, name: string): RGBImage {
  const lower = name.toLowerCase();
  if (lower.endsWith('.hdr')) return decodeRGBE(bytes, name);
  if (lower.endsWith('.exr')) return decodeEXRImage(bytes, name);
  throw new ImageError(name, 'not a Radiance HDR (.hdr) or OpenEXR (.exr) file');
}
