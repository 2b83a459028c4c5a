// Reading a captured environment from a file (Open environment, a dropped .hdr or .exr): the
// pixels as hdrImageFile.ts reads them, then the base light BaseEnvironment.ts makes of them
// (refused, by name, unless the map is a lat-long twice as wide as high).

import { baseEnvironment } from '../core/environment/BaseEnvironment.ts';
import { decodeHDRImageFile } from '../core/formats/hdrImageFile.ts';
import type { LoadedEnvironment } from './DesignState.ts';

export async function decodeEnvironmentFile(file: File, strength: number): Promise<LoadedEnvironment> {
  const bytes = new Uint8Array(await file.arrayBuffer());
  const base = baseEnvironment(decodeHDRImageFile(bytes, file.name), strength, file.name);
  return { ref: file.name, base, file: { name: file.name, bytes } };
}
