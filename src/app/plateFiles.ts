// Reading a background plate from a file: PNG, JPEG and WebP through the browser's own decoder
// (embedded colour profiles converted to sRGB, as the browser shows the file), then sRGB-decoded to
// linear (plateImage.ts); Radiance HDR by this project's reader (rgbe.ts); OpenEXR by three.js's
// EXRLoader (half and float, the compressions OpenEXR writes). A plate larger than the GPU's
// texture limit is shrunk by a whole factor, and says so.

import { EXRLoader } from 'three/examples/jsm/loaders/EXRLoader.js';
import { FloatType } from 'three';
import { downscale, linearFromSrgb8 } from '../core/compositing/plateImage.ts';
import { decodeRGBE } from '../core/formats/rgbe.ts';
import { ImageError } from '../core/formats/ImageError.ts';
import { checkEXRLayout } from '../core/formats/exrLayout.ts';
import type { RGBImage } from '../core/specular/cubeLayouts.ts';
import type { LoadedPlate } from './DesignState.ts';

const PLATE_EXTENSIONS = ['.png', '.jpg', '.jpeg', '.webp', '.hdr', '.exr'];

export function isPlateFileName(name: string): boolean {
  const lower = name.toLowerCase();
  return PLATE_EXTENSIONS.some((ext) => lower.endsWith(ext));
}

export interface DecodedPlate {
  plate: LoadedPlate;
  /** Set when the plate was shrunk to fit the GPU: the file's own size. */
  shrunkFrom?: { width: number; height: number };
}

/** EXR pixels (RGBA floats, row 0 at the bottom as EXRLoader leaves them) → linear RGB, row 0 at the top. */
function exrImage(bytes: ArrayBuffer, name: string): RGBImage {
  checkEXRLayout(new Uint8Array(bytes), name); // (EXRLoader never returns from some truncated files)
  let parsed: { width: number; height: number; data: ArrayLike<number> };
  try {
    parsed = new EXRLoader().setDataType(FloatType).parse(bytes) as typeof parsed;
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

/** An 8-bit image through the browser's decoder → linear RGB. */
async function browserImage(file: Blob, name: string): Promise<RGBImage> {
  let bitmap: ImageBitmap;
  try {
    bitmap = await createImageBitmap(file, { premultiplyAlpha: 'none' });
  } catch {
    throw new ImageError(name, 'not an image this browser can read (PNG, JPEG, WebP, Radiance HDR or OpenEXR)');
  }
  const { width, height } = bitmap;
  if (width === 0 || height === 0) throw new ImageError(name, `has no pixels (${width} × ${height})`);
  const canvas = new OffscreenCanvas(width, height);
  const context = canvas.getContext('2d')!;
  context.drawImage(bitmap, 0, 0);
  bitmap.close();
  return linearFromSrgb8(context.getImageData(0, 0, width, height).data, width, height);
}

/** Decodes `file` as a plate whose sides are at most `maxSize` pixels (the GPU's texture limit). */
export async function decodePlateFile(file: File, maxSize: number): Promise<DecodedPlate> {
  const lower = file.name.toLowerCase();
  const hdr = lower.endsWith('.hdr') || lower.endsWith('.exr');
  const bytes = new Uint8Array(await file.arrayBuffer());
  let image: RGBImage;
  if (lower.endsWith('.hdr')) image = decodeRGBE(bytes, file.name);
  else if (lower.endsWith('.exr')) image = exrImage(bytes.buffer, file.name);
  else image = await browserImage(file, file.name);
  if (image.width === 0 || image.height === 0) throw new ImageError(file.name, `has no pixels (${image.width} × ${image.height})`);
  const kept = { name: file.name, bytes };
  const factor = Math.ceil(Math.max(image.width, image.height) / maxSize);
  if (factor <= 1) return { plate: { ref: file.name, image, hdr, file: kept } };
  return { plate: { ref: file.name, image: downscale(image, factor), hdr, file: kept }, shrunkFrom: { width: image.width, height: image.height } };
}
