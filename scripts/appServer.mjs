// The app's static server (what `npm start` runs, scripts/serve.mjs; the memory benchmark serves
// its own build with it too), node:http only.
//
// Locked down: every response carries a Content-Security-Policy that lets the page load code, data
// and workers from this origin only, and a request is answered only with a file under the root.
// A path is refused (403) when, once percent-decoded, it still holds a `%` (double encoding), a
// backslash, a NUL, or a `.`/`..` segment, rather than being normalised: no spelling of "parent
// directory" gets as far as the file system, and symbolic links that lead out of the root are
// refused too.
import { createServer } from 'node:http';
import { readFile, realpath, stat } from 'node:fs/promises';
import { extname, join, resolve, sep } from 'node:path';

// What the app needs and no more: its own scripts, module workers (transfer precomputation) and
// styles; fetches of same-origin sessions and models; the `data:,` favicon in index.html. The
// app's inline styling is done through element.style (CSSOM), which style-src does not govern, and
// nothing evaluates strings as code or instantiates WebAssembly.
const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self'",
  "worker-src 'self'",
  "connect-src 'self'",
  "img-src 'self' data:",
  "style-src 'self'",
  "font-src 'self'",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
  "frame-ancestors 'none'",
].join('; ');

const SECURITY_HEADERS = {
  'Content-Security-Policy': CONTENT_SECURITY_POLICY,
  'X-Content-Type-Options': 'nosniff',
  'Referrer-Policy': 'no-referrer',
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Resource-Policy': 'same-origin',
  'X-Frame-Options': 'DENY',
};

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.hdr': 'image/vnd.radiance',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.jpeg': 'image/jpeg',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.obj': 'text/plain; charset=utf-8',
  '.ply': 'application/octet-stream',
  '.stl': 'application/octet-stream',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.txt': 'text/plain; charset=utf-8',
};

/** The file path under root that a request target names, or null when it is refused. */
function fileFor(root, target) {
  if (!target.startsWith('/')) return null; // absolute-form or relative targets: not ours to serve
  const rawPath = target.split(/[?#]/, 1)[0];
  let path;
  try {
    path = decodeURIComponent(rawPath);
  } catch {
    return null; // malformed escapes, overlong UTF-8
  }
  if (/[%\\\0]/.test(path)) return null;
  const segments = path.split('/').slice(1);
  if (segments.some((s) => s === '.' || s === '..')) return null;
  const file = resolve(root, ...segments.filter((s) => s !== ''));
  return file === root || file.startsWith(root + sep) ? file : null;
}

/** Whether `file`, after following links, still lies under root. */
async function insideRoot(root, file) {
  const [real, realRoot] = await Promise.all([realpath(file), realpath(root)]);
  return real === realRoot || real.startsWith(realRoot + sep);
}

function refuse(res, status, text) {
  res.writeHead(status, { ...SECURITY_HEADERS, 'Content-Type': 'text/plain; charset=utf-8', 'Content-Length': Buffer.byteLength(text) });
  res.end(text);
}

/** The app's server over `root` (not yet listening). */
export function createAppServer(root) {
  return createServer(async (req, res) => {
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      res.writeHead(405, { ...SECURITY_HEADERS, Allow: 'GET, HEAD' }).end();
      return;
    }
    let path = fileFor(root, req.url ?? '');
    if (!path) {
      refuse(res, 403, 'forbidden\n');
      return;
    }
    try {
      if ((await stat(path)).isDirectory()) path = join(path, 'index.html');
      if (!(await insideRoot(root, path))) {
        refuse(res, 403, 'forbidden\n');
        return;
      }
      const body = await readFile(path);
      res.writeHead(200, {
        ...SECURITY_HEADERS,
        'Content-Type': MIME[extname(path).toLowerCase()] ?? 'application/octet-stream',
        'Content-Length': body.length,
        'Cache-Control': 'no-cache',
      });
      res.end(req.method === 'HEAD' ? undefined : body);
    } catch {
      refuse(res, 404, 'not found\n'); // the path is not echoed: nothing the request sent comes back
    }
  });
}
