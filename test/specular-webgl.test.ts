// The cube map layout against a real WebGL 2 implementation (headless Chromium, ANGLE on
// SwiftShader): faces uploaded exactly as CubeMap.ts stores them, sampled by direction in a
// shader, must give the texel directionToTexel names (NEAREST) and what sampleCube computes
// (LINEAR, seamless filtering) — so the viewport can upload the cube as it is.

import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { chromium, type Browser } from 'playwright-core';
import { createCubeMap, directionToFace, directionToTexel, faceOffset } from '../src/core/specular/CubeMap.ts';
import { sampleCube } from '../src/core/specular/cubeSampling.ts';

import { CHROMIUM, requireChromium } from './requiredTool.ts';
const N = 8;

// Texel values: distinct per texel and exactly representable as halves (k/64 + face).
const cube = createCubeMap(N);
for (let t = 0; t < 6 * N * N; t++) {
  const f = Math.floor(t / (N * N)), rem = t % (N * N);
  cube.data[3 * t] = f;
  cube.data[3 * t + 1] = (rem % N) / 8;
  cube.data[3 * t + 2] = Math.floor(rem / N) / 8;
}

function directions(count: number, seed: number): number[] {
  const out: number[] = [];
  let a = seed;
  const random = () => { a = (a * 1103515245 + 12345) >>> 0; return a / 4294967296; };
  while (out.length < 3 * count) {
    const x = 2 * random() - 1, y = 2 * random() - 1, z = 2 * random() - 1;
    const l = Math.hypot(x, y, z);
    if (l > 0.2 && l <= 1) out.push(x / l, y / l, z / l);
  }
  return out;
}

/** Samples the cube along each direction on the GPU; returns RGB per direction (or null without WebGL 2 float support). */
async function gpuSample(browser: Browser, dirs: number[], filter: 'NEAREST' | 'LINEAR'): Promise<number[] | null> {
  const page = await browser.newPage();
  try {
    const faces = Array.from({ length: 6 }, (_, f) => Array.from(cube.data.subarray(faceOffset(N, f), faceOffset(N, f + 1))));
    return await page.evaluate(({ faces, dirs, size, filter }) => {
      const canvas = document.createElement('canvas');
      const gl = canvas.getContext('webgl2');
      if (!gl || !gl.getExtension('EXT_color_buffer_float')) return null;
      const count = dirs.length / 3;
      const tex = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, tex);
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
      for (let f = 0; f < 6; f++) {
        gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, gl.RGB16F, size, size, 0, gl.RGB, gl.FLOAT, new Float32Array(faces[f]));
      }
      const mode = filter === 'NEAREST' ? gl.NEAREST : gl.LINEAR;
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, mode);
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, mode);
      // Directions as a count × 1 float texture.
      const dirTex = gl.createTexture();
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_2D, dirTex);
      const rgba = new Float32Array(4 * count);
      for (let k = 0; k < count; k++) rgba.set([dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2], 0], 4 * k);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, count, 1, 0, gl.RGBA, gl.FLOAT, rgba);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      const target = gl.createTexture();
      gl.activeTexture(gl.TEXTURE2);
      gl.bindTexture(gl.TEXTURE_2D, target);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, count, 1, 0, gl.RGBA, gl.FLOAT, null);
      const fb = gl.createFramebuffer();
      gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
      const compile = (type: number, src: string) => { const s = gl.createShader(type)!; gl.shaderSource(s, src); gl.compileShader(s); if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s) ?? 'shader'); return s; };
      const program = gl.createProgram()!;
      gl.attachShader(program, compile(gl.VERTEX_SHADER, `#version 300 es
        in vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }`));
      gl.attachShader(program, compile(gl.FRAGMENT_SHADER, `#version 300 es
        precision highp float;
        uniform samplerCube uCube; uniform sampler2D uDirs; out vec4 color;
        void main() { vec3 d = texelFetch(uDirs, ivec2(int(gl_FragCoord.x), 0), 0).xyz; color = vec4(texture(uCube, d).rgb, 1.0); }`));
      gl.linkProgram(program);
      gl.useProgram(program);
      gl.uniform1i(gl.getUniformLocation(program, 'uCube'), 0);
      gl.uniform1i(gl.getUniformLocation(program, 'uDirs'), 1);
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 3, -1, -1, 3]), gl.STATIC_DRAW);
      const loc = gl.getAttribLocation(program, 'p');
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, 2, gl.FLOAT, false, 0, 0);
      gl.viewport(0, 0, count, 1);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, tex);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      const out = new Float32Array(4 * count);
      gl.readPixels(0, 0, count, 1, gl.RGBA, gl.FLOAT, out);
      const rgb: number[] = [];
      for (let k = 0; k < count; k++) rgb.push(out[4 * k], out[4 * k + 1], out[4 * k + 2]);
      return rgb;
    }, { faces, dirs, size: N, filter });
  } finally {
    await page.close();
  }
}

describe('cube map on WebGL 2 (Chromium, SwiftShader)', () => {
  let browser: Browser;
  beforeAll(async () => {
    requireChromium();
    browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
  }, 60_000);
  afterAll(async () => { await browser?.close(); });

  it('NEAREST: the GPU reads the texel directionToTexel names, on every face', async () => {
    const dirs = directions(400, 12345);
    const gpu = await gpuSample(browser, dirs, 'NEAREST');
    expect(gpu, 'WebGL 2 with EXT_color_buffer_float').not.toBeNull();
    const st = new Float64Array(3);
    const faces = new Set<number>();
    let checked = 0;
    for (let k = 0; k < dirs.length / 3; k++) {
      const [x, y, z] = dirs.slice(3 * k, 3 * k + 3);
      directionToFace(x, y, z, st);
      // Skip directions within 1% of a texel boundary, where rounding may pick either texel.
      const fu = (st[1] * N) % 1, fv = (st[2] * N) % 1;
      if (Math.min(fu, 1 - fu, fv, 1 - fv) < 0.01) continue;
      const t = directionToTexel(N, x, y, z);
      for (let c = 0; c < 3; c++) expect(gpu![3 * k + c]).toBe(cube.data[3 * t + c]);
      faces.add(st[0]);
      checked++;
    }
    expect(faces.size).toBe(6);
    expect(checked).toBeGreaterThan(350);
  }, 60_000);

  it('LINEAR: seamless GPU filtering matches sampleCube', async () => {
    const dirs = directions(400, 777);
    const gpu = await gpuSample(browser, dirs, 'LINEAR');
    expect(gpu).not.toBeNull();
    const cpu = new Float64Array(3);
    let worst = 0;
    for (let k = 0; k < dirs.length / 3; k++) {
      sampleCube(cube, dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2], cpu);
      // Channel 0 (the face number) jumps across edges, which the seam rule blends (corners:
      // the mean of the three texels there); G and B are the in-face coordinates.
      for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(gpu![3 * k + c] - cpu[c]));
    }
    // SwiftShader interpolates in float (2e-5 here); hardware with 8-bit filter fractions would
    // differ by up to 1/256 of the neighbouring texels' difference.
    expect(worst).toBeLessThan(1e-3);
  }, 60_000);
});
