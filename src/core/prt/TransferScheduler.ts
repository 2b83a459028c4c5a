// The thread-independent half of the transfer pools (NodeTransferPool, BrowserTransferPool):
// splits the vertices into small chunks and hands them out dynamically — a worker that finishes
// gets the next chunk — so all cores stay busy although vertices differ in cost (a vertex deep
// in a fold stops its rays early, one on an open flank traces them all). Each worker keeps the
// mesh between chunks and builds its hierarchy once. Jobs run one after another, first come
// first served. Cancelling terminates the workers, which is the only way to stop a synchronous
// computation at once; they are started again on the next job.
// The output does not depend on the split or on which worker did what: computeTransfer is a
// per-vertex function of (mesh, options, vertex index).

import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import { abortError, validateTransferOptions, type TransferOptions } from './transferOptions.ts';
import type { TransferWorkerRequest, TransferWorkerResponse } from './workerProtocol.ts';

/** What a pool needs from one worker, whatever the platform. */
export interface TransferWorkerPort {
  post(message: TransferWorkerRequest, transfer: ArrayBuffer[]): void;
  terminate(): void;
  /** Called with true while the worker has work (Node: ref() so the process waits for it). */
  setBusy?(busy: boolean): void;
}

/** Starts one worker whose messages and failures go to the given handlers. */
export type TransferWorkerFactory = (onMessage: (message: TransferWorkerResponse) => void, onFailure: (error: Error) => void) => TransferWorkerPort;

export interface TransferComputeOptions {
  /** Fraction of vertices done, 0 … 1, after each chunk. */
  onProgress?: (fraction: number) => void;
  /** Aborting rejects the promise with an AbortError and stops the workers. */
  signal?: AbortSignal;
}

/** Rays per chunk: ~50–100 ms of work per chunk, so progress is smooth and cancel is prompt. */
const RAYS_PER_CHUNK = 1 << 17;
/** At least this many chunks per thread, for load balance on small meshes. */
const CHUNKS_PER_THREAD = 8;

/** Vertices per chunk for a mesh of `vertexTotal` vertices. */
export function chunkSize(vertexTotal: number, samples: number, threads: number): number {
  const byRays = Math.max(8, Math.min(4096, Math.round(RAYS_PER_CHUNK / samples)));
  const byBalance = Math.ceil(vertexTotal / (threads * CHUNKS_PER_THREAD));
  return Math.max(1, Math.min(byRays, byBalance));
}

interface SharedMeshArrays { positions: Float32Array; normals: Float32Array; indices: Uint32Array }

/** One copy of the mesh in SharedArrayBuffers where the platform has them, so N workers share it. */
function shareArrays(mesh: TriangleMesh): SharedMeshArrays {
  if (typeof SharedArrayBuffer !== 'function') return { positions: mesh.positions, normals: mesh.normals, indices: mesh.indices };
  const share = <T extends Float32Array | Uint32Array>(source: T, make: (buffer: SharedArrayBuffer) => T): T => {
    if (source.buffer instanceof SharedArrayBuffer) return source;
    const copy = make(new SharedArrayBuffer(source.byteLength));
    copy.set(source);
    return copy;
  };
  return {
    positions: share(mesh.positions, (b) => new Float32Array(b)),
    normals: share(mesh.normals, (b) => new Float32Array(b)),
    indices: share(mesh.indices, (b) => new Uint32Array(b)),
  };
}

interface Job {
  id: number;
  meshId: number;
  arrays: SharedMeshArrays;
  options: Required<TransferOptions>;
  vertexTotal: number;
  chunk: number;
  next: number;
  done: number;
  out: Float32Array;
  onProgress?: (fraction: number) => void;
  signal?: AbortSignal;
  onAbort?: () => void;
  resolve: (transfer: Float32Array) => void;
  reject: (error: unknown) => void;
}

interface WorkerSlot {
  port: TransferWorkerPort;
  meshId: number;
  jobId: number; // −1 when idle
}

export class TransferScheduler {
  private readonly factory: TransferWorkerFactory;
  private readonly threads: number;
  private workers: WorkerSlot[] = [];
  private readonly queue: Job[] = [];
  private active: Job | undefined;
  private nextJobId = 1;
  private nextMeshId = 1;
  private disposed = false;
  /** Meshes already shared, so repeated computations on one mesh send it once. */
  private readonly meshes = new WeakMap<TriangleMesh, { meshId: number; arrays: SharedMeshArrays; positions: Float32Array; normals: Float32Array; indices: Uint32Array }>();

  constructor(factory: TransferWorkerFactory, threads: number) {
    if (!Number.isInteger(threads) || threads < 1) throw new Error(`prt: threads must be an integer ≥ 1, got ${String(threads)}`);
    this.factory = factory;
    this.threads = threads;
  }

  /** Transfer of every vertex, V·bands² floats, vertex-major — the same as computeTransfer(mesh, options). */
  compute(mesh: TriangleMesh, options: TransferOptions, opts: TransferComputeOptions = {}): Promise<Float32Array> {
    return new Promise<Float32Array>((resolve, reject) => {
      if (this.disposed) throw new Error('prt: the transfer pool has been disposed');
      const valid = validateTransferOptions(options);
      if (!mesh || !(mesh.positions instanceof Float32Array) || !(mesh.normals instanceof Float32Array) || !(mesh.indices instanceof Uint32Array)) {
        throw new Error('prt: mesh must have Float32Array positions and normals and Uint32Array indices');
      }
      if (mesh.normals.length !== mesh.positions.length || mesh.positions.length % 3 !== 0 || mesh.indices.length % 3 !== 0) {
        throw new Error('prt: mesh arrays have inconsistent lengths (positions and normals 3 per vertex, indices 3 per triangle)');
      }
      const { signal } = opts;
      if (signal?.aborted) throw abortError();
      const vertexTotal = mesh.positions.length / 3;
      const n = valid.bands * valid.bands;
      if (vertexTotal === 0) { resolve(new Float32Array(0)); return; }
      let shared = this.meshes.get(mesh);
      if (!shared || shared.positions !== mesh.positions || shared.normals !== mesh.normals || shared.indices !== mesh.indices) {
        shared = { meshId: this.nextMeshId++, arrays: shareArrays(mesh), positions: mesh.positions, normals: mesh.normals, indices: mesh.indices };
        this.meshes.set(mesh, shared);
      }
      const job: Job = {
        id: this.nextJobId++,
        meshId: shared.meshId,
        arrays: shared.arrays,
        options: valid,
        vertexTotal,
        chunk: chunkSize(vertexTotal, valid.samples, this.threads),
        next: 0,
        done: 0,
        out: new Float32Array(vertexTotal * n),
        onProgress: opts.onProgress,
        signal,
        resolve,
        reject,
      };
      if (signal) {
        job.onAbort = () => this.abort(job);
        signal.addEventListener('abort', job.onAbort, { once: true });
      }
      this.queue.push(job);
      this.pump();
    });
  }

  /** Terminates the workers; pending and later computations reject. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    const error = new Error('prt: the transfer pool has been disposed');
    if (this.active) this.settle(this.active, error);
    for (const job of this.queue.splice(0)) this.settle(job, error);
    this.terminateWorkers();
  }

  private settle(job: Job, error: unknown | undefined): void {
    if (job.signal && job.onAbort) job.signal.removeEventListener('abort', job.onAbort);
    if (this.active === job) this.active = undefined;
    if (error === undefined) job.resolve(job.out);
    else job.reject(error);
  }

  private abort(job: Job): void {
    const queued = this.queue.indexOf(job);
    if (queued >= 0) {
      this.queue.splice(queued, 1);
      this.settle(job, abortError());
      return;
    }
    if (this.active !== job) return;
    this.terminateWorkers(); // the only way to stop a chunk mid-computation
    this.settle(job, abortError());
    this.pump();
  }

  private terminateWorkers(): void {
    for (const w of this.workers) w.port.terminate();
    this.workers = [];
  }

  private fail(error: Error): void {
    const job = this.active;
    this.terminateWorkers();
    if (job) this.settle(job, error);
    this.pump();
  }

  private pump(): void {
    if (this.disposed) return;
    if (!this.active) {
      this.active = this.queue.shift();
      if (!this.active) return;
    }
    const job = this.active;
    const wanted = Math.min(this.threads, Math.ceil((job.vertexTotal - job.next) / job.chunk) + this.busyCount());
    while (this.workers.length < wanted) this.startWorker();
    for (const w of this.workers) if (w.jobId === -1) this.dispatch(w, job);
  }

  private busyCount(): number {
    let busy = 0;
    for (const w of this.workers) if (w.jobId !== -1) busy++;
    return busy;
  }

  private startWorker(): void {
    const slot: WorkerSlot = { port: undefined as unknown as TransferWorkerPort, meshId: -1, jobId: -1 };
    slot.port = this.factory(
      (message) => this.onMessage(slot, message),
      (error) => { if (this.workers.includes(slot)) this.fail(error); },
    );
    slot.port.setBusy?.(false);
    this.workers.push(slot);
  }

  private dispatch(w: WorkerSlot, job: Job): void {
    if (job.next >= job.vertexTotal) {
      if (w.jobId === -1) w.port.setBusy?.(false);
      return;
    }
    const start = job.next, end = Math.min(job.vertexTotal, start + job.chunk);
    job.next = end;
    if (w.meshId !== job.meshId) {
      const { positions, normals, indices } = job.arrays;
      w.port.post({ type: 'mesh', meshId: job.meshId, positions, normals, indices }, []);
      w.meshId = job.meshId;
    }
    w.jobId = job.id;
    w.port.setBusy?.(true);
    w.port.post({ type: 'chunk', jobId: job.id, meshId: job.meshId, options: job.options, start, end }, []);
  }

  private onMessage(w: WorkerSlot, message: TransferWorkerResponse): void {
    if (!this.workers.includes(w)) return; // a terminated worker's last words
    const job = this.active;
    w.jobId = -1;
    if (!job || message.jobId !== job.id) { this.pump(); return; }
    if (message.type === 'error') {
      const error = new Error(message.message);
      error.name = message.name;
      this.fail(error);
      return;
    }
    const n = job.options.bands * job.options.bands;
    job.out.set(message.data, message.start * n);
    job.done += message.end - message.start;
    job.onProgress?.(job.done / job.vertexTotal);
    if (this.active !== job) return; // onProgress cancelled it
    if (job.done === job.vertexTotal) {
      for (const other of this.workers) other.port.setBusy?.(false);
      this.settle(job, undefined);
      this.pump();
      return;
    }
    this.dispatch(w, job);
  }
}
