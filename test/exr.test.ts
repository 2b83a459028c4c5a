// The OpenEXR writer, read back by two independent readers: three.js's EXRLoader (in process)
// and OpenImageIO's oiiotool (Debian's openimageio-tools; the test fails naming it when it is missing) — every pixel, half and float, raw and ZIP.

import { beforeAll, describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { deflateSync } from 'node:zlib';
import { requireOiiotool } from './requiredTool.ts';
import { FloatType } from 'three';
import { EXRLoader } from 'three/examples/jsm/loaders/EXRLoader.js';
import { encodeEXR, encodeEXRAsync, floatToHalf, type EXRCompression, type EXRPixelType } from '../src/core/formats/exr.ts';
import { decodeEXRImage } from '../src/core/formats/hdrImageFile.ts';

/** Decodes binary16 bits (the reference for floatToHalf). */
function halfToFloat(h: number): number {
  const sign = h & 0x8000 ? -1 : 1;
  const e = (h >> 10) & 0x1f, m = h & 0x3ff;
  if (e === 0) return sign * m * 2 ** -24;
  if (e === 31) return m ? NaN : sign * Infinity;
  return sign * (1 + m / 1024) * 2 ** (e - 15);
}

// A W × H test image with a gradient, large values, tiny values, negatives and an odd size
// (not a multiple of ZIP's 16 lines).
const W = 37, H = 21;
const image = new Float32Array(W * H * 3);
for (let y = 0; y < H; y++) {
  for (let x = 0; x < W; x++) {
    const p = 3 * (y * W + x);
    image[p] = x / 10 - 0.5;
    image[p + 1] = y * 97.25;
    image[p + 2] = (x + y) % 5 === 0 ? 60000 + x : 0.001 * (x + 1);
  }
}

/** The value a reader should return for `value` stored as the given type. */
const stored = (value: number, type: EXRPixelType) => (type === 'float' ? Math.fround(value) : halfToFloat(floatToHalf(value)));

function readWithThree(bytes: Uint8Array) {
  const loader = new EXRLoader();
  loader.setDataType(FloatType);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  return loader.parse(buffer) as unknown as { width: number; height: number; data: Float32Array };
}

const cases: [EXRPixelType, EXRCompression][] = [['half', 'none'], ['float', 'none'], ['half', 'zip'], ['float', 'zip']];

describe('floatToHalf', () => {
  it('rounds to nearest even and matches exact binary16 values', () => {
    expect(floatToHalf(1)).toBe(0x3c00);
    expect(floatToHalf(-2)).toBe(0xc000);
    expect(floatToHalf(65504)).toBe(0x7bff);
    expect(floatToHalf(1e6)).toBe(0x7bff); // clamped, not ∞
    expect(floatToHalf(2 ** -24)).toBe(0x0001); // smallest subnormal
    expect(floatToHalf(1 + 2 ** -11)).toBe(0x3c00); // tie → even
    expect(floatToHalf(1 + 3 * 2 ** -11)).toBe(0x3c02); // tie → even (up)
    expect(Number.isNaN(halfToFloat(floatToHalf(NaN)))).toBe(true);
    // Every half in [2^-14, 65504] is reproduced exactly.
    for (let h = 0x0400; h <= 0x7bff; h += 7) expect(floatToHalf(halfToFloat(h))).toBe(h);
  });
});

describe('encodeEXR read back by three.js EXRLoader', () => {
  it.each(cases)('%s, %s: every pixel', (pixelType, compression) => {
    const bytes = encodeEXR(W, H, image, { pixelType, compression, deflate: (d) => deflateSync(d) });
    const r = readWithThree(bytes);
    expect([r.width, r.height]).toEqual([W, H]);
    for (let y = 0; y < H; y++) {
      for (let x = 0; x < W; x++) {
        for (let c = 0; c < 3; c++) {
          // EXRLoader returns RGBA with its row 0 at the bottom (y = H − 1).
          expect(r.data[4 * ((H - 1 - y) * W + x) + c]).toBe(stored(image[3 * (y * W + x) + c], pixelType));
        }
      }
    }
  });

  it('ZIP blocks are smaller than raw for smooth data, and the async (CompressionStream) writer agrees', async () => {
    const raw = encodeEXR(W, H, image, { pixelType: 'float' });
    const zipped = encodeEXR(W, H, image, { pixelType: 'float', compression: 'zip', deflate: (d) => deflateSync(d) });
    expect(zipped.length).toBeLessThan(raw.length);
    const viaStream = await encodeEXRAsync(W, H, image, { pixelType: 'float', compression: 'zip' });
    const a = readWithThree(viaStream), b = readWithThree(zipped);
    expect(Array.from(a.data)).toEqual(Array.from(b.data));
  });

  it('rejects bad input with a message naming it', () => {
    expect(() => encodeEXR(2, 2, new Float32Array(11))).toThrow(/exr: expected 12 floats/);
    expect(() => encodeEXR(2, 2, new Float32Array(12), { compression: 'zip' })).toThrow(/exr: ZIP compression needs/);
  });
});

describe('encodeEXR read back by oiiotool', () => {
  beforeAll(requireOiiotool);
  it.each(cases)('%s, %s: format and every pixel', (pixelType, compression) => {
    const dir = mkdtempSync(join(tmpdir(), 'ib-exr-'));
    try {
      const file = join(dir, 'image.exr');
      writeFileSync(file, encodeEXR(W, H, image, { pixelType, compression, deflate: (d) => deflateSync(d) }));
      const info = spawnSync('oiiotool', ['--info', '-v', file], { encoding: 'utf8' });
      expect(info.status, info.stderr).toBe(0);
      expect(info.stdout).toMatch(new RegExp(`${W} x\\s*${H}, 3 channel, ${pixelType}`));
      expect(info.stdout).toMatch(new RegExp(`compression: "${compression === 'zip' ? 'zip' : 'none'}"`));
      // OpenImageIO lists EXR channels as R, G, B whatever their order in the file.
      expect(info.stdout).toMatch(/channel list: R, G, B/);
      const dump = spawnSync('oiiotool', ['--dumpdata', file], { encoding: 'utf8', maxBuffer: 1 << 24 });
      expect(dump.status, dump.stderr).toBe(0);
      let seen = 0;
      for (const m of dump.stdout.matchAll(/Pixel \((\d+), (\d+)\): (\S+) (\S+) (\S+)/g)) {
        const p = 3 * (Number(m[2]) * W + Number(m[1]));
        for (let c = 0; c < 3; c++) {
          const expected = stored(image[p + c], pixelType);
          expect(Math.abs(Number(m[3 + c]) - expected)).toBeLessThanOrEqual(5.1e-10 + 1e-9 * Math.abs(expected)); // printed with 9 decimals
        }
        seen++;
      }
      expect(seen).toBe(W * H);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});

describe('decodeEXRImage (hdrImageFile.ts): the loader\'s RGBA rows, packed to RGB top row first in place', () => {
  it('reads back what encodeEXR wrote, pixel for pixel, at odd and even heights, float and zip', () => {
    for (const [width, height] of [[5, 3], [4, 4], [1, 1]] as const) {
      const rgb = Float32Array.from({ length: 3 * width * height }, (_, k) => (k * 37 % 101) / 7 - 2);
      for (const compression of ['none', 'zip'] as const) {
        const bytes = encodeEXR(width, height, rgb, { pixelType: 'float', compression, deflate: (d) => deflateSync(d) });
        const image = decodeEXRImage(bytes, 'round.exr');
        expect([image.width, image.height]).toEqual([width, height]);
        expect(Array.from(image.data)).toEqual(Array.from(rgb));
      }
    }
  });
});
