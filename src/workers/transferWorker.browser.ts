// Module Web Worker entry of BrowserTransferPool.
import { createTransferWorkerHandler } from '../core/prt/transferWorkerHandler.ts';
import type { TransferWorkerRequest } from '../core/prt/workerProtocol.ts';

const scope = self as unknown as {
  postMessage(message: unknown, transfer: Transferable[]): void;
  onmessage: ((event: MessageEvent<TransferWorkerRequest>) => void) | null;
};
const handle = createTransferWorkerHandler((message, transfer) => scope.postMessage(message, transfer));
scope.onmessage = (event) => handle(event.data);
