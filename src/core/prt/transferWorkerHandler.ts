// The body of a transfer worker, shared by the Node and browser entry points: it keeps the
// latest mesh (and, through its TransferContext, the hierarchy built once for it) and answers
// chunk requests with computeTransfer's output for the chunk's vertex range.

import { computeTransferWithContext, createTransferContext, type TransferContext } from './computeTransfer.ts';
import type { TransferWorkerRequest, TransferWorkerResponse } from './workerProtocol.ts';

export type PostToPool = (message: TransferWorkerResponse, transfer: ArrayBuffer[]) => void;

export function createTransferWorkerHandler(post: PostToPool): (request: TransferWorkerRequest) => void {
  let meshId = -1;
  let context: TransferContext | undefined;
  let contextError: Error | undefined;
  return (request) => {
    if (request.type === 'mesh') {
      meshId = request.meshId;
      context = undefined;
      contextError = undefined;
      try {
        context = createTransferContext({ positions: request.positions, normals: request.normals, indices: request.indices });
      } catch (error) {
        contextError = error as Error;
      }
      return;
    }
    const { jobId } = request;
    try {
      if (contextError) throw contextError;
      if (!context || request.meshId !== meshId) throw new Error(`prt: worker has mesh ${meshId}, chunk wants mesh ${request.meshId}`);
      const data = computeTransferWithContext(context, request.options, { start: request.start, end: request.end });
      post({ type: 'result', jobId, start: request.start, end: request.end, data }, [data.buffer as ArrayBuffer]);
    } catch (error) {
      const e = error as Error;
      post({ type: 'error', jobId, name: e?.name ?? 'Error', message: e?.message ?? String(error) }, []);
    }
  };
}
