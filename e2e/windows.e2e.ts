// The app in a laptop's window, at 1280×800 and 1024×640 (and the toolbar at 800×600 too): the
// shortcuts overlay fits and scrolls with Close in view, every toolbar control is on screen and
// takes a click, each action replaces the status bar's last message (deselect, a lobe switch, Solve
// in deferred mode), the stroke list's rename and hide leave the tool in hand alone, typed rotation
// angles stay as typed, the undo history survives a reload, and a long message wraps to two lines
// and opens in full on a click.
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import {
  cornerSquare, drag, line, launch, modelBox, openApp, screenshot, solveCount, statusText, viewportGrid, waitForComputedTransfer, waitForSolves,
  watchErrors,
} from './harness.ts';

const SIZES = [
  { width: 1280, height: 800 },
  { width: 1024, height: 640 },
];

let browser: Browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => {
  await browser?.close();
});

/** Every control of the toolbar: inside the window and the toolbar, and the element a click at its centre reaches. */
async function toolbarReachable(page: Page): Promise<{ name: string; reachable: boolean }[]> {
  return page.evaluate(() => {
    const bar = document.querySelector('[role="toolbar"]')!.getBoundingClientRect();
    return [...document.querySelectorAll<HTMLButtonElement>('[role="toolbar"] button')].map((button) => {
      const r = button.getBoundingClientRect();
      const inside = r.left >= 0 && r.top >= 0 && r.right <= innerWidth && r.bottom <= bar.bottom + 0.5 && r.width > 0;
      const hit = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);
      return { name: button.textContent ?? '', reachable: inside && (hit === button || button.contains(hit)) };
    });
  });
}

const pressed = (page: Page, name: string) => page.getByRole('button', { name, exact: true }).getAttribute('aria-pressed');

describe('the app fits the window', () => {
  for (const size of SIZES) {
    describe(`${size.width}×${size.height}`, () => {
      let page: Page;
      let errors: string[];
      beforeAll(async () => {
        const context = await browser.newContext({ viewport: size, acceptDownloads: true });
        page = await context.newPage();
        errors = watchErrors(page);
        await openApp(page);
      });

      test('the shortcuts overlay fits, its list scrolls, and Close stays in view', async () => {
        await page.keyboard.press('?');
        const dialog = page.getByRole('dialog', { name: 'Keyboard and mouse' });
        await expect.poll(() => dialog.isVisible()).toBe(true);
        const box = (await dialog.boundingBox())!;
        expect(box.y).toBeGreaterThanOrEqual(0);
        expect(box.y + box.height).toBeLessThanOrEqual(size.height);
        const close = (await page.getByRole('button', { name: 'Close' }).boundingBox())!;
        expect(close.y + close.height).toBeLessThanOrEqual(size.height);
        const list = page.getByLabel('Shortcuts');
        const fits = await list.evaluate((dl) => dl.scrollHeight <= dl.clientHeight);
        if (!fits) {
          // The keyboard scrolls it (the list has the focus), and so does the wheel.
          await page.keyboard.press('End');
          await expect.poll(() => list.evaluate((dl) => dl.scrollTop)).toBeGreaterThan(0);
          await list.evaluate((dl) => (dl.scrollTop = 0));
          await list.hover();
          await page.mouse.wheel(0, 400);
          await expect.poll(() => list.evaluate((dl) => dl.scrollTop)).toBeGreaterThan(0);
        }
        // The last entry can be brought into view inside the dialog.
        const last = list.locator('dd').last();
        await last.scrollIntoViewIfNeeded();
        const lastBox = (await last.boundingBox())!;
        expect(lastBox.y + lastBox.height).toBeLessThanOrEqual(close.y + 1);
        await screenshot(page, `50-help-${size.width}x${size.height}`);
        await page.getByRole('button', { name: 'Close' }).click();
        await expect.poll(() => dialog.isVisible()).toBe(false);
      });

      test('every toolbar control is on screen and takes a click (and at 800×600)', async () => {
        for (const width of [size.width, 800]) {
          await page.setViewportSize(width === size.width ? size : { width: 800, height: 600 });
          const controls = await toolbarReachable(page);
          expect(controls.length).toBeGreaterThanOrEqual(11);
          expect(controls.filter((c) => !c.reachable).map((c) => c.name), `at ${width} px`).toEqual([]);
          if (width === 800) await screenshot(page, `51-toolbar-800x600`);
        }
        await page.setViewportSize(size);
      });

      test('each action replaces the last message: deselect, a lobe switch, Solve in deferred mode', async () => {
        const corner = await cornerSquare(page);
        const model = modelBox(await viewportGrid(page), corner);
        const path = line([model.x + 0.35 * model.w, model.y + 0.45 * model.h], [model.x + 0.6 * model.w, model.y + 0.43 * model.h], 10);
        let solves = await solveCount(page);
        await drag(page, path);
        await waitForSolves(page, solves + 1);
        await page.keyboard.press('v');
        await page.mouse.click(...path[5]);
        await expect.poll(() => statusText(page)).toMatch(/^Selected s1/);
        await page.keyboard.press('Escape');
        await expect.poll(() => statusText(page)).toBe('Deselected s1.');

        solves = await solveCount(page);
        await page.getByLabel('Specular model').selectOption('ggx');
        await waitForSolves(page, solves + 1);
        await expect.poll(() => statusText(page)).toMatch(/^Specular: GGX, roughness 0\.\d\d/);

        await page.getByRole('checkbox', { name: 'Immediate update' }).uncheck();
        await page.getByRole('button', { name: 'Solve', exact: true }).click();
        await expect.poll(() => statusText(page)).toMatch(/^Solved: \d bands, [\d,]+ painted vertices, \d+\.\d ms\.$/);
        await page.getByRole('checkbox', { name: 'Immediate update' }).check();
      });

      test('renaming or hiding a stroke in the list leaves the tool in hand', async () => {
        await page.keyboard.press('b');
        expect(await pressed(page, 'Diffuse brush')).toBe('true');
        const name = page.getByRole('list', { name: 'Strokes' }).locator('li').first().getByRole('textbox');
        await name.click();
        await name.fill('Key light');
        await name.press('Enter');
        await expect.poll(() => statusText(page)).toBe('Renamed the stroke to "Key light".');
        expect(await pressed(page, 'Diffuse brush')).toBe('true');
        expect(await pressed(page, 'Select stroke')).toBe('false');
        const solves = await solveCount(page);
        await page.getByRole('button', { name: 'Hide Key light' }).click();
        await waitForSolves(page, solves + 1);
        expect(await pressed(page, 'Diffuse brush')).toBe('true');
        await page.getByRole('button', { name: 'Hide Key light' }).click();
      });

      test('typed rotation angles are kept: pitch 120 stays 120 (not yaw 180, pitch 60, roll 180)', async () => {
        const field = (name: string) => page.getByRole('spinbutton', { name, exact: true });
        const fields = () => Promise.all(['Yaw', 'Pitch', 'Roll'].map((name) => field(name).inputValue()));
        let solves = await solveCount(page);
        await field('Pitch').fill('120');
        await field('Pitch').press('Enter');
        await waitForSolves(page, solves + 1);
        expect(await fields()).toEqual(['0', '120', '0']);
        // The next field typed keeps the others as typed, and the rotation is the one all three make.
        solves = await solveCount(page);
        await field('Roll').fill('10');
        await field('Roll').press('Enter');
        await waitForSolves(page, solves + 1);
        expect(await fields()).toEqual(['0', '120', '10']);
        await field('Yaw').fill('');
        await field('Yaw').press('Tab');
        expect(await statusText(page)).toBe('Yaw takes a number of degrees: it is back to 0°.');
        expect(await fields()).toEqual(['0', '120', '10']);
        // Reset: the designed orientation, and the fields say so.
        solves = await solveCount(page);
        await page.getByRole('button', { name: 'Reset rotation' }).click();
        await waitForSolves(page, solves + 1);
        expect(await fields()).toEqual(['0', '0', '0']);
      });

      test('the undo history survives a reload: Undo steps back, Redo forward', async () => {
        const strokes = () => page.getByRole('list', { name: 'Strokes' }).locator('li').count();
        const corner = await cornerSquare(page);
        const model = modelBox(await viewportGrid(page), corner);
        const path = line([model.x + 0.4 * model.w, model.y + 0.6 * model.h], [model.x + 0.6 * model.w, model.y + 0.62 * model.h], 8);
        await page.keyboard.press('b');
        const before = await strokes();
        let solves = await solveCount(page);
        await drag(page, path);
        await waitForSolves(page, solves + 1);
        expect(await strokes()).toBe(before + 1);
        await page.reload();
        await waitForComputedTransfer(page);
        expect(await strokes()).toBe(before + 1);
        const undo = page.getByRole('button', { name: 'Undo', exact: true });
        expect(await undo.isDisabled()).toBe(false);
        solves = await solveCount(page);
        await undo.click();
        await waitForSolves(page, solves + 1);
        expect(await strokes()).toBe(before);
        solves = await solveCount(page);
        await page.getByRole('button', { name: 'Redo', exact: true }).click();
        await waitForSolves(page, solves + 1);
        expect(await strokes()).toBe(before + 1);
      });

      test('a long message wraps to two lines and opens in full on a click', async () => {
        const longName = `${'a-model-with-a-very-long-file-name-'.repeat(12)}.obj`;
        const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open model', exact: true }).click()]);
        await chooser.setFiles({ name: longName, mimeType: 'text/plain', buffer: Buffer.from('this is not a mesh') });
        const message = page.getByRole('status');
        await expect.poll(() => message.textContent()).toContain(longName);
        const lineHeight = await message.evaluate((m) => parseFloat(getComputedStyle(m).lineHeight));
        const clamped = (await message.boundingBox())!;
        expect(clamped.height).toBeLessThanOrEqual(2 * lineHeight + 1);
        expect(clamped.height).toBeGreaterThan(1.5 * lineHeight); // two lines, not one cut off
        await message.click();
        const open = (await message.boundingBox())!;
        expect(open.height).toBeGreaterThan(2 * lineHeight + 1);
        expect(open.y).toBeGreaterThanOrEqual(0);
        expect(await message.evaluate((m) => m.scrollHeight <= m.clientHeight + 1)).toBe(true); // all of it shows
        // …on top: what is at its middle is the message itself, nothing clips or covers it.
        expect(await message.evaluate((m) => {
          const r = m.getBoundingClientRect();
          return m.contains(document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2));
        })).toBe(true);
        await screenshot(page, `52-long-message-${size.width}x${size.height}`);
        await message.click();
        expect((await message.boundingBox())!.height).toBeLessThanOrEqual(2 * lineHeight + 1);
        expect(errors).toEqual([]);
      });
    });
  }
});
