// Session files in (journey 6, second half): a session on the built-in bunny opens at once; one
// on a model file waits until that file is opened; a bad one changes nothing; ?session=URL opens
// a session served from the same origin, with its model fetched next to it.
import { readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, test } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import { parseSession } from '../src/core/formats/sessionFile.ts';
import { baseUrl, cornerSquare, frames, openApp, pixelsAt, screenshot, solveCount, statusText, waitForComputedTransfer, waitForSolves, watchErrors, withApp } from './harness.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';

const torusObj = readFileSync(fixturePath('meshes/torus.obj'));

let context: BrowserContext;
let page: Page;
let errors: string[];
withApp((app) => ({ context, page, errors } = app));

/** A session painting the given vertices warm orange (vertices form, as the contract allows). */
function session(mesh: string, vertices: number[], extra: object = {}): string {
  return JSON.stringify({
    format: 'illumination-brush-session', version: 1, mesh,
    transfer: { shadows: true, samples: 64, bounces: 0 },
    strokes: [{ id: 'warm', kind: 'diffuse', color: [1.0, 0.35, 0.05], vertices }],
    ...extra,
  });
}

async function choose(button: string, name: string, buffer: Buffer): Promise<void> {
  const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: button, exact: true }).click()]);
  await chooser.setFiles({ name, mimeType: 'application/octet-stream', buffer });
}

async function savedSession() {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
  return parseSession(readFileSync((await download.path())!, 'utf8'), download.suggestedFilename());
}

async function cornerCentre() {
  const corner = await cornerSquare(page);
  return (await pixelsAt(page, [[corner.x + corner.w / 2, corner.y + corner.h / 2]]))[0];
}

describe('sessions', () => {
  test('a session on builtin:bunny opens at once and relights the bunny; Undo goes back', async () => {
    const white = await cornerCentre();
    const vertices = Array.from({ length: 400 }, (_, k) => k * 7);
    const solves = await solveCount(page);
    await choose('Open session', 'warm.ibsession.json', Buffer.from(session('builtin:bunny', vertices)));
    await waitForSolves(page, solves + 1);
    await screenshot(page, '11-session-bunny');
    expect(await statusText(page)).toMatch(/opened warm\.ibsession\.json/i);
    const warm = await cornerCentre();
    expect(warm[0] - warm[2], `corner sphere ${warm} should be warm`).toBeGreaterThan(60);
    expect((await savedSession()).strokes.map((s) => s.id)).toEqual(['warm']);

    const again = await solveCount(page);
    await page.keyboard.press('Control+z');
    await waitForSolves(page, again + 1);
    expect(await cornerCentre()).toEqual(white);
    expect(errors).toEqual([]);
  });

  test('a bad session names what is wrong and changes nothing', async () => {
    const before = await cornerCentre();
    const bad = session('builtin:bunny', [1, 2, 3]).replace('[1,0.35,0.05]', '[1,0.35]');
    await choose('Open session', 'bad.ibsession.json', Buffer.from(bad));
    await expect.poll(() => statusText(page)).toMatch(/bad\.ibsession\.json/);
    const message = await statusText(page);
    expect(message).toMatch(/color/);
    expect(message).toMatch(/nothing was changed/i);
    await frames(page);
    expect(await cornerCentre()).toEqual(before);
    expect(await page.locator('#model-readout').textContent()).toMatch(/bunny/);
  });

  test('a session on a model file waits for that file, then opens on it', async () => {
    await choose('Open session', 'ring.ibsession.json', Buffer.from(session('models/torus.obj', [0, 1, 2, 3, 4, 5, 6, 7, 8, 9])));
    await expect.poll(() => statusText(page)).toMatch(/open that model file/i);
    expect(await statusText(page)).toContain('torus.obj');
    expect(await page.locator('#model-readout').textContent()).toMatch(/bunny/);

    const solves = await solveCount(page);
    await choose('Open model', 'torus.obj', torusObj);
    await waitForSolves(page, solves + 1);
    await waitForComputedTransfer(page);
    await screenshot(page, '12-session-torus');
    expect(await page.locator('#model-readout').textContent()).toMatch(/torus\.obj · 2,304 vertices/);
    const saved = await savedSession();
    expect(saved.mesh).toBe('models/torus.obj');
    expect(saved.strokes[0].vertices).toEqual([0, 1, 2, 3, 4, 5, 6, 7, 8, 9]);
    expect(errors).toEqual([]);
  });

  test('?session=URL opens a session served from the same origin, its model fetched beside it', async () => {
    const fresh = await context.browser()!.newContext({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
    const other = await fresh.newPage();
    const otherErrors = watchErrors(other);
    await other.route('**/designs/ring.ibsession.json', (route) => route.fulfill({ body: session('meshes/torus.obj', [100, 101, 102, 103, 104]), contentType: 'application/json' }));
    await other.route('**/designs/meshes/torus.obj', (route) => route.fulfill({ body: torusObj, contentType: 'text/plain' }));
    await other.goto(new URL('?samples=64&session=designs/ring.ibsession.json', baseUrl()).href);
    await waitForComputedTransfer(other);
    await other.screenshot({ path: resolve(dirname(fileURLToPath(import.meta.url)), 'screenshots/13-session-url.png') });
    expect(await other.locator('#model-readout').textContent()).toMatch(/torus\.obj · 2,304 vertices/);
    // The design now lives in the autosave: the address no longer names the session, so a reload keeps edits.
    expect(new URL(other.url()).searchParams.has('session')).toBe(false);
    expect(new URL(other.url()).searchParams.get('samples')).toBe('64');
    await openApp(other, new URL(other.url()).search);
    expect(await other.locator('#model-readout').textContent()).toMatch(/torus\.obj/);
    expect(otherErrors).toEqual([]);
    await fresh.close();
  });
});
