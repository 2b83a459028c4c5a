// One environment for both brushes (the default, src/core/design/coupledSolve.ts), painted as an
// artist paints: a warm diffuse stroke, then a white highlight. Drawn without the highlight the
// warm place shows its painted colour — the highlight's lights, which light it too, are in the
// solve; seen from where it was painted the highlight is the diffuse shading plus the painted
// radiance; and the exported environment.hdr is the one light: lighting.json is its SH projection
// (the SH part and the lights), diffuse.hdr + specular.hdr its two parts.
import { describe, expect, test } from 'vitest';
import type { Page } from 'playwright-core';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { projectLatLong } from '../src/core/sh/latlong.ts';
import { evalSH } from '../src/core/sh/basis.ts';
import { linearToSrgb, srgbToLinear } from '../src/core/color/colorPick.ts';
import {
  channelDistance, cornerSquare, diffusePixelsAt, drag, exportEnvironment, frames, line, modelBox, pickColor, pixelsAt, screenshot, solveCount,
  viewportGrid, waitForSolves, withApp, type RGB,
} from './harness.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

const EXPOSURE = -2; // display gain 1/4, so diffuse + highlight stays below white
const PAINTED = 2; // white at Brush intensity 0.5 under −2 EV

async function setExposure(value: number): Promise<void> {
  await page.getByLabel('Exposure', { exact: true }).evaluate((el, value) => {
    (el as HTMLInputElement).value = String(value);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, value);
  await frames(page);
}

describe('one environment for the diffuse and the specular brush', () => {
  let at: (fx: number, fy: number) => [number, number];
  let warmPath: [number, number][];

  test('a warm stroke, then a highlight: the warm place keeps its colour, the highlight is diffuse + paint', async () => {
    expect(await page.getByRole('checkbox', { name: 'One environment' }).isChecked()).toBe(true);
    const box = modelBox(await viewportGrid(page), await cornerSquare(page));
    at = (fx, fy) => [box.x + fx * box.w, box.y + fy * box.h];
    await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
    // Along the belly, facing down and forward: out of the way of the light a highlight on the
    // back asks for (a place that light shines on cannot stay saturated orange under it).
    warmPath = line(at(0.45, 0.88), at(0.75, 0.86), 14);
    await pickColor(page, 'Brush color', '#c08040');
    let solves = await solveCount(page);
    await drag(page, warmPath);
    await waitForSolves(page, solves + 1);
    const warm: RGB = [0xc0, 0x80, 0x40];
    const warmBefore = await diffusePixelsAt(page, warmPath.slice(2, -2));

    // The highlight, at −2 EV, on the back.
    await setExposure(EXPOSURE);
    const highlightPath = line(at(0.4, 0.42), at(0.54, 0.41), 9), inner = highlightPath.slice(2, -2);
    await page.getByLabel('Brush radius').evaluate((el) => {
      (el as HTMLInputElement).value = '2';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await page.keyboard.press('s');
    await pickColor(page, 'Brush color', '#ffffff');
    await page.getByLabel('Brush intensity', { exact: true }).fill('0.5');
    await page.getByLabel('Brush intensity', { exact: true }).dispatchEvent('change');
    solves = await solveCount(page);
    await drag(page, highlightPath);
    await waitForSolves(page, solves + 1);
    await frames(page);
    await screenshot(page, '41-coupled-highlight');

    // From the painting eye: each highlight pixel is its diffuse shading (drawn without the
    // highlight) plus the painted radiance, in display space.
    const diffuse = await diffusePixelsAt(page, inner);
    const shown = await pixelsAt(page, inner);
    const expected = diffuse.map((d) => d.map((b) => 255 * linearToSrgb(srgbToLinear(b / 255) + 2 ** EXPOSURE * PAINTED)) as RGB);
    const off = shown.map((p, k) => channelDistance(p, expected[k]));
    console.log(`coupled highlight: ${JSON.stringify(diffuse)} + ${PAINTED} → ${JSON.stringify(shown)}; within ${Math.max(...off).toFixed(1)}/255 of diffuse + paint`);
    shown.forEach((p, k) => expect(Math.max(...p) - Math.max(...diffuse[k])).toBeGreaterThan(40)); // it is there
    expect(Math.max(...off)).toBeLessThanOrEqual(8);

    // The warm place, back at 0 EV and drawn without the sheen, is still the painted colour: the
    // highlight's lights light it too, and the solve took that off the SH part.
    await setExposure(0);
    const warmAfter = await diffusePixelsAt(page, warmPath.slice(2, -2));
    const warmOff = warmAfter.map((p) => channelDistance(p, warm));
    console.log(`warm stroke: before the highlight within ${Math.max(...warmBefore.map((p) => channelDistance(p, warm)))}/255, after it ${Math.max(...warmOff)}/255 of #c08040`);
    expect(Math.max(...warmOff), `warm pixels ${JSON.stringify(warmAfter)}`).toBeLessThanOrEqual(16);
    expect(errors).toEqual([]);
  });

  test('Export environment: environment.hdr = diffuse.hdr + specular.hdr, and lighting.json is its SH projection', async () => {
    const { files } = await exportEnvironment(page);
    const environment = decodeRGBE(files['environment.hdr']);
    const sh = decodeRGBE(files['diffuse.hdr']), lights = decodeRGBE(files['specular.hdr']);
    let sumWorst = 0, lightPeak = 0, mean = 0;
    for (let p = 0; p < environment.data.length; p += 3) {
      // RGBE keeps each channel to 1/256 of its pixel's brightest one.
      const peak = Math.max(...[0, 1, 2].map((c) => Math.max(environment.data[p + c], sh.data[p + c] + lights.data[p + c])), 1e-9);
      for (let c = 0; c < 3; c++) {
        sumWorst = Math.max(sumWorst, Math.abs(environment.data[p + c] - sh.data[p + c] - lights.data[p + c]) / peak);
        lightPeak = Math.max(lightPeak, lights.data[p + c]);
        mean += environment.data[p + c] / environment.data.length;
      }
    }
    expect(lightPeak).toBeGreaterThan(10 * mean); // the highlight's lights are in the map
    // Each file rounds on its own (RGBE: 1/256 of a pixel's brightest channel), and where the SH
    // part dips a hair below 0 between its constraint directions diffuse.hdr holds 0 there.
    expect(sumWorst).toBeLessThan(0.02);
    // lighting.json: the SH of all of the environment's light (what an SH-lit engine should use).
    const lighting = JSON.parse(new TextDecoder().decode(files['lighting.json'])) as { bands: number; coefficients: number[][] };
    const projected = projectLatLong(environment.data, environment.width, environment.height, lighting.bands);
    let worst = 0, size = 0;
    lighting.coefficients.forEach((row, i) => row.forEach((c, ch) => { worst = Math.max(worst, Math.abs(c - projected[3 * i + ch])); size = Math.max(size, Math.abs(c)); }));
    console.log(`lighting.json vs the SH projection of environment.hdr: within ${(100 * worst / size).toFixed(2)}% of the largest coefficient`);
    expect(worst / size).toBeLessThan(0.03);

    // lighting.glsl compiles in the browser's WebGL2 and gives, on the GPU, the radiance and the
    // irradiance (Σ Âₗ cᵢ Yᵢ) of lighting.json's first 3 bands.
    const glsl = new TextDecoder().decode(files['lighting.glsl']);
    const directions = [[0, 1, 0], [0.6, 0, 0.8], [-0.48, 0.6, -0.64], [0, -1, 0]];
    const gpu = await page.evaluate(({ glsl, directions }) => {
      const gl = document.createElement('canvas').getContext('webgl2')!;
      if (!gl.getExtension('EXT_color_buffer_float')) return { error: 'no EXT_color_buffer_float' };
      const shader = (type: number, source: string) => {
        const s = gl.createShader(type)!;
        gl.shaderSource(s, source);
        gl.compileShader(s);
        if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s) ?? 'compile failed');
        return s;
      };
      const program = gl.createProgram()!;
      gl.attachShader(program, shader(gl.VERTEX_SHADER, '#version 300 es\nvoid main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); gl_PointSize = 1.0; }'));
      gl.attachShader(program, shader(gl.FRAGMENT_SHADER, `#version 300 es\nprecision highp float;\n${glsl}\nuniform vec3 uDirection; uniform int uIrradiance; out vec4 colour;\n` +
        'void main() { colour = vec4(uIrradiance == 1 ? ibIrradiance(uDirection) : ibRadiance(uDirection), 1.0); }'));
      gl.linkProgram(program);
      if (!gl.getProgramParameter(program, gl.LINK_STATUS)) return { error: gl.getProgramInfoLog(program) };
      const texture = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, texture);
      gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, 1, 1);
      gl.bindFramebuffer(gl.FRAMEBUFFER, gl.createFramebuffer());
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
      gl.viewport(0, 0, 1, 1);
      gl.useProgram(program);
      const out: number[][] = [];
      for (const irradiance of [0, 1]) {
        for (const d of directions) {
          gl.uniform3fv(gl.getUniformLocation(program, 'uDirection'), d);
          gl.uniform1i(gl.getUniformLocation(program, 'uIrradiance'), irradiance);
          gl.drawArrays(gl.POINTS, 0, 1);
          const pixel = new Float32Array(4);
          gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.FLOAT, pixel);
          out.push(Array.from(pixel.slice(0, 3)));
        }
      }
      return { out };
    }, { glsl, directions });
    expect(gpu.error).toBeUndefined();
    const cosineLobe = [Math.PI, (2 * Math.PI) / 3, Math.PI / 4];
    directions.forEach((d, k) => {
      const basis = new Float64Array(9);
      evalSH(3, d[0], d[1], d[2], basis);
      for (let c = 0; c < 3; c++) {
        let radiance = 0, irradiance = 0;
        for (let i = 0; i < Math.min(9, lighting.coefficients.length); i++) {
          radiance += basis[i] * lighting.coefficients[i][c];
          irradiance += cosineLobe[Math.floor(Math.sqrt(i))] * basis[i] * lighting.coefficients[i][c];
        }
        expect(Math.abs(gpu.out![k][c] - radiance)).toBeLessThan(1e-4 * Math.max(1, Math.abs(radiance)));
        expect(Math.abs(gpu.out![directions.length + k][c] - irradiance)).toBeLessThan(1e-4 * Math.max(1, Math.abs(irradiance)));
      }
    });
  });
});
