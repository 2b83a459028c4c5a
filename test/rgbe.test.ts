// Radiance HDR (RGBE): our encoder read back by independent readers — three.js's HDRLoader, a
// small decoder written here, and OpenImageIO's oiiotool (Debian's openimageio-tools, required) — and our decoder
// checked against three.js on the bundled Poly Haven HDRIs.
//
// Precision bound: each channel comes back within max(r, g, b)/255.5 of its value (mantissas are
// rounded to nearest, the exponent bumped when the brightest channel rounds to 256), i.e. a
// relative error ≤ 1/255.5 for the brightest channel — better than the 1/128 of truncation.
// Convention: we decode m·2^(e−136) like Ward/Walter's rgbe.c and OpenImageIO; three.js's
// HDRLoader decodes m·2^(e−128)/255, i.e. 256/255 times that, which the comparisons account for.

import { describe, expect, it } from 'vitest';
import { readFileSync, writeFileSync, mkdtempSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { spawnSync } from 'node:child_process';
import fc from 'fast-check';
import { FloatType } from 'three';
import { HDRLoader } from 'three/examples/jsm/loaders/HDRLoader.js';
import { decodeRGBE, encodeRGBE, floatToRGBE } from '../src/core/formats/rgbe.ts';
import { fixturePath } from './fixtures/fixturePath.ts';
import { requireOiiotool } from './requiredTool.ts';

const THREE_SCALE = 256 / 255; // three's HDRLoader reads m·2^(e−128)/255 instead of m·2^(e−136)
const BOUND = 1 / 255.5;

function threeDecode(bytes: Uint8Array): { width: number; height: number; data: Float32Array } {
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  const tex = new HDRLoader().setDataType(FloatType).parse(buffer) as unknown as { width: number; height: number; data: Float32Array };
  return tex;
}

/** An independent minimal reader: header to the blank line, "-Y H +X W", new-RLE or flat scanlines. */
function testDecode(bytes: Uint8Array): { width: number; height: number; data: Float64Array } {
  let p = 0;
  const line = () => { let s = ''; while (bytes[p] !== 10) s += String.fromCharCode(bytes[p++]); p++; return s; };
  expect(line()).toBe('#?RADIANCE');
  let l: string;
  const header: string[] = [];
  while ((l = line()) !== '') header.push(l);
  expect(header).toContain('FORMAT=32-bit_rle_rgbe');
  const m = /^-Y (\d+) \+X (\d+)$/.exec(line());
  expect(m).not.toBeNull();
  const height = Number(m![1]), width = Number(m![2]);
  const data = new Float64Array(width * height * 3);
  const rgbe = new Uint8Array(4 * width);
  for (let y = 0; y < height; y++) {
    if (width >= 8 && width < 32768) {
      expect([bytes[p], bytes[p + 1], (bytes[p + 2] << 8) | bytes[p + 3]]).toEqual([2, 2, width]);
      p += 4;
      for (let c = 0; c < 4; c++) {
        for (let x = 0; x < width;) {
          const n = bytes[p++];
          if (n > 128) { for (let k = 0; k < n - 128; k++) rgbe[4 * (x + k) + c] = bytes[p]; p++; x += n - 128; }
          else { for (let k = 0; k < n; k++) rgbe[4 * (x + k) + c] = bytes[p++]; x += n; }
        }
      }
    } else {
      rgbe.set(bytes.subarray(p, p + 4 * width));
      p += 4 * width;
    }
    for (let x = 0; x < width; x++) {
      const e = rgbe[4 * x + 3];
      const f = e === 0 ? 0 : Math.pow(2, e - 136);
      for (let c = 0; c < 3; c++) data[3 * (y * width + x) + c] = rgbe[4 * x + c] * f;
    }
  }
  expect(p).toBe(bytes.length);
  return { width, height, data };
}

/** A pseudo-random image with smooth areas (long runs), noise and a huge dynamic range. */
function testImage(width: number, height: number, seed: number): Float32Array {
  let s = seed >>> 0;
  const rand = () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32);
  const out = new Float32Array(width * height * 3);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const p = 3 * (y * width + x);
      if (x < width / 3) { out[p] = 0.5; out[p + 1] = 0.25; out[p + 2] = 0.125; } // flat: runs
      else for (let c = 0; c < 3; c++) out[p + c] = rand() * Math.pow(10, 8 * rand() - 4);
    }
  }
  return out;
}

function expectWithinBound(decoded: ArrayLike<number>, source: ArrayLike<number>, scale = 1) {
  for (let p = 0; p < source.length; p += 3) {
    const max = Math.max(source[p], source[p + 1], source[p + 2], 0);
    for (let c = 0; c < 3; c++) {
      const want = Math.max(0, source[p + c]) * scale;
      expect(Math.abs(decoded[p + c] - want)).toBeLessThanOrEqual(max * scale * BOUND * (1 + 1e-6) + 1e-37);
    }
  }
}

describe('encodeRGBE', () => {
  it('writes the docs/conventions.md header and known pixel bytes', () => {
    const bytes = encodeRGBE(2, 1, Float32Array.of(0.75, 0.38, 0.01, -1, NaN, 2));
    const header = '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n';
    expect(new TextDecoder().decode(bytes.subarray(0, header.length))).toBe(header);
    // Width 2 < 8: flat pixels. 0.75 = 192·2^−8 (e byte 128); −1 and NaN → 0; 2 = 128·2^−6 (130).
    expect(Array.from(bytes.subarray(header.length))).toEqual([192, 97, 3, 128, 0, 0, 128, 130]);
  });

  it('rounds mantissas to nearest and bumps the exponent when the brightest rounds to 256', () => {
    const px = new Uint8Array(4);
    floatToRGBE(1, 1, 1, px, 0);
    expect(Array.from(px)).toEqual([128, 128, 128, 129]);
    floatToRGBE(255.6 / 256, 0.5, 0, px, 0); // 255.6 rounds to 256: e + 1, mantissa 127.8 → 128
    expect(Array.from(px)).toEqual([128, 64, 0, 129]);
    floatToRGBE(255.4 / 256, 0.5, 0, px, 0);
    expect(Array.from(px)).toEqual([255, 128, 0, 128]);
    floatToRGBE(0, 0, 0, px, 0);
    expect(Array.from(px)).toEqual([0, 0, 0, 0]);
    floatToRGBE(Infinity, 1, 0, px, 0); // clamps to the largest value, does not wrap
    expect(px[0]).toBe(255);
    expect(px[3]).toBe(255);
  });

  it('run-length encodes scanlines of width 8…32767 and writes other widths flat', () => {
    const headerLength = (w: number, h: number) => `#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y ${h} +X ${w}\n`.length;
    const flat7 = encodeRGBE(7, 3, testImage(7, 3, 1));
    expect(flat7.length).toBe(headerLength(7, 3) + 4 * 7 * 3);
    const wide = encodeRGBE(32768, 1, new Float32Array(32768 * 3).fill(1));
    expect(wide.length).toBe(headerLength(32768, 1) + 4 * 32768);
    const uniform = encodeRGBE(512, 256, new Float32Array(512 * 256 * 3).fill(1));
    // Each scanline: 4 marker bytes + 4 channels × 5 runs of ≤ 127 (2 bytes each).
    expect(uniform.length).toBe(headerLength(512, 256) + 256 * (4 + 4 * 5 * 2));
  });
});

describe('our files read by independent readers', () => {
  const sizes: [number, number][] = [[64, 32], [7, 3], [300, 5], [8, 1]];

  it.each(sizes)('test decoder and three.js HDRLoader, %i × %i', (w, h) => {
    const source = testImage(w, h, w * 31 + h);
    const bytes = encodeRGBE(w, h, source);
    const ours = testDecode(bytes);
    expect([ours.width, ours.height]).toEqual([w, h]);
    expectWithinBound(ours.data, source);
    const three = threeDecode(bytes);
    expect([three.width, three.height]).toEqual([w, h]);
    const threeRGB = new Float64Array(w * h * 3);
    for (let p = 0; p < w * h; p++) for (let c = 0; c < 3; c++) threeRGB[3 * p + c] = three.data[4 * p + c];
    for (let k = 0; k < threeRGB.length; k++) expect(Math.abs(threeRGB[k] - ours.data[k] * THREE_SCALE)).toBeLessThanOrEqual(1e-6 * threeRGB[k] + 1e-37);
    expectWithinBound(threeRGB, source, THREE_SCALE);
  });

  it('oiiotool (OpenImageIO) reads the same pixel values', () => {
    requireOiiotool();
    const dir = mkdtempSync(join(tmpdir(), 'ib-rgbe-'));
    try {
      const [w, h] = [40, 20];
      const source = testImage(w, h, 7);
      const file = join(dir, 'test.hdr');
      writeFileSync(file, encodeRGBE(w, h, source));
      const r = spawnSync('oiiotool', ['--dumpdata', file], { encoding: 'utf8', maxBuffer: 1 << 24 });
      expect(r.status).toBe(0);
      expect(r.stdout).toMatch(/40 x\s+20, 3 channel/);
      const ours = decodeRGBE(readFileSync(file));
      let count = 0;
      for (const m of r.stdout.matchAll(/Pixel \((\d+), (\d+)\): (\S+) (\S+) (\S+)/g)) {
        const p = 3 * (Number(m[2]) * w + Number(m[1]));
        for (let c = 0; c < 3; c++) {
          const theirs = Number(m[3 + c]);
          expect(Math.abs(theirs - ours.data[p + c])).toBeLessThanOrEqual(Math.abs(ours.data[p + c]) * 1e-8 + 1e-9); // printed with 9 decimals
        }
        count++;
      }
      expect(count).toBe(w * h);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});

describe('decodeRGBE', () => {
  it.each(['rooitou_park_1k.hdr', 'studio_small_03_1k.hdr'])('reads %s consistently with three.js and re-encodes it losslessly', (name) => {
    const bytes = new Uint8Array(readFileSync(fixturePath(`hdri/${name}`)));
    const ours = decodeRGBE(bytes);
    const three = threeDecode(bytes);
    expect([ours.width, ours.height]).toEqual([1024, 512]);
    expect([three.width, three.height]).toEqual([1024, 512]);
    let worst = 0, peak = 0;
    for (let p = 0; p < 1024 * 512; p++) {
      for (let c = 0; c < 3; c++) {
        const a = ours.data[3 * p + c] * THREE_SCALE, b = three.data[4 * p + c];
        worst = Math.max(worst, Math.abs(a - b) / Math.max(Math.abs(b), 1e-30));
        peak = Math.max(peak, ours.data[3 * p + c]);
      }
    }
    expect(worst).toBeLessThan(1e-6);
    if (name.startsWith('rooitou')) expect(peak).toBeGreaterThan(30000); // the unclipped sun
    // Decoded values are exact RGBE values, so encoding them again reproduces every pixel.
    const again = decodeRGBE(encodeRGBE(ours.width, ours.height, ours.data));
    let mismatches = 0;
    for (let k = 0; k < ours.data.length; k++) if (again.data[k] !== ours.data[k]) mismatches++;
    expect(mismatches).toBe(0);
  });

  it('round-trips random pixels within max/255.5 (fast-check, seed 20061)', () => {
    const finite = fc.float({ min: Math.fround(-1e30), max: Math.fround(1e30), noNaN: true });
    fc.assert(fc.property(fc.array(fc.tuple(finite, finite, finite), { minLength: 1, maxLength: 40 }), (pixels) => {
      const rgb = Float32Array.from(pixels.flat());
      const back = decodeRGBE(encodeRGBE(pixels.length, 1, rgb));
      expectWithinBound(back.data, rgb);
    }), { seed: 20061, numRuns: 300 });
  });

  it('reads old-style RLE and the other orientations', () => {
    const enc = (s: string) => Array.from(s, (ch) => ch.charCodeAt(0));
    // Old-style: pixel A, then (1,1,1,3) repeats it 3 times; width 8 but no new-RLE marker.
    const A = [128, 64, 32, 129], B = [10, 20, 30, 136];
    const oldStyle = Uint8Array.from([...enc('#?RGBE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 8\n'), ...A, 1, 1, 1, 3, ...B, ...B, ...B, ...B]);
    const img = decodeRGBE(oldStyle);
    expect(img.width).toBe(8);
    expect(Array.from(img.data.subarray(0, 12))).toEqual([1, 0.5, 0.25, 1, 0.5, 0.25, 1, 0.5, 0.25, 1, 0.5, 0.25]);
    expect(Array.from(img.data.subarray(12, 15))).toEqual([10, 20, 30]);
    // "+Y 2 +X 1": the file starts with the bottom row.
    const bottomUp = decodeRGBE(Uint8Array.from([...enc('#?RADIANCE\n\n+Y 2 +X 1\n'), ...A, ...B]));
    expect(Array.from(bottomUp.data)).toEqual([10, 20, 30, 1, 0.5, 0.25]);
    // "-Y 1 -X 2": right to left.
    const mirrored = decodeRGBE(Uint8Array.from([...enc('#?RADIANCE\n\n-Y 1 -X 2\n'), ...A, ...B]));
    expect(Array.from(mirrored.data)).toEqual([10, 20, 30, 1, 0.5, 0.25]);
  });

  it.each([
    ['no signature', new TextEncoder().encode('P6\n1 1\n255\n'), /^hdr: not a Radiance HDR file/],
    ['XYZE pixels', new TextEncoder().encode('#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n\0\0\0\0'), /^hdr: unsupported pixel format/],
    ['bad resolution', new TextEncoder().encode('#?RADIANCE\n\nY 1 X 1\n\0\0\0\0'), /^hdr: bad resolution line/],
    ['truncated header', new TextEncoder().encode('#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n'), /^hdr: truncated header/],
    ['truncated pixels', encodeRGBE(64, 4, testImage(64, 4, 3)).subarray(0, 200), /^hdr: truncated pixel data at scanline/],
  ])('rejects %s with an "hdr: " error', (_name, bytes, message) => {
    expect(() => decodeRGBE(bytes)).toThrow(message);
  });
});

describe('floatToRGBE against the textbook frexp (Math.log2), the oracle kept from before the bit-level one', () => {
  /** Greg Ward's float2rgbe, written plainly: e = frexp(max) by logarithms, mantissa = x · 2^(8 − e). */
  function reference(r: number, g: number, b: number): number[] {
    r = r > 0 ? r : 0; g = g > 0 ? g : 0; b = b > 0 ? b : 0;
    const v = Math.max(r, g, b);
    if (!(v > 0)) return [0, 0, 0, 0];
    let e = v === Infinity ? 128 : Math.floor(Math.log2(v)) + 1;
    if (v / 2 ** e >= 1) e++;
    else if (v / 2 ** e < 0.5) e--;
    if (e > 127) { e = 127; r = Math.min(r, 255 * 2 ** 119); g = Math.min(g, 255 * 2 ** 119); b = Math.min(b, 255 * 2 ** 119); }
    if (e < -127) e = -127;
    let scale = 2 ** (8 - e);
    if (Math.round(Math.max(r, g, b) * scale) >= 256 && e < 127) { e++; scale /= 2; }
    const m = [r, g, b].map((x) => Math.min(255, Math.round(x * scale)));
    return m.every((x) => x === 0) ? [0, 0, 0, 0] : [...m, e + 128];
  }

  it('writes the same bytes for any floats, tiny, huge, infinite and not a number included (fast-check, seed 21)', () => {
    const channel = fc.oneof(fc.float({ noDefaultInfinity: false }), fc.double({ min: 1e-40, max: 1e40 }), fc.constantFrom(0, -0, 1, 0.5, 255.5 / 256, Infinity, NaN, 2 ** -130, 2 ** 127));
    const out = new Uint8Array(4);
    fc.assert(fc.property(channel, channel, channel, (r, g, b) => {
      floatToRGBE(r, g, b, out, 0);
      expect(Array.from(out)).toEqual(reference(r, g, b));
    }), { seed: 21, numRuns: 5000 });
  });
});
