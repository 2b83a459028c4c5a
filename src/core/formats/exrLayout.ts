// The layout of an OpenEXR file, checked before its pixels are read ("OpenEXR File Layout",
// openexr.com): magic number and version, the header's attributes up to its terminating null byte,
// the line-offset table, and every chunk (y, byte count, data) inside the file. A decoder handed a
// truncated file can read past its end or never finish (three.js's EXRLoader loops on one): this
// says what is wrong instead, naming the file.

import { ImageError } from './ImageError.ts';

const MAGIC = 20000630;
/** Version field flags: tiled, long names, deep data, multi-part. */
const TILED = 0x200, DEEP = 0x800, MULTIPART = 0x1000;
/** Scan lines per chunk of each compression (NONE, RLE, ZIPS, ZIP, PIZ, PXR24, B44, B44A, DWAA, DWAB). */
const LINES_PER_CHUNK = [1, 1, 1, 16, 32, 16, 32, 32, 32, 256];

export interface EXRLayout {
  width: number;
  height: number;
  compression: number;
  chunks: number;
}

/** Checks `bytes` as a single-part scan-line OpenEXR file; throws ImageError(name, reason) if it is not one whole. */
export function checkEXRLayout(bytes: Uint8Array, name: string): EXRLayout {
  const fail = (reason: string): never => {
    throw new ImageError(name, `not a readable OpenEXR file (${reason})`);
  };
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.length < 8 || view.getInt32(0, true) !== MAGIC) fail('no OpenEXR magic number');
  const version = view.getInt32(4, true);
  if (version & (TILED | DEEP | MULTIPART)) fail('tiled, deep or multi-part images are not read; save it as a single-part scan-line EXR');
  let at = 8;
  const text = (): string => {
    const start = at;
    while (at < bytes.length && bytes[at] !== 0) at++;
    if (at >= bytes.length) fail('the header ends early');
    return new TextDecoder().decode(bytes.subarray(start, at++));
  };
  let compression = -1;
  let window: number[] | null = null;
  for (;;) {
    const attribute = text();
    if (attribute === '') break;
    text(); // its type
    if (at + 4 > bytes.length) fail('the header ends early');
    const size = view.getInt32(at, true);
    at += 4;
    if (size < 0 || at + size > bytes.length) fail(`attribute "${attribute}" runs past the end of the file`);
    if (attribute === 'compression' && size >= 1) compression = bytes[at];
    if (attribute === 'dataWindow' && size >= 16) window = [0, 4, 8, 12].map((k) => view.getInt32(at + k, true));
    at += size;
  }
  if (!window) return fail('no dataWindow attribute');
  if (compression < 0 || compression >= LINES_PER_CHUNK.length) fail(`unknown compression ${compression}`);
  const [xMin, yMin, xMax, yMax] = window;
  const width = xMax - xMin + 1, height = yMax - yMin + 1;
  if (!(width > 0 && height > 0)) fail(`no pixels (${width} × ${height})`);
  const chunks = Math.ceil(height / LINES_PER_CHUNK[compression]);
  if (at + 8 * chunks > bytes.length) fail(`its offset table of ${chunks} chunks runs past the end of the file`);
  for (let k = 0; k < chunks; k++) {
    const offset = Number(view.getBigUint64(at + 8 * k, true));
    if (offset + 8 > bytes.length) fail(`chunk ${k} of ${chunks} starts past the end of the file: it is cut short`);
    const size = view.getInt32(offset + 4, true);
    if (size < 0 || offset + 8 + size > bytes.length) fail(`chunk ${k} of ${chunks} runs past the end of the file: it is cut short`);
  }
  return { width, height, compression, chunks };
}
