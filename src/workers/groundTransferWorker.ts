// Module Web Worker: the shadow catcher's ground transfer (shadowCatcher.ts), off the main thread.
import { groundTransfer } from '../core/compositing/shadowCatcher.ts';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import type { TransferOptions } from '../core/prt/transferOptions.ts';

export interface GroundTransferRequest {
  model: TriangleMesh;
  ground: TriangleMesh;
  options: TransferOptions;
}

const scope = self as unknown as {
  postMessage(message: unknown, transfer?: Transferable[]): void;
  onmessage: ((event: MessageEvent<GroundTransferRequest>) => void) | null;
};
scope.onmessage = (event) => {
  const { model, ground, options } = event.data;
  try {
    const transfer = groundTransfer(model, ground, options);
    scope.postMessage({ transfer }, [transfer.buffer]);
  } catch (error) {
    scope.postMessage({ error: (error as Error).message });
  }
};
