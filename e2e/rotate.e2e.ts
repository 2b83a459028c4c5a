// Issue 5, journey 4 (paper Figures 7–8): rotate the whole lighting by dragging a highlight or a
// shadow on the surface. Paint an orange key on the back and a blue fill on the belly, take Rotate
// lighting, grab a lit spot on the flank and drag it ~80 px in small mouse steps: the pixel under
// the cursor keeps the grabbed colour while the rest of the picture turns; one undo step brings
// the picture and the identity rotation back. Then the corner sphere as a trackball, Reset
// rotation, and the Yaw / Pitch / Roll fields.
import { readFileSync } from 'node:fs';
import { describe, expect, test } from 'vitest';
import type { Page } from 'playwright-core';
import { parseSession } from '../src/core/formats/sessionFile.ts';
import type { Quaternion } from '../src/core/math/geometry.ts';
import {
  autosavedText, channelDistance, cornerSquare, drag, frames, line, modelBox, pickColor, pixelsAt, screenshot, solveCount,
  statusText, viewportGrid, waitForSolves, type RGB, withApp,
} from './harness.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

/** The session file Save session downloads, as its text. */
async function savedText(): Promise<string> {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
  return readFileSync((await download.path())!, 'utf8');
}
const rotationOf = (text: string): Quaternion => parseSession(text, 'saved').rotation;
const IDENTITY: Quaternion = [0, 0, 0, 1];

/** The rotation fields as shown: [yaw, pitch, roll] text. */
async function fields(): Promise<string[]> {
  return Promise.all(['Yaw', 'Pitch', 'Roll'].map((name) => page.getByRole('spinbutton', { name, exact: true }).inputValue()));
}

/** Grid pixels (on the model, off the corner sphere) that differ by more than `threshold`. */
function changed(a: RGB[], b: RGB[], keep: boolean[], threshold: number): number {
  return a.filter((p, k) => keep[k] && channelDistance(p, b[k]) > threshold).length;
}

/** The panorama canvas's pixels. */
async function panorama(): Promise<{ width: number; height: number; data: number[] }> {
  return page.getByRole('img', { name: 'Environment panorama' }).evaluate((c) => {
    const canvas = c as HTMLCanvasElement;
    const data = canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data;
    return { width: canvas.width, height: canvas.height, data: Array.from(data) };
  });
}

const TOLERANCE = 3; // /255 per channel: the drag keeps the radiance to ~0.01 %, the pixel is 8-bit

let painted = '';
/** The viewport before the first rotation. */
let original: RGB[] = [];
let grabbedAt: [number, number] = [0, 0];
let droppedAt: [number, number] = [0, 0];

describe('rotate lighting', () => {
  test('grab a lit spot and drag it: the colour under the cursor stays while the rest of the picture turns', async () => {
    const corner = await cornerSquare(page);
    const box = modelBox(await viewportGrid(page), corner);
    const at = (fx: number, fy: number): [number, number] => [Math.floor(box.x + fx * box.w) + 0.5, Math.floor(box.y + fy * box.h) + 0.5];
    // A warm key from above and a cool fill from below, as in journey 1: colours in all channels.
    await pickColor(page, 'Brush color', '#ff8000');
    let solves = await solveCount(page);
    await drag(page, line(at(0.32, 0.45), at(0.62, 0.42), 14));
    await waitForSolves(page, solves + 1);
    await pickColor(page, 'Brush color', '#2050ff');
    solves = await solveCount(page);
    await drag(page, line(at(0.45, 0.88), at(0.75, 0.86), 14));
    await waitForSolves(page, solves + 1);
    await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck(); // the shading alone
    await frames(page);
    painted = await savedText();
    expect(rotationOf(painted)).toEqual(IDENTITY);
    expect(await fields()).toEqual(['0', '0', '0']);
    expect(await page.getByRole('button', { name: 'Reset rotation' }).isDisabled()).toBe(true);

    const before = await viewportGrid(page);
    original = before.pixels;
    const onModel = before.points.map(([x, y], k) => channelDistance(before.pixels[k], [0x2a, 0x2d, 0x33]) > 3 && !(x >= corner.x && y >= corner.y));

    await page.getByRole('button', { name: 'Rotate lighting' }).click();
    expect(await page.getByRole('button', { name: 'Rotate lighting' }).getAttribute('aria-pressed')).toBe('true');
    await screenshot(page, '31-rotate-before');

    // The flank, where orange and blue mix; then 80 px to the left (the body is wide there).
    grabbedAt = at(0.55, 0.62);
    droppedAt = [grabbedAt[0] - 80, grabbedAt[1]];
    const [grabbed, elsewhereBefore] = await pixelsAt(page, [grabbedAt, droppedAt]);
    console.log(`rotate: grabbed ${grabbed} at (${grabbedAt}); the drop point shows ${elsewhereBefore} before the drag`);
    // The drop point looks different at first, so keeping the colour means the light turned.
    expect(channelDistance(grabbed, elsewhereBefore)).toBeGreaterThan(8);

    await page.mouse.move(...grabbedAt);
    await page.mouse.down();
    for (let k = 1; k <= 20; k++) await page.mouse.move(grabbedAt[0] - 4 * k, grabbedAt[1], { steps: 1 });
    await frames(page, 3);
    // Still held: the light is turned live, the fields follow, nothing is in the document yet.
    const [held] = await pixelsAt(page, [droppedAt]);
    const live = await fields();
    expect(live, 'the rotation fields follow the drag').not.toEqual(['0', '0', '0']);
    expect(rotationOf((await autosavedText(page))!)).toEqual(IDENTITY);
    await screenshot(page, '32-rotate-held');
    solves = await solveCount(page);
    await page.mouse.up();
    await waitForSolves(page, solves + 1);
    await screenshot(page, '33-rotate-dropped');

    const [under] = await pixelsAt(page, [droppedAt]);
    const after = await viewportGrid(page);
    const moved = changed(after.pixels, before.pixels, onModel, 12);
    const modelPixels = onModel.filter(Boolean).length;
    const worst = Math.max(...after.pixels.map((p, k) => (onModel[k] ? channelDistance(p, before.pixels[k]) : 0)));
    console.log(`rotate: under the cursor ${under} (held ${held}) vs grabbed ${grabbed}: ${channelDistance(under, grabbed)}/255; fields ${live}; ${moved} of ${modelPixels} model pixels changed by over 12/255 (at most ${worst}/255)`);
    expect(channelDistance(under, grabbed), `pixel under the cursor ${under} vs grabbed ${grabbed}`).toBeLessThanOrEqual(TOLERANCE);
    expect(channelDistance(held, grabbed)).toBeLessThanOrEqual(TOLERANCE);
    expect(moved, 'the rest of the picture changed').toBeGreaterThan(0.2 * modelPixels);
    expect(worst).toBeGreaterThan(30);

    expect(await statusText(page)).toMatch(/turned the lighting/i);
    const rotated = await savedText();
    const q = rotationOf(rotated);
    const angle = (2 * Math.acos(Math.min(1, Math.abs(q[3]))) * 180) / Math.PI;
    console.log(`rotate: saved rotation [${q.map((x) => x.toFixed(4))}] (${angle.toFixed(1)}°)`);
    expect(angle).toBeGreaterThan(5);
    expect(await fields()).toEqual(live);
    expect(await page.getByRole('button', { name: 'Reset rotation' }).isEnabled()).toBe(true);
    expect(errors).toEqual([]);
  });

  test('one Undo brings back the picture and the identity rotation; Redo turns it again', async () => {
    const turned = await viewportGrid(page);
    let solves = await solveCount(page);
    await page.getByRole('button', { name: 'Undo' }).click();
    await waitForSolves(page, solves + 1);
    expect(await savedText()).toBe(painted);
    expect(await fields()).toEqual(['0', '0', '0']);
    const undoneGrid = await viewportGrid(page);
    const undoneWorst = Math.max(...undoneGrid.pixels.map((p, k) => channelDistance(p, original[k])));
    console.log(`undo: the viewport is back within ${undoneWorst}/255 of the picture before the rotation`);
    expect(undoneWorst).toBeLessThanOrEqual(2);
    const [back] = await pixelsAt(page, [droppedAt]);
    await screenshot(page, '34-rotate-undone');
    solves = await solveCount(page);
    await page.getByRole('button', { name: 'Redo' }).click();
    await waitForSolves(page, solves + 1);
    const again = await viewportGrid(page);
    const worst = Math.max(...again.pixels.map((p, k) => channelDistance(p, turned.pixels[k])));
    expect(worst, 'redo shows the turned picture again').toBeLessThanOrEqual(2);
    solves = await solveCount(page);
    await page.keyboard.press('Control+Z');
    await waitForSolves(page, solves + 1);
    const [undone] = await pixelsAt(page, [droppedAt]);
    expect(channelDistance(undone, back)).toBeLessThanOrEqual(1);

    // Esc during a drag puts the light back: nothing recorded.
    await page.mouse.move(...grabbedAt);
    await page.mouse.down();
    for (let k = 1; k <= 8; k++) await page.mouse.move(grabbedAt[0] - 5 * k, grabbedAt[1] - 3 * k);
    await frames(page, 3);
    expect(await fields()).not.toEqual(['0', '0', '0']);
    await page.keyboard.press('Escape');
    await page.mouse.up();
    await frames(page, 3);
    expect(await fields()).toEqual(['0', '0', '0']);
    const [cancelled] = await pixelsAt(page, [droppedAt]);
    expect(channelDistance(cancelled, back)).toBeLessThanOrEqual(1);
    expect(await statusText(page)).toMatch(/cancelled/i);
    expect(await savedText()).toBe(painted);
    expect(errors).toEqual([]);
  });

  test('dragging the corner sphere turns the light like a trackball; Reset rotation goes back', async () => {
    const corner = await cornerSquare(page);
    const centre: [number, number] = [corner.x + corner.w / 2, corner.y + corner.h / 2];
    // The cursor shows the sphere can be grabbed (with any tool: take the brush).
    await page.keyboard.press('b');
    await page.mouse.move(centre[0] + 10, centre[1] + 10);
    await page.mouse.move(...centre);
    await expect.poll(() => page.locator('#viewport-wrap').getAttribute('class')).toMatch(/over-corner/);
    expect(await page.locator('canvas[aria-label="Viewport"]').evaluate((c) => getComputedStyle(c).cursor)).toBe('grab');
    const sphereBefore = await viewportGrid(page, 6);
    const inCorner = sphereBefore.points.map(([x, y]) => Math.hypot(x - centre[0], y - centre[1]) < corner.w * 0.42);
    const solves = await solveCount(page);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) await page.mouse.move(centre[0] + 5 * k, centre[1] + 2 * k);
    await page.mouse.up();
    await waitForSolves(page, solves + 1);
    expect(await statusText(page)).toMatch(/turned the lighting/i);
    await screenshot(page, '35-trackball');
    const q = rotationOf(await savedText());
    const angle = (2 * Math.acos(Math.min(1, Math.abs(q[3]))) * 180) / Math.PI;
    const sphereAfter = await viewportGrid(page, 6);
    const changedOnSphere = changed(sphereAfter.pixels, sphereBefore.pixels, inCorner, 8);
    console.log(`trackball: 54 px across the sphere turned the light ${angle.toFixed(1)}° [${q.map((x) => x.toFixed(4))}]; ${changedOnSphere} of ${inCorner.filter(Boolean).length} sphere pixels changed`);
    expect(angle).toBeGreaterThan(10);
    expect(changedOnSphere).toBeGreaterThan(10);
    // No stroke was painted by that press.
    expect(parseSession(await savedText(), 'after').strokes).toHaveLength(2);

    const reset = await solveCount(page);
    await page.getByRole('button', { name: 'Reset rotation' }).click();
    await waitForSolves(page, reset + 1);
    expect(rotationOf(await savedText())).toEqual(IDENTITY);
    expect(await fields()).toEqual(['0', '0', '0']);
    const sphereReset = await viewportGrid(page, 6);
    expect(Math.max(...sphereReset.pixels.map((p, k) => (inCorner[k] ? channelDistance(p, sphereBefore.pixels[k]) : 0)))).toBeLessThanOrEqual(2);
    // Reset is one undo step of its own.
    const undo = await solveCount(page);
    await page.getByRole('button', { name: 'Undo' }).click();
    await waitForSolves(page, undo + 1);
    expect(rotationOf(await savedText())).toEqual(q);
    await page.getByRole('button', { name: 'Redo' }).click();
    await expect.poll(async () => rotationOf(await savedText())).toEqual(IDENTITY);
    expect(errors).toEqual([]);
  });

  test('the Yaw / Pitch / Roll fields: yaw 90 is a quarter turn about +Y, and back; R takes the tool', async () => {
    await page.getByRole('checkbox', { name: 'Show panorama' }).check();
    await frames(page);
    const panoramaBefore = await panorama();
    const yaw = page.getByRole('spinbutton', { name: 'Yaw', exact: true });
    let solves = await solveCount(page);
    await yaw.fill('90');
    await yaw.press('Enter');
    await waitForSolves(page, solves + 1);
    const q = rotationOf(await savedText());
    [0, Math.SQRT1_2, 0, Math.SQRT1_2].forEach((x, k) => expect(q[k]).toBeCloseTo(x, 12));
    expect(await fields()).toEqual(['90', '0', '0']);
    await screenshot(page, '36-yaw-90');
    // The panorama turned a quarter about +Y: L′(ω) = L(R⁻¹ω) puts at azimuth φ what was at
    // φ + 90°, i.e. a quarter of the width to the right (docs/conventions.md lat-long layout).
    const panoramaAfter = await panorama();
    const { width, height } = panoramaAfter;
    let shifted = 0, unshifted = 0;
    for (let j = 0; j < height; j++) {
      for (let i = 0; i < width; i++) {
        const p = 4 * (j * width + i), o = 4 * (j * width + ((i + width / 4) % width)), same = 4 * (j * width + i);
        for (let c = 0; c < 3; c++) {
          shifted = Math.max(shifted, Math.abs(panoramaAfter.data[p + c] - panoramaBefore.data[o + c]));
          unshifted = Math.max(unshifted, Math.abs(panoramaAfter.data[p + c] - panoramaBefore.data[same + c]));
        }
      }
    }
    console.log(`yaw 90: the panorama equals the unrotated one shifted a quarter turn within ${shifted}/255 (unshifted it differs by ${unshifted}/255)`);
    expect(shifted).toBeLessThanOrEqual(1);
    expect(unshifted).toBeGreaterThan(20);
    await page.getByRole('checkbox', { name: 'Show panorama' }).uncheck();
    const pitch = page.getByRole('spinbutton', { name: 'Pitch', exact: true });
    solves = await solveCount(page);
    await pitch.fill('-30');
    await pitch.press('Tab');
    await waitForSolves(page, solves + 1);
    expect(await fields()).toEqual(['90', '-30', '0']);
    // Nonsense is refused, says why, changes nothing, and the field shows its value again.
    const roll = page.getByRole('spinbutton', { name: 'Roll', exact: true });
    const text = await savedText();
    await roll.fill('');
    expect(await roll.getAttribute('aria-invalid')).toBe('true');
    await roll.press('Tab');
    expect(await statusText(page)).toBe('Roll takes a number of degrees: it is back to 0°.');
    expect(await roll.inputValue()).toBe('0');
    expect(await savedText()).toBe(text);
    // Two undo steps back to the identity.
    for (let k = 0; k < 2; k++) {
      solves = await solveCount(page);
      await page.getByRole('button', { name: 'Undo' }).click();
      await waitForSolves(page, solves + 1);
    }
    expect(rotationOf(await savedText())).toEqual(IDENTITY);
    expect(await fields()).toEqual(['0', '0', '0']);
    // Deferred mode: a rotation needs no solve, so it shows at once and the light is not out of date.
    await page.getByRole('checkbox', { name: 'Immediate update' }).uncheck();
    const unturned = await viewportGrid(page);
    const solvesBefore = await solveCount(page);
    await roll.fill('45');
    await roll.press('Enter');
    await frames(page, 3);
    const turned = await viewportGrid(page);
    expect(Math.max(...turned.pixels.map((p, k) => channelDistance(p, unturned.pixels[k])))).toBeGreaterThan(20);
    expect((await page.getByRole('button', { name: 'Solve' }).getAttribute('class')) ?? '').not.toMatch(/stale/);
    expect(await solveCount(page)).toBe(solvesBefore);
    await page.getByRole('button', { name: 'Undo' }).click();
    await frames(page, 3);
    const back = await viewportGrid(page);
    expect(Math.max(...back.pixels.map((p, k) => channelDistance(p, unturned.pixels[k])))).toBeLessThanOrEqual(1);
    await page.getByRole('checkbox', { name: 'Immediate update' }).check();
    // R takes the tool (focus off the fields), and the help lists it.
    await page.getByRole('button', { name: 'Diffuse brush' }).click();
    await page.keyboard.press('r');
    expect(await page.getByRole('button', { name: 'Rotate lighting' }).getAttribute('aria-pressed')).toBe('true');
    expect(await page.getByRole('button', { name: 'Rotate lighting' }).getAttribute('title')).toMatch(/\(R\)/);
    await page.keyboard.press('?');
    const help = page.getByRole('dialog', { name: 'Keyboard and mouse' });
    expect(await help.textContent()).toMatch(/RRotate lighting/);
    expect(await help.textContent()).toMatch(/Drag the corner sphere/);
    await page.keyboard.press('Escape');
    expect(errors).toEqual([]);
  });
});
