// A captured HDRI as the design's base (docs/contract.md `environment`), through the command line
// as users run it: with no strokes the exports are the base itself, pixel for pixel at its own
// resolution, and radiance.json its projected diffuse shading; a warm stroke's correction shows at
// the stroke and little elsewhere, and a darkening one never takes a texel below zero light
// (correction.exr read back by OpenImageIO, the base by this project's reader).

import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { computeTransfer } from '../src/core/prt/computeTransfer.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { readLightingFile, readRadianceFile, readShadingFile } from '../src/core/formats/outputFiles.ts';
import { projectLatLong } from '../src/core/sh/latlong.ts';
import { readPixelsWithOiio } from './environmentRenderer.ts';
import { requireOiiotool } from './requiredTool.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

const repoRoot = fileURLToPath(new URL('..', import.meta.url));
const exe = resolve(repoRoot, 'bin/illumbrush');
const HDRI = 'studio_small_03_1k.hdr';
const BANDS = 4, SAMPLES = 32, ALBEDO = [0.7, 0.7, 0.7];

function run(args: string[]) {
  const r = spawnSync(exe, args, { cwd: repoRoot, encoding: 'utf8', timeout: 120_000 });
  return { status: r.status, stderr: r.stderr, lines: r.stderr.trim().split('\n').filter((l) => l.length > 0) };
}

let dir: string;
beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'ib-env-'));
  copyFileSync(fixturePath(`hdri/${HDRI}`), join(dir, HDRI));
  copyFileSync(fixturePath('meshes/torus.obj'), join(dir, 'torus.obj'));
});
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const mesh = parseOBJ(readFileSync(fixturePath('meshes/torus.obj'), 'utf8'));
const V = mesh.positions.length / 3;
const base = decodeRGBE(new Uint8Array(readFileSync(fixturePath(`hdri/${HDRI}`))), HDRI);
const transfer = computeTransfer(mesh, { bands: BANDS, samples: SAMPLES, shadows: true });
const n = BANDS * BANDS;
/** The base's own diffuse shading of each vertex, computed here: albedo × T · (its SH projection). */
const L0 = projectLatLong(base.data, base.width, base.height, BANDS);
const baseRadiance = (v: number, c: number) => {
  let s = 0;
  for (let i = 0; i < n; i++) s += transfer[v * n + i] * L0[3 * i + c];
  return ALBEDO[c] * s;
};

function solve(name: string, strokes: unknown[], extra: Record<string, unknown> = {}) {
  const path = join(dir, `${name}.ibsession.json`);
  writeFileSync(path, JSON.stringify({
    format: 'illumination-brush-session', version: 1, mesh: 'torus.obj',
    material: { albedo: ALBEDO, specular: [0, 0, 0] },
    transfer: { shadows: true, samples: SAMPLES, bounces: 0 },
    solver: { bands: BANDS, nonNegative: true, adaptive: false },
    environment: { image: HDRI },
    strokes,
    ...extra,
  }));
  const out = join(dir, name);
  return { ...run(['solve', path, '--out', out]), out, path };
}

/** Vertices facing up and to +X (a patch on the torus's top). */
const patch = Array.from({ length: V }, (_, v) => v).filter((v) => mesh.normals[3 * v + 1] > 0.85 && mesh.positions[3 * v] > 0.3);

describe('a captured HDRI as the base', () => {
  it('with no strokes exports the base itself at its resolution, and radiance.json is its projected diffuse shading', () => {
    const r = solve('bare', []);
    expect(r.status, r.stderr).toBe(0);
    for (const name of ['environment.hdr', 'diffuse.hdr']) {
      const written = decodeRGBE(new Uint8Array(readFileSync(join(r.out, name))), name);
      expect([written.width, written.height]).toEqual([base.width, base.height]);
      // (bit for bit: the file holds the base's own RGBE values)
      expect(Buffer.compare(Buffer.from(written.data.buffer), Buffer.from(base.data.buffer)), name).toBe(0);
    }
    const correction = readPixelsWithOiio(join(r.out, 'correction.exr'));
    expect([correction.width, correction.height, correction.channels]).toEqual([base.width, base.height, 3]);
    expect(correction.values.every((x) => x === 0)).toBe(true);
    const radiance = readRadianceFile(readFileSync(join(r.out, 'radiance.json'), 'utf8')).radiance;
    let worst = 0;
    for (let v = 0; v < V; v++) for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(radiance[3 * v + c] - baseRadiance(v, c)) / (baseRadiance(v, c) + 1e-3));
    expect(worst).toBeLessThan(1e-5);
    const lighting = readLightingFile(readFileSync(join(r.out, 'lighting.json'), 'utf8'));
    for (let k = 0; k < 3 * n; k++) expect(lighting.coefficients[k]).toBeCloseTo(L0[k], 6);
  });

  it('a warm stroke shows at the stroke; the far side changes by less than the paint asked; no texel below zero', () => {
    expect(patch.length).toBeGreaterThan(20);
    const before = [0, 1, 2].map((c) => patch.reduce((s, v) => s + baseRadiance(v, c), 0) / patch.length);
    const target = [1.6 * before[0], 1.15 * before[1], 0.7 * before[2]];
    const r = solve('warm', [{ id: 'warm', kind: 'diffuse', color: target, vertices: patch }]);
    expect(r.status, r.stderr).toBe(0);
    const radiance = readRadianceFile(readFileSync(join(r.out, 'radiance.json'), 'utf8')).radiance;
    const after = [0, 1, 2].map((c) => patch.reduce((s, v) => s + radiance[3 * v + c], 0) / patch.length);
    const asked = [0, 1, 2].map((c) => Math.abs(target[c] - before[c]));
    // Far from the stroke: the vertices facing down.
    const far = Array.from({ length: V }, (_, v) => v).filter((v) => mesh.normals[3 * v + 1] < -0.85);
    const farChange = [0, 1, 2].map((c) => far.reduce((s, v) => s + Math.abs(radiance[3 * v + c] - baseRadiance(v, c)), 0) / far.length);
    console.log(`warm stroke on the base: painted ${before.map((x) => x.toFixed(3))} → ${after.map((x) => x.toFixed(3))} (asked ${target.map((x) => x.toFixed(3))}); far side changed by ${farChange.map((x) => x.toFixed(4))}`);
    for (let c = 0; c < 3; c++) expect(Math.abs(after[c] - target[c])).toBeLessThan(0.05 * target[c]);
    // The colour change (RGB length) far away is less than the paint asked at the stroke.
    expect(Math.hypot(...farChange)).toBeLessThan(Math.hypot(...asked));
    checkNonNegative(r.out, 'warm');
  });

  it('a darkening stroke takes light away down to zero, never below it', () => {
    const r = solve('dark', [{ id: 'dark', kind: 'diffuse', color: [0.002, 0.002, 0.002], vertices: patch }]);
    expect(r.status, r.stderr).toBe(0);
    const radiance = readRadianceFile(readFileSync(join(r.out, 'radiance.json'), 'utf8')).radiance;
    const after = patch.reduce((s, v) => s + radiance[3 * v + 1], 0) / patch.length;
    const before = patch.reduce((s, v) => s + baseRadiance(v, 1), 0) / patch.length;
    console.log(`darkening stroke on the base: painted ${before.toFixed(4)} → ${after.toFixed(4)}`);
    expect(after).toBeLessThan(0.5 * before);
    checkNonNegative(r.out, 'dark');
  });

  it.each([true, false])('a specular stroke on the base (coupled: %s): from its eye the highlight is the paint, over the base\'s own highlight and diffuse', (coupled) => {
    const eye = [0, 2, 4];
    const shine = { specular: [0.5, 0.5, 0.5], shininess: 50 };
    const material = { albedo: ALBEDO, ...shine };
    const shade = (stem: string, strokes: unknown[]) => {
      const name = `${stem}-${coupled}`;
      const r = solve(name, strokes, { material, solver: { bands: BANDS, nonNegative: true, adaptive: false, coupled } });
      expect(r.status, r.stderr).toBe(0);
      const view = join(dir, `${name}-view.json`);
      const shaded = run(['shade', r.path, '--eye', eye.join(','), '--out', view]);
      expect(shaded.status, shaded.stderr).toBe(0);
      const total = readShadingFile(readFileSync(view, 'utf8')).radiance, diffuse = readRadianceFile(readFileSync(join(r.out, 'radiance.json'), 'utf8')).radiance;
      return (v: number, c: number) => total[3 * v + c] - diffuse[3 * v + c];
    };
    // The base's own highlight where the stroke goes (vertices facing the eye's mirror), then paint brighter.
    const bare = shade('shine-bare', []);
    const facing = Array.from({ length: V }, (_, v) => v).filter((v) => {
      const p = [0, 1, 2].map((k) => mesh.positions[3 * v + k]), nrm = [0, 1, 2].map((k) => mesh.normals[3 * v + k]);
      const toEye = [0, 1, 2].map((k) => eye[k] - p[k]), len = Math.hypot(...toEye);
      return (nrm[0] * toEye[0] + nrm[1] * toEye[1] + nrm[2] * toEye[2]) / len > 0.5;
    }).sort((a, b) => bare(b, 1) - bare(a, 1)).slice(0, 6); // where the base's highlight is brightest
    expect(facing.length).toBeGreaterThan(2);
    const before = [0, 1, 2].map((c) => facing.reduce((s, v) => s + bare(v, c), 0) / facing.length);
    expect(before[1]).toBeGreaterThan(0.2); // (a highlight the solve must count, not a dark corner)
    const paint = before.map((b) => 1.5 * b + 0.5);
    const painted = shade('shine', [{ id: 'shine', kind: 'specular', color: paint, eye, vertices: facing }]);
    const after = [0, 1, 2].map((c) => facing.reduce((s, v) => s + painted(v, c), 0) / facing.length);
    console.log(`highlight on the base from the stroke's eye: the base's ${before.map((x) => x.toFixed(3))}, painted ${paint.map((x) => x.toFixed(3))}, shown ${after.map((x) => x.toFixed(3))}`);
    for (let c = 0; c < 3; c++) expect(Math.abs(after[c] - paint[c])).toBeLessThan(0.1 * paint[c]);
  });

  it('refuses a map that is not a lat-long, a cut HDR and a missing file by name, exit 2', () => {
    const wide = new Uint8Array(readFileSync(fixturePath(`hdri/${HDRI}`)));
    // A 3:1 map: the same file's header claiming another shape is not checkable, so write one.
    const header = '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 12\n';
    writeFileSync(join(dir, 'strip.hdr'), Buffer.concat([Buffer.from(header), Buffer.alloc(4 * 12 * 4, 128)]));
    writeFileSync(join(dir, 'cut.hdr'), wide.subarray(0, 5000));
    for (const [image, message] of [
      ['strip.hdr', /environment\.image: .*strip\.hdr: is 12 × 4: a lat-long environment is twice as wide as it is high/],
      ['cut.hdr', /environment\.image: .*cut\.hdr: /],
      ['nowhere.hdr', /environment\.image ".*nowhere\.hdr": cannot read \(no such file\)/],
    ] as const) {
      const r = solve(`bad-${image}`, [], { environment: { image } });
      expect(r.status, `${image}: ${r.stderr}`).toBe(2);
      expect(r.lines).toHaveLength(1);
      expect(r.lines[0]).toMatch(message);
    }
  });
});

/**
 * base + correction ≥ 0 in every texel (the sum formed and measured by OpenImageIO, reading the
 * base HDR and correction.exr itself), up to float rounding; environment.hdr is that sum.
 */
function checkNonNegative(out: string, name: string): void {
  requireOiiotool();
  const stats = spawnSync('oiiotool', [join(dir, HDRI), join(out, 'correction.exr'), '--add', '--printstats'], { encoding: 'utf8' });
  expect(stats.status, stats.stderr).toBe(0);
  const min = /Stats Min: (\S+) (\S+) (\S+)/.exec(stats.stdout)!.slice(1).map(Number);
  const peak = base.data.reduce((a, b) => Math.max(a, b), 0);
  console.log(`${name}: base + correction at least ${min.map((x) => x.toExponential(2)).join(', ')} (the base's peak ${peak.toFixed(1)})`);
  for (const m of min) expect(m).toBeGreaterThan(-1e-6 * peak);
  const environment = decodeRGBE(new Uint8Array(readFileSync(join(out, 'environment.hdr'))), 'environment.hdr');
  expect(environment.data.reduce((a, b) => Math.min(a, b), Infinity)).toBeGreaterThanOrEqual(0);
}
