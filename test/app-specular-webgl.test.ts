// The prefilter shader the viewport runs (specularShading.glsl.ts), on a real WebGL 2 (headless
// Chromium, ANGLE on SwiftShader): rendered into the faces of a half-float cube, read back, it
// must equal prefilterCube (the core's P at texel centres) — same faces, same texel orientation
// (window row j = texel row t), same lobe — for Phong and GGX. Also prints the GPU time.

import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { chromium, type Browser } from 'playwright-core';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { SpecularDesign } from '../src/core/specular/SpecularDesign.ts';
import type { SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import { prefilterCube } from '../src/core/specular/specularSources.ts';
import { lobeBandFactors, type GlossySH } from '../src/core/specular/lobeBandFactors.ts';
import { lobeKernel } from '../src/core/specular/specularLobe.ts';
import { defaultLighting } from '../src/core/design/shading.ts';
import { lobeUniforms, packSources, prefilterFragmentShader, prefilterVertexShader } from '../src/render/specularShading.glsl.ts';

import { CHROMIUM, requireChromium } from './requiredTool.ts';
const SIZE = 32;

function lighting(material: SpecularMaterial) {
  const sphere = icosphere(3);
  const eye = [0.5, 1, 4];
  const l = Math.hypot(...eye);
  const vertices: number[] = [];
  for (let v = 0; v < sphere.positions.length / 3; v++) {
    const p = sphere.positions.subarray(3 * v, 3 * v + 3);
    if ((p[0] * eye[0] + p[1] * eye[1] + p[2] * eye[2]) / (l * Math.hypot(p[0], p[1], p[2])) > Math.cos(0.35)) vertices.push(v);
  }
  const design = new SpecularDesign(sphere, material);
  design.setStrokes([{ id: 'h', kind: 'specular', color: [2, 1, 0.5], eye: [0.5, 1, 4], vertices }]);
  return design.solve([0, 0, 0, 1]);
}

describe('prefilter shader on WebGL 2 (Chromium, SwiftShader)', () => {
  let browser: Browser;
  beforeAll(async () => {
    requireChromium();
    browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
  }, 60_000);
  afterAll(async () => { await browser?.close(); });

  // The SH part's sheen of a coupled design (SpecularLighting.glossy): the default light seen
  // through the lobe, 3 bands.
  const sheen = (material: SpecularMaterial): GlossySH => {
    const { bands, coefficients } = defaultLighting(), factors = lobeBandFactors(lobeKernel(material), bands);
    const glossy = new Float64Array(coefficients.length);
    for (let l = 0; l < bands; l++) for (let i = l * l; i < (l + 1) * (l + 1); i++) for (let c = 0; c < 3; c++) glossy[3 * i + c] = factors[l] * coefficients[3 * i + c];
    return { bands, coefficients: glossy };
  };
  for (const [material, withSheen] of [
    [{ model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] }, false],
    [{ model: 'ggx', roughness: 0.4, specular: [0.5, 0.5, 0.5] }, false],
    [{ model: 'ggx', roughness: 0.4, specular: [0.5, 0.5, 0.5] }, true],
  ] as [SpecularMaterial, boolean][]) {
    it(`${material.model}${withSheen ? ' with an SH part\'s sheen' : ''}: the GPU prefilter equals prefilterCube on all six faces`, async () => {
      const light = lighting(material);
      const glossy = withSheen ? sheen(material) : undefined;
      const expected = prefilterCube(light.sources, material, SIZE, glossy);
      const glossyUniform = new Float32Array(3 * 64);
      if (glossy) glossyUniform.set(glossy.coefficients);
      const packed = packSources(light.sources);
      const u = lobeUniforms(material);
      const page = await browser.newPage();
      try {
        const result = await page.evaluate(({ vs, fs, packed, u, size, count, glossy, glossyCount }) => {
          const gl = document.createElement('canvas').getContext('webgl2')!;
          if (!gl.getExtension('EXT_color_buffer_float')) return null;
          const compile = (type: number, src: string) => {
            const s = gl.createShader(type)!;
            gl.shaderSource(s, src);
            gl.compileShader(s);
            if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s) ?? 'shader');
            return s;
          };
          const program = gl.createProgram()!;
          gl.attachShader(program, compile(gl.VERTEX_SHADER, `#version 300 es\nin vec3 position;\n${vs}`));
          gl.attachShader(program, compile(gl.FRAGMENT_SHADER, `#version 300 es\n${fs}`));
          gl.linkProgram(program);
          if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(program) ?? 'link');
          gl.useProgram(program);
          const sources = gl.createTexture();
          gl.activeTexture(gl.TEXTURE0);
          gl.bindTexture(gl.TEXTURE_2D, sources);
          gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, packed.width, packed.height, 0, gl.RGBA, gl.FLOAT, new Float32Array(packed.data));
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
          const loc = (name: string) => gl.getUniformLocation(program, name);
          gl.uniform1i(loc('uSources'), 0);
          gl.uniform1i(loc('uSourceCount'), count);
          gl.uniform1i(loc('uSourceWidth'), packed.width);
          gl.uniform1f(loc('uFaceSize'), size);
          gl.uniform1i(loc('uLobeModel'), u.model);
          gl.uniform1f(loc('uLobeExponent'), u.exponent);
          gl.uniform1f(loc('uLobeScale'), u.scale);
          gl.uniform1f(loc('uLobeHalf'), u.half);
          gl.uniform1fv(loc('uViewScale[0]'), new Float32Array(u.viewTable));
          gl.uniform3fv(loc('uGlossy[0]'), new Float32Array(glossy));
          gl.uniform1i(loc('uGlossyCount'), glossyCount);
          const cube = gl.createTexture();
          gl.bindTexture(gl.TEXTURE_CUBE_MAP, cube);
          gl.texStorage2D(gl.TEXTURE_CUBE_MAP, 1, gl.RGBA16F, size, size);
          const fb = gl.createFramebuffer();
          gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
          const buffer = gl.createBuffer();
          gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
          // The two triangles of three's PlaneGeometry(2, 2), as position.xy.
          gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, 1, 0, -1, -1, 0, 1, 1, 0, -1, -1, 0, 1, -1, 0, 1, 1, 0]), gl.STATIC_DRAW);
          const at = gl.getAttribLocation(program, 'position');
          gl.enableVertexAttribArray(at);
          gl.vertexAttribPointer(at, 3, gl.FLOAT, false, 0, 0);
          gl.viewport(0, 0, size, size);
          const faces: number[][] = [];
          const started = performance.now();
          for (let f = 0; f < 6; f++) {
            gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, cube, 0);
            gl.uniform1i(loc('uFace'), f);
            gl.drawArrays(gl.TRIANGLES, 0, 6);
            const out = new Float32Array(4 * size * size);
            gl.readPixels(0, 0, size, size, gl.RGBA, gl.FLOAT, out);
            faces.push(Array.from(out));
          }
          return { faces, ms: performance.now() - started };
        }, { vs: prefilterVertexShader, fs: prefilterFragmentShader, packed: { ...packed, data: Array.from(packed.data) }, u: { ...u, viewTable: Array.from(u.viewTable) }, size: SIZE, count: light.sources.count, glossy: Array.from(glossyUniform), glossyCount: glossy ? glossy.bands * glossy.bands : 0 });
        expect(result, 'WebGL 2 with EXT_color_buffer_float').not.toBeNull();
        let peak = 0, worst = 0;
        for (let f = 0; f < 6; f++) {
          for (let t = 0; t < SIZE * SIZE; t++) {
            for (let c = 0; c < 3; c++) {
              const want = expected.data[3 * (f * SIZE * SIZE + t) + c];
              peak = Math.max(peak, want);
              worst = Math.max(worst, Math.abs(result!.faces[f][4 * t + c] - want));
            }
          }
        }
        console.log(`${material.model}${withSheen ? ' + sheen' : ''}: ${light.sources.count} sources, 6 × ${SIZE}² texels in ${result!.ms.toFixed(0)} ms (incl. read-back); worst ${(100 * worst / peak).toFixed(3)} % of peak ${peak.toFixed(2)}`);
        expect(peak).toBeGreaterThan(0.5);
        expect(worst / peak).toBeLessThan(2e-3); // half-float storage: 2⁻¹¹ relative
      } finally {
        await page.close();
      }
    }, 60_000);
  }
});
