// Transfer precompute on module Web Workers (the app). Same API and the same scheduler
// (core/prt/TransferScheduler.ts) as NodeTransferPool; this file only starts the workers, in the
// form Vite recognises and bundles: new Worker(new URL('./x.ts', import.meta.url), { type: 'module' }).
// Results come back as transferred ArrayBuffers; the mesh is shared through SharedArrayBuffer
// when the page is cross-origin isolated and copied to each worker otherwise.

import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import type { TransferOptions } from '../core/prt/transferOptions.ts';
import { TransferScheduler, type TransferComputeOptions, type TransferWorkerPort } from '../core/prt/TransferScheduler.ts';
import type { TransferWorkerResponse } from '../core/prt/workerProtocol.ts';

export class BrowserTransferPool {
  readonly threads: number;
  private readonly scheduler: TransferScheduler;

  constructor(threads = (typeof navigator !== 'undefined' && navigator.hardwareConcurrency) || 4) {
    this.threads = threads;
    this.scheduler = new TransferScheduler((onMessage, onFailure) => {
      const worker = new Worker(new URL('./transferWorker.browser.ts', import.meta.url), { type: 'module' });
      worker.onmessage = (event: MessageEvent<TransferWorkerResponse>) => onMessage(event.data);
      worker.onerror = (event: ErrorEvent) => {
        event.preventDefault();
        onFailure(new Error(`prt: transfer worker failed: ${event.message || 'could not load'}`));
      };
      worker.onmessageerror = () => onFailure(new Error('prt: a transfer worker message could not be decoded'));
      const port: TransferWorkerPort = {
        post: (message, transfer) => worker.postMessage(message, transfer),
        terminate: () => worker.terminate(),
      };
      return port;
    }, threads);
  }

  /** V·bands² floats, vertex-major; identical to computeTransfer(mesh, options). */
  compute(mesh: TriangleMesh, options: TransferOptions, opts?: TransferComputeOptions): Promise<Float32Array> {
    return this.scheduler.compute(mesh, options, opts);
  }

  /** Terminates the workers; pending computations reject. */
  dispose(): void {
    this.scheduler.dispose();
  }
}
