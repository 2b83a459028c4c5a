// Journey 1 (paper Fig. 3): the bunny under soft white light; paint orange on its back and the
// painted place shows orange; paint blue below; Undo takes the blue back.
import { describe, expect, test } from 'vitest';
import type { Page } from 'playwright-core';
import { evalSHSum } from '../src/core/sh/basis.ts';
import { shToLatLong } from '../src/core/sh/latlong.ts';
import { displayColor } from '../src/core/color/colorPick.ts';
import { FRAMING_DIRECTION } from '../src/render/framing.ts';
import {
  BACKGROUND, channelDistance, cornerSquare, drag, exportEnvironment, frames, line, modelBox, pickColor, pixelsAt, diffusePixelsAt, screenshot,
  solveCount, statusText, viewportGrid, waitForSolves, type RGB, withApp,
} from './harness.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

const brightness = (c: RGB) => Math.max(...c);

/** Where to paint, from where the model is drawn (so the test does not depend on framing details). */
async function layout() {
  const corner = await cornerSquare(page);
  const box = modelBox(await viewportGrid(page), corner);
  const at = (fx: number, fy: number): [number, number] => [box.x + fx * box.w, box.y + fy * box.h];
  return { box, corner, at };
}

describe('first light', () => {
  test('the app opens on the bunny, lit, and the corner sphere shows the light', async () => {
    const rect = (await page.getByLabel('Viewport').boundingBox())!;
    const [centre] = await pixelsAt(page, [[rect.x + rect.width / 2, rect.y + rect.height / 2]]);
    await screenshot(page, '01-first-light');
    expect(channelDistance(centre, BACKGROUND), `centre pixel ${centre} is the background`).toBeGreaterThan(40);
    expect(brightness(centre), `centre pixel ${centre} is dark`).toBeGreaterThan(100);

    const { corner } = await layout();
    const [top, middle, bottom] = await pixelsAt(page, [
      [corner.x + corner.w / 2, corner.y + corner.h * 0.12],
      [corner.x + corner.w / 2, corner.y + corner.h / 2],
      [corner.x + corner.w / 2, corner.y + corner.h * 0.88],
    ]);
    expect(brightness(middle), `corner sphere centre ${middle}`).toBeGreaterThan(100);
    // The default key light comes from above: the sphere's top is brighter than its bottom.
    expect(brightness(top)).toBeGreaterThan(brightness(bottom) + 10);
    // Neutral white light: no channel far from the others.
    expect(Math.max(...middle) - Math.min(...middle)).toBeLessThan(8);
    expect(await statusText(page)).toMatch(/ready|paint/i);
    expect(errors).toEqual([]);
  });

  test('painting orange makes the painted place orange; blue below; Undo takes the blue back', async () => {
    const { at } = await layout();
    const orangePath = line(at(0.32, 0.45), at(0.62, 0.42), 14); // across the back
    const bluePath = line(at(0.45, 0.88), at(0.75, 0.86), 14); // along the belly and feet
    const orange: RGB = [255, 128, 0];

    await pickColor(page, 'Brush color', '#ff8000');
    const before = await solveCount(page);
    await drag(page, orangePath);
    await waitForSolves(page, before + 1);
    await screenshot(page, '02-orange-with-strokes');
    await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
    await frames(page);
    await screenshot(page, '03-orange-shading-only');

    // The painted points' diffuse shading is the painted colour (the default material's sheen, the
    // glossy reflection of that light, adds on top: drawn without it here). One stroke is within
    // reach of 3-band light, but the fit is least squares over ~150 vertices, not exact at each:
    // 16/255 per channel at worst, 8/255 on average (measured: 2/255 and 0.6/255).
    const painted = await diffusePixelsAt(page, orangePath.slice(2, -2));
    const errorsOrange = painted.map((p) => channelDistance(p, orange));
    const mean = errorsOrange.reduce((a, b) => a + b, 0) / errorsOrange.length;
    console.log(`orange stroke: painted pixels within ${Math.max(...errorsOrange)}/255 of #ff8000 (mean ${mean.toFixed(1)}/255) over ${painted.length} points`);
    expect(Math.max(...errorsOrange), `painted pixels ${JSON.stringify(painted)}`).toBeLessThanOrEqual(16);
    expect(mean).toBeLessThanOrEqual(8);

    const orangeOnly = await viewportGrid(page);
    await pickColor(page, 'Brush color', '#2050ff');
    const beforeBlue = await solveCount(page);
    await drag(page, bluePath);
    await waitForSolves(page, beforeBlue + 1);
    await screenshot(page, '04-orange-and-blue');
    const blue = await diffusePixelsAt(page, bluePath.slice(3, -3));
    const bluish = blue.filter((p) => p[2] > p[0] + 40).length;
    expect(bluish, `belly pixels ${JSON.stringify(blue)}`).toBeGreaterThanOrEqual(blue.length - 1);
    const orangeAfterBlue = await diffusePixelsAt(page, orangePath.slice(2, -2));
    expect(orangeAfterBlue.filter((p) => p[0] > p[2] + 60).length).toBeGreaterThanOrEqual(orangeAfterBlue.length - 1);

    const beforeUndo = await solveCount(page);
    await page.getByRole('button', { name: 'Undo' }).click();
    await waitForSolves(page, beforeUndo + 1);
    await screenshot(page, '05-after-undo');
    const undone = await viewportGrid(page);
    const worst = Math.max(...undone.pixels.map((p, k) => channelDistance(p, orangeOnly.pixels[k])));
    expect(worst, 'the view after Undo differs from the one before the blue stroke').toBeLessThanOrEqual(2);
    await expect.poll(() => page.getByRole('button', { name: 'Redo' }).isEnabled()).toBe(true);
    expect(errors).toEqual([]);
  });

  test('the corner sphere and the panorama show the solved lighting that Export writes', async () => {
    const { files } = await exportEnvironment(page);
    const lighting = JSON.parse(new TextDecoder().decode(files['lighting.json'])) as { bands: number; coefficients: number[][] };
    const radiance = (d: readonly number[]) => [0, 1, 2].map((c) => evalSHSum(lighting.bands, lighting.coefficients.map((row) => row[c]), d[0], d[1], d[2]));
    const toByte = (rgb: number[]) => displayColor(rgb, 0).map((v) => Math.round(255 * v)) as RGB;

    // The sphere's centre faces the camera, which looks at the model from FRAMING_DIRECTION.
    const len = Math.hypot(...FRAMING_DIRECTION);
    const towardCamera = FRAMING_DIRECTION.map((x) => x / len);
    const { corner } = await layout();
    const [centre] = await pixelsAt(page, [[corner.x + corner.w / 2, corner.y + corner.h / 2]]);
    expect(channelDistance(centre, toByte(radiance(towardCamera))), `sphere centre ${centre}`).toBeLessThanOrEqual(3);

    await page.getByRole('checkbox', { name: 'Show panorama' }).check();
    await frames(page);
    await screenshot(page, '06-panorama');
    const panorama = page.getByLabel('Environment panorama');
    const width = await panorama.evaluate((c) => (c as HTMLCanvasElement).width);
    const expected = shToLatLong(lighting.coefficients.flat(), lighting.bands, width);
    const samples: [number, number][] = [[0.5, 0.1], [0.25, 0.5], [0.75, 0.5], [0.5, 0.9], [0.05, 0.3]].map(([u, v]) => [Math.floor(u * width), Math.floor((v * width) / 2)]);
    const got = await panorama.evaluate((c, samples) => {
      const context = (c as HTMLCanvasElement).getContext('2d')!;
      return samples.map(([i, j]) => Array.from(context.getImageData(i, j, 1, 1).data.slice(0, 3)));
    }, samples);
    samples.forEach(([i, j], k) => {
      const p = 3 * (j * width + i);
      expect(channelDistance(got[k] as RGB, toByte([expected[p], expected[p + 1], expected[p + 2]])), `panorama pixel ${i},${j}`).toBeLessThanOrEqual(1);
    });
  });

  test('the camera: right-drag and Alt+left-drag orbit without painting, the wheel zooms; a stroke off the model is dropped', async () => {
    const undoSteps = async () => (await page.getByRole('button', { name: 'Undo' }).isEnabled());
    const { box, corner } = await layout();
    const solves = await solveCount(page);

    // A drag that starts and stays off the model paints nothing, says so, and adds no undo step.
    await page.getByRole('button', { name: 'Undo' }).click(); // back to no strokes at all
    await waitForSolves(page, solves + 1);
    expect(await undoSteps()).toBe(false);
    await drag(page, line([box.x - 60, box.y + 10], [box.x - 60, box.y + box.h - 10], 6));
    await expect.poll(() => statusText(page)).toMatch(/missed the model/);
    expect(await undoSteps()).toBe(false);

    const before = await viewportGrid(page);
    const centre: [number, number] = [box.x + box.w / 2, box.y + box.h / 2];
    await page.mouse.move(...centre);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(centre[0] + 150, centre[1], { steps: 6 });
    await page.mouse.up({ button: 'right' });
    await frames(page);
    await screenshot(page, '07-orbited');
    const orbited = await viewportGrid(page);
    const changed = orbited.pixels.filter((p, k) => channelDistance(p, before.pixels[k]) > 8).length;
    expect(changed, 'right-drag should turn the view').toBeGreaterThan(200);
    expect(await undoSteps()).toBe(false);

    await page.keyboard.down('Alt');
    await drag(page, line(centre, [centre[0] - 150, centre[1]], 6));
    await page.keyboard.up('Alt');
    await frames(page);
    expect(await undoSteps(), 'Alt+left-drag orbits, it does not paint').toBe(false);

    const wide = modelBox(await viewportGrid(page), corner);
    await page.mouse.move(...centre);
    await page.mouse.wheel(0, -600);
    await frames(page, 4);
    const near = modelBox(await viewportGrid(page), corner);
    expect(near.w * near.h, 'the wheel should zoom in').toBeGreaterThan(1.3 * wide.w * wide.h);
    expect(errors).toEqual([]);
  });
});
