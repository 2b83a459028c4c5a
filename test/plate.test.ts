// The background plate's geometry (plateFrame.ts) and pixels (plateImage.ts): known answers, the
// frame's projection checked against a camera's, and the sampling against sums written out.
import { describe, expect, it } from 'vitest';
import { plateFrame, viewFieldOfView } from '../src/core/compositing/plateFrame.ts';
import { downscale, linearFromSrgb8, meanRadiance } from '../src/core/compositing/plateImage.ts';
import { srgbToLinear } from '../src/core/color/colorPick.ts';
import { mulberry32 } from '../src/core/seededRandom.ts';

describe('plateFrame', () => {
  it('fits the plate whole and centred: bars beside a narrow plate, above and below a wide one', () => {
    expect(plateFrame(1000, 500, 600, 400)).toEqual({ x: 125, y: 0, width: 750, height: 500 });
    expect(plateFrame(600, 800, 600, 400)).toEqual({ x: 0, y: 200, width: 600, height: 400 });
    expect(plateFrame(300, 200, 600, 400)).toEqual({ x: 0, y: 0, width: 300, height: 200 });
  });

  it('seed 3: the view\'s field of view puts the frame\'s top and bottom edges at ±frameFov/2', () => {
    const random = mulberry32(3);
    for (let k = 0; k < 200; k++) {
      const view = [200 + random() * 1600, 200 + random() * 1000], plate = [100 + random() * 4000, 100 + random() * 3000];
      const fov = 5 + random() * 120;
      const frame = plateFrame(view[0], view[1], plate[0], plate[1]);
      expect(frame.width / frame.height).toBeCloseTo(plate[0] / plate[1], 9);
      const viewFov = viewFieldOfView(fov, view[1], frame.height);
      expect(viewFov).toBeGreaterThanOrEqual(fov - 1e-9);
      // A ray fov/2 above the axis, through the view's camera, lands at the frame's top edge (NDC y = frame height / view height).
      const ndc = Math.tan((fov * Math.PI) / 360) / Math.tan((viewFov * Math.PI) / 360);
      expect(ndc).toBeCloseTo(frame.height / view[1], 9);
    }
    expect(viewFieldOfView(35, 600, 600)).toBeCloseTo(35, 12);
    expect(viewFieldOfView(60, 800, 400)).toBeCloseTo((360 / Math.PI) * Math.atan(2 * Math.tan(Math.PI / 6)), 12);
  });
});

describe('plate pixels', () => {
  it('an 8-bit plate decodes through the sRGB curve, channel by channel, alpha ignored', () => {
    const rgba = new Uint8ClampedArray([0, 128, 255, 7, 10, 200, 60, 255]);
    const { width, height, data } = linearFromSrgb8(rgba, 2, 1);
    expect([width, height]).toEqual([2, 1]);
    const expected = [0, 128, 255, 10, 200, 60].map((v) => srgbToLinear(v / 255));
    for (let k = 0; k < 6; k++) expect(data[k]).toBeCloseTo(expected[k], 7);
    expect(() => linearFromSrgb8(rgba, 3, 1)).toThrow(/8 bytes for 3 × 1/);
  });

  it('the mean over a disc is the sum written out; a point outside the plate has none', () => {
    const width = 9, height = 7;
    const data = Float32Array.from({ length: 3 * width * height }, (_, k) => (k % 3) + Math.floor(k / 3) * 0.01);
    const image = { width, height, data };
    const x = 4.2, y = 3.6, radius = 2.1;
    const sum = [0, 0, 0];
    let count = 0;
    for (let j = 0; j < height; j++) {
      for (let i = 0; i < width; i++) {
        if ((i + 0.5 - x) ** 2 + (j + 0.5 - y) ** 2 > radius * radius) continue;
        for (let c = 0; c < 3; c++) sum[c] += data[3 * (j * width + i) + c];
        count++;
      }
    }
    expect(count).toBeGreaterThan(9);
    const mean = meanRadiance(image, x, y, radius)!;
    for (let c = 0; c < 3; c++) expect(mean[c]).toBeCloseTo(sum[c] / count, 6);
    // Radius 0: the pixel under the point.
    expect(meanRadiance(image, 2.9, 0.1, 0)).toEqual([data[6], data[7], data[8]]);
    expect(meanRadiance(image, -0.5, 3, 1)).toBeNull();
    expect(meanRadiance(image, 9, 3, 1)).toBeNull();
  });

  it('downscaling keeps each block\'s mean, and the whole plate\'s where the size divides', () => {
    const width = 8, height = 6;
    const data = Float32Array.from({ length: 3 * width * height }, (_, k) => Math.sin(k));
    const small = downscale({ width, height, data }, 2);
    expect([small.width, small.height]).toEqual([4, 3]);
    let block = 0;
    for (const [x, y] of [[2, 2], [3, 2], [2, 3], [3, 3]]) block += data[3 * (y * width + x)];
    expect(small.data[3 * (1 * 4 + 1)]).toBeCloseTo(block / 4, 6);
    const total = (d: Float32Array) => d.reduce((s, v) => s + v, 0) / d.length;
    expect(total(small.data)).toBeCloseTo(total(data), 6);
    expect(downscale({ width, height, data }, 1).data).toBe(data);
    expect(() => downscale({ width, height, data }, 1.5)).toThrow(/whole number/);
  });
});
