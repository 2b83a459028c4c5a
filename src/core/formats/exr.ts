// OpenEXR writer: single-part scanline images, channels B, G, R (linear RGB, docs/conventions.md),
// half or float, uncompressed or ZIP (16 scanlines a block). Layout after the OpenEXR file
// format document ("The OpenEXR File Layout", openexr.com): magic 0x762f3101, version 2, a
// header of attributes (name, type, size, value) ending in a 0 byte, a table of one 64-bit file
// offset per block, then blocks of [int32 first y, int32 size, data]. A block's data holds its
// scanlines top to bottom, each scanline its channels in alphabetical order (B, G, R), each
// channel its pixels left to right, little-endian. ZIP (ImfZip.cpp) reorders the bytes of the
// block (even-indexed bytes, then odd-indexed), replaces each byte after the first by its
// difference to the previous one plus 128 (mod 256), and zlib-compresses the result; a block
// whose compressed form is not smaller is stored raw, which readers detect by its size.
// Half conversion rounds to nearest even; values beyond half's range are written as ±65504 (the
// largest finite half) rather than ±∞, since a bright light must stay a number. Row 0 of the
// input is the top of the image (y = 0 of the data window).

export type EXRPixelType = 'half' | 'float';
export type EXRCompression = 'none' | 'zip';

export interface EXROptions {
  pixelType?: EXRPixelType;
  compression?: EXRCompression;
  /** zlib compressor (RFC 1950 stream) for 'zip', e.g. node:zlib's deflateSync. */
  deflate?: (data: Uint8Array) => Uint8Array;
}

const ZIP_LINES = 16;
const HALF_MAX = 0x7bff; // 65504

const f32 = new Float32Array(1);
const u32 = new Uint32Array(f32.buffer);

/** IEEE 754 binary16 bits of x (round to nearest even; overflow clamps to ±65504; NaN stays NaN). */
export function floatToHalf(x: number): number {
  f32[0] = x;
  const bits = u32[0];
  const sign = (bits >>> 16) & 0x8000;
  const exponent = (bits >>> 23) & 0xff;
  let mantissa = bits & 0x7fffff;
  if (exponent === 0xff) return mantissa !== 0 ? sign | 0x7e00 : sign | HALF_MAX;
  const e = exponent - 127 + 15;
  if (e >= 31) return sign | HALF_MAX;
  if (e <= 0) {
    if (e < -10) return sign; // below half the smallest subnormal
    mantissa |= 0x800000; // the implicit leading 1
    const shift = 14 - e;
    let half = mantissa >>> shift;
    const remainder = mantissa & ((1 << shift) - 1);
    const midpoint = 1 << (shift - 1);
    if (remainder > midpoint || (remainder === midpoint && (half & 1) === 1)) half++;
    return sign | half;
  }
  let half = (e << 10) | (mantissa >>> 13);
  const remainder = mantissa & 0x1fff;
  if (remainder > 0x1000 || (remainder === 0x1000 && (half & 1) === 1)) half++;
  if ((half & 0x7fff) >= 0x7c00) return sign | HALF_MAX; // rounded up past the largest finite
  return sign | half;
}

class ByteWriter {
  private bytes = new Uint8Array(1024);
  private view = new DataView(this.bytes.buffer);
  length = 0;

  private reserve(n: number): void {
    if (this.length + n <= this.bytes.length) return;
    let size = this.bytes.length;
    while (size < this.length + n) size *= 2;
    const next = new Uint8Array(size);
    next.set(this.bytes.subarray(0, this.length));
    this.bytes = next;
    this.view = new DataView(next.buffer);
  }

  u8(x: number): void { this.reserve(1); this.bytes[this.length++] = x; }
  i32(x: number): void { this.reserve(4); this.view.setInt32(this.length, x, true); this.length += 4; }
  u64(x: number): void { this.reserve(8); this.view.setBigUint64(this.length, BigInt(x), true); this.length += 8; }
  f32(x: number): void { this.reserve(4); this.view.setFloat32(this.length, x, true); this.length += 4; }
  text(s: string): void { for (let k = 0; k < s.length; k++) this.u8(s.charCodeAt(k)); this.u8(0); }
  raw(data: Uint8Array): void { this.reserve(data.length); this.bytes.set(data, this.length); this.length += data.length; }
  setU64(at: number, x: number): void { this.view.setBigUint64(at, BigInt(x), true); }
  result(): Uint8Array { return this.bytes.slice(0, this.length); }
}

function attribute(w: ByteWriter, name: string, type: string, size: number, write: () => void): void {
  w.text(name);
  w.text(type);
  w.i32(size);
  const start = w.length;
  write();
  if (w.length - start !== size) throw new Error(`exr: attribute ${name} wrote ${w.length - start} bytes, declared ${size}`);
}

/** ImfZip.cpp's reordering and delta predictor, in place into `out`. */
function zipPredict(raw: Uint8Array, out: Uint8Array): void {
  const half = (raw.length + 1) >> 1;
  for (let k = 0, a = 0, b = half; k < raw.length; k++) {
    if ((k & 1) === 0) out[a++] = raw[k];
    else out[b++] = raw[k];
  }
  let previous = out[0];
  for (let k = 1; k < out.length; k++) {
    const current = out[k];
    out[k] = (current - previous + 128 + 256) & 0xff;
    previous = current;
  }
}

interface Prepared {
  width: number;
  height: number;
  pixelType: EXRPixelType;
  compression: EXRCompression;
  blocks: Uint8Array[];
  linesPerBlock: number;
}

function prepare(width: number, height: number, rgb: ArrayLike<number>, options: EXROptions): Prepared {
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1) throw new RangeError(`exr: image size must be positive integers, got ${width} × ${height}`);
  if (rgb.length !== width * height * 3) throw new RangeError(`exr: expected ${width * height * 3} floats (RGB), got ${rgb.length}`);
  const pixelType = options.pixelType ?? 'half';
  const compression = options.compression ?? 'none';
  if (pixelType !== 'half' && pixelType !== 'float') throw new RangeError(`exr: pixel type must be "half" or "float", got ${String(pixelType)}`);
  if (compression !== 'none' && compression !== 'zip') throw new RangeError(`exr: compression must be "none" or "zip", got ${String(compression)}`);
  const bytesPerValue = pixelType === 'half' ? 2 : 4;
  const linesPerBlock = compression === 'zip' ? ZIP_LINES : 1;
  const lineBytes = width * 3 * bytesPerValue;
  const blocks: Uint8Array[] = [];
  for (let y0 = 0; y0 < height; y0 += linesPerBlock) {
    const lines = Math.min(linesPerBlock, height - y0);
    const block = new Uint8Array(lines * lineBytes);
    const view = new DataView(block.buffer);
    let at = 0;
    for (let y = y0; y < y0 + lines; y++) {
      for (const channel of [2, 1, 0]) { // B, G, R
        for (let x = 0; x < width; x++) {
          const value = rgb[3 * (y * width + x) + channel];
          if (pixelType === 'half') { view.setUint16(at, floatToHalf(value), true); at += 2; }
          else { view.setFloat32(at, value, true); at += 4; }
        }
      }
    }
    blocks.push(block);
  }
  return { width, height, pixelType, compression, blocks, linesPerBlock };
}

function assemble(p: Prepared, stored: Uint8Array[]): Uint8Array {
  const w = new ByteWriter();
  w.u8(0x76); w.u8(0x2f); w.u8(0x31); w.u8(0x01); // magic 20000630
  w.u8(2); w.u8(0); w.u8(0); w.u8(0); // version 2, single-part scanline
  const typeCode = p.pixelType === 'half' ? 1 : 2;
  attribute(w, 'channels', 'chlist', 3 * 18 + 1, () => {
    for (const name of ['B', 'G', 'R']) {
      w.text(name);
      w.i32(typeCode);
      w.u8(0); w.u8(0); w.u8(0); w.u8(0); // pLinear, reserved
      w.i32(1); w.i32(1); // x, y sampling
    }
    w.u8(0);
  });
  attribute(w, 'compression', 'compression', 1, () => w.u8(p.compression === 'zip' ? 3 : 0));
  for (const name of ['dataWindow', 'displayWindow']) {
    attribute(w, name, 'box2i', 16, () => { w.i32(0); w.i32(0); w.i32(p.width - 1); w.i32(p.height - 1); });
  }
  attribute(w, 'lineOrder', 'lineOrder', 1, () => w.u8(0)); // INCREASING_Y
  attribute(w, 'pixelAspectRatio', 'float', 4, () => w.f32(1));
  attribute(w, 'screenWindowCenter', 'v2f', 8, () => { w.f32(0); w.f32(0); });
  attribute(w, 'screenWindowWidth', 'float', 4, () => w.f32(1));
  w.u8(0); // end of header
  const table = w.length;
  for (let b = 0; b < stored.length; b++) w.u64(0);
  for (let b = 0; b < stored.length; b++) {
    w.setU64(table + 8 * b, w.length);
    w.i32(b * p.linesPerBlock);
    w.i32(stored[b].length);
    w.raw(stored[b]);
  }
  return w.result();
}

function zipBlock(raw: Uint8Array, compressed: Uint8Array): Uint8Array {
  return compressed.length < raw.length ? compressed : raw;
}

/** An OpenEXR file of a W × H RGB image (row 0 at the top). ZIP needs options.deflate. */
export function encodeEXR(width: number, height: number, rgb: ArrayLike<number>, options: EXROptions = {}): Uint8Array {
  const p = prepare(width, height, rgb, options);
  if (p.compression === 'none') return assemble(p, p.blocks);
  const deflate = options.deflate;
  if (!deflate) throw new Error('exr: ZIP compression needs a zlib deflate function (options.deflate), or use encodeEXRAsync');
  return assemble(p, p.blocks.map((raw) => {
    const predicted = new Uint8Array(raw.length);
    zipPredict(raw, predicted);
    return zipBlock(raw, deflate(predicted));
  }));
}

/** As encodeEXR, compressing ZIP blocks with the platform's CompressionStream('deflate') (zlib). */
export async function encodeEXRAsync(width: number, height: number, rgb: ArrayLike<number>, options: Omit<EXROptions, 'deflate'> = {}): Promise<Uint8Array> {
  const p = prepare(width, height, rgb, options);
  if (p.compression === 'none') return assemble(p, p.blocks);
  const stored: Uint8Array[] = [];
  for (const raw of p.blocks) {
    const predicted = new Uint8Array(raw.length);
    zipPredict(raw, predicted);
    const stream = new Blob([predicted]).stream().pipeThrough(new CompressionStream('deflate'));
    const compressed = new Uint8Array(await new Response(stream).arrayBuffer());
    stored.push(zipBlock(raw, compressed));
  }
  return assemble(p, stored);
}
