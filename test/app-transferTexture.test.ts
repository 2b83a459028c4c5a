import { describe, expect, test } from 'vitest';
import { packTransfer, TRANSFER_TEXTURE_WIDTH } from '../src/render/transferTexture.ts';

// What the vertex shader does (prtShading.glsl.ts): texel t = v·texelsPerVertex + k at
// (t mod width, t div width), coefficient 4k + c in channel c.
function fetchCoefficient(packed: ReturnType<typeof packTransfer>, v: number, i: number): number {
  const t = v * packed.texelsPerVertex + Math.floor(i / 4);
  const x = t % packed.width, y = Math.floor(t / packed.width);
  return packed.data[4 * (y * packed.width + x) + (i % 4)];
}

describe('transfer texture packing', () => {
  test.each([1, 2, 3, 5, 8])('every coefficient of every vertex is found where the shader looks (%i bands)', (bands) => {
    const n = bands * bands;
    const vertices = 3001; // more texels than one row at 8 bands
    const transfer = Float32Array.from({ length: vertices * n }, (_, k) => k + 0.5);
    const packed = packTransfer(transfer, bands, vertices);
    expect(packed.texelsPerVertex).toBe(Math.ceil(n / 4));
    expect(packed.width).toBeLessThanOrEqual(TRANSFER_TEXTURE_WIDTH);
    expect(packed.width * packed.height).toBeGreaterThanOrEqual(vertices * packed.texelsPerVertex);
    let misplaced = 0, nonZeroPadding = 0;
    for (let v = 0; v < vertices; v++) {
      for (let i = 0; i < n; i++) if (fetchCoefficient(packed, v, i) !== v * n + i + 0.5) misplaced++;
      // Padding past bands² is zero, so uniforms past the solved bands meet zeros.
      for (let i = n; i < 4 * packed.texelsPerVertex; i++) if (fetchCoefficient(packed, v, i) !== 0) nonZeroPadding++;
    }
    expect(misplaced).toBe(0);
    expect(nonZeroPadding).toBe(0);
  });

  test('a length that does not match the vertex count is refused', () => {
    expect(() => packTransfer(new Float32Array(10), 3, 2)).toThrow(/transferTexture: 10 values for 2 vertices × 9/);
  });

  test('rows widen to the GPU limit, and a transfer too big for it is refused by name', () => {
    const vertices = 3000, bands = 8;
    const transfer = new Float32Array(vertices * 64).map((_, k) => k);
    const wide = packTransfer(transfer, bands, vertices, 8192);
    expect(wide.width).toBe(8192);
    expect(fetchCoefficient(wide, 2999, 63)).toBe(2999 * 64 + 63);
    expect(() => packTransfer(transfer, bands, vertices, 64)).toThrow(/3000 vertices at 8 bands need a 64×750 texture, more than this GPU's 64×64/);
  });
});
