// The command line on fuzzed input: a mesh and a session broken by fast-check (fixed seeds named
// in the tests) make `illumbrush solve` exit 2 with exactly the one line the in-process reader's
// error gives — the same path users hit, run as a separate process. Two cases, not thousands:
// the readers themselves are fuzzed in process (fuzz-mesh, fuzz-session).

import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseMesh } from '../src/core/mesh/parseMesh.ts';
import { MeshError } from '../src/core/mesh/MeshError.ts';
import { parseSession, SessionError } from '../src/core/formats/sessionFile.ts';
import { BinaryWriter, flippedBytes } from './fuzzInputs.ts';

const repoRoot = fileURLToPath(new URL('..', import.meta.url));
const exe = resolve(repoRoot, 'bin/illumbrush');

let dir: string;
beforeAll(() => { dir = mkdtempSync(join(tmpdir(), 'ib-fuzz-cli-')); });
afterAll(() => { rmSync(dir, { recursive: true, force: true }); });

function solve(sessionPath: string, out: string) {
  const r = spawnSync(exe, ['solve', sessionPath, '--out', out], { cwd: repoRoot, encoding: 'utf8', timeout: 60_000 });
  return { status: r.status, stdout: r.stdout, lines: r.stderr.split('\n').filter((l) => l.length > 0) };
}

/** A binary little-endian PLY tetrahedron. */
function tetraPly(): Uint8Array {
  const w = new BinaryWriter().ascii('ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n' +
    'element face 4\nproperty list uchar int vertex_indices\nend_header\n');
  [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1].forEach((x) => w.f32(x));
  for (const f of [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]) { w.u8(3); f.forEach((i) => w.i32(i)); }
  return w.result();
}

/** The first of `candidates` that `read` refuses with `errorClass`, with its message. */
async function firstRefused(candidates: Uint8Array[], read: (b: Uint8Array) => unknown, errorClass: new (...a: never[]) => Error) {
  for (const bytes of candidates) {
    try { await read(bytes); } catch (err) { if (err instanceof errorClass) return { bytes, message: err.message }; throw err; }
  }
  throw new Error('no candidate was refused');
}

const SESSION = { format: 'illumination-brush-session', version: 1, transfer: { samples: 4 }, strokes: [{ id: 'a', kind: 'diffuse', color: [1, 1, 1], vertices: [0] }] };

describe('illumbrush solve on fuzzed input → exit 2, one line on stderr', () => {
  it('a PLY with flipped bytes after its header (fast-check, seed 951)', async () => {
    const meshPath = join(dir, 'flipped.ply');
    const whole = tetraPly();
    const bodyStart = new TextDecoder('latin1').decode(whole).indexOf('end_header\n') + 'end_header\n'.length;
    const flipped = fc.sample(flippedBytes(whole.slice(bodyStart)), { seed: 951, numRuns: 50 }).map((body) => Uint8Array.from([...whole.slice(0, bodyStart), ...body]));
    const broken = await firstRefused(flipped, (b) => parseMesh(b, meshPath), MeshError);
    writeFileSync(meshPath, broken.bytes);
    const sessionPath = join(dir, 'flipped-mesh.ibsession.json');
    writeFileSync(sessionPath, JSON.stringify({ ...SESSION, mesh: 'flipped.ply' }));
    const r = solve(sessionPath, join(dir, 'out1'));
    expect(r.status, r.lines.join('\n')).toBe(2);
    expect(r.lines).toEqual([`illumbrush: ${broken.message}`]);
    expect(r.stdout).toBe('');
    expect(existsSync(join(dir, 'out1', 'lighting.json'))).toBe(false);
  });

  it('a session with flipped bytes (fast-check, seed 952)', async () => {
    const sessionPath = join(dir, 'flipped.ibsession.json');
    const good = new TextEncoder().encode(JSON.stringify({ ...SESSION, mesh: 'builtin:bunny' }, null, 2));
    // Flips that keep the file UTF-8, so the error comes from the session reader itself.
    const utf8 = fc.sample(flippedBytes(good), { seed: 952, numRuns: 200 }).filter((b) => {
      try { new TextDecoder('utf-8', { fatal: true }).decode(b); return true; } catch { return false; }
    });
    const broken = await firstRefused(utf8, (b) => parseSession(new TextDecoder().decode(b), sessionPath), SessionError);
    writeFileSync(sessionPath, broken.bytes);
    const r = solve(sessionPath, join(dir, 'out2'));
    expect(r.status, r.lines.join('\n')).toBe(2);
    expect(r.lines).toEqual([`illumbrush: ${broken.message.replace(/\s*\n\s*/g, ' ')}`]);
    expect(r.stdout).toBe('');
  });
});
