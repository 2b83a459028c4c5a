// Background plates from HDR and EXR files (plateFiles.ts): this project's writers' files read back
// pixel for pixel (row 0 at the top), shrunk to the GPU's limit, and broken files refused by name.
import { describe, expect, it } from 'vitest';
import { decodePlateFile, isPlateFileName } from '../src/app/plateFiles.ts';
import { encodeEXR } from '../src/core/formats/exr.ts';
import { encodeRGBE } from '../src/core/formats/rgbe.ts';
import { ImageError } from '../src/core/formats/ImageError.ts';
import { zlibSync } from 'fflate';
import { checkEXRLayout } from '../src/core/formats/exrLayout.ts';

const width = 6, height = 4;
// Every pixel different, and the top row brightest: a flipped reading cannot pass.
const rgb = Float32Array.from({ length: 3 * width * height }, (_, k) => {
  const p = Math.floor(k / 3), y = Math.floor(p / width);
  return (height - y) * 2 + (p % width) * 0.25 + (k % 3) * 0.01;
});

function fileOf(parts: Uint8Array[], name: string): File {
  return new File(parts.map((p) => p.slice() as Uint8Array<ArrayBuffer>), name);
}

describe('decodePlateFile', () => {
  it('an EXR (float, zip) reads back as written, row 0 at the top, as linear radiance', async () => {
    const file = fileOf([encodeEXR(width, height, rgb, { pixelType: 'float', compression: 'zip', deflate: zlibSync })], 'plate.exr');
    const { plate, shrunkFrom } = await decodePlateFile(file, 4096);
    expect(plate.ref).toBe('plate.exr');
    expect(plate.hdr).toBe(true);
    expect(shrunkFrom).toBeUndefined();
    expect([plate.image.width, plate.image.height]).toEqual([width, height]);
    expect(Array.from(plate.image.data)).toEqual(Array.from(rgb));
  });

  it('a Radiance HDR reads back within its 8-bit mantissa, row 0 at the top', async () => {
    const file = fileOf([encodeRGBE(width, height, rgb)], 'plate.hdr');
    const { plate } = await decodePlateFile(file, 4096);
    expect(plate.hdr).toBe(true);
    for (let k = 0; k < rgb.length; k++) expect(Math.abs(plate.image.data[k] - rgb[k])).toBeLessThan(rgb[k] / 128 + 1e-6);
  });

  it('a plate larger than the GPU\'s limit is shrunk by a whole factor, and says from what', async () => {
    const file = fileOf([encodeEXR(width, height, rgb, { pixelType: 'float' })], 'big.exr');
    const { plate, shrunkFrom } = await decodePlateFile(file, 3);
    expect(shrunkFrom).toEqual({ width, height });
    expect([plate.image.width, plate.image.height]).toEqual([3, 2]);
    const block = [0, 1, width, width + 1].map((p) => rgb[3 * p]);
    expect(plate.image.data[0]).toBeCloseTo(block.reduce((s, v) => s + v, 0) / 4, 5);
  });

  it('a truncated EXR or HDR is refused with the file\'s name', async () => {
    const exr = encodeEXR(width, height, rgb, { pixelType: 'half' });
    await expect(decodePlateFile(fileOf([exr.slice(0, exr.length >> 1)], 'cut.exr'), 4096)).rejects.toThrow(ImageError);
    await expect(decodePlateFile(fileOf([exr.slice(0, exr.length >> 1)], 'cut.exr'), 4096)).rejects.toThrow(/^cut\.exr: /);
    const hdr = encodeRGBE(width, height, rgb);
    await expect(decodePlateFile(fileOf([hdr.slice(0, hdr.length - 20)], 'cut.hdr'), 4096)).rejects.toThrow(/^cut\.hdr: /);
    await expect(decodePlateFile(fileOf([new Uint8Array([1, 2, 3])], 'noise.exr'), 4096)).rejects.toThrow(/^noise\.exr: not a readable OpenEXR file/);
    // Cut in its pixels (the header whole): the chunk that runs past the end is named.
    const big = encodeEXR(64, 64, new Float32Array(3 * 64 * 64).fill(0.25), { pixelType: 'float' });
    expect(() => checkEXRLayout(big.slice(0, big.length - 100), 'big.exr')).toThrow(/^big\.exr: not a readable OpenEXR file \(chunk 63 of 64 runs past the end of the file: it is cut short\)$/);
    expect(checkEXRLayout(big, 'big.exr')).toEqual({ width: 64, height: 64, compression: 0, chunks: 64 });
    await expect(decodePlateFile(fileOf([big.slice(0, big.length - 100)], 'big.exr'), 4096)).rejects.toThrow(/cut short/);
  });

  it('knows plate files by their extension', () => {
    for (const name of ['a.png', 'B.JPG', 'c.jpeg', 'd.webp', 'e.hdr', 'f.EXR']) expect(isPlateFileName(name)).toBe(true);
    for (const name of ['bunny.obj', 'design.ibsession.json', 'x.gif', 'png']) expect(isPlateFileName(name)).toBe(false);
  });
});
