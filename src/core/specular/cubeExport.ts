// Files of the specular light for other tools: the six cube faces and the vertical cross, as
// Radiance HDR or OpenEXR, showing the lighting with the session rotation applied (what the
// viewport shows). Faces use three.js's layout by default (px … nz, as CubeTextureLoader and
// HDRCubeTextureLoader read them; see cubeLayouts.ts), or WebGL's own.

import type { Quaternion } from '../formats/Session.ts';
import { encodeRGBE } from '../formats/rgbe.ts';
import { encodeEXR, type EXROptions } from '../formats/exr.ts';
import type { CubeMap } from './CubeMap.ts';
import { cubeFaceImages, cubeToVerticalCross, rotateCube, type RGBImage } from './cubeLayouts.ts';
import { isIdentityQuaternion } from './rotateDirection.ts';

export type ImageFormat = 'hdr' | 'exr';

export interface ExportedFile {
  name: string;
  bytes: Uint8Array;
}

export function encodeImage(image: RGBImage, format: ImageFormat, exr: EXROptions = {}): Uint8Array {
  if (format === 'hdr') return encodeRGBE(image.width, image.height, image.data);
  if (format === 'exr') return encodeEXR(image.width, image.height, image.data, exr);
  throw new RangeError(`cube export: format must be "hdr" or "exr", got ${String(format)}`);
}

/** `${prefix}-cross.${format}`: the vertical cross of cubeLayouts.ts (3N × 4N). */
export function verticalCrossFile(cube: CubeMap, rotation: Quaternion | undefined, format: ImageFormat, prefix = 'specular', exr: EXROptions = {}): ExportedFile {
  return { name: `${prefix}-cross.${format}`, bytes: encodeImage(cubeToVerticalCross(cube, rotation), format, exr) };
}

/** `${prefix}-px.${format}` … `${prefix}-nz.${format}`: the six faces, N × N each. */
export function cubeFaceFiles(cube: CubeMap, rotation: Quaternion | undefined, format: ImageFormat, layout: 'three' | 'webgl' = 'three', prefix = 'specular', exr: EXROptions = {}): ExportedFile[] {
  const shown = rotation && !isIdentityQuaternion(rotation) ? rotateCube(cube, rotation) : cube;
  return cubeFaceImages(shown, layout).map(({ name, image }) => ({ name: `${prefix}-${name}.${format}`, bytes: encodeImage(image, format, exr) }));
}
