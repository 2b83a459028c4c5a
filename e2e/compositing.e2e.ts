// Journey 5 (paper §5, Figures 13–14): a photograph behind the model, shown whole and through the
// same display transform as the model; colours picked from it become the brush, and painting with
// one makes the model show the plate's colour; the field of view matches the camera to the
// photograph; bad images are refused with the design kept.
import { copyFileSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fixturePath } from '../test/fixtures/fixturePath.ts';
import { describe, expect, test } from 'vitest';
import type { Download, Page } from 'playwright-core';
import { readPixelsWithOiio } from '../test/environmentRenderer.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { displayColor, linearToSrgb, srgbToLinear } from '../src/core/color/colorPick.ts';
import { builtinMesh } from '../src/core/mesh/builtinMeshes.ts';
import { boundsDiagonal, meshBounds } from '../src/core/mesh/meshBounds.ts';
import {
  BACKGROUND, SCREENSHOTS, channelDistance, cornerSquare, drag, line, modelBox, pickColor, pixelsAt, screenshot, solveCount, statusText, viewportGrid,
  waitForSolves, waitForComputedTransfer, frames, type RGB, withApp,
} from './harness.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

/** The synthetic plate: 800 × 500, four quadrants of known colours (8-bit sRGB), a thin white border. */
const PLATE = { width: 800, height: 500 };
const PATCHES: RGB[] = [[200, 120, 60], [60, 90, 160], [128, 128, 128], [80, 160, 90]];

async function platePng(): Promise<Buffer> {
  const bytes = await page.evaluate(async ({ width, height, patches }) => {
    const canvas = new OffscreenCanvas(width, height);
    const context = canvas.getContext('2d')!;
    patches.forEach(([r, g, b], k) => {
      context.fillStyle = `rgb(${r}, ${g}, ${b})`;
      context.fillRect((k % 2) * (width / 2), Math.floor(k / 2) * (height / 2), width / 2, height / 2);
    });
    const blob = await canvas.convertToBlob({ type: 'image/png' });
    return Array.from(new Uint8Array(await blob.arrayBuffer()));
  }, { ...PLATE, patches: PATCHES });
  return Buffer.from(bytes);
}

async function openBackground(name: string, buffer: Buffer, mimeType = 'image/png'): Promise<void> {
  const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open background', exact: true }).click()]);
  await chooser.setFiles({ name, mimeType, buffer });
}

/** The plate's frame in page coordinates: fitted whole and centred in the viewport (plateFrame.ts). */
async function plateFrameOnPage() {
  const box = (await page.getByLabel('Viewport').boundingBox())!;
  const scale = Math.min(box.width / PLATE.width, box.height / PLATE.height);
  const w = PLATE.width * scale, h = PLATE.height * scale;
  const x = box.x + (box.width - w) / 2, y = box.y + (box.height - h) / 2;
  return { x, y, w, h, at: (fx: number, fy: number): [number, number] => [x + fx * w, y + fy * h], viewport: box };
}

/** A point inside patch k, near the plate's edge: away from the model in the middle and the corner sphere at the bottom right. */
const patchPoint = (k: number): [number, number] => [[0.06, 0.94, 0.06, 0.7][k], k < 2 ? 0.05 : 0.97];

describe('into the photograph', () => {
  test('Open background shows the plate whole behind the model, its pixels as they are; Remove and Undo', async () => {
    // No gloss: the model's pixels are its diffuse shading alone, what the diffuse brush paints.
    await pickColor(page, 'Specular color', '#000000');
    await openBackground('patches.png', await platePng());
    await page.waitForFunction(() => document.querySelector('#background-readout')?.textContent?.includes('patches.png'));
    await frames(page);
    const frame = await plateFrameOnPage();
    const shown = await pixelsAt(page, PATCHES.map((_, k) => frame.at(...patchPoint(k))));
    shown.forEach((p, k) => expect(channelDistance(p, PATCHES[k]), `patch ${k}: ${p} for ${PATCHES[k]}`).toBeLessThanOrEqual(1));
    // Beside the frame, or above it, where the viewport's aspect is not 8:5: the viewport's own background.
    const pillarbox = frame.x - frame.viewport.x > 20;
    expect(pillarbox || frame.y - frame.viewport.y > 20).toBe(true);
    const [bar] = await pixelsAt(page, [pillarbox ? [frame.viewport.x + 6, frame.y + frame.h / 2] : [frame.x + 40, frame.viewport.y + 6]]);
    expect(channelDistance(bar, BACKGROUND), `bar ${bar}`).toBeLessThanOrEqual(1);
    expect(await page.locator('#background-readout').textContent()).toBe('patches.png: 800 × 500, 8-bit sRGB');
    expect(await page.getByRole('button', { name: 'Remove background' }).isEnabled()).toBe(true);
    await screenshot(page, '70-background');

    await page.getByRole('button', { name: 'Remove background' }).click();
    await frames(page);
    const [gone] = await pixelsAt(page, [frame.at(...patchPoint(0))]);
    expect(channelDistance(gone, BACKGROUND)).toBeLessThanOrEqual(1);
    await page.getByRole('button', { name: 'Undo', exact: true }).click();
    await frames(page);
    const [back] = await pixelsAt(page, [frame.at(...patchPoint(0))]);
    expect(channelDistance(back, PATCHES[0])).toBeLessThanOrEqual(1);
    expect(errors).toEqual([]);
  });

  test('Pick color from each patch, paint the model with it: the painted place shows the plate\'s colour within 3/255', async () => {
    const frame = await plateFrameOnPage();
    // The bunny is framed in the middle of the view (first light's centre pixel is on it).
    const centre: [number, number] = [frame.viewport.x + frame.viewport.width / 2, frame.viewport.y + frame.viewport.height / 2];
    for (let k = 0; k < PATCHES.length; k++) {
      await page.getByRole('button', { name: 'Pick color', exact: true }).click();
      await page.mouse.click(...frame.at(...patchPoint(k)));
      expect(await statusText(page)).toMatch(/^Picked #[0-9a-f]{6}.* from the photograph/);
      const solves = await solveCount(page);
      await drag(page, line([centre[0] - 12, centre[1]], [centre[0] + 12, centre[1]], 6));
      await waitForSolves(page, solves + 1);
      const [painted] = await pixelsAt(page, [centre]);
      console.log(`patch ${k} ${PATCHES[k]}: brush ${await page.getByLabel('Brush color').inputValue()} × ${await page.getByLabel('Brush intensity').inputValue()}, painted pixel ${painted}`);
      expect(channelDistance(painted, PATCHES[k]), `patch ${k}: painted ${painted} for ${PATCHES[k]}`).toBeLessThanOrEqual(3);
      if (k === 0) await screenshot(page, '71-picked-and-painted');
      await page.getByRole('button', { name: 'Undo', exact: true }).click();
    }
    // I arms the picker too, Esc puts it down; Ctrl+click with a brush picks at once.
    await page.getByLabel('Viewport').focus();
    await page.keyboard.press('i');
    expect(await page.getByRole('button', { name: 'Pick color' }).getAttribute('aria-pressed')).toBe('true');
    await page.keyboard.press('Escape');
    expect(await page.getByRole('button', { name: 'Pick color' }).getAttribute('aria-pressed')).toBe('false');
    await page.getByRole('button', { name: 'Diffuse brush', exact: true }).click();
    const solves = await solveCount(page);
    await page.keyboard.down('Control');
    await page.mouse.click(...frame.at(...patchPoint(1)));
    await page.keyboard.up('Control');
    expect(await page.getByLabel('Brush color').inputValue()).toBe('#3c5aa0');
    expect(await solveCount(page)).toBe(solves); // a pick, not a stroke
    expect(errors).toEqual([]);
  });

  test('Field of view: typed degrees turn the camera\'s lens; a bad value says why and is put back; Lock camera holds the view', async () => {
    // (on the plain viewport, where the model's outline is what is not the background)
    await page.getByRole('button', { name: 'Remove background' }).click();
    await frames(page);
    const grid = async () => modelBox(await viewportGrid(page), await cornerSquare(page));
    const wide = await grid();
    const field = page.getByLabel('Field of view');
    await field.fill('20');
    await field.press('Enter');
    await frames(page);
    const narrow = await grid();
    // A narrower lens makes the model larger in the frame, about tan(35°/2) / tan(20°/2) ≈ 1.79 times.
    expect(narrow.h / wide.h).toBeGreaterThan(1.5);
    await field.fill('0');
    await field.press('Enter');
    expect(await statusText(page)).toBe('Field of view takes degrees from 1 to 150: it is back to 20°.');
    expect(await field.inputValue()).toBe('20');
    await field.fill('35');
    await field.press('Enter');
    // Lock camera: a right-drag (an orbit) leaves the view as it is; unlocked, it turns it.
    const rightDrag = async () => {
      const box = (await page.getByLabel('Viewport').boundingBox())!;
      const centre: [number, number] = [box.x + box.width / 2, box.y + box.height / 2];
      await page.mouse.move(...centre);
      await page.mouse.down({ button: 'right' });
      await page.mouse.move(centre[0] + 150, centre[1], { steps: 6 });
      await page.mouse.up({ button: 'right' });
      await frames(page);
    };
    // (no tool in hand, so no brush outline follows the pointer)
    await page.getByLabel('Viewport').focus();
    await page.keyboard.press('Escape');
    await page.getByLabel('Lock camera').check();
    const locked = await viewportGrid(page);
    await rightDrag();
    expect((await viewportGrid(page)).pixels).toEqual(locked.pixels);
    await page.getByLabel('Lock camera').uncheck();
    await rightDrag();
    const turned = (await viewportGrid(page)).pixels.filter((p, k) => channelDistance(p, locked.pixels[k]) > 8).length;
    expect(turned).toBeGreaterThan(200);
    await page.getByRole('button', { name: 'Diffuse brush', exact: true }).click();
    await page.getByRole('button', { name: 'Undo', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('#background-readout')?.textContent?.includes('patches.png'));
    expect(errors).toEqual([]);
  });

  test('Shadow catcher: the plate darkens in front of the model\'s feet (ratio < 0.85), stays as it was far away, and comes back exactly when off', async () => {
    type Hook = { __illumbrush: { camera(): { position: number[] }; project(points: number[][]): number[][] } };
    const frame = await plateFrameOnPage();
    // The ground's contact point is the model's lowest vertex; look at the ground just in front of it (towards the camera).
    const bunny = builtinMesh('bunny');
    let low = 0;
    for (let v = 0; v < bunny.positions.length / 3; v++) if (bunny.positions[3 * v + 1] < bunny.positions[3 * low + 1]) low = v;
    const contact = [0, 1, 2].map((k) => bunny.positions[3 * low + k]);
    const eye = (await page.evaluate(() => (window as unknown as Hook).__illumbrush.camera())).position;
    const toward = [eye[0] - contact[0], 0, eye[2] - contact[2]], length = Math.hypot(toward[0], toward[2]);
    let radius = 0;
    for (let v = 0; v < bunny.positions.length / 3; v++) radius = Math.max(radius, Math.hypot(...[0, 1, 2].map((k) => bunny.positions[3 * v + k] - contact[k])));
    // Ground points ever further in front of the contact: the first that shows the plate (not the model's own foot).
    const ground = Array.from({ length: 30 }, (_, k) => (0.01 + 0.01 * k) * radius).map((d) => [contact[0] + (d * toward[0]) / length, contact[1], contact[2] + (d * toward[2]) / length]);
    const projected = (await page.evaluate((p) => (window as unknown as Hook).__illumbrush.project(p), ground)) as [number, number][];
    const seen = await pixelsAt(page, projected);
    const first = seen.findIndex((p) => PATCHES.some((patch) => channelDistance(p, patch) <= 1));
    expect(first, `no ground point in front of the feet shows the plate: ${seen.slice(0, 5)}`).toBeGreaterThanOrEqual(0);
    const points = [projected[first], projected[Math.min(projected.length - 1, first + 3)]];
    const far = frame.at(...patchPoint(0));
    const before = await pixelsAt(page, [...points, far]);
    await page.getByLabel('Shadow catcher').check();
    await page.waitForFunction(() => /Shadow catcher on/.test(document.querySelector('[role=status]')?.textContent ?? ''), undefined, { timeout: 60_000 });
    await frames(page);
    const on = await pixelsAt(page, [...points, far]);
    await screenshot(page, '74-shadow-catcher');
    const linear = (c: number) => srgbToLinear(c / 255);
    const ratios = points.map((_, k) => [0, 1, 2].map((c) => linear(on[k][c]) / linear(before[k][c])));
    console.log(`shadow catcher: ${(0.01 + 0.01 * first).toFixed(2)} radii in front of the contact: ratio ${ratios.map((r) => r.map((x) => x.toFixed(3)).join('/')).join(', ')}; far pixel ${before[2]} → ${on[2]}`);
    expect(Math.max(...ratios[0])).toBeLessThan(0.85);
    expect(channelDistance(on[2], before[2])).toBeLessThanOrEqual(2);

    // Ground height and pitch move the ground (one undo step each); the design keeps them over a reload.
    const groundShown = (key: string) => page.waitForFunction((k) => (document.querySelector('#shadow-catcher') as HTMLElement).dataset.shown === k, key, { timeout: 60_000 });
    await groundShown('0 0 0');
    const diagonal = boundsDiagonal(meshBounds(bunny));
    const slide = async (label: string, value: number) => {
      await page.getByLabel(label, { exact: true }).evaluate((el, v) => {
        (el as HTMLInputElement).value = String(v);
        el.dispatchEvent(new Event('input', { bubbles: true }));
        el.dispatchEvent(new Event('change', { bubbles: true }));
      }, value);
    };
    const lower = Number((-0.06 * diagonal).toFixed(4));
    await slide('Ground height', lower);
    const height = await page.getByLabel('Ground height', { exact: true }).inputValue();
    await slide('Ground pitch', 8);
    const moved = `${height} 8 0`;
    await groundShown(moved);
    await frames(page);
    const placed = await pixelsAt(page, [...points, far]);
    await screenshot(page, '74-shadow-catcher-moved');
    console.log(`ground ${moved}: ${placed.slice(0, 2).join(' | ')} (level: ${on.slice(0, 2).join(' | ')})`);
    expect(Math.max(channelDistance(placed[0], on[0]), channelDistance(placed[1], on[1])), 'the shadow moved with the ground').toBeGreaterThan(2);
    expect(channelDistance(placed[2], before[2])).toBeLessThanOrEqual(2);
    await page.getByRole('button', { name: 'Undo' }).click();
    await page.getByRole('button', { name: 'Undo' }).click();
    await groundShown('0 0 0');
    await frames(page);
    expect(await pixelsAt(page, [...points, far]), 'Undo: the level ground\'s shadow again').toEqual(on);
    await page.getByRole('button', { name: 'Redo' }).click();
    await page.getByRole('button', { name: 'Redo' }).click();
    await groundShown(moved);
    await page.waitForTimeout(1200); // (the autosave's debounce)
    await page.reload();
    await waitForComputedTransfer(page);
    await groundShown(moved);
    await frames(page);
    expect(await page.getByLabel('Shadow catcher').isChecked()).toBe(true);
    expect(await page.getByLabel('Ground pitch', { exact: true }).inputValue()).toBe('8');
    expect(await pixelsAt(page, [...points, far]), 'after a reload: the same ground, the same shadow').toEqual(placed);

    await page.getByLabel('Shadow catcher').uncheck();
    await groundShown('off');
    await frames(page);
    expect(await pixelsAt(page, [...points, far])).toEqual(before);
    expect(errors).toEqual([]);
  });

  test('a reload brings the photograph back, with its exposure, and Save session names it with the matched camera', async () => {
    const exposure = page.getByLabel('Background exposure');
    await exposure.evaluate((el) => {
      (el as HTMLInputElement).value = '-1';
      el.dispatchEvent(new Event('input', { bubbles: true }));
      el.dispatchEvent(new Event('change', { bubbles: true }));
    });
    await page.waitForFunction(() => document.querySelector('#background-exposure-value')?.textContent === '−1.0 EV');
    await frames(page);
    const frame = await plateFrameOnPage();
    const [darker] = await pixelsAt(page, [frame.at(...patchPoint(2))]);
    // 128 halved in linear light: sRGB 128 → 0.2158 → 0.1079 → 92.
    expect(channelDistance(darker, [92, 92, 92]), `at −1 EV ${darker}`).toBeLessThanOrEqual(1);
    await page.waitForTimeout(1200); // (the autosave's debounce)
    await page.reload();
    await waitForComputedTransfer(page);
    await page.waitForFunction(() => document.querySelector('#background-readout')?.textContent?.startsWith('patches.png'));
    await frames(page);
    const [again] = await pixelsAt(page, [frame.at(...patchPoint(2))]);
    expect(channelDistance(again, [92, 92, 92]), `after the reload ${again}`).toBeLessThanOrEqual(1);
    expect(await exposure.inputValue()).toBe('-1');
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
    const saved = JSON.parse(readFileSync((await download.path())!, 'utf8'));
    expect(saved.background).toEqual({ image: 'patches.png', exposure: -1 });
    expect(saved.camera.fov).toBe(35);
    expect(saved.camera.position).toHaveLength(3);
    expect(errors).toEqual([]);
  });

  test('a file that is not an image, or a cut EXR, is refused by name and the photograph stays', async () => {
    const frame = await plateFrameOnPage();
    const [before] = await pixelsAt(page, [frame.at(...patchPoint(0))]);
    await openBackground('notes.png', Buffer.from('these are not pixels'));
    await page.waitForFunction(() => /Could not open the background/.test(document.querySelector('[role=status]')?.textContent ?? ''));
    expect(await statusText(page)).toBe('Could not open the background: notes.png: not an image this browser can read (PNG, JPEG, WebP, Radiance HDR or OpenEXR). The background and the design are unchanged.');
    await openBackground('cut.exr', Buffer.from([0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0, 0x63]), 'image/x-exr');
    await page.waitForFunction(() => /cut\.exr/.test(document.querySelector('[role=status]')?.textContent ?? ''));
    expect(await statusText(page)).toMatch(/^Could not open the background: cut\.exr: not a readable OpenEXR file \(the header ends early\)/);
    await frames(page);
    const [still] = await pixelsAt(page, [frame.at(...patchPoint(0))]);
    expect(still).toEqual(before);
    expect(await page.locator('#background-readout').textContent()).toBe('patches.png: 800 × 500, 8-bit sRGB');
    expect(errors).toEqual([]);
  });
  test('a real photograph: the bunny on the coffee table, its colour picked from the table top', async () => {
    await openBackground('coffee.png', readFileSync(fixturePath('plates/coffee.png')));
    await page.waitForFunction(() => document.querySelector('#background-readout')?.textContent?.startsWith('coffee.png: 600 × 400'));
    const frame = await plateFrameOnPage();
    await page.getByRole('button', { name: 'Pick color', exact: true }).click();
    await page.mouse.click(...frame.at(0.15, 0.85)); // the table top, lower left
    expect(await statusText(page)).toMatch(/^Picked #[0-9a-f]{6}.* from the photograph/);
    const [table] = await pixelsAt(page, [frame.at(0.15, 0.85)]);
    const centre: [number, number] = [frame.viewport.x + frame.viewport.width / 2, frame.viewport.y + frame.viewport.height / 2];
    const solves = await solveCount(page);
    await drag(page, line([centre[0] - 12, centre[1]], [centre[0] + 12, centre[1]], 6));
    await waitForSolves(page, solves + 1);
    const [painted] = await pixelsAt(page, [centre]);
    await screenshot(page, '72-coffee-table');
    const hex = await page.getByLabel('Brush color').inputValue();
    const picked: RGB = [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16)) as RGB;
    expect(channelDistance(painted, picked), `painted ${painted}, picked ${hex}`).toBeLessThanOrEqual(3);
    // (the picked disc's mean against the one pixel under the click: a few levels of the wood's grain)
    expect(channelDistance(picked, table), `picked ${hex}, table ${table}`).toBeLessThanOrEqual(16);
    expect(errors).toEqual([]);
  });

  test('Export image writes the composite at the photograph\'s resolution and the model alone over transparency (read by OpenImageIO)', async () => {
    const [first, second] = await new Promise<Download[]>((resolve) => {
      const got: Download[] = [];
      page.on('download', function take(d) {
        got.push(d);
        if (got.length === 2) { page.off('download', take); resolve(got); }
      });
      void page.getByRole('button', { name: 'Export image' }).click();
    });
    const files = new Map([[first.suggestedFilename(), (await first.path())!], [second.suggestedFilename(), (await second.path())!]]);
    expect([...files.keys()].sort()).toEqual(['composite.png', 'model.png']);
    copyFileSync(files.get('composite.png')!, join(SCREENSHOTS, '73-composite.png')); // to look at
    const composite = readPixelsWithOiio(files.get('composite.png')!, { unassociatedAlpha: true });
    const model = readPixelsWithOiio(files.get('model.png')!, { unassociatedAlpha: true });
    const plate = readPixelsWithOiio(fixturePath('plates/coffee.png'));
    expect([composite.width, composite.height, model.width, model.height]).toEqual([600, 400, 600, 400]);
    const at = (image: typeof plate, x: number, y: number) => Array.from(image.values.subarray(image.channels * (y * image.width + x), image.channels * (y * image.width + x) + image.channels));
    // Off the model (the table, lower left): the photograph's own pixel, and nothing of the model.
    const table = at(composite, 60, 360), file = at(plate, 60, 360);
    // (OpenImageIO's dump of an 8-bit PNG: code values 0–255)
    for (let c = 0; c < 3; c++) expect(Math.abs(table[c] - file[c]), `table ${table} vs file ${file}`).toBeLessThanOrEqual(1);
    expect(at(model, 60, 360)[3]).toBe(0);
    // On the model (the middle of the picture, where the stroke was painted): the model, opaque, the same in both files.
    const [mr, mg, mb, ma] = at(model, 300, 200), middle = at(composite, 300, 200);
    expect(ma).toBe(255);
    for (const [c, v] of [mr, mg, mb].entries()) expect(Math.abs(middle[c] - v)).toBeLessThanOrEqual(1);
    const picked = await page.getByLabel('Brush color').inputValue();
    const hex = [1, 3, 5].map((k) => parseInt(picked.slice(k, k + 2), 16));
    for (let c = 0; c < 3; c++) expect(Math.abs(middle[c] - hex[c]), `composite middle ${middle} vs brush ${picked}`).toBeLessThanOrEqual(4);
    expect(await statusText(page)).toBe('Exported composite.png (the model in the photograph) and model.png (the model alone, transparent elsewhere), 600×400.');
    expect(errors).toEqual([]);
  });

  test('an HDR plate shows its linear radiance × 2^(background exposure) through the display transform', async () => {
    const bytes = readFileSync(fixturePath('hdri/studio_small_03_1k.hdr'));
    const hdr = decodeRGBE(new Uint8Array(bytes), 'studio_small_03_1k.hdr');
    await openBackground('studio_small_03_1k.hdr', bytes, 'image/vnd.radiance');
    await page.waitForFunction(() => document.querySelector('#background-readout')?.textContent?.includes('HDR (linear)'));
    await frames(page);
    const box = (await page.getByLabel('Viewport').boundingBox())!;
    const scale = Math.min(box.width / hdr.width, box.height / hdr.height);
    const frame = { x: box.x + (box.width - hdr.width * scale) / 2, y: box.y + (box.height - hdr.height * scale) / 2 };
    // Points of the plate away from the model (left and right thirds, mid-height), each on a pixel centre.
    const points = [[0.1, 0.3], [0.9, 0.3], [0.15, 0.6]].map(([fx, fy]) => {
      const px = Math.floor(fx * hdr.width), py = Math.floor(fy * hdr.height);
      return { px, py, at: [frame.x + (px + 0.5) * scale, frame.y + (py + 0.5) * scale] as [number, number] };
    });
    for (const ev of [0, 1.5]) {
      if (ev !== 0) {
        await page.getByLabel('Background exposure').evaluate((el, v) => {
          (el as HTMLInputElement).value = String(v);
          el.dispatchEvent(new Event('input', { bubbles: true }));
          el.dispatchEvent(new Event('change', { bubbles: true }));
        }, ev);
        await frames(page);
      }
      const shown = await pixelsAt(page, points.map((p) => p.at));
      points.forEach(({ px, py }, k) => {
        const linear = [0, 1, 2].map((c) => hdr.data[3 * (py * hdr.width + px) + c]);
        const expected = displayColor(linear.map((v) => v * 2 ** ev), 0).map((v) => Math.round(v * 255)) as RGB;
        // (the view samples the plate between its pixels: a level or two where neighbours differ)
        expect(channelDistance(shown[k], expected), `at ${ev} EV, plate pixel ${px},${py}: ${shown[k]} for ${expected}`).toBeLessThanOrEqual(3);
      });
    }

    // Export image: composite.exr is the picture's linear radiance, the PNG that through the display transform.
    const got: Download[] = [];
    page.on('download', (d) => got.push(d));
    await page.getByRole('button', { name: 'Export image' }).click();
    await expect.poll(() => got.length, { timeout: 30_000 }).toBe(3);
    page.removeAllListeners('download');
    const files = new Map(await Promise.all(got.map(async (d) => [d.suggestedFilename(), (await d.path())!] as const)));
    expect([...files.keys()].sort()).toEqual(['composite.exr', 'composite.png', 'model.png']);
    const exr = readPixelsWithOiio(files.get('composite.exr')!), png = readPixelsWithOiio(files.get('composite.png')!, { unassociatedAlpha: true });
    expect([exr.width, exr.height, exr.channels]).toEqual([hdr.width, hdr.height, 3]);
    const gain = 2 ** 1.5;
    let worstPlate = 0;
    for (const { px, py } of points) {
      for (let c = 0; c < 3; c++) {
        const expected = hdr.data[3 * (py * hdr.width + px) + c] * gain;
        // (the plate's texture is half float: 11 significant bits)
        worstPlate = Math.max(worstPlate, Math.abs(exr.values[3 * (py * hdr.width + px) + c] - expected) / Math.max(expected, 1e-3));
      }
    }
    expect(worstPlate, 'composite.exr off the model: the plate\'s radiance × 2^1.5').toBeLessThan(1e-3);
    // Everywhere but on the model's edge (radiance over 1 the PNG clips): the PNG is the EXR
    // displayed, to a level. On the anti-aliased edge (model.png's alpha between 0 and 255) the EXR
    // averages the samples in linear light, the PNG their display code values.
    const alone = readPixelsWithOiio(files.get('model.png')!, { unassociatedAlpha: true });
    let worstPng = 0, compared = 0, edges = 0, onModel = 0;
    for (let i = 0; i < hdr.width * hdr.height; i += 5) {
      const alpha = alone.values[4 * i + 3];
      if (alpha !== 0 && alpha !== 255) { edges++; continue; }
      compared++;
      if (alpha === 255) onModel++;
      for (let c = 0; c < 3; c++) worstPng = Math.max(worstPng, Math.abs(png.values[4 * i + c] - 255 * linearToSrgb(exr.values[3 * i + c])));
    }
    console.log(`composite.exr: plate pixels within ${worstPlate.toExponential(2)} of the HDR × 2^1.5; PNG = display(EXR) within ${worstPng.toFixed(2)} levels at ${compared} pixels (${onModel} on the model; ${edges} on its edge left out)`);
    expect(onModel).toBeGreaterThan(1000);
    expect(worstPng).toBeLessThanOrEqual(1.5);
    expect(errors).toEqual([]);
  });
});
