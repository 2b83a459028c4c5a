// The Radiance HDR reader under random and broken input (fast-check, fixed seeds named in the
// tests): random bytes, random bytes after a valid header, random old-style runs, truncations
// (every length of small files, a dense sample of a real HDRI), flipped bytes and absurd sizes.
// Each input is either read into an image of the size its header gives or refused with an
// ImageError naming the file — never a TypeError/RangeError, an out-of-memory or a hang.

import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { readFileSync } from 'node:fs';
import { decodeRGBE, encodeRGBE, MAX_PIXELS, type RGBEImage } from '../src/core/formats/rgbe.ts';
import { ImageError } from '../src/core/formats/ImageError.ts';
import { fixturePath } from './fixtures/fixturePath.ts';
import { expectReadOrCleanError, flippedBytes, text, truncations } from './fuzzInputs.ts';

const FILE = 'fuzz.hdr';

function checkImage(image: RGBEImage): void {
  expect(image.width >= 1 && image.height >= 1).toBe(true);
  expect(image.data.length).toBe(3 * image.width * image.height);
  for (const x of image.data) if (!(x >= 0 && x < Infinity)) throw new Error(`pixel value ${x}`);
}

const readHdr = (bytes: Uint8Array) => expectReadOrCleanError(() => decodeRGBE(bytes, FILE), ImageError, FILE, checkImage);

function gradient(width: number, height: number): Float32Array {
  const rgb = new Float32Array(3 * width * height);
  for (let k = 0; k < rgb.length; k++) rgb[k] = ((k * 7919) % 1000) / 100 + (k % 3 === 0 ? 0 : 0.25);
  return rgb;
}

const RLE = encodeRGBE(16, 4, gradient(16, 4)); // new-style run-length scanlines
const FLAT = encodeRGBE(5, 3, gradient(5, 3)); // too narrow for RLE: flat pixels
const OLD_STYLE = Uint8Array.from([...text('#?RGBE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 8\n'),
  128, 64, 32, 129, 1, 1, 1, 3, 10, 20, 30, 136, 10, 20, 30, 136, 10, 20, 30, 136, 10, 20, 30, 136,
  1, 1, 1, 7, 5, 5, 5, 130]);

describe('the HDR reader on random and broken input', () => {
  it('the bases read (so the variants below start from real files)', () => {
    expect(decodeRGBE(RLE, FILE).width).toBe(16);
    expect(decodeRGBE(FLAT, FILE).height).toBe(3);
    // The old-style file: pixel A then 3 repeats; then 4 × B; the second row repeats B 7 times and ends on C.
    expect(Array.from(decodeRGBE(OLD_STYLE, FILE).data.subarray(3 * 8, 3 * 9))).toEqual([10, 20, 30]);
  });

  it('random bytes, with and without the signature (fast-check, seed 701)', async () => {
    await fc.assert(fc.asyncProperty(fc.uint8Array({ maxLength: 500 }), fc.boolean(), async (bytes, signed) => {
      await readHdr(signed ? Uint8Array.from([0x23, 0x3f, ...bytes]) : bytes);
    }), { seed: 701, numRuns: 500 });
  });

  it('random bytes after a valid header (fast-check, seed 702)', async () => {
    const sizes = fc.constantFrom('-Y 4 +X 16', '+Y 3 -X 9', '-X 8 +Y 2', '-Y 1 +X 1', '-Y 2 +X 40000', '+X 5 -Y 6');
    await fc.assert(fc.asyncProperty(sizes, fc.uint8Array({ maxLength: 600 }), async (size, body) => {
      await readHdr(Uint8Array.from([...text(`#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n${size}\n`), ...body]));
    }), { seed: 702, numRuns: 500 });
  });

  it('random old-style runs and new-style run headers (fast-check, seed 703)', async () => {
    const item = fc.oneof(
      fc.integer({ min: 0, max: 255 }).map((n) => [1, 1, 1, n]), // old-style run: n·256^k repeats
      fc.tuple(fc.nat(255), fc.nat(255), fc.nat(255), fc.nat(255)),
      fc.integer({ min: 0, max: 0x7fff }).map((w) => [2, 2, w >> 8, w & 0xff]), // new-style scanline header
    );
    await fc.assert(fc.asyncProperty(fc.array(item, { maxLength: 60 }), fc.integer({ min: 1, max: 300 }), async (items, width) => {
      await readHdr(Uint8Array.from([...text(`#?RADIANCE\n\n-Y 3 +X ${width}\n`), ...items.flat()]));
    }), { seed: 703, numRuns: 500 });
  });

  it.each([['RLE', RLE], ['flat', FLAT], ['old-style', OLD_STYLE]])('every truncation of the %s file', async (_name, bytes) => {
    for (const prefix of truncations(bytes)) expect(await readHdr(prefix)).toBe('refused');
  });

  it('60 truncations of a real 1k HDRI, spread over its length', async () => {
    const real = new Uint8Array(readFileSync(fixturePath('hdri/rooitou_park_1k.hdr')));
    checkImage(decodeRGBE(real, FILE));
    for (const prefix of truncations(real, 60)) expect(await readHdr(prefix)).toBe('refused');
  });

  it.each([['RLE', RLE, 704], ['flat', FLAT, 705], ['old-style', OLD_STYLE, 706]])('flipped bytes in the %s file (fast-check, seed %i)', async (_name, bytes, seed) => {
    await fc.assert(fc.asyncProperty(flippedBytes(bytes), async (broken) => { await readHdr(broken); }), { seed, numRuns: 400 });
  });
});

describe('absurd sizes are refused before anything is allocated for them', () => {
  const header = (size: string) => text(`#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n${size}\n`);

  it.each([
    ['a billion × a billion', '-Y 1000000000 +X 1000000000', /1000000000000000000 pixels is more than this program reads/],
    ['a 20-digit width', '-Y 1 +X 99999999999999999999', /pixels is more than this program reads/],
    ['2³¹ scanlines', '-Y 2147483648 +X 1', /pixels is more than/],
    ['just over the cap', `-Y 8192 +X ${16384 + 1}`, /pixels is more than/],
    ['100,000 scanlines and 40 bytes', '-Y 100000 +X 1', /truncated: 100000 scanlines need at least 400000 bytes, the file has 40/],
  ])('%s', async (_name, size, reason) => {
    const bytes = Uint8Array.from([...header(size), ...new Array(40).fill(7)]);
    expect(() => decodeRGBE(bytes, FILE)).toThrow(ImageError);
    expect(() => decodeRGBE(bytes, FILE)).toThrow(reason);
    expect(await readHdr(bytes)).toBe('refused');
  });

  it('the cap is 16384 × 8192', () => {
    expect(MAX_PIXELS).toBe(16384 * 8192);
  });

  it('old-style runs whose count passes 2³¹ (a 32-bit shift made it negative, and the position with it)', async () => {
    // A pixel, three runs of 0 (the next run's count is then ·2^24), a run of 255, a pixel.
    const bytes = Uint8Array.from([...header('-Y 1 +X 100'), 9, 9, 9, 128, ...Array(3).fill([1, 1, 1, 0]).flat(), 1, 1, 1, 255, 9, 9, 9, 128]);
    expect(() => decodeRGBE(bytes, FILE)).toThrow(`${FILE}: bad old-style run in scanline 0`);
    expect(await readHdr(bytes)).toBe('refused');
  });

  it('a header with no end', async () => {
    const bytes = Uint8Array.from([0x23, 0x3f, ...new Array(200_000).fill(0x41)]);
    expect(() => decodeRGBE(bytes, FILE)).toThrow(/the header is longer than 65536 bytes/);
    expect(await readHdr(bytes)).toBe('refused');
  });
});
