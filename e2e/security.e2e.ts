// The served app is locked down: it paints its first light under the server's
// Content-Security-Policy without a single violation (and the policy is really in force), and
// `?session=URL` on another origin is refused with a message, fetches nothing from there, and
// keeps the design the browser had.
import { readFileSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { parseSession } from '../src/core/formats/sessionFile.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';
import {
  BACKGROUND, baseUrl, channelDistance, launch, newContext, openApp, pixelsAt, screenshot, solveCount, statusText, TEST_SAMPLES,
  waitForSolves, watchErrors,
} from './harness.ts';

declare global {
  interface Window {
    cspViolations: string[];
  }
}

let browser: Browser;
let page: Page;
let errors: string[];
const violations: string[] = []; // console lines about the policy
const requests: string[] = []; // every URL the page asked for
const documentHeaders: Record<string, string>[] = [];
const scriptHeaders: Record<string, string>[] = [];

// Another origin (a different port) that serves a valid session and model and counts requests, so
// a refusal can only come from the app's own check, never from a 404 there.
let other: Server;
let otherOrigin: string;
const otherRequests: string[] = [];
const torusObj = readFileSync(fixturePath('meshes/torus.obj'));

function session(mesh: string, id: string): string {
  return JSON.stringify({
    format: 'illumination-brush-session', version: 1, mesh,
    transfer: { shadows: true, samples: TEST_SAMPLES, bounces: 0 },
    strokes: [{ id, kind: 'diffuse', color: [1.0, 0.35, 0.05], vertices: Array.from({ length: 300 }, (_, k) => k * 9) }],
  });
}

beforeAll(async () => {
  other = createServer((req, res) => {
    otherRequests.push(req.url ?? '');
    const body = req.url === '/torus.obj' ? torusObj : session('torus.obj', 'foreign');
    res.writeHead(200, { 'Access-Control-Allow-Origin': '*' }).end(body);
  });
  await new Promise<void>((done) => other.listen(0, '127.0.0.1', done));
  const address = other.address();
  otherOrigin = `http://127.0.0.1:${typeof address === 'object' && address ? address.port : 0}`;

  browser = await launch();
  const context = await newContext(browser);
  // Before any page script runs: record every violation the document reports.
  await context.addInitScript(() => {
    window.cspViolations = [];
    document.addEventListener('securitypolicyviolation', (e) => {
      window.cspViolations.push(`${e.effectiveDirective} blocked ${e.blockedURI || '(inline)'} at ${e.sourceFile}:${e.lineNumber}`);
    });
  });
  page = await context.newPage();
  errors = watchErrors(page);
  page.on('console', (message) => {
    if (/content security policy|refused to/i.test(message.text())) violations.push(message.text());
  });
  page.on('request', (request) => requests.push(request.url()));
  page.on('response', async (response) => {
    const type = response.request().resourceType();
    if (type === 'document') documentHeaders.push(await response.allHeaders());
    if (type === 'script' && response.url().endsWith('.js')) scriptHeaders.push(await response.allHeaders());
  });
  await openApp(page);
}, 180_000);

afterAll(async () => {
  await browser?.close();
  other?.close();
});

const pageViolations = () => page.evaluate(() => window.cspViolations);

async function savedStrokeIds(): Promise<string[]> {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
  return parseSession(readFileSync((await download.path())!, 'utf8'), download.suggestedFilename()).strokes.map((s) => s.id);
}

/** The requests the page made to any origin but the app's (data: URLs fetch nothing). */
const foreignRequests = () => requests.filter((url) => !url.startsWith('data:') && new URL(url).origin !== new URL(baseUrl()).origin);

/** Opens the app at `query` and waits for its first solve (the autosaved design, or the default). */
async function reopen(query: string): Promise<void> {
  requests.length = 0;
  await openApp(page, query);
}

describe('content security policy', () => {
  test('the app paints its first light under the policy with no violation', async () => {
    const rect = (await page.getByLabel('Viewport').boundingBox())!;
    const [centre] = await pixelsAt(page, [[rect.x + rect.width / 2, rect.y + rect.height / 2]]);
    await screenshot(page, '40-security-first-light');
    expect(channelDistance(centre, BACKGROUND), `centre pixel ${centre} is the background`).toBeGreaterThan(40);
    expect(await statusText(page)).toMatch(/ready|paint/i);

    expect(documentHeaders.length).toBeGreaterThan(0);
    expect(documentHeaders[0]['content-security-policy']).toMatch(/^default-src 'self';/);
    expect(documentHeaders[0]['x-content-type-options']).toBe('nosniff');
    // The page script and the transfer worker both came from the server with the headers.
    expect(scriptHeaders.length).toBeGreaterThanOrEqual(1);
    for (const headers of scriptHeaders) {
      expect(headers['content-security-policy']).toBe(documentHeaders[0]['content-security-policy']);
      expect(headers['x-content-type-options']).toBe('nosniff');
    }
    expect(requests.some((url) => /transferWorker.*\.js$/.test(url)), 'the transfer worker was loaded').toBe(true);

    expect(await pageViolations()).toEqual([]);
    expect(violations).toEqual([]);
    expect(errors).toEqual([]);
  });

  test('the policy is in force: eval, inline script and a fetch to another origin are blocked and reported', async () => {
    // On a page of its own, so that what it provokes is not counted against the other tests.
    const probe = await page.context().newPage();
    const consoleLines: string[] = [];
    probe.on('console', (message) => consoleLines.push(message.text()));
    await probe.goto(baseUrl());
    const outcome = await probe.evaluate(async (otherOrigin) => {
      // From a timer: code that DevTools evaluates directly is exempt from the eval check.
      const later = <T>(run: () => Promise<T> | T) => new Promise<T>((done) => setTimeout(() => done(run()), 0));
      const result: string[] = [];
      result.push(await later(() => {
        try {
          (0, eval)('1');
          return 'eval ran';
        } catch (e) {
          return `eval: ${(e as Error).name}`;
        }
      }));
      result.push(await later(() => fetch(`${otherOrigin}/probe`).then(() => 'fetch went through', (e: Error) => `fetch: ${e.name}`)));
      const script = document.createElement('script');
      script.textContent = 'window.cspViolations.push("inline script ran")';
      document.head.append(script);
      await new Promise((r) => setTimeout(r, 100));
      return result;
    }, otherOrigin);
    expect(outcome).toEqual(['eval: EvalError', 'fetch: TypeError']);
    const reported = await probe.evaluate(() => window.cspViolations);
    expect(reported).not.toContain('inline script ran');
    expect(reported.map((v) => v.split(' ')[0]).sort()).toEqual(['connect-src', 'script-src', 'script-src-elem']);
    expect(otherRequests).toEqual([]);
    await expect.poll(() => consoleLines.filter((line) => /content security policy/i.test(line)).length).toBeGreaterThanOrEqual(3);
    await probe.close();
  });
});

describe('?session= on another origin', () => {
  test('is refused with a message, nothing is fetched from there, and the autosaved design is kept', async () => {
    // A design of our own first: a session file opened from disk, autosaved.
    const solves = await solveCount(page);
    const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Open session', exact: true }).click()]);
    await chooser.setFiles({ name: 'mine.ibsession.json', mimeType: 'application/json', buffer: Buffer.from(session('builtin:bunny', 'mine')) });
    await waitForSolves(page, solves + 1);
    expect(await savedStrokeIds()).toEqual(['mine']);

    for (const foreign of [`${otherOrigin}/x.ibsession.json`, 'http://example.invalid/x.json', `//example.invalid/x.json`]) {
      await reopen(`?samples=${TEST_SAMPLES}&session=${encodeURIComponent(foreign)}`);
      const message = await statusText(page);
      expect(message, foreign).toContain(`Could not open the session ${foreign}: it is not from this app's own site, ${new URL(baseUrl()).origin}`);
      expect(message).toMatch(/open it with Open session/);
      if (foreign.startsWith(otherOrigin)) await screenshot(page, '41-security-foreign-session');
      expect(foreignRequests(), foreign).toEqual([]);
      expect(otherRequests).toEqual([]);
      expect(await page.locator('#model-readout').textContent()).toMatch(/bunny/);
      expect(await savedStrokeIds(), 'the autosaved design is still the one open').toEqual(['mine']);
    }
    expect(await pageViolations()).toEqual([]);
    expect(violations).toEqual([]);
    expect(errors).toEqual([]);
  });

  test('a same-origin session whose model is on another origin is refused before the model is fetched', async () => {
    await page.route('**/designs/remote.ibsession.json', (route) => route.fulfill({ body: session(`${otherOrigin}/torus.obj`, 'remote'), contentType: 'application/json' }));
    await reopen(`?samples=${TEST_SAMPLES}&session=designs/remote.ibsession.json`);
    expect(await statusText(page)).toContain(`remote.ibsession.json: its model ${otherOrigin}/torus.obj is not from this app's own site`);
    expect(foreignRequests()).toEqual([]);
    expect(otherRequests).toEqual([]);
    expect(await savedStrokeIds()).toEqual(['mine']);
    expect(await pageViolations()).toEqual([]);
    expect(errors).toEqual([]);
  });
});
