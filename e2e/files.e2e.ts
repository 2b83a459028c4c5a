// Files in and out, and journey 6 (coming back tomorrow): a broken model changes nothing; Save
// session and Export environment download files the project's own readers accept; a reload
// brings the design back; a corrupt autosave starts fresh with a message.
import { readFileSync } from 'node:fs';
import { describe, expect, test } from 'vitest';
import type { Download, Page } from 'playwright-core';
import { parseSession } from '../src/core/formats/sessionFile.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { shToLatLong } from '../src/core/sh/latlong.ts';
import { targetRadianceFromPick } from '../src/core/color/colorPick.ts';
import {
  autosavedText, channelDistance, cornerSquare, drag, exportEnvironment, frames, line, modelBox, pickColor, pixelsAt, screenshot, setAutosavedText, solveCount,
  statusText, viewportGrid, waitForComputedTransfer, waitForSolves, withApp,
} from './harness.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

async function chooseFile(button: string, file: { name: string; mimeType: string; buffer: Buffer }): Promise<void> {
  const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: button, exact: true }).click()]);
  await chooser.setFiles(file);
}

async function downloadText(download: Download): Promise<Buffer> {
  return readFileSync((await download.path())!);
}

let strokePath: [number, number][] = [];

describe('files and autosave', () => {
  test('a broken model file gives a clear message and leaves the bunny and its strokes alone', async () => {
    const corner = await cornerSquare(page);
    const box = modelBox(await viewportGrid(page), corner);
    strokePath = line([box.x + 0.3 * box.w, box.y + 0.5 * box.h], [box.x + 0.6 * box.w, box.y + 0.45 * box.h], 12);
    await pickColor(page, 'Brush color', '#ff8000');
    const solves = await solveCount(page);
    await drag(page, strokePath);
    await waitForSolves(page, solves + 1);
    const before = await viewportGrid(page);

    await chooseFile('Open model', { name: 'broken.obj', mimeType: 'text/plain', buffer: Buffer.from('v 0 0 0\nv 1 0 0\nf 1 2 7\n') });
    await expect.poll(() => statusText(page)).toMatch(/broken\.obj/);
    await screenshot(page, '06-broken-model');
    const message = await statusText(page);
    expect(message).toMatch(/could not open the model/i);
    expect(message).toMatch(/unchanged/);
    await expect.poll(() => page.locator('#status-message').getAttribute('class')).toMatch(/error/);
    expect(await page.locator('#model-readout').textContent()).toMatch(/bunny/);
    await frames(page);
    const after = await viewportGrid(page);
    const worst = Math.max(...after.pixels.map((p, k) => channelDistance(p, before.pixels[k])));
    expect(worst, 'the view changed after a failed open').toBeLessThanOrEqual(1);
    expect(errors).toEqual([]);
  });

  test('Save session downloads a session file parseSession accepts, with the painted stroke', async () => {
    const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
    expect(download.suggestedFilename()).toBe('design.ibsession.json');
    const session = parseSession((await downloadText(download)).toString('utf8'), 'design.ibsession.json');
    expect(session.mesh).toBe('builtin:bunny');
    expect(session.strokes).toHaveLength(1);
    const [stroke] = session.strokes;
    expect(stroke.kind).toBe('diffuse');
    expect(stroke.path!.length).toBeGreaterThanOrEqual(5);
    expect(stroke.radius).toBeGreaterThan(0);
    const expected = targetRadianceFromPick('#ff8000', 0, 1);
    stroke.color.forEach((c, k) => expect(c).toBeCloseTo(expected[k], 6));
    for (const p of stroke.path!) {
      expect(p.face).toBeGreaterThanOrEqual(0);
      expect(p.bary.reduce((a, b) => a + b, 0)).toBeCloseTo(1, 6);
    }
    expect(session.transfer.samples).toBe(64);
  });

  test('Export environment downloads bunny-lighting.zip: environment.hdr (1024×512 lat-long) and lighting.json that agree', async () => {
    const exported = await exportEnvironment(page);
    expect(exported.name).toBe('bunny-lighting.zip');
    // With the diffuse and specular parts on their own (no specular light painted here: the
    // environment is the diffuse light alone; e2e/specular.e2e.ts checks the sum).
    const names = ['environment.hdr', 'diffuse.hdr', 'specular.hdr', 'lighting.json', 'lighting-three.js', 'lighting.glsl', 'lighting-unity.cs', 'blender-world.py'];
    expect(Object.keys(exported.files)).toEqual(names);
    // On request, the same files one by one, byte for byte.
    await page.getByLabel('Export as').selectOption('files');
    const downloads: Download[] = [];
    page.on('download', (d) => downloads.push(d));
    await page.getByRole('button', { name: 'Export environment' }).click();
    await expect.poll(() => downloads.length).toBe(8);
    page.removeAllListeners('download');
    await page.getByLabel('Export as').selectOption('zip');
    expect(downloads.map((d) => d.suggestedFilename()).sort()).toEqual([...names].sort());
    for (const download of downloads) expect(new Uint8Array(await downloadText(download)), download.suggestedFilename()).toEqual(exported.files[download.suggestedFilename()]);
    const hdrBytes = Buffer.from(exported.files['environment.hdr']);
    const header = hdrBytes.subarray(0, 80).toString('latin1');
    expect(header).toMatch(/^#\?RADIANCE\n/);
    expect(header).toContain('FORMAT=32-bit_rle_rgbe');
    expect(header).toContain('-Y 512 +X 1024');
    const lighting = JSON.parse(new TextDecoder().decode(exported.files['lighting.json']));
    expect(lighting.format).toBe('illumination-brush-lighting');
    expect(lighting.version).toBe(1);
    expect(lighting.coefficients).toHaveLength(lighting.bands * lighting.bands);
    // The picture is the lighting: decode it and compare with the coefficients, pixel by pixel.
    const image = decodeRGBE(new Uint8Array(hdrBytes));
    const expected = shToLatLong(lighting.coefficients.flat(), lighting.bands, 1024);
    // RGBE shares one exponent per pixel: each channel is exact to 1/256 of the pixel's brightest.
    let worst = 0;
    for (let p = 0; p < expected.length / 3; p += 31) {
      const peak = Math.max(expected[3 * p], expected[3 * p + 1], expected[3 * p + 2], 1e-6);
      for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(image.data[3 * p + c] - Math.max(0, expected[3 * p + c])) / peak);
    }
    expect(image.width).toBe(1024);
    expect(image.height).toBe(512);
    expect(worst, 'decoded environment.hdr vs shToLatLong(lighting.json)').toBeLessThan(1 / 128);
  });

  test('a reload brings the design back: same strokes, same picture', async () => {
    await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
    await frames(page);
    const before = await pixelsAt(page, strokePath);
    await page.reload();
    await waitForComputedTransfer(page);
    await screenshot(page, '07-after-reload');
    expect(await page.getByRole('checkbox', { name: 'Show strokes' }).isChecked()).toBe(false);
    const after = await pixelsAt(page, strokePath);
    const worst = Math.max(...after.map((p, k) => channelDistance(p, before[k])));
    expect(worst, `before ${JSON.stringify(before)} after ${JSON.stringify(after)}`).toBeLessThanOrEqual(2);
    const saved = await autosavedText(page);
    expect(parseSession(saved!, 'autosave').strokes).toHaveLength(1);
    expect(errors).toEqual([]);
  });

  test('a corrupt autosave is set aside with a message, and the bunny opens under the default light', async () => {
    await setAutosavedText(page, '{"format": "illumination-brush-session", "version": 1, "mesh": 42}');
    await page.reload();
    await waitForComputedTransfer(page);
    await expect.poll(() => statusText(page)).toMatch(/autosaved design could not be read/i);
    await screenshot(page, '08-corrupt-autosave');
    const rect = (await page.getByLabel('Viewport').boundingBox())!;
    const [centre] = await pixelsAt(page, [[rect.x + rect.width / 2, rect.y + rect.height / 2]]);
    expect(Math.max(...centre) - Math.min(...centre), `centre ${centre} should be neutral white light`).toBeLessThan(8);
    expect(Math.min(...centre)).toBeGreaterThan(100);
    expect(errors).toEqual([]);
  });

  test('opening a model from disk, then a long transfer shows progress with Cancel', async () => {
    const bust = readFileSync(fixturePath('meshes/demosthenes-low-res.obj'));
    let solves = await solveCount(page);
    await chooseFile('Open model', { name: 'demosthenes-low-res.obj', mimeType: 'text/plain', buffer: bust });
    await waitForSolves(page, solves + 1);
    await waitForComputedTransfer(page);
    await screenshot(page, '09-bust-opened');
    expect(await page.locator('#model-readout').textContent()).toMatch(/demosthenes-low-res\.obj · 8,394 vertices/);
    const rect = (await page.getByLabel('Viewport').boundingBox())!;
    const [centre] = await pixelsAt(page, [[rect.x + rect.width / 2, rect.y + rect.height / 2]]);
    expect(Math.min(...centre), `centre ${centre}: the bust should be framed and lit`).toBeGreaterThan(60);

    // 1024 samples on 8,394 vertices takes seconds here: the progress bar appears, Cancel stops it.
    await page.getByLabel('Samples').selectOption('1024');
    const progress = page.locator('#progress');
    await expect.poll(() => progress.getAttribute('class'), { timeout: 20_000 }).toMatch(/visible/);
    expect(await statusText(page)).toMatch(/computing light transport for demosthenes/i);
    await expect.poll(() => page.locator('#progress-bar').evaluate((p) => (p as HTMLProgressElement).value)).toBeGreaterThan(0);
    await screenshot(page, '10-progress');
    await page.getByRole('button', { name: 'Cancel' }).click();
    await expect.poll(() => statusText(page)).toMatch(/cancelled/i);
    expect(await progress.getAttribute('class')).not.toMatch(/visible/);

    // Undo twice: back to 64 samples (its transfer is still at hand), then back to the bunny.
    solves = await solveCount(page);
    await page.getByRole('button', { name: 'Undo' }).click();
    await waitForSolves(page, solves + 1);
    expect(await page.getByLabel('Samples').inputValue()).toBe('64');
    solves = await solveCount(page);
    await page.getByRole('button', { name: 'Undo' }).click();
    await waitForSolves(page, solves + 1);
    expect(await page.locator('#model-readout').textContent()).toMatch(/bunny/);
    expect(errors).toEqual([]);
  });

  test('dropping a model file on the page opens it', async () => {
    const torus = readFileSync(fixturePath('meshes/torus.obj'), 'utf8');
    const solves = await solveCount(page);
    const dataTransfer = await page.evaluateHandle((text) => {
      const transfer = new DataTransfer();
      transfer.items.add(new File([text], 'torus.obj', { type: 'text/plain' }));
      return transfer;
    }, torus);
    await page.dispatchEvent('canvas[aria-label="Viewport"]', 'dragenter', { dataTransfer });
    expect(await page.locator('#viewport-wrap').getAttribute('class')).toMatch(/dropping/);
    await page.dispatchEvent('canvas[aria-label="Viewport"]', 'drop', { dataTransfer });
    await waitForSolves(page, solves + 1);
    await waitForComputedTransfer(page);
    await screenshot(page, '11-dropped-torus');
    expect(await page.locator('#model-readout').textContent()).toMatch(/torus\.obj · 2,304 vertices · 4,608 triangles/);
    expect(await page.locator('#viewport-wrap').getAttribute('class')).not.toMatch(/dropping/);
    expect(errors).toEqual([]);
  });
});
