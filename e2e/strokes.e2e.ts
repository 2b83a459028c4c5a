// Issue 4, strokes as objects: paint two strokes with the mouse, select one by clicking it on the
// model, recolour it through Brush color (the light re-solves while the picker moves, one undo
// step when it settles), drag it over the surface, undo everything back to the start (the saved
// session byte for byte), and edit strokes in the list (rename, hide, reorder, delete).
import { readFileSync } from 'node:fs';
import { describe, expect, test } from 'vitest';
import type { Page } from 'playwright-core';
import { parseSession } from '../src/core/formats/sessionFile.ts';
import type { Stroke } from '../src/core/formats/Session.ts';
import { builtinMesh } from '../src/core/mesh/builtinMeshes.ts';
import { surfacePointPosition } from '../src/core/strokes/surfacePoint.ts';
import { targetRadianceFromPick } from '../src/core/color/colorPick.ts';
import {
  autosavedText, cornerSquare, drag, frames, line, modelBox, pickColor, pixelsAt, screenshot, solveCount, statusText,
  viewportGrid, waitForSolves, type RGB, withApp,
} from './harness.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

/** The session file Save session downloads, as its bytes (text). */
async function savedText(): Promise<string> {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
  return readFileSync((await download.path())!, 'utf8');
}

const strokeList = () => page.getByRole('list', { name: 'Strokes' });
const selectedRow = () => strokeList().locator('li[aria-current="true"]');

/** Clicks a button and waits for the solve it causes. */
async function clickAndSolve(name: string): Promise<void> {
  const before = await solveCount(page);
  await page.getByRole('button', { name, exact: true }).click();
  await waitForSolves(page, before + 1);
}

const mesh = builtinMesh('bunny');
function pathPositions(stroke: Stroke): number[][] {
  return stroke.path!.map((p) => Array.from(surfacePointPosition(mesh, p)));
}
const mean = (points: number[][]) => [0, 1, 2].map((c) => points.reduce((s, p) => s + p[c], 0) / points.length);
const distance = (a: number[], b: number[]) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const greenness = (p: RGB) => p[1] - p[0];

let empty = '';
let painted = '';
let pathA: [number, number][] = [];

describe('strokes as objects', () => {
  test('paint two strokes, select one on the model: the list and the surface show the selection', async () => {
    empty = await savedText();
    const corner = await cornerSquare(page);
    const box = modelBox(await viewportGrid(page), corner);
    const at = (fx: number, fy: number): [number, number] => [box.x + fx * box.w, box.y + fy * box.h];
    pathA = line(at(0.32, 0.45), at(0.62, 0.42), 14);
    await pickColor(page, 'Brush color', '#ff8000');
    let solves = await solveCount(page);
    await drag(page, pathA);
    await waitForSolves(page, solves + 1);
    await pickColor(page, 'Brush color', '#2050ff');
    solves = await solveCount(page);
    await drag(page, line(at(0.45, 0.88), at(0.75, 0.86), 14));
    await waitForSolves(page, solves + 1);
    painted = await savedText();
    expect(parseSession(painted, 'painted').strokes.map((s) => s.id)).toEqual(['s1', 's2']);
    await expect.poll(() => strokeList().locator('li').count()).toBe(2);
    await screenshot(page, '21-strokes-painted');

    // V takes Select stroke; a click on the orange stroke selects it.
    await page.keyboard.press('v');
    expect(await page.getByRole('button', { name: 'Select stroke' }).getAttribute('aria-pressed')).toBe('true');
    const before = await pixelsAt(page, pathA.slice(3, -3));
    const middle = pathA[7];
    await page.mouse.click(middle[0], middle[1]);
    await expect.poll(() => selectedRow().count()).toBe(1);
    expect(await selectedRow().getByRole('textbox').inputValue()).toBe('s1');
    expect(await statusText(page)).toMatch(/selected s1/i);
    // Brush color now shows the stroke's own colour.
    expect(await page.getByLabel('Brush color', { exact: true }).inputValue()).toBe('#ff8000');
    await frames(page);
    await screenshot(page, '22-stroke-selected');
    // The highlight: light cyan (high green and blue) appears over the orange stroke.
    const highlighted = await pixelsAt(page, pathA.slice(3, -3));
    const cyan = highlighted.filter((p, k) => p[2] > before[k][2] + 40).length;
    expect(cyan, `selected ${JSON.stringify(highlighted)} vs ${JSON.stringify(before)}`).toBeGreaterThan(0);
    // It stays with Show strokes off (the hatching goes, the selection's marks do not).
    await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
    await frames(page);
    await screenshot(page, '22b-selected-strokes-hidden');
    const grid = await viewportGrid(page, 4);
    const selectionPixels = grid.pixels.filter((p) => p[1] > 200 && p[2] > 200 && p[0] < 190).length;
    expect(selectionPixels, 'light cyan selection marks with Show strokes off').toBeGreaterThan(20);
    await page.getByRole('checkbox', { name: 'Show strokes' }).check();

    // A click on bare surface deselects; a click in the list selects, in both directions.
    const bare = at(0.5, 0.65);
    await page.mouse.click(bare[0], bare[1]);
    await expect.poll(() => selectedRow().count()).toBe(0);
    await strokeList().locator('li').nth(1).locator('.swatch').click();
    expect(await selectedRow().getByRole('textbox').inputValue()).toBe('s2');
    expect(await page.getByLabel('Brush color', { exact: true }).inputValue()).toBe('#2050ff');
    await page.mouse.click(middle[0], middle[1]);
    expect(await selectedRow().getByRole('textbox').inputValue()).toBe('s1');
    expect(errors).toEqual([]);
  });

  test('recolour: the light re-solves while the picker moves, and one undo step when it settles', async () => {
    // Pixels of the shading alone (no hatching, no highlight) along the stroke, before and after.
    const shading = async () => {
      await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
      await page.getByRole('button', { name: 'Select stroke' }).focus();
      await page.keyboard.press('Escape'); // deselect: no highlight
      await frames(page);
      const pixels = await pixelsAt(page, pathA.slice(3, -3));
      await page.getByRole('checkbox', { name: 'Show strokes' }).check();
      await page.mouse.click(pathA[7][0], pathA[7][1]);
      await expect.poll(() => selectedRow().count()).toBe(1);
      return pixels;
    };
    const orange = await shading();
    expect(orange.every((p) => p[0] > p[1] + 40), JSON.stringify(orange)).toBe(true);

    // Dragging in the picker: `input` events only. Each re-solves; nothing is recorded yet.
    const colour = page.getByLabel('Brush color', { exact: true });
    const input = (hex: string) => colour.evaluate((el, hex) => {
      (el as HTMLInputElement).value = hex;
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }, hex);
    for (const hex of ['#c0a000', '#80c020', '#20ff40']) {
      const solves = await solveCount(page);
      await input(hex);
      await waitForSolves(page, solves + 1);
    }
    expect(await autosavedText(page)).toBe(painted); // not yet an edit
    const solves = await solveCount(page);
    await colour.evaluate((el) => el.dispatchEvent(new Event('change', { bubbles: true })));
    await waitForSolves(page, solves + 1);
    await screenshot(page, '23-recoloured');

    const session = parseSession(await savedText(), 'recoloured');
    const [a, b] = session.strokes;
    const expected = targetRadianceFromPick('#20ff40', 0, 1);
    a.color.forEach((c, k) => expect(c).toBeCloseTo(expected[k], 9));
    expect(a.extra?.ui).toMatchObject({ hex: '#20ff40', intensity: 1 });
    expect(a.path).toEqual(parseSession(painted, 'painted').strokes[0].path);
    expect(b).toEqual(parseSession(painted, 'painted').strokes[1]);

    const green = await shading();
    console.log(`recolour: shading along the stroke ${JSON.stringify(orange.slice(0, 3))} → ${JSON.stringify(green.slice(0, 3))}`);
    green.forEach((p, k) => expect(greenness(p), `pixel ${k}: ${orange[k]} → ${p}`).toBeGreaterThan(greenness(orange[k]) + 60));
    expect(errors).toEqual([]);
  });

  test('drag the stroke over the surface: it moves, keeps its points and shape, the light follows', async () => {
    const recolouredText = await savedText();
    const before = parseSession(recolouredText, 'before').strokes[0];
    const grab = pathA[7];
    const solves = await solveCount(page);
    await page.mouse.move(grab[0], grab[1]);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) await page.mouse.move(grab[0] - 2 * k, grab[1] + 7 * k, { steps: 2 });
    await page.mouse.up();
    await waitForSolves(page, solves + 1);
    await frames(page);
    await screenshot(page, '24-dragged');

    const after = parseSession(await savedText(), 'dragged').strokes[0];
    expect(after.id).toBe('s1');
    expect(after.path!.length).toBe(before.path!.length);
    expect(after.color).toEqual(before.color);
    const p0 = pathPositions(before), p1 = pathPositions(after);
    const moved = distance(mean(p0), mean(p1));
    const size = 9.7; // the bunny's height (builtinMeshes.ts)
    console.log(`drag: the stroke's centre moved ${moved.toFixed(3)} (${((100 * moved) / size).toFixed(1)}% of the bunny's height)`);
    expect(moved).toBeGreaterThan(0.05 * size);
    // Its shape: each edge keeps its length (geodesic ≈ chord for these short edges) within 15%.
    for (let k = 1; k < p0.length; k++) {
      const l0 = distance(p0[k - 1], p0[k]), l1 = distance(p1[k - 1], p1[k]);
      expect(Math.abs(l1 - l0), `edge ${k}: ${l0} → ${l1}`).toBeLessThanOrEqual(0.15 * l0 + 1e-3);
    }
    expect(errors).toEqual([]);
  });

  test('undo goes back to the start, byte for byte; redo forward again', async () => {
    const final = await savedText();
    const undo = () => clickAndSolve('Undo');
    await undo(); // the drag
    await undo(); // the recolour
    expect(await savedText()).toBe(painted);
    await undo();
    await undo();
    expect(await savedText()).toBe(empty);
    expect(await page.getByRole('button', { name: 'Undo' }).isEnabled()).toBe(false);
    await expect.poll(() => strokeList().locator('li').count()).toBe(0);
    await screenshot(page, '25-undone');
    for (let k = 0; k < 4; k++) {
      const solves = await solveCount(page);
      await page.keyboard.press('Control+Shift+Z');
      await waitForSolves(page, solves + 1);
    }
    expect(await savedText()).toBe(final);
    expect(errors).toEqual([]);
  });

  test('the list renames, hides, reorders and deletes; shortcuts stay out of the name field', async () => {
    const rows = strokeList().locator('li');
    const name = rows.nth(0).getByRole('textbox');
    const toolBefore = await page.getByRole('button', { name: 'Select stroke' }).getAttribute('aria-pressed');
    await name.click();
    await name.fill('');
    // Real key presses: B (Diffuse brush), V, Backspace and Delete (delete stroke) belong to the field here.
    await name.pressSequentially('Back light vx');
    await name.press('Backspace');
    await name.press('ArrowLeft');
    await name.press('Delete');
    await name.press('Enter');
    const autosaved = async () => parseSession((await autosavedText(page))!, 'autosave');
    await expect.poll(async () => (await autosaved()).strokes[0].extra?.ui).toMatchObject({ name: 'Back light' });
    expect((await autosaved()).strokes).toHaveLength(2);
    // Renaming in the list leaves the tool in hand as it was.
    expect(await page.getByRole('button', { name: 'Select stroke' }).getAttribute('aria-pressed')).toBe(toolBefore);
    expect(await name.inputValue()).toBe('Back light');

    await clickAndSolve('Hide Back light');
    let session = parseSession(await savedText(), 'hidden');
    expect(session.strokes[0].extra?.ui).toMatchObject({ hidden: true });
    expect(await rows.nth(0).getAttribute('class')).toMatch(/hidden-stroke/);
    await screenshot(page, '26-list-hidden');
    await clickAndSolve('Hide Back light');

    await clickAndSolve('Move s2 up');
    session = parseSession(await savedText(), 'reordered');
    expect(session.strokes.map((s) => s.id)).toEqual(['s2', 's1']);
    expect(await rows.nth(0).getByRole('textbox').inputValue()).toBe('s2');

    await clickAndSolve('Delete s2');
    await expect.poll(() => rows.count()).toBe(1);
    // Delete on the keyboard removes the selected stroke.
    await page.mouse.click(pathA[7][0] - 14, pathA[7][1] + 49); // where the drag left it
    const selected = await selectedRow().count();
    if (selected === 0) await rows.nth(0).locator('.swatch').click();
    const solves = await solveCount(page);
    await page.getByRole('button', { name: 'Select stroke' }).focus();
    await page.keyboard.press('Delete');
    await waitForSolves(page, solves + 1);
    await expect.poll(() => rows.count()).toBe(0);
    expect(parseSession(await savedText(), 'deleted').strokes).toEqual([]);
    await clickAndSolve('Undo');
    await expect.poll(() => rows.count()).toBe(1);
    await screenshot(page, '27-list-after-undo');

    // The help lists the new shortcuts.
    await page.keyboard.press('?');
    const help = page.getByRole('dialog', { name: 'Keyboard and mouse' });
    await expect.poll(() => help.isVisible()).toBe(true);
    expect(await help.textContent()).toMatch(/VSelect stroke/);
    expect(await help.textContent()).toMatch(/Delete, BackspaceDelete the selected stroke/);
    await screenshot(page, '28-help');
    await page.keyboard.press('Escape');
    expect(errors).toEqual([]);
  });
});
