// Paper Fig. 1d: the designed light rendered by a path tracer. Paint an orange stroke, turn on
// Path-traced preview, let samples gather: the painted places look as the real-time view shows
// them (within 10 % in linear radiance); orbiting returns to the real-time view, and the trace
// starts over once the view rests; Export image writes render.png and render.exr, read back here
// by OpenImageIO. Over a photograph the traced model sits on the plate and its shadow catcher as
// the real-time view draws them.
import { describe, expect, test } from 'vitest';
import type { Download, Page } from 'playwright-core';
import { linearToSrgb, srgbToLinear } from '../src/core/color/colorPick.ts';
import { readPixelsWithOiio } from '../test/environmentRenderer.ts';
import {
  BACKGROUND, channelDistance, cornerSquare, drag, frames, line, modelBox, pickColor, pixelsAt, screenshot, solveCount, viewportGrid, waitForSolves, type RGB, withApp,
} from './harness.ts';

let page: Page;
let errors: string[];
// (the transfer at the app's own 1,024 rays a vertex: at the tests' usual 64 its noise alone is ~10 %)
withApp((app) => ({ page, errors } = app), '?samples=1024');

/**
 * Samples per pixel the comparison waits for. At 16 a single pixel is within ±25 % of its mean
 * (p10–p90, measured): a 7 × 7 patch's mean at 32 within about ±3 %.
 */
const SAMPLES = 32;
/** A small window: Chromium's software GL traces about 0.3 Mpixel-samples a second here. */
const WINDOW = { width: 860, height: 600 };

const linear = (c: RGB) => c.map((v) => srgbToLinear(v / 255));

/** Mean linear colour of the 7 × 7 pixels around each point (CSS px apart ≈ device px here). */
async function patchMeans(points: readonly [number, number][]): Promise<number[][]> {
  const offsets = [-3, -2, -1, 0, 1, 2, 3];
  const size = offsets.length ** 2;
  const all: [number, number][] = points.flatMap(([x, y]) => offsets.flatMap((dy) => offsets.map((dx) => [x + dx, y + dy] as [number, number])));
  const pixels = (await pixelsAt(page, all)).map(linear);
  return points.map((_, k) => {
    const mean = [0, 0, 0];
    for (let j = 0; j < size; j++) for (let c = 0; c < 3; c++) mean[c] += pixels[size * k + j][c] / size;
    return mean;
  });
}

const tracedSamples = () => page.locator('#traced-readout').evaluate((el) => Number((el as HTMLElement).dataset.samples ?? 0));

describe('path-traced preview', () => {
  let painted: [number, number][] = [];

  test('the painted places path-trace within 10 % of the real-time view', async () => {
    await page.setViewportSize(WINDOW);
    await frames(page);
    const corner = await cornerSquare(page);
    const box = modelBox(await viewportGrid(page), corner);
    const at = (fx: number, fy: number): [number, number] => [box.x + fx * box.w, box.y + fy * box.h];
    const stroke = line(at(0.32, 0.45), at(0.62, 0.42), 14);
    // The diffuse shading alone (kₛ = 0): the tracer's GGX reflects more than the app's lobe at the
    // grazing angles the bunny's back is seen at (README, "Path-traced preview").
    await pickColor(page, 'Specular color', '#000000');
    await pickColor(page, 'Brush color', '#c08040'); // (no channel clipped on screen)
    const before = await solveCount(page);
    await drag(page, stroke);
    await waitForSolves(page, before + 1);
    await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
    await frames(page);
    painted = stroke.slice(2, -2);
    const realTime = await patchMeans(painted);
    await screenshot(page, '50-real-time');

    const started = Date.now();
    await page.getByRole('checkbox', { name: 'Path-traced preview' }).check();
    await expect.poll(tracedSamples, { timeout: 240_000, interval: 500 }).toBeGreaterThanOrEqual(SAMPLES);
    const seconds = (Date.now() - started) / 1000;
    const traced = await patchMeans(painted);
    await screenshot(page, '51-path-traced');
    // Channels the display resolves to better than 2 % (8-bit sRGB steps are ~1 % of 0.1).
    const ratios = traced.map((t, k) => t.map((v, c) => (realTime[k][c] > 0.1 ? v / realTime[k][c] : 1)));
    const worst = Math.max(...ratios.flat().map((r) => Math.abs(r - 1)));
    console.log(`path traced: ${await tracedSamples()} samples in ${seconds.toFixed(1)} s; traced / real-time at ${painted.length} painted places: ` +
      `${ratios.map((r) => r.map((x) => x.toFixed(3)).join('/')).join(', ')}; worst ${(100 * worst).toFixed(1)} %`);
    expect(worst).toBeLessThan(0.1);
    expect(errors).toEqual([]);
  }, 300_000);

  test('Export image: render.png is the preview as shown, render.exr its linear radiance (read by OpenImageIO)', async () => {
    const downloads: Download[] = [];
    page.on('download', (d) => downloads.push(d));
    // The trace goes on adding samples: the export is of a moment between these two looks.
    const middle = painted[Math.floor(painted.length / 2)];
    const before = (await patchMeans([middle]))[0];
    await page.getByRole('button', { name: 'Export image' }).click();
    const after = (await patchMeans([middle]))[0];
    await expect.poll(() => downloads.length, { timeout: 30_000 }).toBe(2);
    page.removeAllListeners('download');
    const file = async (name: string) => {
      const download = downloads.find((d) => d.suggestedFilename() === name);
      expect(download, name).toBeDefined();
      return (await download!.path())!;
    };
    const canvas = await page.getByLabel('Viewport').evaluate((c) => [(c as HTMLCanvasElement).width, (c as HTMLCanvasElement).height]);
    const rect = (await page.getByLabel('Viewport').boundingBox())!;
    // The 7 × 7 window patchMeans reads at the stroke's middle, in canvas pixels.
    const [px, py] = middle;
    const crop: [number, number, number, number] = [Math.floor(((px - rect.x) * canvas[0]) / rect.width) - 3, Math.floor(((py - rect.y) * canvas[1]) / rect.height) - 3, 7, 7];
    const png = readPixelsWithOiio(await file('render.png'), { crop, unassociatedAlpha: true });
    const exr = readPixelsWithOiio(await file('render.exr'), { crop });
    expect([png.channels, exr.channels]).toEqual([4, 3]);
    let worst = 0;
    for (let k = 0; k < 49; k++) {
      expect(png.values[4 * k + 3], 'alpha on the model').toBe(255);
      // (exposure 0: the PNG is the EXR through the sRGB transfer function, to the byte)
      for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(png.values[4 * k + c] - 255 * linearToSrgb(exr.values[3 * k + c])));
    }
    expect(worst).toBeLessThanOrEqual(0.5 + 1e-6);
    // The background is transparent in the PNG, black in the EXR (the corner at the top left).
    const background = readPixelsWithOiio(await file('render.png'), { crop: [0, 0, 1, 1], unassociatedAlpha: true });
    expect(background.values[3]).toBe(0);
    // And the files hold what the viewport shows there.
    const mean = [0, 1, 2].map((c) => Array.from({ length: 49 }, (_, k) => Math.min(1, exr.values[3 * k + c])).reduce((a, b) => a + b) / 49);
    console.log(`render.exr at the stroke's middle ${mean.map((x) => x.toFixed(4))}, the viewport before ${before.map((x) => x.toFixed(4))} and after ${after.map((x) => x.toFixed(4))}`);
    for (let c = 0; c < 3; c++) {
      if (before[c] <= 0.1) continue; // (8-bit steps: see the first test)
      expect(mean[c]).toBeGreaterThan(Math.min(before[c], after[c]) * 0.99);
      expect(mean[c]).toBeLessThan(Math.max(before[c], after[c]) * 1.01);
    }
    expect(await page.getByRole('status').textContent()).toMatch(/Exported render\.png and render\.exr \(\d+×\d+, \d+ samples per pixel\)/);
  });

  test('orbiting shows the real-time view; once the view rests the trace starts over from there', async () => {
    const rect = (await page.getByLabel('Viewport').boundingBox())!;
    const badge = page.locator('#traced-readout');
    await page.mouse.move(rect.x + rect.width * 0.2, rect.y + rect.height * 0.2);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(rect.x + rect.width * 0.3, rect.y + rect.height * 0.22, { steps: 5 });
    await expect.poll(() => badge.textContent()).toMatch(/Real-time view/);
    expect(await tracedSamples()).toBe(0);
    await screenshot(page, '52-orbiting-real-time');
    await page.mouse.up({ button: 'right' });
    await expect.poll(tracedSamples, { timeout: 60_000, interval: 250 }).toBeGreaterThanOrEqual(2);
    expect(await badge.textContent()).toMatch(/Path traced · \d+ samples/);
    // Off: the real-time view, and the badge goes.
    await page.keyboard.press('p');
    await expect.poll(() => badge.isHidden()).toBe(true);
    expect(await page.getByRole('checkbox', { name: 'Path-traced preview' }).isChecked()).toBe(false);
    expect(await page.getByRole('button', { name: 'Export image' }).isDisabled()).toBe(true);
    expect(errors).toEqual([]);
  });

  test('over a photograph: the plate and its shadow catcher around the traced model as in the real-time view', async () => {
    // A plate of one colour the lit model never shows, so that its pixels are told apart exactly.
    const plate: RGB = [150, 110, 170];
    const png = Buffer.from(await page.evaluate(async ([r, g, b]) => {
      const canvas = new OffscreenCanvas(640, 400);
      const context = canvas.getContext('2d')!;
      context.fillStyle = `rgb(${r}, ${g}, ${b})`;
      context.fillRect(0, 0, 640, 400);
      return Array.from(new Uint8Array(await (await canvas.convertToBlob({ type: 'image/png' })).arrayBuffer()));
    }, plate));
    const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open background', exact: true }).click()]);
    await chooser.setFiles({ name: 'lilac.png', mimeType: 'image/png', buffer: png });
    await page.waitForFunction(() => document.querySelector('#background-readout')?.textContent?.startsWith('lilac.png'));
    await frames(page);
    const corner = await cornerSquare(page);
    const outsideCorner = ([x, y]: [number, number]) => x < corner.x - 4 || y < corner.y - 4;
    const bare = await viewportGrid(page, 6);
    // The plate's own pixels (not the model's, nor its edges): where the catcher may darken them.
    const open = bare.points.filter((p, k) => outsideCorner(p) && channelDistance(bare.pixels[k], plate) === 0);
    const model = bare.points.filter((p, k) => outsideCorner(p) && channelDistance(bare.pixels[k], plate) > 30 && channelDistance(bare.pixels[k], BACKGROUND) > 3);
    await page.getByLabel('Shadow catcher').check();
    await page.waitForFunction(() => (document.querySelector('#shadow-catcher') as HTMLElement).dataset.shown === '0 0 0', undefined, { timeout: 60_000 });
    await frames(page);
    const realTime = await pixelsAt(page, open);
    const shadowed = realTime.filter((p) => srgbToLinear(p[1] / 255) < 0.85 * srgbToLinear(plate[1] / 255)).length;
    await page.getByRole('checkbox', { name: 'Path-traced preview' }).check();
    await expect.poll(tracedSamples, { timeout: 120_000, interval: 250 }).toBeGreaterThanOrEqual(2);
    const traced = await pixelsAt(page, open);
    const tracedModel = await pixelsAt(page, model);
    await screenshot(page, '53-path-traced-over-plate');
    const same = traced.filter((p, k) => channelDistance(p, realTime[k]) <= 1).length;
    console.log(`path traced over a plate: ${same} of ${open.length} plate pixels as in the real-time view (${shadowed} of them in the catcher's shadow); ` +
      `${tracedModel.filter((p) => channelDistance(p, plate) > 30).length} of ${model.length} model pixels traced`);
    expect(shadowed, 'the catcher darkens some of the plate').toBeGreaterThan(10);
    // (a pixel of the real-time view's anti-aliased edge may be covered a little in the trace)
    expect(same / open.length).toBeGreaterThan(0.98);
    expect(tracedModel.filter((p) => channelDistance(p, plate) > 30).length / model.length).toBeGreaterThan(0.95);
    // Export image: the composite at the photograph's resolution and the traced render, both.
    const names: string[] = [];
    page.on('download', (d) => names.push(d.suggestedFilename()));
    await page.getByRole('button', { name: 'Export image' }).click();
    await expect.poll(() => names.length, { timeout: 30_000 }).toBe(4);
    page.removeAllListeners('download');
    expect(names.sort()).toEqual(['composite.png', 'model.png', 'render.exr', 'render.png']);
    expect(await page.getByRole('status').textContent()).toMatch(/^Exported composite\.png .*, 640×400; render\.png and render\.exr \(\d+×\d+, \d+ samples per pixel\)\.$/);
    await page.getByRole('checkbox', { name: 'Path-traced preview' }).uncheck();
    expect(errors).toEqual([]);
  }, 200_000);
});
