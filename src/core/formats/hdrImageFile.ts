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

/**
 * EXR pixels (RGBA floats, row 0 at the bottom as EXRLoader leaves them) → linear RGB, row 0 at
 * the top — in the loader's own buffer (RGB packed into its first three quarters, rows swapped in
 * place), so a 4k map costs no second copy.
 */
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
  const pixels = width * height;
  const out = data instanceof Float32Array && channels >= 3 ? data : new Float32Array(3 * pixels);
  // Packing forwards is safe in place: pixel p's RGB goes to 3p ≤ its own channels·p.
  for (let p = 0; p < pixels; p++) for (let c = 0; c < 3; c++) out[3 * p + c] = data[channels * p + Math.min(c, channels - 1)];
  const rgb = out.subarray(0, 3 * pixels), row = new Float32Array(3 * width);
  for (let y = 0; y < height >> 1; y++) {
    const top = 3 * width * y, bottom = 3 * width * (height - 1 - y);
    row.set(rgb.subarray(top, top + 3 * width));
    rgb.copyWithin(top, bottom, bottom + 3 * width);
    rgb.set(row, bottom);
  }
  return { width, height, data: rgb };
}

/** A .hdr or .exr file's pixels: linear RGB, row 0 at the top. */
export function decodeHDRImageFile(bytes: Uint8Array, name: string): RGBImage {
  const lower = name.toLowerCase();
  if (lower.endsWith('.hdr')) return decodeRGBE(bytes, name);
  if (lower.endsWith('.exr')) return decodeEXRImage(bytes, name);
  throw new ImageError(name, 'not a Radiance HDR (.hdr) or OpenEXR (.exr) file');
}
