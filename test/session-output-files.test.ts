// The JSON files of `solve` and `shade` (docs/contract.md): shapes, exact float32 round trips of the
// radiance lists, and the readers' validation.

import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import {
  lightingFile, radianceFile, readLightingFile, readRadianceFile, readShadingFile, shadingFile, shortestFloat32, OutputFileError,
} from '../src/core/formats/outputFiles.ts';

describe('lighting.json', () => {
  it('has docs/contract.md\'s shape and reads back exactly', () => {
    const coefficients = Float64Array.from({ length: 27 }, (_, k) => Math.sin(k + 1) * 3.5);
    const file = lightingFile({ bands: 3, coefficients });
    expect(file.format).toBe('illumination-brush-lighting');
    expect(file.version).toBe(1);
    expect(file.bands).toBe(3);
    expect(file.coefficients).toHaveLength(9);
    expect(file.coefficients[4]).toEqual([coefficients[12], coefficients[13], coefficients[14]]);
    const back = readLightingFile(JSON.stringify(file));
    expect(back.bands).toBe(3);
    expect(Array.from(back.coefficients)).toEqual(Array.from(coefficients));
  });

  it('rejects files of the wrong shape, naming the field', () => {
    const good = lightingFile({ bands: 2, coefficients: new Float64Array(12).fill(1) });
    expect(() => readLightingFile(JSON.stringify({ ...good, coefficients: good.coefficients.slice(1) }), 'l.json')).toThrow(/l.json: coefficients: expected 4 \[r, g, b\] entries for 2 bands, got 3/);
    expect(() => readLightingFile(JSON.stringify({ ...good, format: 'x' }))).toThrow(OutputFileError);
    expect(() => readLightingFile(JSON.stringify({ ...good, bands: 9 }))).toThrow(/bands/);
    expect(() => readLightingFile(JSON.stringify({ ...good, coefficients: [[1, 1], [1, 1, 1], [1, 1, 1], [1, 1, 1]] }))).toThrow(/coefficients\[0\]/);
    expect(() => lightingFile({ bands: 3, coefficients: new Float64Array(26) })).toThrow(/27/);
  });
});

describe('radiance.json and the shading file', () => {
  it('write each float32 with the shortest decimal that reads back as the same float32 (seed 7)', () => {
    fc.assert(fc.property(fc.float({ noNaN: true, noDefaultInfinity: true }), (x) => {
      const s = shortestFloat32(x);
      expect(Math.fround(s)).toBe(Math.fround(x) + 0);
      expect(s.toExponential().split('e')[0].replace(/[-.]/g, '').length).toBeLessThanOrEqual(9); // significant digits
    }), { seed: 7, numRuns: 2000 });
    expect(shortestFloat32(Math.fround(0.8))).toBe(0.8); // not 0.800000011920929
    expect(shortestFloat32(1 / 3)).toBe(0.33333334);
    expect(shortestFloat32(Math.fround(65504.5))).toBe(65504.5);
  });

  it('radiance lists round-trip exactly through JSON', () => {
    const radiance = Float32Array.from({ length: 3 * 500 }, (_, k) => Math.exp(Math.sin(k) * 5) / 7);
    const file = radianceFile(radiance);
    expect(file.format).toBe('illumination-brush-radiance');
    expect(file.vertexCount).toBe(500);
    const text = JSON.stringify(file);
    const back = readRadianceFile(text);
    expect(back.vertexCount).toBe(500);
    expect(Array.from(back.radiance)).toEqual(Array.from(radiance));
    expect(text.length).toBeLessThan(JSON.stringify(Array.from(radiance)).length * 0.75); // shorter than full doubles
  });

  it('the shading file carries the eye', () => {
    const radiance = Float32Array.of(1, 2, 3, 0.5, 0.25, 0.125);
    const file = shadingFile([0, 1, 4], radiance);
    expect(file).toEqual({ format: 'illumination-brush-shading', version: 1, eye: [0, 1, 4], vertexCount: 2, radiance: [1, 2, 3, 0.5, 0.25, 0.125] });
    const back = readShadingFile(JSON.stringify(file));
    expect(back.eye).toEqual([0, 1, 4]);
    expect(Array.from(back.radiance)).toEqual(Array.from(radiance));
    expect(() => readShadingFile(JSON.stringify({ ...file, vertexCount: 3 }))).toThrow(/radiance: expected 9 numbers/);
    expect(() => radianceFile(Float32Array.of(1, NaN, 0))).toThrow(/not finite/);
  });
});
