// Options of the precomputed radiance transfer and their validation (shared by computeTransfer,
// the worker pools and the cache key, so bad input fails the same way everywhere).

import { MAX_SH_BANDS } from '../sh/basis.ts';

export interface TransferOptions {
  /** SH bands 1 … 8 (bands² coefficients per vertex). */
  bands: number;
  /** Visibility rays per vertex, ≥ 1. */
  samples: number;
  /** Trace visibility (true) or take V ≡ 1 (false). */
  shadows: boolean;
  /** Selects the per-vertex randomisation of the point set; an integer, 0 by default. */
  seed?: number;
}

/** Throws an Error prefixed "prt: " naming the bad option; returns the options with seed filled in. */
export function validateTransferOptions(options: TransferOptions): Required<TransferOptions> {
  if (options === null || typeof options !== 'object') throw new Error('prt: options must be an object { bands, samples, shadows, seed? }');
  const { bands, samples, shadows } = options;
  const seed = options.seed ?? 0;
  if (!Number.isInteger(bands) || bands < 1 || bands > MAX_SH_BANDS) throw new Error(`prt: bands must be an integer 1…${MAX_SH_BANDS}, got ${String(bands)}`);
  if (!Number.isInteger(samples) || samples < 1) throw new Error(`prt: samples must be an integer ≥ 1, got ${String(samples)}`);
  if (samples > 1 << 24) throw new Error(`prt: samples must be at most ${1 << 24}, got ${samples}`);
  if (typeof shadows !== 'boolean') throw new Error(`prt: shadows must be true or false, got ${String(shadows)}`);
  if (!Number.isSafeInteger(seed) || seed < 0) throw new Error(`prt: seed must be a non-negative integer, got ${String(seed)}`);
  return { bands, samples, shadows, seed };
}

/** An Error named 'AbortError', what a cancelled precompute rejects or throws with. */
export function abortError(message = 'prt: transfer computation was cancelled'): Error {
  const error = new Error(message);
  error.name = 'AbortError';
  return error;
}
