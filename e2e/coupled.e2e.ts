// One environment for both brushes (the default, src/core/design/coupledSolve.ts), painted as an
// artist paints: a warm diffuse stroke, then a white highlight. Drawn without the highlight the
// warm place shows its painted colour — the highlight's lights, which light it too, are in the
// solve; seen from where it was painted the highlight is the diffuse shading plus the painted
// radiance; and the exported environment.hdr is the one light: lighting.json is its SH projection
// (the SH part and the lights), diffuse.hdr + specular.hdr its two parts.
import { readFileSync } from 'node:fs';
import { describe, expect, test } from 'vitest';
import type { Download, Page } from 'playwright-core';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { projectLatLong } from '../src/core/sh/latlong.ts';
import { linearToSrgb, srgbToLinear } from '../src/core/color/colorPick.ts';
import {
  channelDistance, cornerSquare, diffusePixelsAt, drag, frames, line, modelBox, pickColor, pixelsAt, screenshot, solveCount,
  viewportGrid, waitForSolves, withApp, type RGB,
} from './harness.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

const EXPOSURE = -2; // display gain 1/4, so diffuse + highlight stays below white
const PAINTED = 2; // white at Brush intensity 0.5 under −2 EV

async function setExposure(value: number): Promise<void> {
  await page.getByLabel('Exposure').evaluate((el, value) => {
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
    const downloads: Download[] = [];
    page.on('download', (d) => downloads.push(d));
    await page.getByRole('button', { name: 'Export environment' }).click();
    await expect.poll(() => downloads.length).toBe(4);
    page.removeAllListeners('download');
    const read = async (name: string) => readFileSync((await downloads.find((d) => d.suggestedFilename() === name)!.path())!);
    const environment = decodeRGBE(await read('environment.hdr'));
    const sh = decodeRGBE(await read('diffuse.hdr')), lights = decodeRGBE(await read('specular.hdr'));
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
    const lighting = JSON.parse((await read('lighting.json')).toString('utf8')) as { bands: number; coefficients: number[][] };
    const projected = projectLatLong(environment.data, environment.width, environment.height, lighting.bands);
    let worst = 0, size = 0;
    lighting.coefficients.forEach((row, i) => row.forEach((c, ch) => { worst = Math.max(worst, Math.abs(c - projected[3 * i + ch])); size = Math.max(size, Math.abs(c)); }));
    console.log(`lighting.json vs the SH projection of environment.hdr: within ${(100 * worst / size).toFixed(2)}% of the largest coefficient`);
    expect(worst / size).toBeLessThan(0.03);
  });
});
