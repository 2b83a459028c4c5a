// Transfer precompute on Node worker threads (the CLI and benchmarks). The scheduling lives in
// core/prt/TransferScheduler.ts, shared with BrowserTransferPool; this file only starts threads.
// Workers run src/workers/transferWorker.node.ts through nodeWorkerBootstrap.mjs (Node 20 does
// not apply tsx's loader inside worker threads). Idle workers are unref()'d, so a pool that is
// not disposed never keeps the process alive.

import { Worker } from 'node:worker_threads';
import os from 'node:os';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import type { TransferOptions } from '../core/prt/transferOptions.ts';
import { TransferScheduler, type TransferComputeOptions, type TransferWorkerPort } from '../core/prt/TransferScheduler.ts';

const BOOTSTRAP = new URL('./nodeWorkerBootstrap.mjs', import.meta.url);
const ENTRY = new URL('./transferWorker.node.ts', import.meta.url).href;

export class NodeTransferPool {
  readonly threads: number;
  private readonly scheduler: TransferScheduler;

  constructor(threads = os.availableParallelism()) {
    this.threads = threads;
    this.scheduler = new TransferScheduler((onMessage, onFailure) => {
      const worker = new Worker(BOOTSTRAP, { workerData: { entry: ENTRY } });
      let terminated = false;
      worker.on('message', onMessage);
      worker.on('error', (error) => onFailure(error instanceof Error ? error : new Error(String(error))));
      worker.on('exit', (code) => {
        if (!terminated) onFailure(new Error(`prt: transfer worker exited unexpectedly with code ${code}`));
      });
      const port: TransferWorkerPort = {
        post: (message, transfer) => worker.postMessage(message, transfer),
        terminate: () => { terminated = true; void worker.terminate(); },
        setBusy: (busy) => { if (busy) worker.ref(); else worker.unref(); },
      };
      return port;
    }, threads);
  }

  /** V·bands² floats, vertex-major; identical to computeTransfer(mesh, options). */
  compute(mesh: TriangleMesh, options: TransferOptions, opts?: TransferComputeOptions): Promise<Float32Array> {
    return this.scheduler.compute(mesh, options, opts);
  }

  /** Stops the worker threads; pending computations reject. */
  dispose(): void {
    this.scheduler.dispose();
  }
}
