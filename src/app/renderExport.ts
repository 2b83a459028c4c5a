// The path-traced preview as files (Export image): render.png, the picture as shown — the display
// transform of docs/conventions.md (×2^exposure, sRGB), the background transparent (alpha = the
// model's coverage) for compositing — and render.exr, the linear radiance (32-bit float RGB, 0 off
// the model), for a compositor or to compare with another renderer.

import { linearToSrgb } from '../core/color/colorPick.ts';
import { encodeImageAsync } from '../core/export/imageFiles.ts';
import type { RGBImage } from '../core/specular/cubeLayouts.ts';
import type { OutputFile } from './environmentExport.ts';

/** RGBA bytes of the image as displayed under `exposure` EV, alpha from `alpha`. */
export function displayBytes(image: RGBImage, alpha: Float32Array, exposure: number): Uint8ClampedArray<ArrayBuffer> {
  const gain = 2 ** exposure;
  const n = image.width * image.height;
  const bytes = new Uint8ClampedArray(4 * n);
  for (let i = 0; i < n; i++) {
    for (let c = 0; c < 3; c++) bytes[4 * i + c] = Math.round(255 * linearToSrgb(image.data[3 * i + c] * gain));
    bytes[4 * i + 3] = Math.round(255 * alpha[i]);
  }
  return bytes;
}

export async function pngOf(width: number, height: number, bytes: Uint8ClampedArray<ArrayBuffer>): Promise<Uint8Array<ArrayBuffer>> {
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  const context = canvas.getContext('2d');
  if (!context) throw new Error('render export: no 2D canvas to encode the PNG with');
  context.putImageData(new ImageData(bytes, width, height), 0, 0);
  const blob = await new Promise<Blob | null>((resolve) => canvas.toBlob(resolve, 'image/png'));
  if (!blob) throw new Error('render export: the browser could not encode the PNG');
  return new Uint8Array(await blob.arrayBuffer());
}

/**
 * The real-time composite at the plate's resolution (Export image with a background): the
 * picture with the photograph (composite.png) and the model alone over transparency (model.png),
 * both display-encoded as the view shows them; with an HDR plate also composite.exr, the
 * picture's linear radiance (32-bit float RGB).
 */
export async function compositeFiles(
  composite: { width: number; height: number; data: Uint8ClampedArray<ArrayBuffer> },
  model: { data: Uint8ClampedArray<ArrayBuffer> },
  linear: RGBImage | null,
): Promise<OutputFile[]> {
  const { width, height } = composite;
  const files: OutputFile[] = [
    { name: 'composite.png', bytes: await pngOf(width, height, composite.data), type: 'image/png' },
    { name: 'model.png', bytes: await pngOf(width, height, model.data), type: 'image/png' },
  ];
  if (linear) files.push({ name: 'composite.exr', bytes: await encodeImageAsync(linear, 'exr') as Uint8Array<ArrayBuffer>, type: 'image/x-exr' });
  return files;
}

export async function renderFiles(render: { image: RGBImage; alpha: Float32Array }, exposure: number): Promise<OutputFile[]> {
  const { image, alpha } = render;
  return [
    { name: 'render.png', bytes: await pngOf(image.width, image.height, displayBytes(image, alpha, exposure)), type: 'image/png' },
    { name: 'render.exr', bytes: await encodeImageAsync(image, 'exr') as Uint8Array<ArrayBuffer>, type: 'image/x-exr' },
  ];
}
