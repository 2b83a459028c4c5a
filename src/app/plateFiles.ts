// Reading a background plate from a file: PNG, JPEG and WebP through the browser's own decoder
// (embedded colour profiles converted to sRGB, as the browser shows the file), then sRGB-decoded to
// linear (plateImage.ts); Radiance HDR and OpenEXR as hdrImageFile.ts reads them. A plate larger than the GPU's
// texture limit is shrunk by a whole factor, and says so.

import { downscale, linearFromSrgb8 } from '../core/compositing/plateImage.ts';
import { ImageError } from '../core/formats/ImageError.ts';
import { decodeHDRImageFile, isHDRImageFileName } from '../core/formats/hdrImageFile.ts';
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
  const hdr = isHDRImageFileName(file.name);
  const bytes = new Uint8Array(await file.arrayBuffer());
  const image = hdr ? decodeHDRImageFile(bytes, file.name) : await browserImage(file, file.name);
  if (image.width === 0 || image.height === 0) throw new ImageError(file.name, `has no pixels (${image.width} × ${image.height})`);
  const kept = { name: file.name, bytes };
  const factor = Math.ceil(Math.max(image.width, image.height) / maxSize);
  if (factor <= 1) return { plate: { ref: file.name, image, hdr, file: kept } };
  return { plate: { ref: file.name, image: downscale(image, factor), hdr, file: kept }, shrunkFrom: { width: image.width, height: image.height } };
}
