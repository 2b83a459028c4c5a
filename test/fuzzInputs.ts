// What the fuzz tests (test/fuzz-*.test.ts) share: broken variants of a valid file (every
// truncation, flipped bytes) and the one outcome every reader must have on any input — it reads
// the file, or it throws its own error class with a message that starts with the file name and
// says what is wrong; never a TypeError/RangeError, a stack overflow, or a hang.

import fc from 'fast-check';
import { expect } from 'vitest';

/** Longest any one input may take to read or be refused: far above the milliseconds they take. */
export const MAX_READ_MS = 2000;

type ErrorClass = abstract new (...args: never[]) => Error;

/**
 * Runs `read` and checks it either returns (then `check` validates the result) or throws an
 * `errorClass` whose message is `${fileName}: reason` with a non-empty reason.
 */
export async function expectReadOrCleanError<T>(
  read: () => T | Promise<T>,
  errorClass: ErrorClass,
  fileName: string,
  check: (result: T) => void,
): Promise<'read' | 'refused'> {
  const start = performance.now();
  let outcome: 'read' | 'refused';
  try {
    const result = await read();
    check(result);
    outcome = 'read';
  } catch (err) {
    if (!(err instanceof errorClass)) {
      throw new Error(`expected ${errorClass.name} or success, got ${(err as Error)?.name}: ${(err as Error)?.message}\n${(err as Error)?.stack}`, { cause: err });
    }
    expect(err.message.startsWith(`${fileName}: `), err.message).toBe(true);
    expect(err.message.length).toBeGreaterThan(fileName.length + 4);
    expect(err.message, 'a value shown as [object …]').not.toMatch(/\[object /);
    outcome = 'refused';
  }
  const ms = performance.now() - start;
  expect(ms, `reading took ${ms.toFixed(0)} ms`).toBeLessThan(MAX_READ_MS);
  return outcome;
}

/** Every prefix of `bytes` shorter than the whole, or `samples` lengths spread densely over them. */
export function truncations(bytes: Uint8Array, samples = Infinity): Uint8Array[] {
  const lengths: number[] = [];
  if (bytes.length <= samples) for (let n = 0; n < bytes.length; n++) lengths.push(n);
  else for (let k = 0; k < samples; k++) lengths.push(Math.floor((k * bytes.length) / samples));
  return lengths.map((n) => bytes.slice(0, n));
}

/** `bytes` with 1–8 bytes XOR-ed with a non-zero value (fast-check shrinks to the fewest flips). */
export function flippedBytes(bytes: Uint8Array): fc.Arbitrary<Uint8Array> {
  const flip = fc.record({ at: fc.nat(bytes.length - 1), xor: fc.integer({ min: 1, max: 255 }) });
  return fc.array(flip, { minLength: 1, maxLength: 8 }).map((flips) => {
    const out = bytes.slice();
    for (const { at, xor } of flips) out[at] ^= xor;
    return out;
  });
}

export const text = (s: string): Uint8Array => new TextEncoder().encode(s);

/** Little-/big-endian binary writer for hand-built files. */
export class BinaryWriter {
  private buf = new DataView(new ArrayBuffer(1024));
  private n = 0;
  constructor(public littleEndian = true) {}
  private room(k: number) {
    if (this.n + k <= this.buf.byteLength) return;
    const next = new Uint8Array(Math.max(2 * this.buf.byteLength, this.n + k));
    next.set(new Uint8Array(this.buf.buffer, 0, this.n));
    this.buf = new DataView(next.buffer);
  }
  ascii(s: string) { for (const ch of s) this.u8(ch.charCodeAt(0)); return this; }
  bytes(b: Uint8Array) { this.room(b.length); new Uint8Array(this.buf.buffer).set(b, this.n); this.n += b.length; return this; }
  u8(v: number) { this.room(1); this.buf.setUint8(this.n, v); this.n += 1; return this; }
  u16(v: number) { this.room(2); this.buf.setUint16(this.n, v, this.littleEndian); this.n += 2; return this; }
  i32(v: number) { this.room(4); this.buf.setInt32(this.n, v, this.littleEndian); this.n += 4; return this; }
  u32(v: number) { this.room(4); this.buf.setUint32(this.n, v, this.littleEndian); this.n += 4; return this; }
  f32(v: number) { this.room(4); this.buf.setFloat32(this.n, v, this.littleEndian); this.n += 4; return this; }
  result() { return new Uint8Array(this.buf.buffer.slice(0, this.n)); }
}
