// Entry of every Node worker thread: Node 20 does not apply tsx's loader hooks inside worker
// threads started with --import, so each worker registers tsx itself, then loads its TypeScript
// module, whose URL arrives as workerData.entry.
import { register } from 'tsx/esm/api';
import { workerData } from 'node:worker_threads';

register();
await import(workerData.entry);
