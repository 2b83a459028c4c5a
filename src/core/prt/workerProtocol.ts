// Messages between a transfer pool (main thread) and its workers, the same for Node worker
// threads and browser Web Workers. Typed arrays travel by structured clone; result buffers are
// transferred (moved, not copied); mesh arrays may be SharedArrayBuffer-backed.

import type { TransferOptions } from './transferOptions.ts';

export type TransferWorkerRequest =
  /** Replaces the worker's mesh; the next shadowed chunk builds its hierarchy once. */
  | { type: 'mesh'; meshId: number; positions: Float32Array; normals: Float32Array; indices: Uint32Array }
  /** Transfer of the vertices [start, end) of mesh `meshId`. */
  | { type: 'chunk'; jobId: number; meshId: number; options: Required<TransferOptions>; start: number; end: number };

export type TransferWorkerResponse =
  | { type: 'result'; jobId: number; start: number; end: number; data: Float32Array }
  | { type: 'error'; jobId: number; name: string; message: string };
