// The light transport a design state needs, on its way: one request at a time (a newer one, or
// Cancel, aborts the one running), from TransferService (memory, IndexedDB cache or the worker
// pool). It says what happens as TransferEvents — computing (with its cancel), progress, ready,
// cancelled, failed, and always ended — and hands an arrived transfer to its `arrived` handler
// before saying "ready", so the design is built on it by then.

import type { TransferOptions } from '../core/prt/transferOptions.ts';
import { transferCovers, type LoadedModel } from './DesignState.ts';
import { Emitter } from './Emitter.ts';
import type { TransferService } from './TransferService.ts';

/** The transfer's lifecycle, as the engine reports it. */
export type TransferEvent =
  | { phase: 'computing'; model: string; samples: number; shadows: boolean; cancel: () => void }
  | { phase: 'progress'; fraction: number }
  | { phase: 'ready'; source: 'computed' | 'cache' | 'memory'; seconds: number }
  | { phase: 'cancelled'; preview: boolean }
  | { phase: 'failed'; message: string }
  | { phase: 'ended' };

/** A model's transfer with the settings it was computed at. */
export interface TransferFor {
  model: LoadedModel;
  options: TransferOptions;
}

/** Whether `transfer` serves a state on `model` that asks for `want` (more samples or bands serve fewer). */
export function serves(transfer: TransferFor | null, model: LoadedModel, want: TransferOptions): boolean {
  return transfer !== null && transfer.model === model && transferCovers(transfer.options, want);
}

export class TransferLoader extends Emitter<{ transfer: TransferEvent }> {
  /** The transfer the design's display holds (null: none, or a preview). */
  current: TransferFor | null = null;
  private pending: (TransferFor & { abort: AbortController; done: Promise<void> }) | null = null;
  private readonly service: TransferService;
  private readonly arrived: (transfer: Float32Array, computed: TransferFor) => void;
  /** Whether a preview design is painted on meanwhile (what "cancelled" says). */
  private readonly previewing: () => boolean;

  constructor(service: TransferService, arrived: (transfer: Float32Array, computed: TransferFor) => void, previewing: () => boolean) {
    super();
    this.service = service;
    this.arrived = arrived;
    this.previewing = previewing;
  }

  get computing(): boolean {
    return this.pending !== null;
  }

  /** Whether the current transfer, or the one on its way, serves `want` on `model`. */
  covered(model: LoadedModel, want: TransferOptions): boolean {
    return serves(this.current, model, want) || serves(this.pending, model, want);
  }

  /** Asks for `want` on `model` (aborting a request running); resolves when it is settled or superseded. */
  request(model: LoadedModel, want: TransferOptions): Promise<void> {
    this.pending?.abort.abort();
    const abort = new AbortController();
    const pending = { model, options: want, abort, done: Promise.resolve() };
    this.pending = pending;
    pending.done = this.fetch(pending);
    return pending.done;
  }

  /** The request on its way settles (undefined when there is none). */
  get done(): Promise<void> | undefined {
    return this.pending?.done;
  }

  /** Forgets the current transfer (another model is shown). */
  forget(): void {
    this.current = null;
  }

  /** Cancels a running transfer computation; returns whether one was running. */
  cancel(): boolean {
    if (!this.pending) return false;
    this.pending.abort.abort();
    return true;
  }

  private async fetch(request: TransferFor & { abort: AbortController }): Promise<void> {
    const { model, options: want, abort } = request;
    this.emit('transfer', { phase: 'computing', model: model.ref.replace(/^builtin:/, ''), samples: want.samples, shadows: want.shadows, cancel: () => abort.abort() });
    const started = performance.now();
    const superseded = () => this.pending?.abort !== abort;
    try {
      const { transfer, source } = await this.service.get(model.mesh, want, { signal: abort.signal, onProgress: (fraction) => this.emit('transfer', { phase: 'progress', fraction }) });
      if (superseded()) return;
      this.pending = null;
      this.current = { model, options: want };
      this.arrived(transfer, this.current);
      this.emit('transfer', { phase: 'ready', source, seconds: (performance.now() - started) / 1000 });
    } catch (error) {
      if (superseded()) return;
      this.pending = null;
      if ((error as Error).name === 'AbortError') this.emit('transfer', { phase: 'cancelled', preview: this.previewing() });
      else this.emit('transfer', { phase: 'failed', message: (error as Error).message });
    } finally {
      this.emit('transfer', { phase: 'ended' });
    }
  }
}
