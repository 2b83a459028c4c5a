// Radiance HDR (RGBE) images, as docs/conventions.md fixes them: `#?RADIANCE`,
// `FORMAT=32-bit_rle_rgbe`, a blank line, `-Y H +X W`, rows top to bottom.
//
// Pixel encoding (G. Ward, "Real Pixels", Graphics Gems II, 1991; rgbe.c by B. Walter): the three
// channels share one exponent e chosen so that the brightest channel v satisfies
// 128 ≤ v·2^(136−e) < 256; each channel is stored as the 8-bit mantissa m = channel·2^(136−e).
// Decoding is m·2^(e−136) (rgbe.c's rgbe2float: channels in [0, 1] map back into [0, 1]).
// We round the mantissas to nearest instead of truncating, bumping the exponent when the
// brightest channel rounds up to 256, so every channel comes back within
// max(r, g, b)/255.5 of its value (relative error ≤ 1/255.5 for the brightest channel).
// Scanlines of width 8…32767 are written run-length encoded in the "new" format (per-channel
// runs); other widths are written flat. The reader also takes old-style RLE and flat files.
// Reading refuses, as an ImageError naming the file, anything the bytes cannot back before
// allocating for it: every scanline takes at least one 4-byte pixel or run, so a header claiming
// more scanlines than the bytes left is truncated; old-style runs can repeat a pixel 255·2^(8k)
// times, so the size is also capped (MAX_PIXELS).

import { ImageError } from './ImageError.ts';

const MIN_RLE_WIDTH = 8;
const MAX_RLE_WIDTH = 0x7fff;
const MIN_RUN = 4; // shorter runs are cheaper as literals (rgbe.c's MINRUNLENGTH)

/** 16384 × 8192, the largest lat-long HDRIs in common use; 1.6 GB as float RGB. */
export const MAX_PIXELS = 1 << 27;
/** Radiance headers are a few short lines; past this it is not one. */
const MAX_HEADER_BYTES = 1 << 16;

export interface RGBEImage {
  width: number;
  height: number;
  /** Linear RGB, 3 floats per pixel, row 0 = top of the image. */
  data: Float32Array;
}

// frexp by the double's exponent bits (the high word: index 1 on a little-endian platform, 0 else).
const frexpDouble = new Float64Array(1);
const frexpWords = new Uint32Array(frexpDouble.buffer);
const HIGH_WORD = (frexpDouble[0] = 1, frexpWords[1] === 0x3ff00000 ? 1 : 0);
/** 2^(8 − e) for e = −128 … 128, at index e + 128: the mantissa scale of an exponent. */
const MANTISSA_SCALE = Float64Array.from({ length: 257 }, (_, k) => 2 ** (8 - (k - 128)));

/** One pixel's RGBE bytes; negative and NaN channels are written as 0, +∞ as the largest value. */
export function floatToRGBE(r: number, g: number, b: number, out: Uint8Array, offset: number): void {
  r = r > 0 ? r : 0; // NaN > 0 is false
  g = g > 0 ? g : 0;
  b = b > 0 ? b : 0;
  const v = r > g ? (r > b ? r : b) : g > b ? g : b;
  if (!(v > 0)) {
    out[offset] = out[offset + 1] = out[offset + 2] = out[offset + 3] = 0;
    return;
  }
  // e = frexp exponent: v = f·2^e with f in [0.5, 1) — for a normal double 1.m·2^(E−1023), E − 1022.
  frexpDouble[0] = v;
  let e = v === Infinity ? 128 : ((frexpWords[HIGH_WORD] >>> 20) & 0x7ff) - 1022;
  if (e > 127) {
    e = 127; // beyond RGBE's range: clamp to the largest representable value
    r = Math.min(r, 255 * 2 ** (127 - 8));
    g = Math.min(g, 255 * 2 ** (127 - 8));
    b = Math.min(b, 255 * 2 ** (127 - 8));
  }
  if (e < -127) e = -127; // the smallest exponent byte (1); mantissas may round to 0
  let scale = MANTISSA_SCALE[e + 128];
  if (Math.round(Math.max(r, g, b) * scale) >= 256 && e < 127) {
    e++;
    scale /= 2;
  }
  const mr = Math.min(255, Math.round(r * scale));
  const mg = Math.min(255, Math.round(g * scale));
  const mb = Math.min(255, Math.round(b * scale));
  if (mr === 0 && mg === 0 && mb === 0) {
    out[offset] = out[offset + 1] = out[offset + 2] = out[offset + 3] = 0;
    return;
  }
  out[offset] = mr;
  out[offset + 1] = mg;
  out[offset + 2] = mb;
  out[offset + 3] = e + 128;
}

/** Linear value of one RGBE pixel's channel mantissa m with exponent byte `exponent`. */
function rgbeScale(exponent: number): number {
  return exponent === 0 ? 0 : 2 ** (exponent - 136); // 136 = 128 bias + 8 mantissa bits
}

/** A byte buffer written front to back, its size fixed in advance (encodeRGBE's upper bound). */
class ByteWriter {
  length = 0;
  constructor(readonly bytes: Uint8Array) {}
  push(...values: number[]): void {
    for (const v of values) this.bytes[this.length++] = v;
  }
}

/** Appends one channel of a scanline, run-length encoded (runs ≥ MIN_RUN, literals ≤ 128). */
function encodeChannelRLE(channel: Uint8Array, out: ByteWriter): void {
  const n = channel.length;
  let cur = 0;
  while (cur < n) {
    // Find the next run of at least MIN_RUN equal bytes.
    let begRun = cur;
    let runCount = 0;
    while (runCount < MIN_RUN && begRun < n) {
      begRun += runCount;
      runCount = 1;
      while (begRun + runCount < n && runCount < 127 && channel[begRun] === channel[begRun + runCount]) runCount++;
    }
    if (runCount < MIN_RUN) begRun = n; // no run left: the rest is literal
    // A short run of 2–3 right before the long run is cheaper written as a run too.
    if (begRun - cur > 1 && begRun - cur < MIN_RUN) {
      let k = cur + 1;
      while (channel[k] === channel[cur] && k < begRun) k++;
      if (k === begRun) {
        out.push(128 + begRun - cur, channel[cur]);
        cur = begRun;
      }
    }
    // Literals up to the run.
    while (cur < begRun) {
      const count = Math.min(128, begRun - cur);
      out.bytes[out.length++] = count;
      out.bytes.set(channel.subarray(cur, cur + count), out.length);
      out.length += count;
      cur += count;
    }
    if (runCount >= MIN_RUN && begRun < n) {
      out.push(128 + runCount, channel[begRun]);
      cur = begRun + runCount;
    }
  }
}

export function encodeRGBE(width: number, height: number, rgb: Float32Array | ArrayLike<number>): Uint8Array {
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1) {
    throw new RangeError(`hdr: image size must be positive integers, got ${width} × ${height}`);
  }
  if (rgb.length !== width * height * 3) {
    throw new RangeError(`hdr: expected ${width * height * 3} floats for ${width} × ${height} RGB, got ${rgb.length}`);
  }
  const header = `#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y ${height} +X ${width}\n`;
  const rle = width >= MIN_RLE_WIDTH && width <= MAX_RLE_WIDTH;
  // At most: per scanline its 4-byte marker and each channel as literals, a count byte per 128.
  const line = rle ? 4 + 4 * (width + Math.ceil(width / 128)) : 4 * width;
  const out = new ByteWriter(new Uint8Array(header.length + height * line));
  for (let k = 0; k < header.length; k++) out.bytes[out.length++] = header.charCodeAt(k);
  const pixel = new Uint8Array(4 * width);
  const channel = new Uint8Array(width);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const p = 3 * (j * width + i);
      floatToRGBE(rgb[p], rgb[p + 1], rgb[p + 2], pixel, 4 * i);
    }
    if (!rle) {
      out.bytes.set(pixel, out.length);
      out.length += pixel.length;
      continue;
    }
    out.push(2, 2, width >> 8, width & 0xff);
    for (let c = 0; c < 4; c++) {
      for (let i = 0; i < width; i++) channel[i] = pixel[4 * i + c];
      encodeChannelRLE(channel, out);
    }
  }
  return out.bytes.slice(0, out.length);
}

interface Layout {
  /** Scanline count and length: the first and second axis of the resolution string. */
  scanlines: number;
  length: number;
  /** Maps (scanline s, position k) to the pixel index in our top-down, left-to-right order. */
  pixelIndex(s: number, k: number): number;
  width: number;
  height: number;
}

/** Parses a resolution string such as "-Y 512 +X 1024" (any of Radiance's eight orientations). */
function parseResolution(line: string, fileName: string): Layout {
  const m = /^([-+])([XY])\s+(\d+)\s+([-+])([XY])\s+(\d+)\s*$/.exec(line);
  if (!m || m[2] === m[5]) throw new ImageError(fileName, `bad resolution line "${line.slice(0, 40)}"`);
  const slowSign = m[1], slowAxis = m[2], slowN = Number(m[3]);
  const fastSign = m[4], fastN = Number(m[6]);
  if (slowN < 1 || fastN < 1) throw new ImageError(fileName, `empty image (${line})`);
  if (slowN * fastN > MAX_PIXELS) {
    throw new ImageError(fileName, `${line.trim()}: ${slowN * fastN} pixels is more than this program reads (${MAX_PIXELS}, 16384 × 8192)`);
  }
  const yFirst = slowAxis === 'Y';
  const width = yFirst ? fastN : slowN;
  const height = yFirst ? slowN : fastN;
  // Image rows run top (row 0) to bottom: "-Y" means the file starts at the top, "+Y" at the bottom;
  // "+X" runs left to right, "-X" right to left.
  return {
    scanlines: slowN,
    length: fastN,
    width,
    height,
    pixelIndex(s, k) {
      if (yFirst) {
        const row = slowSign === '-' ? s : height - 1 - s;
        const col = fastSign === '+' ? k : width - 1 - k;
        return row * width + col;
      }
      const col = slowSign === '+' ? s : width - 1 - s;
      const row = fastSign === '-' ? k : height - 1 - k;
      return row * width + col;
    },
  };
}

/**
 * Reads a Radiance HDR file. Errors are ImageErrors whose message starts with `fileName` (by
 * default "hdr", so messages read "hdr: truncated header" where no file name is known).
 */
export function decodeRGBE(bytes: Uint8Array, fileName = 'hdr'): RGBEImage {
  const fail = (reason: string) => new ImageError(fileName, reason);
  let pos = 0;
  const readLine = (): string => {
    let s = '';
    while (pos < bytes.length && bytes[pos] !== 0x0a && pos < MAX_HEADER_BYTES) s += String.fromCharCode(bytes[pos++]);
    if (pos >= MAX_HEADER_BYTES) throw fail(`the header is longer than ${MAX_HEADER_BYTES} bytes (not a Radiance HDR file?)`);
    if (pos >= bytes.length) throw fail('truncated header');
    pos++; // the newline
    return s.replace(/\r$/, '');
  };
  if (bytes.length < 2 || bytes[0] !== 0x23 || bytes[1] !== 0x3f) throw fail('not a Radiance HDR file (no "#?" signature)');
  readLine(); // "#?RADIANCE", "#?RGBE", …
  for (;;) {
    const line = readLine();
    if (line === '') break;
    const format = /^FORMAT=(.*)$/.exec(line);
    if (format && format[1].trim() !== '32-bit_rle_rgbe') throw fail(`unsupported pixel format "${format[1].trim()}" (only 32-bit_rle_rgbe)`);
  }
  const layout = parseResolution(readLine(), fileName);
  const { scanlines, length } = layout;
  if (4 * scanlines > bytes.length - pos) {
    throw fail(`truncated: ${scanlines} scanlines need at least ${4 * scanlines} bytes, the file has ${bytes.length - pos} after the header`);
  }
  const data = new Float32Array(layout.width * layout.height * 3);
  const line = new Uint8Array(4 * length); // one scanline, RGBE interleaved
  const scales = new Float64Array(256);
  for (let e = 0; e < 256; e++) scales[e] = rgbeScale(e);
  const store = (s: number) => {
    // A scanline is a row or column walked in one direction: its first pixel and a fixed step.
    const first = layout.pixelIndex(s, 0);
    const step = length > 1 ? layout.pixelIndex(s, 1) - first : 0;
    for (let k = 0; k < length; k++) {
      const scale = scales[line[4 * k + 3]];
      const p = 3 * (first + step * k);
      data[p] = line[4 * k] * scale;
      data[p + 1] = line[4 * k + 1] * scale;
      data[p + 2] = line[4 * k + 2] * scale;
    }
  };
  const truncated = (s: number) => fail(`truncated pixel data at scanline ${s} of ${scanlines}`);
  // Old-style pixels may repeat the previous one, even across scanlines: keep it between calls.
  let prev = [0, 0, 0, 0];
  let shift = 0;
  for (let s = 0; s < scanlines; s++) {
    const newRLE = length >= MIN_RLE_WIDTH && length <= MAX_RLE_WIDTH && pos + 4 <= bytes.length &&
      bytes[pos] === 2 && bytes[pos + 1] === 2 && (bytes[pos + 2] & 0x80) === 0;
    if (newRLE) {
      const encodedLength = (bytes[pos + 2] << 8) | bytes[pos + 3];
      if (encodedLength !== length) throw fail(`scanline ${s} says width ${encodedLength}, the header ${length}`);
      pos += 4;
      for (let c = 0; c < 4; c++) {
        let k = 0;
        while (k < length) {
          if (pos >= bytes.length) throw truncated(s);
          let count = bytes[pos++];
          if (count > 128) {
            count -= 128;
            if (k + count > length || pos >= bytes.length) throw fail(`bad run length in scanline ${s}`);
            const value = bytes[pos++];
            for (let t = 0; t < count; t++) line[4 * (k + t) + c] = value;
          } else {
            if (count === 0 || k + count > length) throw fail(`bad run length in scanline ${s}`);
            if (pos + count > bytes.length) throw truncated(s);
            for (let t = 0; t < count; t++) line[4 * (k + t) + c] = bytes[pos++];
          }
          k += count;
        }
      }
      shift = 0;
    } else {
      // Flat pixels, with old-style runs: (1, 1, 1, n) repeats the previous pixel n·2^shift times
      // (consecutive runs make the higher digits, base 256). Multiplied, not shifted: a 32-bit
      // shift wraps to a negative count after four runs.
      let k = 0;
      while (k < length) {
        if (pos + 4 > bytes.length) throw truncated(s);
        const r = bytes[pos], g = bytes[pos + 1], b = bytes[pos + 2], e = bytes[pos + 3];
        pos += 4;
        if (r === 1 && g === 1 && b === 1) {
          const repeat = e * 2 ** shift;
          if (k + repeat > length) throw fail(`bad old-style run in scanline ${s}`);
          for (let t = 0; t < repeat; t++) line.set(prev, 4 * (k + t));
          k += repeat;
          shift += 8;
        } else {
          prev = [r, g, b, e];
          line.set(prev, 4 * k);
          k++;
          shift = 0;
        }
      }
    }
    store(s);
  }
  return { width: layout.width, height: layout.height, data };
}
