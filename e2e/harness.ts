// What the browser tests share: the system Chromium with software WebGL, opening the app, waiting
// for the light to be solved and drawn, reading the viewport's pixels, painting with the mouse.
import { mkdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { unzipSync } from 'fflate';
import { chromium, type Browser, type BrowserContext, type Page } from 'playwright-core';
import { afterAll, beforeAll, inject } from 'vitest';
import { TAB_DESIGN_KEY, designKey } from '../src/app/autosave.ts';
import { CHROMIUM, CHROMIUM_ARGS, requireChromium } from '../test/requiredTool.ts';

export const SCREENSHOTS = join(dirname(fileURLToPath(import.meta.url)), 'screenshots');
mkdirSync(SCREENSHOTS, { recursive: true });

/** Transfer sample count for tests: enough for shadows to show, small enough to be quick. */
export const TEST_SAMPLES = 64;
export const VIEW = { width: 1280, height: 800 };

export function baseUrl(): string {
  return inject('baseUrl');
}

export async function launch(): Promise<Browser> {
  requireChromium();
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: CHROMIUM_ARGS,
  });
}

export async function newContext(browser: Browser): Promise<BrowserContext> {
  return browser.newContext({ viewport: VIEW, acceptDownloads: true });
}

/** Collects uncaught page errors, so a test can assert there were none. */
export function watchErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  return errors;
}

/**
 * Opens the app and waits until its light has been solved on the computed transfer (not the
 * preview painted on while it computes) and drawn, so pixels compared later do not change under a test.
 */
export async function openApp(page: Page, query = `?samples=${TEST_SAMPLES}`): Promise<void> {
  await page.goto(new URL(query, baseUrl()).href);
  await waitForComputedTransfer(page);
}

/** Waits until the light shown was solved on the computed transfer, then for two frames. */
export async function waitForComputedTransfer(page: Page): Promise<void> {
  await page.waitForFunction(() => document.querySelector<HTMLCanvasElement>('canvas[aria-label="Viewport"]')?.dataset.transfer === 'computed', undefined, { timeout: 90_000 });
  await frames(page);
}

export async function solveCount(page: Page): Promise<number> {
  return page.locator('canvas[aria-label="Viewport"]').evaluate((c) => Number((c as HTMLCanvasElement).dataset.solves ?? 0));
}

/** Waits for the n-th solve, then for two animation frames so it is on the canvas. */
export async function waitForSolves(page: Page, n: number): Promise<void> {
  await page.waitForFunction((n) => Number(document.querySelector<HTMLCanvasElement>('canvas[aria-label="Viewport"]')?.dataset.solves ?? 0) >= n, n, { timeout: 90_000 });
  await frames(page);
}

export async function frames(page: Page, count = 2): Promise<void> {
  await page.evaluate((count) => new Promise<void>((resolve) => {
    const step = (left: number) => (left === 0 ? resolve() : requestAnimationFrame(() => step(left - 1)));
    step(count);
  }), count);
}

export type RGB = [number, number, number];

/**
 * Pixels at `points` drawn without the highlight — the diffuse shading alone, which the diffuse
 * brush paints (the glossy reflection of the light adds on top where the material has one).
 */
export async function diffusePixelsAt(page: Page, points: readonly [number, number][]): Promise<RGB[]> {
  const shading = (on: boolean) => page.evaluate((on) => (window as unknown as { __illumbrush: { specularShading(on: boolean): void } }).__illumbrush.specularShading(on), on);
  await shading(false);
  const pixels = await pixelsAt(page, points);
  await shading(true);
  return pixels;
}

/** The viewport's pixels (8-bit sRGB) at page coordinates; the canvas keeps its drawing buffer. */
export async function pixelsAt(page: Page, points: readonly [number, number][]): Promise<RGB[]> {
  return page.locator('canvas[aria-label="Viewport"]').evaluate((c, points) => {
    const canvas = c as HTMLCanvasElement;
    const rect = canvas.getBoundingClientRect();
    const copy = document.createElement('canvas');
    copy.width = canvas.width;
    copy.height = canvas.height;
    const context = copy.getContext('2d', { willReadFrequently: true })!;
    context.drawImage(canvas, 0, 0);
    return points.map(([x, y]) => {
      const px = Math.floor(((x - rect.left) * canvas.width) / rect.width);
      const py = Math.floor(((y - rect.top) * canvas.height) / rect.height);
      const d = context.getImageData(px, py, 1, 1).data;
      return [d[0], d[1], d[2]] as [number, number, number];
    });
  }, points);
}

/** A coarse grid over the whole viewport (every `step` CSS px): a fingerprint of what is drawn. */
export async function viewportGrid(page: Page, step = 8): Promise<{ points: [number, number][]; pixels: RGB[] }> {
  const box = (await page.locator('canvas[aria-label="Viewport"]').boundingBox())!;
  const points: [number, number][] = [];
  for (let y = box.y + step / 2; y < box.y + box.height; y += step) for (let x = box.x + step / 2; x < box.x + box.width; x += step) points.push([x, y]);
  return { points, pixels: await pixelsAt(page, points) };
}

export function channelDistance(a: RGB, b: RGB): number {
  return Math.max(Math.abs(a[0] - b[0]), Math.abs(a[1] - b[1]), Math.abs(a[2] - b[2]));
}

/** The viewport background (index.html / Viewport.ts: #2a2d33). */
export const BACKGROUND: RGB = [0x2a, 0x2d, 0x33];

/** The bounding box (page coordinates) of what differs from the background, on the grid. */
export function modelBox(grid: { points: [number, number][]; pixels: RGB[] }, exclude?: { x: number; y: number; w: number; h: number }) {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  grid.points.forEach(([x, y], k) => {
    if (exclude && x >= exclude.x && x <= exclude.x + exclude.w && y >= exclude.y && y <= exclude.y + exclude.h) return;
    if (channelDistance(grid.pixels[k], BACKGROUND) <= 3) return;
    x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
  });
  return { x: x0, y: y0, w: x1 - x0, h: y1 - y0 };
}

/** The corner sphere's square (page coordinates), as CornerSphere.rect lays it out. */
export async function cornerSquare(page: Page): Promise<{ x: number; y: number; w: number; h: number }> {
  const box = (await page.locator('canvas[aria-label="Viewport"]').boundingBox())!;
  const size = Math.round(Math.min(200, 0.24 * Math.min(box.width, box.height)));
  return { x: box.x + box.width - size - 12, y: box.y + box.height - size - 12, w: size, h: size };
}

/** Sets a colour input as a person's pick does: value, then input and change events. */
export async function pickColor(page: Page, name: string, hex: string): Promise<void> {
  await page.getByLabel(name, { exact: true }).evaluate((el, hex) => {
    const input = el as HTMLInputElement;
    input.value = hex;
    input.dispatchEvent(new Event('input', { bubbles: true }));
    input.dispatchEvent(new Event('change', { bubbles: true }));
  }, hex);
}

/** A left-drag through `points` with the mouse, in small steps. */
export async function drag(page: Page, points: readonly [number, number][]): Promise<void> {
  await page.mouse.move(points[0][0], points[0][1]);
  await page.mouse.down();
  for (let k = 1; k < points.length; k++) await page.mouse.move(points[k][0], points[k][1], { steps: 3 });
  await page.mouse.up();
}

/** Points along the segment a → b, `count` of them including both ends. */
export function line(a: [number, number], b: [number, number], count: number): [number, number][] {
  return Array.from({ length: count }, (_, k) => [a[0] + ((b[0] - a[0]) * k) / (count - 1), a[1] + ((b[1] - a[1]) * k) / (count - 1)] as [number, number]);
}

export async function screenshot(page: Page, name: string): Promise<void> {
  await page.screenshot({ path: join(SCREENSHOTS, `${name}.png`) });
}

/** The session text this tab has autosaved (its own slot, src/app/autosave.ts), or null when none is written. */
export async function autosavedText(page: Page): Promise<string | null> {
  return page.evaluate(([tabKey, prefix]) => {
    const id = sessionStorage.getItem(tabKey);
    return id === null ? null : localStorage.getItem(prefix + id);
  }, [TAB_DESIGN_KEY, designKey('')]);
}

/** Replaces this tab's autosaved session text (to test what a reload does with it). */
export async function setAutosavedText(page: Page, text: string): Promise<void> {
  await page.evaluate(([tabKey, prefix, text]) => {
    const id = sessionStorage.getItem(tabKey);
    if (id === null) throw new Error('this tab has no autosaved design');
    localStorage.setItem(prefix + id, text);
  }, [TAB_DESIGN_KEY, designKey(''), text]);
}

/** Export environment as the app does by default, one zip named after the design: its name and its files. */
export async function exportEnvironment(page: Page): Promise<{ name: string; files: Record<string, Uint8Array> }> {
  // (float EXR of three 1024 × 512 maps and eighteen faces takes the page a few seconds)
  const [download] = await Promise.all([
    page.waitForEvent('download', { timeout: 60_000 }),
    page.getByRole('button', { name: 'Export environment' }).click(),
  ]);
  return { name: download.suggestedFilename(), files: unzipSync(new Uint8Array(readFileSync((await download.path())!))) };
}

export async function statusText(page: Page): Promise<string> {
  return (await page.getByRole('status').textContent()) ?? '';
}

export interface AppPage {
  browser: Browser;
  context: BrowserContext;
  page: Page;
  errors: string[];
}

/**
 * One Chromium per test file, opened on the app before the file's tests and closed after them;
 * `use` receives the page (and the errors it logs) once it is open.
 */
export function withApp(use: (app: AppPage) => void, query?: string): void {
  let browser: Browser | undefined;
  beforeAll(async () => {
    browser = await launch();
    const context = await newContext(browser);
    const page = await context.newPage();
    const errors = watchErrors(page);
    await openApp(page, query);
    use({ browser, context, page, errors });
  });
  afterAll(async () => {
    await browser?.close();
  });
}
