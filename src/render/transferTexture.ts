// Per-vertex transfer on the GPU: V·n floats (vertex-major, n = bands²) packed four coefficients
// to an RGBA32F texel, each vertex padded to whole texels, texels laid out in rows of
// TRANSFER_TEXTURE_WIDTH. The vertex shader finds vertex v's k-th texel at t = v·texelsPerVertex + k,
// (t mod width, t div width). gl_VertexID is the file vertex index because the geometry is indexed.

import { DataTexture, FloatType, NearestFilter, RGBAFormat } from 'three';

/** 2048 is the smallest MAX_TEXTURE_SIZE WebGL2 guarantees; a GPU that allows more gets wider rows. */
export const TRANSFER_TEXTURE_WIDTH = 2048;

export interface PackedTransfer {
  data: Float32Array;
  width: number;
  height: number;
  texelsPerVertex: number;
}

/**
 * Rows are as wide as the GPU allows (`maxTextureSize`), so that 8 bands fit 4M vertices on an
 * 8192² GPU rather than 1M at 2048; past that the error says so instead of drawing black.
 */
export function packTransfer(transfer: Float32Array, bands: number, vertexCount: number, maxTextureSize = TRANSFER_TEXTURE_WIDTH): PackedTransfer {
  const n = bands * bands;
  if (transfer.length !== vertexCount * n) throw new Error(`transferTexture: ${transfer.length} values for ${vertexCount} vertices × ${n}`);
  const texelsPerVertex = Math.ceil(n / 4);
  const texels = Math.max(1, vertexCount * texelsPerVertex);
  const width = Math.min(maxTextureSize, texels);
  const height = Math.ceil(texels / width);
  if (height > maxTextureSize) {
    throw new Error(`transferTexture: ${vertexCount} vertices at ${bands} bands need a ${width}×${height} texture, more than this GPU's ${maxTextureSize}×${maxTextureSize}; use fewer bands`);
  }
  const data = new Float32Array(width * height * 4);
  const stride = 4 * texelsPerVertex;
  if (stride === n) data.set(transfer);
  else for (let v = 0; v < vertexCount; v++) data.set(transfer.subarray(v * n, v * n + n), v * stride);
  return { data, width, height, texelsPerVertex };
}

export function transferTexture(packed: PackedTransfer): DataTexture {
  const texture = new DataTexture(packed.data, packed.width, packed.height, RGBAFormat, FloatType);
  texture.minFilter = texture.magFilter = NearestFilter;
  texture.generateMipmaps = false;
  texture.flipY = false;
  texture.needsUpdate = true;
  return texture;
}
