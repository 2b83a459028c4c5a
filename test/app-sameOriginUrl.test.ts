// `?session=URL` and what it pulls in stay on the app's origin: the URL check on its own, and
// stateFromSessionUrl against two real HTTP servers (the app's origin and another one that counts
// every request it gets, which must stay at zero when a session is refused).
import { readFileSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import { sameOriginUrl } from '../src/app/sameOriginUrl.ts';
import { stateFromSessionUrl } from '../src/app/sessionLoading.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

const ORIGIN = 'http://127.0.0.1:5173';
const PAGE = `${ORIGIN}/?samples=64`;

describe('sameOriginUrl', () => {
  test.each([
    ['designs/a.json', `${ORIGIN}/designs/a.json`],
    ['/designs/a.json', `${ORIGIN}/designs/a.json`],
    ['../../a.json', `${ORIGIN}/a.json`],
    [`${ORIGIN}/b/c.json?x=1`, `${ORIGIN}/b/c.json?x=1`],
    ['http://127.0.0.1:5173/%2e%2e/a.json', `${ORIGIN}/a.json`],
  ])('%s resolves on the same origin to %s', (reference, href) => {
    expect(sameOriginUrl(reference, PAGE, ORIGIN, 'it').href).toBe(href);
  });

  test.each([
    ['http://example.invalid/x.json', 'it is on http://example.invalid'],
    ['http://127.0.0.1:5174/x.json', 'it is on http://127.0.0.1:5174'],
    ['https://127.0.0.1:5173/x.json', 'it is on https://127.0.0.1:5173'],
    ['http://localhost:5173/x.json', 'it is on http://localhost:5173'],
    ['//example.invalid/x.json', 'it is on http://example.invalid'],
    ['\\\\example.invalid\\x.json', 'it is on http://example.invalid'],
    ['http://127.0.0.1:5173@example.invalid/x.json', 'it is on http://example.invalid'],
    ['data:application/json,{}', 'it is a data: URL'],
    ['javascript:alert(1)', 'it is a javascript: URL'],
  ])('%s is refused (%s)', (reference, where) => {
    expect(() => sameOriginUrl(reference, PAGE, ORIGIN, 'the session')).toThrow(
      `the session is not from this app's own site, ${ORIGIN} (${where}), and only files from there open by URL`,
    );
  });

  test('an unparsable URL is named as such', () => {
    expect(() => sameOriginUrl('http://[', PAGE, ORIGIN, 'the session')).toThrow('the session is not a valid URL');
  });
});

describe('stateFromSessionUrl across two origins', () => {
  const torus = readFileSync(fixturePath('meshes/torus.obj'));
  let app: Server, other: Server;
  let appOrigin: string, otherOrigin: string;
  const otherRequests: string[] = [];
  const session = (mesh: string) => JSON.stringify({
    format: 'illumination-brush-session', version: 1, mesh,
    strokes: [{ id: 'warm', kind: 'diffuse', color: [1, 0.35, 0.05], vertices: [1, 2, 3] }],
  });

  const listen = (server: Server) => new Promise<string>((done) => server.listen(0, '127.0.0.1', () => {
    const address = server.address();
    done(`http://127.0.0.1:${typeof address === 'object' && address ? address.port : 0}`);
  }));

  beforeAll(async () => {
    // The other origin serves the same files, so a refusal cannot come from a 404 there.
    const files = (otherMesh: () => string) => (url: string) => {
      if (url === '/torus.obj') return torus;
      if (url === '/ring.ibsession.json') return session('torus.obj');
      if (url === '/remote-mesh.ibsession.json') return session(otherMesh());
      return null;
    };
    app = createServer((req, res) => {
      const body = files(() => `${otherOrigin}/torus.obj`)(req.url ?? '');
      res.writeHead(body ? 200 : 404).end(body ?? '');
    });
    other = createServer((req, res) => {
      otherRequests.push(req.url ?? '');
      const body = files(() => 'torus.obj')(req.url ?? '');
      res.writeHead(body ? 200 : 404).end(body ?? '');
    });
    [appOrigin, otherOrigin] = await Promise.all([listen(app), listen(other)]);
  });

  afterAll(() => {
    app?.close();
    other?.close();
  });

  test('a session and its model on the app origin open (torus.obj, 2,304 vertices)', async () => {
    const state = await stateFromSessionUrl(new URL('/ring.ibsession.json', appOrigin), appOrigin);
    expect(state.model.ref).toBe('torus.obj');
    expect(state.model.mesh.positions.length / 3).toBe(2304);
    expect(state.session.strokes.map((s) => s.id)).toEqual(['warm']);
  });

  test('a session on another origin is refused and that origin is never asked', async () => {
    await expect(stateFromSessionUrl(new URL('/ring.ibsession.json', otherOrigin), appOrigin)).rejects.toThrow(
      `it is not from this app's own site, ${appOrigin} (it is on ${otherOrigin})`,
    );
    expect(otherRequests).toEqual([]);
  });

  test('a same-origin session whose model is on another origin is refused before the model is fetched', async () => {
    await expect(stateFromSessionUrl(new URL('/remote-mesh.ibsession.json', appOrigin), appOrigin)).rejects.toThrow(
      `remote-mesh.ibsession.json: its model ${otherOrigin}/torus.obj is not from this app's own site`,
    );
    expect(otherRequests).toEqual([]);
  });
});
