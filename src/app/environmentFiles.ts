// Reading a captured environment from a file (Open environment, a dropped .hdr or .exr): the
// pixels as hdrImageFile.ts reads them, then the base light BaseEnvironment.ts makes of them
// (refused, by name, unless the map is a lat-long twice as wide as high) — in a worker
// (environmentWorker.ts), `onStep` told what it is doing, so painting goes on meanwhile.

import type { EnvironmentReply, EnvironmentRequest } from '../workers/environmentWorker.ts';
import type { LoadedEnvironment } from './DesignState.ts';

export async function decodeEnvironmentFile(file: File, strength: number, onStep?: (step: string) => void): Promise<LoadedEnvironment> {
  const bytes = new Uint8Array(await file.arrayBuffer());
  const worker = new Worker(new URL('../workers/environmentWorker.ts', import.meta.url), { type: 'module' });
  try {
    const base = await new Promise<LoadedEnvironment['base']>((resolve, reject) => {
      worker.onmessage = (event: MessageEvent<EnvironmentReply>) => {
        const reply = event.data;
        if ('step' in reply) onStep?.(reply.step);
        else if ('base' in reply) resolve(reply.base);
        else reject(new Error(reply.error));
      };
      worker.onerror = (event) => reject(new Error(`${file.name}: ${event.message || 'the environment could not be read'}`));
      // (a copy goes to the worker: the file's bytes stay here for the autosave)
      const request: EnvironmentRequest = { bytes: bytes.slice(), name: file.name, strength };
      worker.postMessage(request);
    });
    return { ref: file.name, base, file: { name: file.name, bytes } };
  } finally {
    worker.terminate();
  }
}
