// Two tabs never overwrite each other's work: each tab autosaves its own design (a reload finds it
// again), a new tab continues the most recent design no tab has open and offers the others, a
// duplicated tab becomes a copy, models are kept per opened file, the single-slot autosave of
// earlier versions is moved over, old designs are pruned to the cap, and an autosave that fails
// says so once while painting goes on.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import type { Browser, BrowserContext, Page } from 'playwright-core';
import { parseSession } from '../src/core/formats/sessionFile.ts';
import type { Session } from '../src/core/formats/Session.ts';
import { albedoFromHex, targetRadianceFromPick } from '../src/core/color/colorPick.ts';
import { LEGACY_SESSION_KEY, TAB_DESIGN_KEY, designInfoKey, designKey } from '../src/app/autosave.ts';
import {
  TEST_SAMPLES, autosavedText, baseUrl, cornerSquare, drag, frames, launch, line, modelBox, newContext, pickColor, screenshot,
  statusText, viewportGrid,
} from './harness.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';

const RED = '#ff2000', GREEN = '#20ff20', BLUE = '#2040ff', YELLOW = '#ffe020';
const APP = () => new URL(`?samples=${TEST_SAMPLES}`, baseUrl()).href;

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/** Waits until the app can be painted on (light transport ready, light solved and drawn). */
async function ready(page: Page): Promise<void> {
  await page.waitForFunction(() => {
    const canvas = document.querySelector<HTMLCanvasElement>('canvas[aria-label="Viewport"]');
    return canvas?.dataset.ready === 'true' && Number(canvas.dataset.solves ?? 0) >= 1;
  }, undefined, { timeout: 90_000 });
  await frames(page);
}

async function open(context: BrowserContext, errors: string[]): Promise<Page> {
  const page = await context.newPage();
  page.on('pageerror', (e) => errors.push(`${page.url()}: ${e.message}`));
  await page.goto(APP());
  await ready(page);
  return page;
}

async function reload(page: Page): Promise<void> {
  await page.reload();
  await ready(page);
}

const strokeRows = (page: Page) => page.getByRole('list', { name: 'Strokes' }).locator('li');

/** One diffuse stroke across the model at height `fy` of its box, in colour `hex`. */
async function paint(page: Page, hex: string, fy: number): Promise<void> {
  await page.bringToFront(); // the tab one paints in is the one in front (a tab behind draws no frames)
  await frames(page);
  const box = modelBox(await viewportGrid(page), await cornerSquare(page));
  const path = line([box.x + 0.3 * box.w, box.y + fy * box.h], [box.x + 0.6 * box.w, box.y + (fy - 0.03) * box.h], 12);
  await pickColor(page, 'Brush color', hex);
  const before = await strokeRows(page).count();
  await drag(page, path);
  await expect.poll(() => strokeRows(page).count()).toBe(before + 1);
}

async function savedSession(page: Page): Promise<Session> {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
  return parseSession(readFileSync((await download.path())!, 'utf8'), download.suggestedFilename());
}

/** Which of the test's colours each stroke was painted in (its target radiance, exactly). */
function colours(session: Session): string[] {
  const names: Record<string, string> = { [RED]: 'red', [GREEN]: 'green', [BLUE]: 'blue', [YELLOW]: 'yellow' };
  return session.strokes.map((stroke) => {
    const match = Object.keys(names).find((hex) => targetRadianceFromPick(hex, 0, 1).every((c, k) => Math.abs(c - stroke.color[k]) < 1e-6));
    return match ? names[match] : `other ${stroke.color}`;
  });
}

async function autosavedColours(page: Page): Promise<string[]> {
  const text = await autosavedText(page);
  return text === null ? [] : colours(parseSession(text, 'autosave'));
}

const tabDesignId = (page: Page) => page.evaluate((key) => sessionStorage.getItem(key), TAB_DESIGN_KEY);

/** The designs autosaved in the context: id → colours of their strokes. */
async function allDesigns(page: Page): Promise<Map<string, string[]>> {
  const texts: [string, string][] = await page.evaluate((prefix) => {
    const out: [string, string][] = [];
    for (let k = 0; k < localStorage.length; k++) {
      const key = localStorage.key(k)!;
      if (key.startsWith(prefix)) out.push([key.slice(prefix.length), localStorage.getItem(key)!]);
    }
    return out;
  }, designKey(''));
  return new Map(texts.map(([id, text]) => [id, colours(parseSession(text, id))]));
}

describe('tabs', () => {
  let context: BrowserContext;
  const errors: string[] = [];
  let first: Page, second: Page;

  test('two tabs painting at the same time each keep every stroke across reloads', async () => {
    context = await newContext(browser);
    first = await open(context, errors);
    await paint(first, RED, 0.45);
    await expect.poll(() => autosavedColours(first)).toEqual(['red']);

    // The second tab does not take the design the first is editing: it starts its own.
    second = await open(context, errors);
    await expect.poll(() => statusText(second)).toMatch(/open in another tab: this tab starts a new design/i);
    expect(await strokeRows(second).count()).toBe(0);
    await paint(second, GREEN, 0.55);
    await paint(first, BLUE, 0.6);
    await screenshot(second, '90-tabs-second');
    expect(await tabDesignId(first)).not.toBe(await tabDesignId(second));

    await reload(second);
    await reload(first);
    await screenshot(first, '91-tabs-first-reloaded');
    expect(colours(await savedSession(first))).toEqual(['red', 'blue']);
    expect(colours(await savedSession(second))).toEqual(['green']);
    expect(await autosavedColours(first)).toEqual(['red', 'blue']);
    expect(await autosavedColours(second)).toEqual(['green']);
    expect(errors).toEqual([]);
  });

  let third: Page;
  test('a new tab continues the most recent design no tab has open, and offers the other to restore', async () => {
    await first.close();
    await second.close();
    third = await open(context, errors);
    // The first tab's design was changed last: it is the one continued.
    await expect.poll(() => statusText(third)).toMatch(/restored your last autosaved design \(bunny · 2 strokes/i);
    expect(colours(await savedSession(third))).toEqual(['red', 'blue']);
    const notice = third.getByRole('region', { name: 'Autosaved designs' });
    await expect.poll(() => notice.isVisible()).toBe(true);
    expect(await notice.textContent()).toMatch(/1 other design autosaved/);
    expect(await notice.textContent()).toMatch(/bunny · 1 stroke/);
    await screenshot(third, '92-tabs-offered');

    await notice.getByRole('button', { name: /^Restore bunny · 1 stroke/ }).click();
    await expect.poll(() => strokeRows(third).count()).toBe(1);
    await expect.poll(() => statusText(third)).toMatch(/restored bunny · 1 stroke.*stays autosaved/i);
    expect(colours(await savedSession(third))).toEqual(['green']);
    // The design this tab had is offered in its turn.
    await expect.poll(async () => (await notice.textContent()) ?? '').toMatch(/bunny · 2 strokes/);
    const designs = await allDesigns(third);
    expect([...designs.values()].map((c) => c.join(' ')).sort()).toEqual(['green', 'red blue']);
    expect(errors).toEqual([]);
  });

  test('a duplicated tab (its sessionStorage copied) becomes a copy and never writes the original', async () => {
    const id = (await tabDesignId(third))!;
    const dup = await context.newPage();
    dup.on('pageerror', (e) => errors.push(e.message));
    await dup.addInitScript(([key, id]) => {
      if (sessionStorage.getItem(key) === null) sessionStorage.setItem(key, id);
    }, [TAB_DESIGN_KEY, id]);
    await dup.goto(APP());
    await ready(dup);
    await expect.poll(() => statusText(dup)).toMatch(/copy of a design open in another tab/i);
    expect(await tabDesignId(dup)).not.toBe(id);
    expect(colours(await savedSession(dup))).toEqual(['green']);
    await paint(dup, YELLOW, 0.5);
    await paint(third, BLUE, 0.6);
    const designs = await allDesigns(third);
    expect(designs.get(id)).toEqual(['green', 'blue']);
    expect(designs.get((await tabDesignId(dup))!)).toEqual(['green', 'yellow']);
    expect(errors).toEqual([]);
    await context.close();
  });

  test('each tab keeps its own model: two tabs on two model files both reload on theirs', async () => {
    const models = await newContext(browser);
    const a = await open(models, errors);
    const b = await open(models, errors);
    const choose = async (page: Page, name: string) => {
      const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open model', exact: true }).click()]);
      await chooser.setFiles({ name, mimeType: 'application/octet-stream', buffer: readFileSync(fixturePath(`meshes/${name}`)) });
      await expect.poll(() => page.locator('#model-readout').textContent(), { timeout: 60_000 }).toContain(name);
      await ready(page);
    };
    await choose(a, 'torus.obj');
    await choose(b, 'pyramid-ascii.ply');
    await reload(a);
    await reload(b);
    expect(await a.locator('#model-readout').textContent()).toMatch(/torus\.obj · 2,304 vertices/);
    expect(await b.locator('#model-readout').textContent()).toMatch(/pyramid-ascii\.ply/);
    expect(await statusText(a)).not.toMatch(/no longer has/);
    await screenshot(a, '93-tabs-own-model');
    expect(errors).toEqual([]);
    await models.close();
  });

  test('the single-slot autosave of earlier versions opens in a new tab; designs beyond the 10 most recent are pruned', async () => {
    const old = await newContext(browser);
    const page = await open(old, errors);
    const session = (strokes: object[]) => JSON.stringify({ format: 'illumination-brush-session', version: 1, mesh: 'builtin:bunny', transfer: { shadows: true, samples: TEST_SAMPLES, bounces: 0 }, strokes });
    const warm = session([{ id: 'warm', kind: 'diffuse', color: [1, 0.35, 0.05], vertices: Array.from({ length: 300 }, (_, k) => k * 9) }]);
    await page.evaluate(([legacyKey, warm, stale]) => {
      localStorage.setItem(legacyKey, warm);
      // Twelve designs from tabs closed long ago (a day apart, the oldest first).
      for (let k = 0; k < 12; k++) {
        localStorage.setItem(`${stale.text}old${k}`, stale.session);
        localStorage.setItem(`${stale.info}old${k}`, JSON.stringify({ savedAt: 1_600_000_000_000 + k * 86_400_000, writer: 'x', strokes: 0, mesh: 'builtin:bunny' }));
      }
    }, [LEGACY_SESSION_KEY, warm, { text: designKey(''), info: designInfoKey(''), session: session([]) }] as const);

    const next = await open(old, errors);
    expect((await savedSession(next)).strokes.map((s) => s.id)).toEqual(['warm']);
    expect(await next.evaluate((key) => localStorage.getItem(key), LEGACY_SESSION_KEY)).toBeNull();
    const notice = next.getByRole('region', { name: 'Autosaved designs' });
    await expect.poll(async () => (await notice.textContent()) ?? '').toMatch(/9 other designs autosaved/);
    await screenshot(next, '94-tabs-pruned');
    // The migrated design (this tab's) and the 9 most recent old ones: the three oldest are gone.
    const ids = [...(await allDesigns(next)).keys()].sort();
    expect(ids).toHaveLength(10);
    expect(ids.filter((id) => id.startsWith('old')).sort()).toEqual(['old10', 'old11', 'old3', 'old4', 'old5', 'old6', 'old7', 'old8', 'old9']);
    expect(ids).toContain(await tabDesignId(next));
    expect(await page.isClosed()).toBe(false);
    expect(errors).toEqual([]);
    await old.close();
  });
});

describe('autosave failures', () => {
  test('storage full and IndexedDB unavailable: said once each, painting goes on, and once when saving works again', async () => {
    const context = await newContext(browser);
    await context.addInitScript(() => {
      const w = window as unknown as { __statusLog: string[] };
      w.__statusLog = [];
      // Failing until the test says otherwise, across reloads of the tab.
      const failing = () => sessionStorage.getItem('test:storage') !== 'works';
      const setItem = Storage.prototype.setItem;
      Storage.prototype.setItem = function (this: Storage, key: string, value: string) {
        if (failing() && this === window.localStorage) throw new DOMException('The quota has been exceeded.', 'QuotaExceededError');
        return setItem.call(this, key, value);
      };
      const openDb = IDBFactory.prototype.open;
      IDBFactory.prototype.open = function (this: IDBFactory, ...args: [string, number?]) {
        if (failing()) throw new DOMException('IndexedDB is not available in this window.', 'InvalidStateError');
        return openDb.apply(this, args);
      };
      document.addEventListener('DOMContentLoaded', () => {
        const message = document.getElementById('status-message')!;
        new MutationObserver(() => w.__statusLog.push(message.textContent ?? '')).observe(message, { childList: true, characterData: true, subtree: true });
      });
    });
    const errors: string[] = [];
    const page = await open(context, errors);
    const log = () => page.evaluate(() => (window as unknown as { __statusLog: string[] }).__statusLog);
    const count = async (pattern: RegExp) => (await log()).filter((m) => pattern.test(m)).length;
    const mark = page.locator('#autosave-off');

    await paint(page, RED, 0.45);
    await expect.poll(() => count(/^Autosave failed \(storage is full: QuotaExceededError/)).toBe(1);
    expect(await mark.isVisible()).toBe(true);
    expect(await mark.textContent()).toBe('Not autosaved');
    await paint(page, GREEN, 0.55);
    await paint(page, BLUE, 0.6);
    expect(await strokeRows(page).count()).toBe(3);
    await screenshot(page, '95-autosave-failed');

    const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open model', exact: true }).click()]);
    await chooser.setFiles({ name: 'torus.obj', mimeType: 'text/plain', buffer: readFileSync(fixturePath('meshes/torus.obj')) });
    await expect.poll(() => count(/^Could not keep a copy of torus\.obj in this browser \(storage refused it: InvalidStateError/)).toBe(1);
    await ready(page);
    await pickColor(page, 'Albedo', '#c8c8c8'); // another change, saved (and failing) again
    await frames(page, 4);
    expect(await count(/^Autosave failed/)).toBe(1);
    expect(await count(/^Could not keep a copy/)).toBe(1);

    // Storage works again: the next change is saved, and that is said once.
    await page.evaluate(() => sessionStorage.setItem('test:storage', 'works'));
    await pickColor(page, 'Albedo', '#d0d0d0');
    await expect.poll(() => count(/^Autosave works again/)).toBe(1);
    await expect.poll(() => count(/^torus\.obj is kept in this browser again/)).toBe(1);
    expect(await mark.isVisible()).toBe(false);
    await pickColor(page, 'Albedo', '#d8d8d8');
    await frames(page, 4);
    expect(await count(/^Autosave works again/)).toBe(1);

    // What was saved once it worked: the torus (from IndexedDB) and its albedo, after a reload.
    await page.reload();
    await ready(page);
    expect(await page.locator('#model-readout').textContent()).toMatch(/torus\.obj · 2,304 vertices/);
    const saved = await savedSession(page);
    expect(saved.mesh).toBe('torus.obj');
    albedoFromHex('#d8d8d8').forEach((c, k) => expect(saved.material.albedo[k]).toBeCloseTo(c, 12));
    expect((await log()).filter((m) => /unexpected error/i.test(m))).toEqual([]);
    expect(errors).toEqual([]);
    await context.close();
  });
});
