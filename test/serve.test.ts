// scripts/serve.mjs, the `npm start` server, run as a process against a root made here: a request
// may only ever be answered with a file under the root, whatever spelling of "parent directory"
// it uses, and every answer carries the content-security headers. Requests go over a raw socket
// because Node's http client and fetch normalise `..` away before sending.
import { spawn, type ChildProcess } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { connect } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import fc from 'fast-check';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';

const SERVE = resolve(dirname(fileURLToPath(import.meta.url)), '../scripts/serve.mjs');

// Files outside the root carry this marker; no response body may ever contain it.
const SECRET = 'SECRET-OUTSIDE-THE-ROOT-7f3a';
const INDEX = '<!doctype html><title>inside</title><script type="module" src="./assets/app.js"></script>';
const SCRIPT = 'console.log("inside");';

let base: string;
let port: number;
let server: ChildProcess;

beforeAll(async () => {
  // base/package.json, base/index.html, base/dist-secret/ beside the root base/dist/, and a link
  // inside the root that points out of it.
  base = mkdtempSync(join(tmpdir(), 'ib-serve-'));
  const root = join(base, 'dist');
  mkdirSync(join(root, 'assets'), { recursive: true });
  writeFileSync(join(root, 'index.html'), INDEX);
  writeFileSync(join(root, 'assets', 'app.js'), SCRIPT);
  writeFileSync(join(base, 'package.json'), JSON.stringify({ name: SECRET }));
  writeFileSync(join(base, 'index.html'), `<p>${SECRET}</p>`);
  mkdirSync(join(base, 'dist-secret'));
  writeFileSync(join(base, 'dist-secret', 'package.json'), SECRET);
  symlinkSync(join(base, 'dist-secret'), join(root, 'linked'));
  symlinkSync(join(base, 'package.json'), join(root, 'assets', 'linked.json'));

  server = spawn(process.execPath, [SERVE], { env: { ...process.env, PORT: '0', IB_DIST_ROOT: root }, stdio: ['ignore', 'pipe', 'pipe'] });
  port = await new Promise<number>((done, fail) => {
    let output = '';
    server.stdout!.on('data', (chunk: Buffer) => {
      output += chunk.toString();
      const match = /^http:\/\/127\.0\.0\.1:(\d+)\/$/m.exec(output);
      if (match) done(Number(match[1]));
    });
    server.stderr!.on('data', (chunk: Buffer) => (output += chunk.toString()));
    server.once('exit', (code) => fail(new Error(`serve.mjs exited (${code}):\n${output}`)));
  });
});

afterAll(() => {
  server?.kill('SIGTERM');
  if (base) rmSync(base, { recursive: true, force: true });
});

interface RawResponse {
  status: number;
  headers: Map<string, string>;
  body: string;
  raw: string;
}

/** Sends `requestLine` byte for byte (plus Host and Connection: close) and reads the answer. */
function rawRequest(requestLine: string): Promise<RawResponse> {
  return new Promise((done, fail) => {
    const socket = connect(port, '127.0.0.1');
    const chunks: Buffer[] = [];
    socket.on('data', (chunk) => chunks.push(chunk));
    socket.on('error', fail);
    socket.on('end', () => {
      const raw = Buffer.concat(chunks).toString('latin1');
      const split = raw.indexOf('\r\n\r\n');
      const head = raw.slice(0, split < 0 ? raw.length : split).split('\r\n');
      const status = Number(/^HTTP\/1\.1 (\d{3})/.exec(head[0])?.[1] ?? NaN);
      const headers = new Map(head.slice(1).map((line) => {
        const colon = line.indexOf(':');
        return [line.slice(0, colon).trim().toLowerCase(), line.slice(colon + 1).trim()] as [string, string];
      }));
      done({ status, headers, body: split < 0 ? '' : raw.slice(split + 4), raw });
    });
    // write, not end: a client that half-closes first may lose an answer the server is still reading
    socket.write(Buffer.from(`${requestLine}\r\nHost: 127.0.0.1:${port}\r\nConnection: close\r\n\r\n`, 'latin1'));
  });
}

const get = (target: string) => rawRequest(`GET ${target} HTTP/1.1`);

/** The CSP as a map from directive to its sources. */
function csp(value: string | undefined): Map<string, string[]> {
  expect(value, 'Content-Security-Policy header').toBeTypeOf('string');
  return new Map(value!.split(';').map((d) => d.trim()).filter(Boolean).map((d) => {
    const [name, ...sources] = d.split(/\s+/);
    return [name, sources] as [string, string[]];
  }));
}

function expectLockedDown(response: RawResponse): void {
  const policy = csp(response.headers.get('content-security-policy'));
  expect(policy.get('default-src')).toEqual(["'self'"]);
  for (const directive of ['script-src', 'worker-src', 'connect-src', 'style-src']) expect(policy.get(directive), directive).toEqual(["'self'"]);
  expect(policy.get('img-src')).toEqual(["'self'", 'data:']);
  expect(policy.get('object-src')).toEqual(["'none'"]);
  expect(policy.get('frame-ancestors')).toEqual(["'none'"]);
  expect(policy.get('base-uri')).toEqual(["'none'"]);
  const all = [...policy.values()].flat();
  expect(all).not.toContain("'unsafe-eval'");
  expect(all).not.toContain("'unsafe-inline'");
  expect(all).not.toContain('*');
  expect(response.headers.get('x-content-type-options')).toBe('nosniff');
  expect(response.headers.get('referrer-policy')).toBe('no-referrer');
  expect(response.headers.get('cross-origin-opener-policy')).toBe('same-origin');
}

describe('serve.mjs', () => {
  test('serves index.html and its script with the CSP, nosniff and their own content types', async () => {
    for (const target of ['/', '/index.html', '/?session=designs/a.json']) {
      const page = await get(target);
      expect(page.status, target).toBe(200);
      expect(page.body).toBe(INDEX);
      expect(page.headers.get('content-type')).toBe('text/html; charset=utf-8');
      expectLockedDown(page);
    }
    const script = await get('/assets/app.js');
    expect(script.status).toBe(200);
    expect(script.body).toBe(SCRIPT);
    expect(script.headers.get('content-type')).toBe('text/javascript; charset=utf-8');
    expectLockedDown(script);
  });

  test('a missing file is a 404 with the same headers, and does not echo the path', async () => {
    const missing = await get('/assets/%3Cscript%3Enope.js');
    expect(missing.status).toBe(404);
    expect(missing.body).not.toMatch(/script|nope/);
    expectLockedDown(missing);
  });

  test('only GET and HEAD: HEAD answers headers without the body, POST is 405', async () => {
    const head = await rawRequest('HEAD /assets/app.js HTTP/1.1');
    expect(head.status).toBe(200);
    expect(head.headers.get('content-length')).toBe(String(SCRIPT.length));
    expect(head.body).toBe('');
    expect((await rawRequest('POST / HTTP/1.1')).status).toBe(405);
  });

  // Every one of these names a file outside the root (base/package.json, base/index.html,
  // base/dist-secret/…) in some spelling; each must be refused and none may leak the secret.
  const escapes = [
    '/../package.json',
    '/..',
    '/../',
    '/%2e%2e/package.json',
    '/%2E%2E/package.json',
    '/%2e%2e/',
    '/%2e%2e',
    '/.%2e/package.json',
    '/%2e./package.json',
    '/..%2fpackage.json',
    '/..%2Fpackage.json',
    '/%2e%2e%2fpackage.json',
    '/assets/../../package.json',
    '/assets/%2e%2e/%2e%2e/package.json',
    '/assets/..%2f..%2fpackage.json',
    '//..//package.json',
    '/./../package.json',
    '/%252e%252e/package.json',
    '/%252e%252e%252fpackage.json',
    '/..%252fpackage.json',
    '/..\\package.json',
    '/..%5cpackage.json',
    '/..%5Cpackage.json',
    '/%2e%2e%5cpackage.json',
    '/assets\\..\\..\\package.json',
    '/index.html%00',
    '/%00../package.json',
    '/..%00/package.json',
    '/%c0%ae%c0%ae/package.json',
    '/%e0%80%ae%e0%80%ae/package.json',
    '/../dist-secret/package.json',
    '/%2e%2e/dist-secret/package.json',
    '/linked/package.json',
    '/assets/linked.json',
    'http://127.0.0.1/../package.json',
    '*',
  ];

  test.each(escapes)('refuses %s without serving a file outside the root', async (target) => {
    const response = await get(target);
    expect([403, 404], `${target}: ${response.raw.slice(0, 200)}`).toContain(response.status);
    expect(response.raw).not.toContain(SECRET);
    expectLockedDown(response);
  });

  test('a raw NUL byte or a target not starting with / is refused (by the HTTP parser: 400)', async () => {
    for (const target of ['/index.html\0.js', '/..\0/package.json', '../package.json', '..%2fpackage.json']) {
      const response = await get(target);
      expect([400, 403, 404], JSON.stringify(target)).toContain(response.status);
      expect(response.raw).not.toContain(SECRET);
    }
  });

  test('property (fast-check seed 20061120): no path built from traversal pieces serves a file outside the root', async () => {
    const piece = fc.constantFrom(
      '..', '.', '%2e%2e', '%2E%2e', '.%2e', '%2e', '%252e%252e', '..%2f', '..%5c', '..\\', '%00', '%2f', '%5c',
      '', 'assets', 'linked', 'dist-secret', 'package.json', 'index.html', 'app.js', '%c0%ae',
    );
    await fc.assert(
      fc.asyncProperty(fc.array(piece, { minLength: 1, maxLength: 6 }), async (pieces) => {
        const target = `/${pieces.join('/')}`;
        const response = await get(target);
        expect(response.raw, target).not.toContain(SECRET);
        if (response.status === 200) expect([INDEX, SCRIPT], target).toContain(response.body);
        else expect([403, 404], target).toContain(response.status);
      }),
      { seed: 20061120, numRuns: 300 },
    );
  });
});
