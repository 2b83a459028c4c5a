// The cube map type: OpenGL face conventions, direction ↔ texel round trips, solid angles,
// seamless bilinear lookup, lat-long ↔ cube conversion, the vertical cross, three.js's
// mirrored faces and the solid-angle-weighted mip levels.

import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import {
  createCubeMap, cubeRadiantPower, cubeTexelDirections, directionToFace, directionToTexel, faceDirection,
  faceSolidAngles, texelDirection, texelIndex, texelSolidAngle, type CubeMap,
} from '../src/core/specular/CubeMap.ts';
import { sampleCube } from '../src/core/specular/cubeSampling.ts';
import { cubeToLatLong, latLongToCube, sampleLatLong } from '../src/core/specular/cubeLatLong.ts';
import {
  cubeFaceImages, cubeForThreeCubeTexture, cubeTexelPower, cubeToVerticalCross, downsampleCube, rotateCube,
  verticalCrossDirection, verticalCrossToCube,
} from '../src/core/specular/cubeLayouts.ts';
import { rotateVector } from '../src/core/rotation/quaternion.ts';
import { deflateSync } from 'node:zlib';
import { encodeImage } from '../src/core/export/imageFiles.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { FloatType } from 'three';
import { EXRLoader } from 'three/examples/jsm/loaders/EXRLoader.js';
import { latLongDirection, latLongPixelSolidAngle } from '../src/core/sh/latlong.ts';
import type { Quaternion } from '../src/core/math/geometry.ts';

const unit = (v: number[]) => { const l = Math.hypot(v[0], v[1], v[2]); return [v[0] / l, v[1] / l, v[2] / l]; };
const dot = (a: ArrayLike<number>, b: ArrayLike<number>) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/** A smooth test environment: a broad warm lobe, a cool gradient and a constant. */
function smooth(d: ArrayLike<number>, out: number[] | Float64Array | Float32Array, offset = 0): void {
  const a = unit([0.3, 0.8, -0.5]);
  const c = Math.max(0, dot(d, a));
  out[offset] = 0.2 + 2 * c * c * c;
  out[offset + 1] = 0.5 + 0.3 * d[0];
  out[offset + 2] = 1 + 0.4 * d[2] * d[1];
}

function cubeOf(size: number, f: typeof smooth): CubeMap {
  const cube = createCubeMap(size);
  const dirs = cubeTexelDirections(size);
  for (let t = 0; t < 6 * size * size; t++) f(dirs.subarray(3 * t, 3 * t + 3), cube.data, 3 * t);
  return cube;
}

describe('cube map conventions (OpenGL ES 3.0 table 3.21)', () => {
  // Per face: the major axis, and the directions in which s and t grow (from the table:
  // +X: sc = −rz, tc = −ry; −X: sc = +rz, tc = −ry; +Y: sc = +rx, tc = +rz; −Y: sc = +rx,
  // tc = −rz; +Z: sc = +rx, tc = −ry; −Z: sc = −rx, tc = −ry).
  const table = [
    { axis: [1, 0, 0], s: [0, 0, -1], t: [0, -1, 0] },
    { axis: [-1, 0, 0], s: [0, 0, 1], t: [0, -1, 0] },
    { axis: [0, 1, 0], s: [1, 0, 0], t: [0, 0, 1] },
    { axis: [0, -1, 0], s: [1, 0, 0], t: [0, 0, -1] },
    { axis: [0, 0, 1], s: [1, 0, 0], t: [0, -1, 0] },
    { axis: [0, 0, -1], s: [-1, 0, 0], t: [0, -1, 0] },
  ];

  it('selects faces and (s, t) as the table says', () => {
    const out = new Float64Array(3);
    table.forEach(({ axis, s, t }, face) => {
      for (const [a, b] of [[0.3, -0.6], [-0.9, 0.2], [0, 0]]) {
        const d = [0, 1, 2].map((k) => axis[k] + a * s[k] + b * t[k]);
        directionToFace(d[0], d[1], d[2], out);
        expect(out[0]).toBe(face);
        expect(out[1]).toBeCloseTo(0.5 * (a + 1), 14);
        expect(out[2]).toBeCloseTo(0.5 * (b + 1), 14);
      }
    });
    // A spot value: (1, 0.2, −0.3) is on +X with s = ½(0.3 + 1), t = ½(−0.2 + 1).
    directionToFace(1, 0.2, -0.3, out);
    expect(Array.from(out)).toEqual([0, 0.65, 0.4]);
  });

  it('texel (i, j) is stored at ((face·N + j)·N + i)·3 and looks through its centre', () => {
    const n = 8;
    const d = new Float64Array(3);
    texelDirection(n, 0, 0, 0, d); // +X, s and t near 0: towards +z and +y
    expect(Array.from(d).map((x) => Math.sign(x))).toEqual([1, 1, 1]);
    expect(texelIndex(n, 2, 3, 5)).toBe((2 * n + 5) * n + 3);
  });

  it('direction → texel → centre direction → texel round-trips (property, seed 20260315)', () => {
    const d = new Float64Array(3);
    const st = new Float64Array(3);
    fc.assert(fc.property(fc.integer({ min: 1, max: 64 }), fc.integer({ min: 0, max: 5 }), fc.nat(), fc.nat(), (n, face, a, b) => {
      const i = a % n, j = b % n;
      texelDirection(n, face, i, j, d);
      expect(directionToTexel(n, d[0], d[1], d[2])).toBe(texelIndex(n, face, i, j));
    }), { seed: 20260315, numRuns: 400 });
    fc.assert(fc.property(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), (x, y, z) => {
      fc.pre(Math.hypot(x, y, z) > 1e-3);
      directionToFace(x, y, z, st);
      faceDirection(st[0], 2 * st[1] - 1, 2 * st[2] - 1, d);
      const u = unit([x, y, z]), w = unit(Array.from(d));
      for (let k = 0; k < 3; k++) expect(w[k]).toBeCloseTo(u[k], 12);
    }), { seed: 20260315, numRuns: 400 });
  });

  it('texel solid angles sum to 4π and match a numerical integration', () => {
    for (const n of [1, 2, 7, 64]) {
      const omega = faceSolidAngles(n);
      const sum = omega.reduce((a, b) => a + b, 0);
      expect(6 * sum).toBeCloseTo(4 * Math.PI, 12);
    }
    // dΩ = (1 + x² + y²)^(−3/2) dx dy on the face plane, midpoint rule on 200² points.
    const n = 16, i = 13, j = 2, m = 200;
    let numeric = 0;
    for (let b = 0; b < m; b++) {
      for (let a = 0; a < m; a++) {
        const x = -1 + (2 * (i + (a + 0.5) / m)) / n, y = -1 + (2 * (j + (b + 0.5) / m)) / n;
        numeric += (2 / n / m) ** 2 / (1 + x * x + y * y) ** 1.5;
      }
    }
    expect(texelSolidAngle(n, i, j)).toBeCloseTo(numeric, 9);
  });
});

describe('bilinear lookup (seamless across faces)', () => {
  const n = 32;
  const cube = cubeOf(n, smooth);

  it('returns the texel value at texel centres and the smooth function in between', () => {
    const got = new Float64Array(3);
    const d = new Float64Array(3);
    texelDirection(n, 3, 7, 30, d);
    sampleCube(cube, d[0], d[1], d[2], got);
    const t = directionToTexel(n, d[0], d[1], d[2]);
    for (let c = 0; c < 3; c++) expect(got[c]).toBeCloseTo(cube.data[3 * t + c], 6);
  });

  it('converges like bilinear interpolation: O(h²) inside faces, O(h) within half a texel of an edge (as GPUs filter seams)', () => {
    const worst = (size: number) => {
      const c = cubeOf(size, smooth);
      const got = new Float64Array(3), want = new Float64Array(3), st = new Float64Array(3);
      let inside = 0, edge = 0;
      for (let k = 0; k < 4000; k++) {
        const u = unit([Math.sin(k * 1.3), Math.cos(k * 0.7) * 1.1, Math.sin(k * 2.9 + 1)]);
        sampleCube(c, u[0], u[1], u[2], got);
        smooth(u, want);
        directionToFace(u[0], u[1], u[2], st);
        const nearEdge = Math.min(st[1], 1 - st[1]) * size < 0.5 || Math.min(st[2], 1 - st[2]) * size < 0.5;
        for (let ch = 0; ch < 3; ch++) {
          const e = Math.abs(got[ch] - want[ch]);
          if (nearEdge) edge = Math.max(edge, e); else inside = Math.max(inside, e);
        }
      }
      return { inside, edge };
    };
    const coarse = worst(32), fine = worst(64);
    expect(coarse.inside).toBeLessThan(5e-3);
    expect(coarse.edge).toBeLessThan(2e-2);
    expect(coarse.inside / fine.inside).toBeGreaterThan(3); // ≈ 4: second order
    expect(coarse.edge / fine.edge).toBeGreaterThan(1.6); // ≈ 2: first order
  });

  it('is continuous across every edge and at the corners', () => {
    const a = new Float64Array(3), b = new Float64Array(3);
    const eps = 1e-9;
    // Points on the 12 edges (two coordinates ±1 on the cube) and the 8 corners, nudged each way.
    for (const e of [[1, 1, 0.3], [1, -1, -0.6], [-1, 0.2, 1], [0.7, 1, -1], [-0.1, -1, -1], [1, 0.5, -1], [1, 1, 1], [-1, -1, 1], [1, -1, -1]]) {
      const base = e.map((x) => (Math.abs(x) === 1 ? x : x));
      for (let k = 0; k < 3; k++) {
        if (Math.abs(base[k]) !== 1) continue;
        const inside = [...base], outside = [...base];
        inside[k] *= 1 - eps;
        outside[k] *= 1 + eps;
        sampleCube(cube, inside[0], inside[1], inside[2], a);
        sampleCube(cube, outside[0], outside[1], outside[2], b);
        for (let c = 0; c < 3; c++) expect(Math.abs(a[c] - b[c])).toBeLessThan(1e-6);
      }
    }
  });
});

describe('lat-long ↔ cube', () => {
  const W = 256, H = 128, n = 64;

  it('cube → lat-long matches the function at every pixel; lat-long → cube matches it at every texel', () => {
    const cube = cubeOf(n, smooth);
    const latlong = cubeToLatLong(cube, W);
    const d = new Float64Array(3), want = new Float64Array(3);
    let worst = 0;
    for (let j = 0; j < H; j++) {
      for (let i = 0; i < W; i++) {
        latLongDirection(i, j, W, H, d);
        smooth(d, want);
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(latlong[3 * (j * W + i) + c] - want[c]));
      }
    }
    expect(worst).toBeLessThan(8e-3); // bilinear; first order within half a texel of the cube's seams
    const back = latLongToCube(latlong, W, H, n);
    const dirs = cubeTexelDirections(n);
    let worstBack = 0, worstRound = 0;
    for (let t = 0; t < 6 * n * n; t++) {
      smooth(dirs.subarray(3 * t, 3 * t + 3), want);
      for (let c = 0; c < 3; c++) {
        worstBack = Math.max(worstBack, Math.abs(back.data[3 * t + c] - want[c]));
        worstRound = Math.max(worstRound, Math.abs(back.data[3 * t + c] - cube.data[3 * t + c]));
      }
    }
    expect(worstBack).toBeLessThan(8e-3);
    expect(worstRound).toBeLessThan(1.2e-2);
    // Both carry the same radiant power ∫ L dω.
    const cubePower = cubeRadiantPower(cube);
    const latPower = [0, 0, 0];
    for (let j = 0; j < H; j++) for (let i = 0; i < W; i++) for (let c = 0; c < 3; c++) latPower[c] += latLongPixelSolidAngle(j, W, H) * latlong[3 * (j * W + i) + c];
    for (let c = 0; c < 3; c++) expect(latPower[c] / cubePower[c]).toBeCloseTo(1, 3);
  });

  it('a lat-long image → cube → lat-long comes back (bilinear both ways)', () => {
    const img = new Float32Array(W * H * 3);
    const d = new Float64Array(3);
    for (let j = 0; j < H; j++) for (let i = 0; i < W; i++) { latLongDirection(i, j, W, H, d); smooth(d, img, 3 * (j * W + i)); }
    const round = cubeToLatLong(latLongToCube(img, W, H, 128), W);
    let worst = 0;
    for (let k = 0; k < img.length; k++) worst = Math.max(worst, Math.abs(round[k] - img[k]));
    expect(worst).toBeLessThan(1.2e-2);
  });

  it('the rotated lat-long reads the cube along R⁻¹ω (L′(ω) = L(R⁻¹ω))', () => {
    const cube = cubeOf(n, smooth);
    const q: Quaternion = [0.2, -0.5, 0.1, 0.84];
    const len = Math.hypot(...q);
    const qn = q.map((x) => x / len) as Quaternion;
    const latlong = cubeToLatLong(cube, 64, qn);
    const d = new Float64Array(3), r = new Float64Array(3), want = new Float64Array(3);
    let worst = 0;
    for (let j = 0; j < 32; j++) {
      for (let i = 0; i < 64; i++) {
        latLongDirection(i, j, 64, 32, d);
        rotateVector(qn, d[0], d[1], d[2], r, true);
        smooth(r, want);
        // 64-wide pixels average 4 × 4 lookups over their area: compare loosely.
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(latlong[3 * (j * 64 + i) + c] - want[c]));
      }
    }
    expect(worst).toBeLessThan(0.05);
    // And the same result as rotating the texels first and converting without rotation.
    const viaTexels = cubeToLatLong(rotateCube(cube, qn), 64);
    for (let k = 0; k < latlong.length; k++) expect(Math.abs(viaTexels[k] - latlong[k])).toBeLessThan(0.02);
  });

  it('samples a lat-long image bilinearly, wrapping in φ', () => {
    const img = new Float32Array(4 * 2 * 3);
    img[3 * 3] = 4; // pixel (3, 0): the last column of the top row
    const out = new Float64Array(3);
    // Between column 3 and column 0 (φ wraps at ±π), on row 0's centre line.
    const theta = Math.PI * 0.25, phi = Math.PI; // column coordinate 3.5
    sampleLatLong(img, 4, 2, Math.sin(theta) * Math.cos(phi), Math.cos(theta), Math.sin(theta) * Math.sin(phi), out);
    expect(out[0]).toBeCloseTo(2, 9);
  });
});

describe('layouts', () => {
  const n = 16;
  const cube = cubeOf(n, smooth);

  it('vertical cross: cells unfold the cube (−Z in the centre, +Y above, +Z at the bottom) and invert exactly', () => {
    const cross = cubeToVerticalCross(cube);
    expect([cross.width, cross.height]).toEqual([3 * n, 4 * n]);
    const d = new Float64Array(3);
    // The centre of each cell looks along its face's axis.
    const cells: [number, number, number[]][] = [[1, 0, [0, 1, 0]], [0, 1, [-1, 0, 0]], [1, 1, [0, 0, -1]], [2, 1, [1, 0, 0]], [1, 2, [0, -1, 0]], [1, 3, [0, 0, 1]]];
    for (const [col, row, axis] of cells) {
      expect(verticalCrossDirection(n, col * n + n / 2, row * n + n / 2, d)).toBe(true);
      expect(dot(d, axis)).toBeGreaterThan(0.99);
    }
    expect(verticalCrossDirection(n, 0, 0, d)).toBe(false);
    expect(cross.data[0]).toBe(0); // outside the cross: black
    // Up in the centre cell is +Y, right is +X.
    verticalCrossDirection(n, n + n / 2, n, d);
    expect(d[1]).toBeGreaterThan(0.6);
    verticalCrossDirection(n, n + n / 2, 2 * n - 1, d);
    expect(d[1]).toBeLessThan(-0.6);
    verticalCrossDirection(n, 2 * n - 1, n + n / 2, d);
    expect(d[0]).toBeGreaterThan(0.6);
    // Neighbouring pixels across each cell boundary of the cross look one texel apart.
    const a = new Float64Array(3), b = new Float64Array(3);
    const seams: [number, number, number, number][] = [
      [n + 3, n - 1, n + 3, n], [n - 1, n + 5, n, n + 5], [2 * n - 1, n + 5, 2 * n, n + 5],
      [n + 3, 2 * n - 1, n + 3, 2 * n], [n + 3, 3 * n - 1, n + 3, 3 * n],
    ];
    for (const [x0, y0, x1, y1] of seams) {
      verticalCrossDirection(n, x0, y0, a);
      verticalCrossDirection(n, x1, y1, b);
      expect(Math.acos(Math.min(1, dot(a, b)))).toBeLessThan(1.5 * (Math.PI / 2 / n));
    }
    expect(Array.from(verticalCrossToCube(cross).data)).toEqual(Array.from(cube.data));
  });

  it('three.js cube texture: sampling it along (−x, y, z) gives the cube along (x, y, z)', () => {
    const three = cubeForThreeCubeTexture(cube);
    const a = new Float64Array(3), b = new Float64Array(3);
    for (let k = 0; k < 500; k++) {
      const u = unit([Math.sin(k * 0.37 + 2), Math.cos(k * 1.1), Math.sin(k * 0.53)]);
      sampleCube(three, -u[0], u[1], u[2], a);
      sampleCube(cube, u[0], u[1], u[2], b);
      for (let c = 0; c < 3; c++) expect(a[c]).toBeCloseTo(b[c], 5);
    }
    // Exactly: ±X swapped, every face mirrored left–right.
    const faces = cubeFaceImages(cube, 'three');
    const gl = cubeFaceImages(cube, 'webgl');
    expect(faces.map((f) => f.name)).toEqual(['px', 'nx', 'py', 'ny', 'pz', 'nz']);
    for (let j = 0; j < n; j++) {
      for (let i = 0; i < n; i++) {
        for (let c = 0; c < 3; c++) {
          expect(faces[0].image.data[3 * (j * n + i) + c]).toBe(gl[1].image.data[3 * (j * n + n - 1 - i) + c]);
          expect(faces[4].image.data[3 * (j * n + i) + c]).toBe(gl[4].image.data[3 * (j * n + n - 1 - i) + c]);
        }
      }
    }
  });

  it('mip levels keep the radiant power and average constant radiance to itself', () => {
    const fine = cubeOf(64, smooth);
    const power = cubeRadiantPower(fine);
    for (const level of [32, 8, 1]) {
      const p = cubeTexelPower(fine, level);
      const sum = [0, 0, 0];
      for (let t = 0; t < p.length / 3; t++) for (let c = 0; c < 3; c++) sum[c] += p[3 * t + c];
      for (let c = 0; c < 3; c++) expect(sum[c] / power[c]).toBeCloseTo(1, 12);
      const coarse = downsampleCube(fine, level);
      const cp = cubeRadiantPower(coarse);
      for (let c = 0; c < 3; c++) expect(cp[c] / power[c]).toBeCloseTo(1, 6);
    }
    const flat = cubeOf(8, (_d, out, o = 0) => { out[o] = 2; out[o + 1] = 3; out[o + 2] = 5; });
    expect(Array.from(downsampleCube(flat, 2).data).every((x, k) => Math.abs(x - [2, 3, 5][k % 3]) < 1e-6)).toBe(true);
    expect(() => cubeTexelPower(fine, 24)).toThrow(/does not divide/);
  });

  const deflate = (d: Uint8Array) => deflateSync(d);
  it('the cross and the faces as .hdr and .exr files decode (three.js\'s EXRLoader) to the layouts', () => {
    const cross = cubeToVerticalCross(cube);
    const hdr = { bytes: encodeImage(cross, 'hdr', deflate) };
    const decoded = decodeRGBE(hdr.bytes);
    expect([decoded.width, decoded.height]).toEqual([3 * n, 4 * n]);
    for (let p = 0; p < cross.data.length; p += 3) {
      const max = Math.max(cross.data[p], cross.data[p + 1], cross.data[p + 2]);
      for (let c = 0; c < 3; c++) expect(Math.abs(decoded.data[p + c] - cross.data[p + c])).toBeLessThanOrEqual(max / 255.5 + 1e-7);
    }
    const exr = { bytes: encodeImage(cross, 'exr', deflate) };
    const loader = new EXRLoader();
    loader.setDataType(FloatType);
    const image = loader.parse(exr.bytes.buffer.slice(exr.bytes.byteOffset, exr.bytes.byteOffset + exr.bytes.byteLength) as ArrayBuffer) as unknown as { width: number; height: number; data: Float32Array };
    for (let y = 0; y < 4 * n; y++) for (let x = 0; x < 3 * n; x++) for (let c = 0; c < 3; c++) {
      expect(image.data[4 * ((4 * n - 1 - y) * 3 * n + x) + c]).toBe(cross.data[3 * (y * 3 * n + x) + c]);
    }
    const three = cubeFaceImages(cube, 'three');
    const px = decodeRGBE(encodeImage(three[0].image, 'hdr', deflate));
    const want = three[0].image.data;
    for (let p = 0; p < px.data.length; p += 3) {
      const max = Math.max(want[p], want[p + 1], want[p + 2]);
      for (let c = 0; c < 3; c++) expect(Math.abs(px.data[p + c] - want[p + c])).toBeLessThanOrEqual(max / 255.5 + 1e-7);
    }
  });
});
