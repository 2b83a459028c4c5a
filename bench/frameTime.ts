// Viewport frame time with specular shading on, against the diffuse-only frame, on the shared
// Stanford bunny (35,947 vertices; Stanford Computer Graphics Laboratory), in the built app
// (`npm start`) driven by Playwright through the system Chromium. WebGL runs on SwiftShader, i.e.
// on the CPU (no GPU on this machine): absolute times are far above a real GPU's; the ratio is
// what this measures. The model is opened through the Open model input (?samples=16 keeps the
// transfer quick); each frame is the model and the corner sphere drawn synchronously and waited
// for (window.__illumbrush.timeFrames), orbiting the camera 1° per frame so the highlight moves.
// Then a highlight is painted with the Specular brush and frames with and without the specular
// shading are timed, interleaved (the same scene, only the shading differs); the
// live update per painted segment (design update + solve on the CPU, and the GPU prefilter's
// submission) is read from the app as it was painting.
//
// Run alone: npx tsx bench/frameTime.ts
import { spawn, type ChildProcess } from 'node:child_process';
import { createServer } from 'node:net';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium, type Page } from 'playwright-core';
import { fixturePath } from '../test/fixtures/fixturePath.ts';

const BUNNY = fixturePath('meshes/stanford-bunny.obj');
const ROOT = fileURLToPath(new URL('..', import.meta.url));
const FRAMES = 10;
const ROUNDS = 5;

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const address = server.address();
      const port = typeof address === 'object' && address ? address.port : 0;
      server.close(() => resolve(port));
    });
  });
}

async function serve(): Promise<{ url: string; child: ChildProcess }> {
  const port = await freePort();
  const child = spawn('npm', ['start'], { cwd: ROOT, env: { ...process.env, PORT: String(port) }, stdio: ['ignore', 'pipe', 'pipe'], detached: true });
  let output = '';
  const url = await new Promise<string>((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`frameTime: npm start printed no address within 120 s:\n${output}`)), 120_000);
    child.stdout!.on('data', (chunk: Buffer) => {
      output += chunk.toString();
      const match = /^(http:\/\/127\.0\.0\.1:\d+\/)\s*$/m.exec(output);
      if (match) {
        clearTimeout(timer);
        resolve(match[1]);
      }
    });
    child.stderr!.on('data', (chunk: Buffer) => (output += chunk.toString()));
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`frameTime: npm start exited (${code}):\n${output}`));
    });
  });
  return { url, child };
}

async function stop(child: ChildProcess): Promise<void> {
  if (!child.pid || child.exitCode !== null) return;
  const exited = new Promise((resolve) => child.once('exit', resolve));
  process.kill(-child.pid, 'SIGTERM'); // npm's group: shell and server
  await exited;
}

const solves = (page: Page) => page.locator('canvas[aria-label="Viewport"]').evaluate((c) => Number((c as HTMLCanvasElement).dataset.solves ?? 0));

async function waitForSolves(page: Page, n: number, timeout = 90_000): Promise<void> {
  await page.waitForFunction((n) => Number(document.querySelector<HTMLCanvasElement>('canvas[aria-label="Viewport"]')?.dataset.solves ?? 0) >= n, n, { timeout });
}

interface Figures { strokes: number; paintedVertices: number; lights: number; sources: number; faceSize: number; prefilterSize: number; solveMs: number; uploadMs: number; updates: number[] }
type Hook = { __illumbrush: { timeFrames(n: number, degrees?: number, specular?: boolean): number; specular(): Figures | null; timeSpecularUpdates(n: number): number } };

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

export async function frameTimeBench(log: (line: string) => void): Promise<void> {
  const started = performance.now();
  const { url, child } = await serve();
  const browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--disable-background-networking', '--enable-unsafe-swiftshader'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(new URL('?samples=16', url).href);
    await page.waitForFunction(() => document.querySelector<HTMLCanvasElement>('canvas[aria-label="Viewport"]')?.dataset.transfer === 'computed', undefined, { timeout: 90_000 }); // not the preview
    let before = await solves(page);
    await page.getByLabel('Model file').setInputFiles(BUNNY);
    await waitForSolves(page, before + 1, 110_000);
    const size = await page.locator('canvas[aria-label="Viewport"]').evaluate((c) => `${(c as HTMLCanvasElement).width}×${(c as HTMLCanvasElement).height}`);
    log(`frame time: Chromium with SwiftShader (WebGL on the CPU), canvas ${size}, stanford-bunny.obj, ${FRAMES} frames orbiting 1° each`);

    const diffuse = await page.evaluate((n) => (window as unknown as Hook).__illumbrush.timeFrames(n, 1), FRAMES);
    log(`  diffuse only, before painting: ${diffuse.toFixed(1)} ms per frame`);

    // A highlight with the Specular brush across the middle of the model.
    const box = (await page.locator('canvas[aria-label="Viewport"]').boundingBox())!;
    await page.keyboard.press('s');
    await page.getByLabel('Brush color', { exact: true }).evaluate((el) => {
      (el as HTMLInputElement).value = '#ffffff';
      el.dispatchEvent(new Event('change', { bubbles: true }));
    });
    const cx = box.x + box.width * 0.45, cy = box.y + box.height * 0.45;
    before = await solves(page);
    await page.mouse.move(cx - 60, cy);
    await page.mouse.down();
    for (let k = 1; k <= 12; k++) await page.mouse.move(cx - 60 + 10 * k, cy - 2 * k, { steps: 2 });
    await page.mouse.up();
    await waitForSolves(page, before + 1);
    await page.waitForTimeout(300);
    const figures = await page.evaluate(() => (window as unknown as Hook).__illumbrush.specular());
    if (!figures || figures.lights === 0) throw new Error('frameTime: the specular stroke missed the model or lit nothing');
    // The same scene with and without the specular shading, interleaved (the machine is shared:
    // load changes from one second to the next), medians of ROUNDS rounds of FRAMES frames.
    const off: number[] = [], on: number[] = [];
    for (let round = 0; round < ROUNDS; round++) {
      off.push(await page.evaluate((n) => (window as unknown as Hook).__illumbrush.timeFrames(n, 1, false), FRAMES));
      on.push(await page.evaluate((n) => (window as unknown as Hook).__illumbrush.timeFrames(n, 1, true), FRAMES));
    }
    log(`  after painting, interleaved ${ROUNDS} × ${FRAMES} frames each: without specular ${median(off).toFixed(1)} ms, with specular ${median(on).toFixed(1)} ms per frame ` +
      `(${figures.lights} lights, ${figures.sources} sources, ${figures.faceSize}² cube, prefiltered ${figures.prefilterSize}²)`);
    log(`  ratio:                ${(median(on) / median(off)).toFixed(2)} × the diffuse-only frame (per round: ${on.map((x, k) => (x / off[k]).toFixed(2)).join(', ')})`);
    const updates = figures.updates;
    log(`  live update while painting (${figures.paintedVertices} painted vertices at the end): design update + solve on the CPU median ${median(updates).toFixed(1)} ms, ` +
      `max ${Math.max(...updates).toFixed(1)} ms over ${updates.length} updates`);
    const full = await page.evaluate(() => (window as unknown as Hook).__illumbrush.timeSpecularUpdates(3));
    log(`  one full specular update (solve + ${figures.prefilterSize}² prefilter over ${figures.sources} sources on SwiftShader + a frame): ${full.toFixed(0)} ms`);
    log(`  (whole run ${((performance.now() - started) / 1000).toFixed(0)} s)`);
  } finally {
    await browser.close();
    await stop(child);
  }
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) {
  await frameTimeBench((line) => console.log(line));
}
