// Node worker-thread entry of NodeTransferPool (loaded by nodeWorkerBootstrap.mjs).
import { parentPort } from 'node:worker_threads';
import { createTransferWorkerHandler } from '../core/prt/transferWorkerHandler.ts';
import type { TransferWorkerRequest } from '../core/prt/workerProtocol.ts';

if (!parentPort) throw new Error('prt: transferWorker.node.ts must run in a worker thread');
const port = parentPort;
const handle = createTransferWorkerHandler((message, transfer) => port.postMessage(message, transfer));
port.on('message', (request: TransferWorkerRequest) => handle(request));
