// Module Web Worker: a captured environment's file read and made into the base light
// (hdrImageFile.ts, BaseEnvironment.ts) off the main thread — a 4k EXR's decode, projection and
// Gram matrices take seconds — with a message at each step. The map comes back transferred.
import { baseEnvironment, type BaseEnvironment } from '../core/environment/BaseEnvironment.ts';
import { decodeHDRImageFile } from '../core/formats/hdrImageFile.ts';

export interface EnvironmentRequest {
  bytes: Uint8Array;
  name: string;
  strength: number;
}

export type EnvironmentReply =
  | { step: string }
  | { base: BaseEnvironment }
  | { error: string };

const scope = self as unknown as {
  postMessage(message: EnvironmentReply, transfer?: Transferable[]): void;
  onmessage: ((event: MessageEvent<EnvironmentRequest>) => void) | null;
};
scope.onmessage = (event) => {
  const { bytes, name, strength } = event.data;
  try {
    scope.postMessage({ step: 'decoding' });
    const map = decodeHDRImageFile(bytes, name);
    scope.postMessage({ step: `projecting ${map.width} × ${map.height}` });
    const base = baseEnvironment(map, strength, name);
    const buffers = new Set<ArrayBufferLike>([base.image.data.buffer, base.sh.buffer, base.gram.buffer, base.cube.data.buffer]);
    scope.postMessage({ base }, [...buffers] as ArrayBuffer[]);
  } catch (error) {
    scope.postMessage({ error: (error as Error).message });
  }
};
