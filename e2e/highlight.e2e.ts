// One dab, one highlight: a specular dab (brush radius 3 %) on the torus (Phong 50), where the
// tube's curvature spreads the painted vertices' mirror directions over tens of degrees: from the
// painting eye and again after the camera orbits 30°, the pixels the highlight brightens form one
// connected region, not beads (lights at the vertices alone: two pieces, from either eye).
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { fixturePath } from '../test/fixtures/fixturePath.ts';
import { launch, modelBox, openApp, screenshot, solveCount, viewportGrid, waitForSolves, watchErrors, cornerSquare } from './harness.ts';

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

type Hook = { __illumbrush: { timeFrames(n: number, degrees: number): number } };

/** The whole canvas, 8-bit RGBA, as drawn, and where it lies on the page. */
async function canvasPixels(page: Page): Promise<{ width: number; height: number; data: number[]; box: Box }> {
  await page.evaluate(() => (window as unknown as Hook).__illumbrush.timeFrames(1, 0)); // drawn now
  const canvas = page.locator('canvas[aria-label="Viewport"]');
  const { x, y, width: w, height: h } = (await canvas.boundingBox())!;
  const pixels = await canvas.evaluate((c) => {
    const canvas = c as HTMLCanvasElement;
    const copy = document.createElement('canvas');
    copy.width = canvas.width;
    copy.height = canvas.height;
    const context = copy.getContext('2d')!;
    context.drawImage(canvas, 0, 0);
    return { width: canvas.width, height: canvas.height, data: Array.from(context.getImageData(0, 0, canvas.width, canvas.height).data) };
  });
  return { ...pixels, box: { x, y, w, h } };
}

/** The camera turned `degrees` about the vertical through its target. */
async function orbit(page: Page, degrees: number): Promise<void> {
  await page.evaluate((d) => (window as unknown as Hook).__illumbrush.timeFrames(1, d), degrees);
}

type Image = Awaited<ReturnType<typeof canvasPixels>>;
type Box = { x: number; y: number; w: number; h: number };

/**
 * The pixels inside `box` (page coordinates) that the dab brightened (`lit` against `bare`, over
 * `threshold`/255) as 8-connected pieces, largest first.
 */
function highlightPieces(lit: Image, bare: Image, box: Box, threshold = 24): number[] {
  const { width, height } = lit;
  const mask = new Uint8Array(width * height);
  const scale = width / lit.box.w;
  const x0 = Math.floor((box.x - lit.box.x) * scale), x1 = Math.ceil((box.x + box.w - lit.box.x) * scale);
  const y0 = Math.floor((box.y - lit.box.y) * scale), y1 = Math.ceil((box.y + box.h - lit.box.y) * scale);
  for (let p = 0; p < width * height; p++) {
    const x = p % width, y = (p - x) / width;
    if (x < x0 || x >= x1 || y < y0 || y >= y1) continue;
    const gain = (lit.data[4 * p] + lit.data[4 * p + 1] + lit.data[4 * p + 2] - bare.data[4 * p] - bare.data[4 * p + 1] - bare.data[4 * p + 2]) / 3;
    if (gain > threshold) mask[p] = 1;
  }
  const pieces: number[] = [];
  const stack: number[] = [];
  for (let start = 0; start < mask.length; start++) {
    if (mask[start] !== 1) continue;
    mask[start] = 2;
    stack.push(start);
    let size = 0;
    while (stack.length) {
      const p = stack.pop()!;
      size++;
      const x = p % width, y = (p - x) / width;
      for (let dy = -1; dy <= 1; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const q = ny * width + nx;
          if (mask[q] === 1) { mask[q] = 2; stack.push(q); }
        }
      }
    }
    pieces.push(size);
  }
  return pieces.sort((a, b) => b - a);
}

describe('one dab, one highlight', () => {
  for (const size of [{ width: 1280, height: 800 }, { width: 1024, height: 640 }]) {
    test(`${size.width}×${size.height}: a dab on the torus (Phong 50), then a 30° orbit: the highlight is one connected region`, async () => {
      const page = await (await browser.newContext({ viewport: size })).newPage();
      const errors = watchErrors(page);
      await openApp(page);
      let solves = await solveCount(page);
      const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open model', exact: true }).click()]);
      await chooser.setFiles({ name: 'torus.obj', mimeType: 'text/plain', buffer: readFileSync(fixturePath('meshes/torus.obj')) });
      await waitForSolves(page, solves + 1);
      await page.waitForFunction(() => document.querySelector<HTMLCanvasElement>('canvas[aria-label="Viewport"]')?.dataset.transfer === 'computed', undefined, { timeout: 90_000 });
      // The paper's two maps, so the pixels the dab brightens are its highlight alone (in one
      // environment its lights' diffuse light brightens the whole torus too; the solve there is
      // the same lights' problem, tested in test/coupled-solve.test.ts).
      solves = await solveCount(page);
      await page.getByRole('checkbox', { name: 'One environment' }).uncheck();
      await waitForSolves(page, solves + 1);
      solves = await solveCount(page);
      const shininess = page.getByLabel('Shininess', { exact: true });
      await shininess.fill('50');
      await shininess.press('Enter');
      await waitForSolves(page, solves + 1);
      await page.getByLabel('Brush radius').evaluate((el) => {
        (el as HTMLInputElement).value = '3';
        el.dispatchEvent(new Event('input', { bubbles: true }));
      });
      // The highlight alone: the painted strokes' marks drawn over it would cut it in two.
      await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
      // A dab where the torus's tube faces the camera, below its middle.
      const model = modelBox(await viewportGrid(page), await cornerSquare(page));
      const before = await canvasPixels(page);
      await orbit(page, 30);
      const beforeOrbited = await canvasPixels(page);
      await orbit(page, -30);
      await page.getByRole('button', { name: 'Specular brush', exact: true }).click();
      solves = await solveCount(page);
      await page.mouse.click(model.x + 0.5 * model.w, model.y + 0.8 * model.h);
      await waitForSolves(page, solves + 1);
      // The brush cursor off the model (its ring is bright too): the pointer over the background.
      const canvas = (await page.locator('canvas[aria-label="Viewport"]').boundingBox())!;
      await page.mouse.move(canvas.x + 12, canvas.y + 12);
      await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
      // The torus's near half, below its hole: its inner far rim, above the hole, reflects the
      // same lights toward the turned eye (a true second highlight, not a bead of this one).
      const near = { x: model.x, y: model.y + 0.55 * model.h, w: model.w, h: 0.45 * model.h + 8 };
      const painted = highlightPieces(await canvasPixels(page), before, near);
      await screenshot(page, `60-dab-painted-${size.width}x${size.height}`);
      await orbit(page, 30);
      const orbited = highlightPieces(await canvasPixels(page), beforeOrbited, near);
      await screenshot(page, `60-dab-orbited-${size.width}x${size.height}`);
      console.log(`dab on the torus, Phong 50: highlight pieces (pixels) from the painting eye ${JSON.stringify(painted.slice(0, 5))}, after a 30° orbit ${JSON.stringify(orbited.slice(0, 5))}`);
      expect(painted[0]).toBeGreaterThan(4);
      expect(painted.filter((n) => n > 2), `pieces ${JSON.stringify(painted)}`).toHaveLength(1);
      expect(orbited[0]).toBeGreaterThan(4);
      // One region: nothing beside the largest but specks of a pixel or two (edge aliasing).
      expect(orbited.filter((n) => n > 2), `pieces ${JSON.stringify(orbited)}`).toHaveLength(1);
      expect(errors).toEqual([]);
      await page.context().close();
    });
  }
});
