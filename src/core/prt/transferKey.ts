// Cache key of a transfer computation: a content hash of the mesh plus every option that changes
// the output, plus a version of the algorithm, so the same model with the same settings finds
// its stored transfer and anything else misses.

import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import { validateTransferOptions, type TransferOptions } from './transferOptions.ts';

/**
 * Bump whenever computeTransfer's output changes for the same input (point set, per-vertex
 * rotation, ray-origin lift, one-ring rule, triangle test), so stale cached transfers miss.
 */
export const TRANSFER_KERNEL_VERSION = 1;

/**
 * 64-bit content hash over 32-bit words, two independent lanes:
 *  - FNV-1a applied word-wise (Fowler, Noll & Vo): h = (h ⊕ w) · 16777619;
 *  - a MurmurHash3-style lane (Appleby): k = rotl(w · c₁, 15) · c₂; h = rotl(h ⊕ k, 13) · 5 + 0xe6546b64.
 * Word-wise rather than byte-wise keeps it at about a nanosecond per vertex coordinate. Not
 * cryptographic: it guards against accidental reuse, not against an adversary.
 */
export class ContentHash {
  private fnv = 0x811c9dc5;
  private murmur = 0x2545f491;
  private words = 0;

  update(data: Float32Array | Uint32Array | Int32Array): this {
    // Typed arrays of 4-byte elements are always 4-byte aligned.
    const w = new Uint32Array(data.buffer, data.byteOffset, data.length);
    let fnv = this.fnv, murmur = this.murmur;
    for (let i = 0; i < w.length; i++) {
      const x = w[i];
      fnv = Math.imul(fnv ^ x, 16777619);
      let k = Math.imul(x, 0xcc9e2d51);
      k = (k << 15) | (k >>> 17);
      k = Math.imul(k, 0x1b873593);
      murmur ^= k;
      murmur = (murmur << 13) | (murmur >>> 19);
      murmur = (Math.imul(murmur, 5) + 0xe6546b64) | 0;
    }
    this.fnv = fnv;
    this.murmur = murmur;
    this.words += w.length;
    // Separate arrays so that moving data from one to the next changes the hash.
    this.fnv = Math.imul(this.fnv ^ 0xff, 16777619);
    this.murmur = Math.imul(this.murmur ^ data.length, 0x85ebca6b);
    return this;
  }

  /** 16 hex digits. */
  digest(): string {
    // MurmurHash3 finaliser on the second lane, mixed with the length.
    let h = this.murmur ^ this.words;
    h ^= h >>> 16; h = Math.imul(h, 0x85ebca6b);
    h ^= h >>> 13; h = Math.imul(h, 0xc2b2ae35);
    h ^= h >>> 16;
    return (this.fnv >>> 0).toString(16).padStart(8, '0') + (h >>> 0).toString(16).padStart(8, '0');
  }
}

/** Hash of a mesh's positions, normals and indices. */
export function meshContentHash(mesh: TriangleMesh): string {
  return new ContentHash().update(mesh.positions).update(mesh.normals).update(mesh.indices).digest();
}

/**
 * "prt1:V35947:T69451:<hash>:b3:s1024:shadowed:seed0" — readable, so a cache listing says
 * what each entry is. Throws like computeTransfer on bad options.
 */
export function transferCacheKey(mesh: TriangleMesh, options: TransferOptions): string {
  const { bands, samples, shadows, seed } = validateTransferOptions(options);
  const vertexTotal = mesh.positions.length / 3, triangleTotal = mesh.indices.length / 3;
  return `prt${TRANSFER_KERNEL_VERSION}:V${vertexTotal}:T${triangleTotal}:${meshContentHash(mesh)}:b${bands}:s${samples}:${shadows ? 'shadowed' : 'unshadowed'}:seed${seed}`;
}
