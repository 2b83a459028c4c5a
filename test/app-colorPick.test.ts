import { describe, expect, test } from 'vitest';
import { Color, SRGBColorSpace } from 'three';
import { albedoFromHex, displayColor, formatHexColor, hexFromAlbedo, linearToSrgb, parseHexColor, srgbToLinear, targetRadianceFromPick } from '../src/core/color/colorPick.ts';

describe('colour picking and the display transform', () => {
  test('sRGB curve agrees with three.js ColorManagement at every 8-bit code', () => {
    for (let code = 0; code <= 255; code++) {
      const encoded = code / 255;
      const c = new Color().setRGB(encoded, 0, 0, SRGBColorSpace); // stored linear
      expect(srgbToLinear(encoded)).toBeCloseTo(c.r, 10);
      const back = c.getRGB({ r: 0, g: 0, b: 0 }, SRGBColorSpace).r;
      expect(linearToSrgb(srgbToLinear(encoded))).toBeCloseTo(back, 4); // three.js rounds 1/2.4 to 0.41666;
      expect(linearToSrgb(srgbToLinear(encoded))).toBeCloseTo(encoded, 12);
    }
  });

  test('the display clamps: radiance above 1 shows white, below 0 black', () => {
    expect(linearToSrgb(3)).toBeCloseTo(1, 12);
    expect(linearToSrgb(-0.2)).toBe(0);
  });

  test('a picked colour, solved for exactly, displays as the picked colour at any exposure and intensity 1', () => {
    for (const hex of ['#ff8000', '#1a4dcc', '#000000', '#ffffff', '#7f7f7f']) {
      for (const exposure of [-2, -0.5, 0, 1.5]) {
        const target = targetRadianceFromPick(hex, exposure, 1);
        expect(formatHexColor(displayColor(target, exposure))).toBe(hex);
      }
    }
  });

  test('intensity scales the target radiance linearly; exposure divides it by 2^EV', () => {
    const base = targetRadianceFromPick('#ff8000', 0, 1);
    expect(base[0]).toBeCloseTo(1, 12);
    expect(base[1]).toBeCloseTo(0.2158605, 6); // sRGB 128/255 → linear
    expect(base[2]).toBe(0);
    const bright = targetRadianceFromPick('#ff8000', 0, 2.5);
    expect(bright[0]).toBeCloseTo(2.5, 12);
    const exposed = targetRadianceFromPick('#ff8000', 1, 1);
    expect(exposed[0]).toBeCloseTo(0.5, 12);
  });

  test('albedo round-trips through its colour input', () => {
    const albedo = albedoFromHex('#e6e6e6');
    expect(albedo[0]).toBeCloseTo(0.7912979, 6);
    expect(hexFromAlbedo(albedo)).toBe('#e6e6e6');
  });

  test('bad colour strings name the problem', () => {
    expect(() => parseHexColor('orange')).toThrow(/color: expected #rrggbb, got "orange"/);
  });
});
