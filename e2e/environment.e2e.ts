// Journey 7 (a captured HDRI as the base): Open environment lights the model by the studio HDRI at
// once; Export environment writes the base itself, at its own 1024 × 512, while nothing is
// painted; a stroke then paints a correction the model shows, and the export is base × gain
// beside correction.exr; Remove environment and Undo; a map that is not a lat-long is refused; the
// saved session solved by the command line gives the app's export.
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { describe, expect, test } from 'vitest';
import type { Page } from 'playwright-core';
import { fixturePath } from '../test/fixtures/fixturePath.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { srgbToLinear } from '../src/core/color/colorPick.ts';
import { latLongDirection } from '../src/core/sh/latlong.ts';
import { sampleLatLong } from '../src/core/specular/cubeLatLong.ts';
import { rotateVector } from '../src/core/rotation/quaternion.ts';
import {
  channelDistance, cornerSquare, drag, exportEnvironment, frames, line, modelBox, pickColor, pixelsAt, screenshot, solveCount, statusText, viewportGrid,
  waitForComputedTransfer, waitForSolves, withApp,
} from './harness.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

const HDRI = 'studio_small_03_1k.hdr';
const studio = readFileSync(fixturePath(`hdri/${HDRI}`));

async function openEnvironment(name: string, buffer: Buffer): Promise<void> {
  const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open environment', exact: true }).click()]);
  await chooser.setFiles({ name, mimeType: 'image/vnd.radiance', buffer });
}

describe('a captured HDRI as the base', () => {
  let points: [number, number][] = [];

  test('Open environment lights the model by the HDRI; with nothing painted the export is the HDRI itself', async () => {
    const corner = await cornerSquare(page);
    const box = modelBox(await viewportGrid(page), corner);
    points = [[box.x + 0.45 * box.w, box.y + 0.5 * box.h], [box.x + 0.6 * box.w, box.y + 0.35 * box.h], [box.x + 0.3 * box.w, box.y + 0.7 * box.h]];
    const before = await pixelsAt(page, points);
    const solves = await solveCount(page);
    await openEnvironment(HDRI, studio);
    await page.waitForFunction((name) => document.querySelector('#environment-readout')?.textContent?.startsWith(`${name}: 1024 × 512`), HDRI);
    await waitForSolves(page, solves + 1);
    await frames(page);
    const lit = await pixelsAt(page, points);
    await screenshot(page, '80-environment-base');
    console.log(`the model under the default light ${before.join(' | ')}; under ${HDRI} ${lit.join(' | ')}`);
    expect(Math.max(...lit.map((p, k) => channelDistance(p, before[k])))).toBeGreaterThan(10);
    expect(await statusText(page)).toMatch(/^Environment studio_small_03_1k\.hdr, 1024 × 512: the model is lit by it/);

    const { files } = await exportEnvironment(page);
    expect(Object.keys(files)).toContain('correction.exr');
    const exported = decodeRGBE(files['environment.hdr'], 'environment.hdr');
    const base = decodeRGBE(new Uint8Array(studio), HDRI);
    expect([exported.width, exported.height]).toEqual([1024, 512]);
    expect(Buffer.compare(Buffer.from(exported.data.buffer), Buffer.from(base.data.buffer)), 'the base, bit for bit').toBe(0);
    expect(errors).toEqual([]);
  });

  test('Rotate lighting turns the base with the design: at Yaw 90° the export is the HDRI turned, and the model is lit from there', async () => {
    const before = await pixelsAt(page, points);
    const yaw = page.getByRole('spinbutton', { name: 'Yaw', exact: true });
    await yaw.fill('90');
    await yaw.press('Enter');
    await frames(page, 4);
    const turned = await pixelsAt(page, points);
    expect(Math.max(...turned.map((p, k) => channelDistance(p, before[k]))), 'the model sees the HDRI from elsewhere').toBeGreaterThan(10);
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
    const q = JSON.parse(readFileSync((await download.path())!, 'utf8')).rotation as [number, number, number, number];
    const exported = decodeRGBE((await exportEnvironment(page)).files['environment.hdr'], 'environment.hdr');
    const base = decodeRGBE(new Uint8Array(studio), HDRI);
    // Texel ω of the export reads the base along R⁻¹ω (docs/contract.md: the rotation turns the light).
    let worst = 0, checked = 0;
    const d = [0, 0, 0], r = [0, 0, 0], expected = [0, 0, 0];
    for (let j = 20; j < exported.height - 20; j += 37) {
      for (let i = 0; i < exported.width; i += 53) {
        latLongDirection(i, j, exported.width, exported.height, d);
        rotateVector(q, d[0], d[1], d[2], r, true);
        sampleLatLong(base.data, base.width, base.height, r[0], r[1], r[2], expected);
        const p = 3 * (j * exported.width + i);
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(exported.data[p + c] - expected[c]) / (expected[c] + 1e-3));
        checked++;
      }
    }
    console.log(`base turned by Yaw 90°: ${checked} texels within ${(100 * worst).toFixed(2)} % of the HDRI read at R⁻¹ω`);
    expect(worst).toBeLessThan(0.01); // (RGBE rounding)
    await page.getByRole('button', { name: 'Reset rotation' }).click();
    await frames(page, 4);
    expect(await pixelsAt(page, points)).toEqual(before);
    expect(errors).toEqual([]);
  });

  test('Environment strength scales the base: at 0.5 the export is the HDRI halved, value for value; Undo restores it', async () => {
    const strength = page.getByLabel('Environment strength', { exact: true });
    await strength.fill('0.5');
    await strength.dispatchEvent('change');
    await page.waitForFunction(() => /at strength 0\.5/.test(document.querySelector('[role=status]')?.textContent ?? ''));
    const { files } = await exportEnvironment(page);
    const halved = decodeRGBE(files['environment.hdr'], 'environment.hdr');
    const base = decodeRGBE(new Uint8Array(studio), HDRI);
    let worst = 0;
    for (let k = 0; k < base.data.length; k++) worst = Math.max(worst, Math.abs(halved.data[k] - 0.5 * base.data[k]));
    expect(worst, 'RGBE halves exactly (the exponent, not the mantissa)').toBe(0);
    await strength.fill('-2');
    await strength.dispatchEvent('change');
    expect(await statusText(page)).toBe('Environment strength takes a number ≥ 0: it is back to 0.5.');
    await page.getByRole('button', { name: 'Undo' }).click();
    await page.waitForFunction(() => (document.querySelector('#environment-strength') as HTMLInputElement).value === '1');
    const again = decodeRGBE((await exportEnvironment(page)).files['environment.hdr'], 'environment.hdr');
    expect(Buffer.compare(Buffer.from(again.data.buffer), Buffer.from(base.data.buffer))).toBe(0);
    expect(errors).toEqual([]);
  });

  test('a stroke paints a correction: the painted place shows the paint, the export is base × gain', async () => {
    // The diffuse paint alone (kₛ = 0): the studio's softboxes would add their highlight on top.
    await pickColor(page, 'Specular color', '#000000');
    await pickColor(page, 'Brush color', '#ffd8b0');
    const solves = await solveCount(page);
    await drag(page, line([points[0][0] - 14, points[0][1]], [points[0][0] + 14, points[0][1]], 8));
    await waitForSolves(page, solves + 1);
    await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
    await frames(page);
    // The paint is met in the least-squares sense over the painted vertices (a smooth gain cannot
    // make each the same): the stroke's pixels, averaged in linear light.
    const along = line([points[0][0] - 10, points[0][1]], [points[0][0] + 10, points[0][1]], 9);
    const shown = await pixelsAt(page, along);
    const mean = [0, 1, 2].map((c) => shown.reduce((s, p) => s + srgbToLinear(p[c] / 255), 0) / shown.length);
    const paint = [0xff, 0xd8, 0xb0].map((v) => srgbToLinear(v / 255));
    await screenshot(page, '81-environment-corrected');
    console.log(`painted #ffd8b0 over the base: ${shown.join(' | ')}; mean ${mean.map((x) => x.toFixed(3))} for ${paint.map((x) => x.toFixed(3))}`);
    for (let c = 0; c < 3; c++) expect(Math.abs(mean[c] - paint[c])).toBeLessThan(0.15 * paint[c] + 0.01);
    const { files } = await exportEnvironment(page);
    const exported = decodeRGBE(files['environment.hdr'], 'environment.hdr');
    const base = decodeRGBE(new Uint8Array(studio), HDRI);
    let changed = 0;
    for (let k = 0; k < base.data.length; k++) if (exported.data[k] !== base.data[k]) changed++;
    expect(changed / base.data.length, 'the correction reaches the map').toBeGreaterThan(0.1);
    expect(exported.data.every((v) => v >= 0)).toBe(true);
    await page.getByRole('checkbox', { name: 'Show strokes' }).check();
    expect(errors).toEqual([]);
  });

  test('Remove environment, Undo brings it back; a map that is not a lat-long, or a cut one, is refused by name', async () => {
    await page.getByRole('button', { name: 'Remove environment' }).click();
    await page.waitForFunction(() => document.querySelector('#environment-readout')?.textContent === '');
    await page.getByRole('button', { name: 'Undo' }).click();
    await page.waitForFunction((name) => document.querySelector('#environment-readout')?.textContent?.startsWith(name), HDRI);
    const header = '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 12\n';
    await openEnvironment('strip.hdr', Buffer.concat([Buffer.from(header), Buffer.alloc(4 * 12 * 4, 128)]));
    await page.waitForFunction(() => /Could not open the environment/.test(document.querySelector('[role=status]')?.textContent ?? ''));
    expect(await statusText(page)).toBe('Could not open the environment: strip.hdr: is 12 × 4: a lat-long environment is twice as wide as it is high. The design is unchanged.');
    await openEnvironment('cut.hdr', studio.subarray(0, 5000));
    await page.waitForFunction(() => /Could not open the environment: cut\.hdr: /.test(document.querySelector('[role=status]')?.textContent ?? ''));
    expect(await page.locator('#environment-readout').textContent()).toMatch(new RegExp(`^${HDRI.replace(/\./g, '\\.')}`));
    expect(errors).toEqual([]);
  });

  test('a reload brings the environment back with the correction; Save session names it', async () => {
    const before = (await exportEnvironment(page)).files['environment.hdr'];
    await page.waitForTimeout(1200); // (the autosave's debounce)
    await page.reload();
    await waitForComputedTransfer(page);
    await page.waitForFunction((name) => document.querySelector('#environment-readout')?.textContent?.startsWith(`${name}: 1024 × 512`), HDRI);
    const after = (await exportEnvironment(page)).files['environment.hdr'];
    expect(Buffer.compare(Buffer.from(after), Buffer.from(before)), 'the same corrected environment after the reload').toBe(0);
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
    const saved = JSON.parse(readFileSync((await download.path())!, 'utf8'));
    expect(saved.environment).toEqual({ image: HDRI, strength: 1 });
    expect(errors).toEqual([]);
  });

  test('dropping an HDR asks whether it lights the model or stands behind it; Esc leaves all as it was', async () => {
    const drop = async () => {
      const dataTransfer = await page.evaluateHandle((bytes) => {
        const transfer = new DataTransfer();
        transfer.items.add(new File([new Uint8Array(bytes)], 'park.hdr', { type: 'image/vnd.radiance' }));
        return transfer;
      }, Array.from(readFileSync(fixturePath('hdri/rooitou_park_1k.hdr'))));
      await page.dispatchEvent('canvas[aria-label="Viewport"]', 'drop', { dataTransfer });
      await page.getByRole('dialog', { name: 'Open park.hdr as…' }).waitFor();
    };
    await drop();
    await screenshot(page, '82-drop-hdr-choice');
    await page.keyboard.press('Escape');
    await page.getByRole('dialog').waitFor({ state: 'hidden' });
    expect(await page.locator('#environment-readout').textContent()).toMatch(/^studio_small_03_1k\.hdr/);
    expect(await page.locator('#background-readout').textContent()).toBe('');
    await drop();
    await page.getByRole('button', { name: 'Background', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('#background-readout')?.textContent?.startsWith('park.hdr'));
    await drop();
    await page.getByRole('button', { name: 'Environment', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('#environment-readout')?.textContent?.startsWith('park.hdr: 1024 × 512'));
    expect(errors).toEqual([]);
  });

  test('the app and the command line agree: the saved session, solved by illumbrush, exports the app\'s corrected environment', async () => {
    const app = decodeRGBE((await exportEnvironment(page)).files['environment.hdr'], 'environment.hdr');
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
    const dir = mkdtempSync(join(tmpdir(), 'ib-env-agree-'));
    try {
      const sessionPath = join(dir, 'design.ibsession.json');
      copyFileSync((await download.path())!, sessionPath);
      writeFileSync(join(dir, 'park.hdr'), readFileSync(fixturePath('hdri/rooitou_park_1k.hdr')));
      const run = spawnSync(resolve('bin/illumbrush'), ['solve', sessionPath, '--out', join(dir, 'out')], { encoding: 'utf8', timeout: 120_000 });
      expect(run.status, run.stderr).toBe(0);
      const cli = decodeRGBE(new Uint8Array(readFileSync(join(dir, 'out', 'environment.hdr'))), 'environment.hdr');
      expect([cli.width, cli.height]).toEqual([app.width, app.height]);
      let worst = 0, peak = 0;
      for (let k = 0; k < app.data.length; k++) { worst = Math.max(worst, Math.abs(cli.data[k] - app.data[k]) / Math.max(app.data[k], 1e-3)); peak = Math.max(peak, app.data[k]); }
      console.log(`app vs illumbrush solve on the saved session: environment.hdr within ${(100 * worst).toFixed(2)} % a value (peak ${peak.toFixed(0)})`);
      expect(worst).toBeLessThan(0.02); // (RGBE keeps 8 bits of mantissa: one step is 0.4–0.8 %)
      // …and it is a corrected map, not the park as captured (the stroke is still in the design).
      const park = decodeRGBE(new Uint8Array(readFileSync(fixturePath('hdri/rooitou_park_1k.hdr'))), 'park.hdr');
      expect(app.data.filter((v, k) => Math.abs(v - park.data[k]) > 0.01 * park.data[k] + 1e-4).length / app.data.length).toBeGreaterThan(0.1);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
    expect(errors).toEqual([]);
  });
});
