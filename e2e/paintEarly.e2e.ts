// Painting from the first second (paper §3: "the user can immediately start painting"): strokes
// painted while the shadowed transfer is still being computed are solved at once on the preview
// transfer, kept in the session, and re-solved when the computed transfer arrives — on the bundled
// bunny and on a model the user opens.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { parseSession } from '../src/core/formats/sessionFile.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';
import {
  baseUrl, channelDistance, cornerSquare, drag, frames, launch, line, modelBox, newContext, pickColor, diffusePixelsAt,
  screenshot, solveCount, statusText, viewportGrid, waitForComputedTransfer, waitForSolves, watchErrors, type RGB,
} from './harness.ts';

// Enough samples that the transfer takes seconds here (7,350 and 8,394 vertices on two cores), so
// that a stroke is painted and solved before it comes even when the machine is fast (at 2,048 the
// bust's transfer once came first).
const SLOW_SAMPLES = 4096;
const ORANGE: RGB = [255, 128, 0];

let browser: Browser;
let page: Page;
let errors: string[];

beforeAll(async () => {
  browser = await launch();
  page = await (await newContext(browser)).newPage();
  errors = watchErrors(page);
});
afterAll(async () => {
  await browser?.close();
});

const transferShown = () => page.getByLabel('Viewport').evaluate((c) => (c as HTMLCanvasElement).dataset.transfer);

async function savedSession() {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
  return parseSession(readFileSync((await download.path())!, 'utf8'), download.suggestedFilename());
}

/** Paints an orange stroke across the model while its transfer is being computed; returns its path. */
async function paintWhileComputing(name: string): Promise<[number, number][]> {
  expect(await transferShown(), 'the light shown should be the preview one').toBe('preview');
  const box = modelBox(await viewportGrid(page), await cornerSquare(page));
  const at = (fx: number, fy: number): [number, number] => [box.x + fx * box.w, box.y + fy * box.h];
  const path = line(at(0.35, 0.42), at(0.62, 0.4), 14);
  await pickColor(page, 'Brush color', '#ff8000');
  const solves = await solveCount(page);
  await drag(page, path);
  await waitForSolves(page, solves + 1);
  await screenshot(page, `${name}-painted-while-computing`);
  // Still computing: the stroke was painted and solved on the preview, not after the transfer came.
  expect(await transferShown()).toBe('preview');
  expect(await page.locator('#progress').getAttribute('class')).toMatch(/visible/);
  expect(await statusText(page)).toMatch(/painted stroke/i);
  return path;
}

async function expectOrangeOnComputedTransfer(name: string, path: [number, number][]): Promise<void> {
  await waitForComputedTransfer(page);
  await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
  await frames(page);
  await screenshot(page, `${name}-after-transfer`);
  // The same tolerance as a stroke painted on the computed transfer (firstLight.e2e.ts).
  const painted = await diffusePixelsAt(page, path.slice(2, -2)); // without the sheen on top
  const off = painted.map((p) => channelDistance(p, ORANGE));
  expect(Math.max(...off), `painted pixels ${JSON.stringify(painted)}`).toBeLessThanOrEqual(16);
  expect(off.reduce((a, b) => a + b, 0) / off.length).toBeLessThanOrEqual(8);
  await page.getByRole('checkbox', { name: 'Show strokes' }).check();
}

describe('painting while the light transport is computed', () => {
  test('on the bundled bunny: the stroke is solved at once, saved, and re-solved with shadows', async () => {
    await page.goto(new URL(`?samples=${SLOW_SAMPLES}`, baseUrl()).href);
    await waitForSolves(page, 1);
    const path = await paintWhileComputing('20-bunny');
    const saved = await savedSession();
    expect(saved.strokes).toHaveLength(1);
    expect(saved.strokes[0].kind).toBe('diffuse');
    expect(saved.strokes[0].color[0]).toBeGreaterThan(saved.strokes[0].color[2] * 10); // orange
    await expectOrangeOnComputedTransfer('21-bunny', path);
    expect((await savedSession()).strokes).toHaveLength(1);
    expect(errors).toEqual([]);
  });

  test('on an opened model: the same', async () => {
    const solves = await solveCount(page);
    const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open model', exact: true }).click()]);
    await chooser.setFiles({ name: 'demosthenes-low-res.obj', mimeType: 'text/plain', buffer: readFileSync(fixturePath('meshes/demosthenes-low-res.obj')) });
    await waitForSolves(page, solves + 1);
    expect(await page.locator('#model-readout').textContent()).toMatch(/demosthenes-low-res\.obj/);
    const path = await paintWhileComputing('22-bust');
    const saved = await savedSession();
    expect(saved.mesh).toBe('demosthenes-low-res.obj');
    expect(saved.strokes).toHaveLength(1);
    await expectOrangeOnComputedTransfer('23-bust', path);
    expect(errors).toEqual([]);
  });
});
