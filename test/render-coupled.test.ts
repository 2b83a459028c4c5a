// The exported light renders as the app shows it: a sphere resting on a floor, painted with the
// look a known environment gives it (a warm key and blue sky, and a small bright light whose
// highlight is painted with the specular brush) — so the paint is reachable by non-negative light —
// solved by `illumbrush solve`, and environment.hdr rendered by an independent renderer
// (test/environmentRenderer.ts: every pixel an area light, visibility by three-mesh-bvh). With the
// coupled solve the painted diffuse places render as radiance.json says and as painted, and the
// highlight from the painting eye as diffuse + paint; the paper's independent solves
// (`solver.coupled: false`) miss, because the small lights that make the highlight also light
// every diffuse surface.

import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { icosphere, planeGrid } from '../src/core/mesh/primitives.ts';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import type { TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { readRadianceFile, readShadingFile } from '../src/core/formats/outputFiles.ts';
import type { SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import { EnvironmentRenderer, readImageWithOiio, type EnvironmentImage } from './environmentRenderer.ts';

const repoRoot = fileURLToPath(new URL('..', import.meta.url));
const exe = resolve(repoRoot, 'bin/illumbrush');
const run = (args: string[]) => spawnSync(exe, args, { cwd: repoRoot, encoding: 'utf8', timeout: 300_000 });

const ALBEDO = [0.8, 0.8, 0.8];
const MATERIAL: SpecularMaterial = { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] };
const EYE = [0, 2.2, 4.5];
const W = 128, H = 64;

/** The sphere (radius 1) resting on an 8 × 8 floor, as one OBJ. */
function sceneObj(): string {
  const sphere = icosphere(3), floor = planeGrid(8, 16);
  const lines: string[] = [];
  for (let v = 0; v < sphere.positions.length / 3; v++) lines.push(`v ${sphere.positions[3 * v]} ${sphere.positions[3 * v + 1] + 1} ${sphere.positions[3 * v + 2]}`);
  for (let v = 0; v < floor.positions.length / 3; v++) lines.push(`v ${floor.positions[3 * v]} ${floor.positions[3 * v + 1]} ${floor.positions[3 * v + 2]}`);
  const offset = sphere.positions.length / 3;
  for (let f = 0; f < sphere.indices.length; f += 3) lines.push(`f ${sphere.indices[f] + 1} ${sphere.indices[f + 1] + 1} ${sphere.indices[f + 2] + 1}`);
  for (let f = 0; f < floor.indices.length; f += 3) lines.push(`f ${floor.indices[f] + offset + 1} ${floor.indices[f + 1] + offset + 1} ${floor.indices[f + 2] + offset + 1}`);
  return lines.join('\n') + '\n';
}

const unit = (v: number[]) => { const l = Math.hypot(v[0], v[1], v[2]); return v.map((x) => x / l); };
const KEY = unit([0.5, 0.8, 0.35]), SUN = unit([-0.45, 0.7, 0.55]);
const SUN_RADIUS = (6 * Math.PI) / 180;

/** The look to paint: blue sky, a broad warm key and a small bright light, as a lat-long image. */
function knownEnvironment(): EnvironmentImage {
  const data = new Float64Array(3 * W * H);
  for (let j = 0; j < H; j++) {
    for (let i = 0; i < W; i++) {
      const theta = (Math.PI * (j + 0.5)) / H, phi = 2 * Math.PI * ((i + 0.5) / W - 0.5);
      const d = [Math.sin(theta) * Math.cos(phi), Math.cos(theta), Math.sin(theta) * Math.sin(phi)];
      const key = Math.max(0, d[0] * KEY[0] + d[1] * KEY[1] + d[2] * KEY[2]) ** 2;
      const sun = d[0] * SUN[0] + d[1] * SUN[1] + d[2] * SUN[2] > Math.cos(SUN_RADIUS) ? 30 : 0;
      const sky = [0.2, 0.25, 0.35], warm = [1.1, 0.8, 0.5];
      for (let c = 0; c < 3; c++) data[3 * (j * W + i) + c] = sky[c] + warm[c] * key + sun;
    }
  }
  return { width: W, height: H, data };
}

let dir: string;
beforeAll(() => { dir = mkdtempSync(join(tmpdir(), 'ib-render-')); });
afterAll(() => { rmSync(dir, { recursive: true, force: true }); });

describe('environment.hdr rendered by an independent renderer', () => {
  let mesh: TriangleMesh;
  let truth: EnvironmentRenderer;
  const diffusePainted: { v: number; color: number[] }[] = [];
  const specularPainted: { v: number; color: number[]; diffuse: number[] }[] = [];

  /** Solves the painted design with `coupled` and renders its environment.hdr at the painted places. */
  const solveAndRender = (coupled: boolean, bands: number) => {
    const strokes = [
      ...diffusePainted.map(({ v, color }) => ({ id: `d${v}`, kind: 'diffuse', color, vertices: [v] })),
      ...specularPainted.map(({ v, color }) => ({ id: `s${v}`, kind: 'specular', color, eye: EYE, vertices: [v] })),
    ];
    const name = `${coupled ? 'coupled' : 'two-maps'}-${bands}`;
    const sessionPath = join(dir, `${name}.ibsession.json`);
    writeFileSync(sessionPath, JSON.stringify({
      format: 'illumination-brush-session', version: 1, mesh: 'scene.obj',
      material: { albedo: ALBEDO, specular: MATERIAL.specular, shininess: 20 },
      transfer: { shadows: true, samples: 1024, bounces: 0 },
      solver: { bands, nonNegative: true, adaptive: false, coupled },
      rotation: [0, 0, 0, 1], strokes,
    }));
    const out = join(dir, name);
    const solved = run(['solve', sessionPath, '--out', out, '--width', String(W)]);
    expect(solved.status, solved.stderr).toBe(0);
    const shadePath = join(dir, `${name}-shade.json`);
    const shaded = run(['shade', sessionPath, '--eye', EYE.join(','), '--out', shadePath]);
    expect(shaded.status, shaded.stderr).toBe(0);
    const renderer = new EnvironmentRenderer(mesh, readImageWithOiio(join(out, 'environment.hdr')));
    return {
      radiance: readRadianceFile(readFileSync(join(out, 'radiance.json'), 'utf8')).radiance,
      shading: readShadingFile(readFileSync(shadePath, 'utf8')).radiance,
      renderer,
    };
  };
  /** Largest |a − b| / b over channels (b the reference, at least `floor`). */
  const relative = (a: readonly number[], b: readonly number[], floor = 0.02) => Math.max(...[0, 1, 2].map((c) => Math.abs(a[c] - b[c]) / Math.max(b[c], floor)));

  beforeAll(() => {
    writeFileSync(join(dir, 'scene.obj'), sceneObj());
    mesh = parseOBJ(readFileSync(join(dir, 'scene.obj'), 'utf8'), 'scene.obj');
    truth = new EnvironmentRenderer(mesh, knownEnvironment());
    const V = mesh.positions.length / 3, p = mesh.positions, n = mesh.normals;
    const sphereVertices = icosphere(3).positions.length / 3;
    // Diffuse paint: every 12th sphere vertex off the floor, and floor vertices around the sphere
    // outside its contact and its shadow of the small light (which 3 SH bands cannot draw sharp).
    for (let v = 0; v < V; v++) {
      const onSphere = v < sphereVertices;
      if (onSphere ? v % 12 !== 0 || p[3 * v + 1] < 0.4 : Math.hypot(p[3 * v], p[3 * v + 2]) < 1.6 || Math.hypot(p[3 * v], p[3 * v + 2]) > 3.2 || v % 2 !== 0) continue;
      if (!onSphere) {
        // The ray to the small light's centre passes the sphere (centre (0,1,0), radius 1) by more than 1.3.
        const o = [p[3 * v], p[3 * v + 1], p[3 * v + 2] - 0], c = [-o[0], 1 - o[1], -o[2]];
        const along = c[0] * SUN[0] + c[1] * SUN[1] + c[2] * SUN[2];
        if (along > 0 && Math.hypot(c[0] - along * SUN[0], c[1] - along * SUN[1], c[2] - along * SUN[2]) < 1.3) continue;
      }
      diffusePainted.push({ v, color: truth.diffuse(v, ALBEDO) });
    }
    // Specular paint: the sphere vertices where the small light's highlight is brightest from the
    // eye, painted with the highlight the whole known light gives them.
    const candidates: { v: number; strength: number }[] = [];
    for (let v = 0; v < sphereVertices; v++) {
      let vx = EYE[0] - p[3 * v], vy = EYE[1] - p[3 * v + 1], vz = EYE[2] - p[3 * v + 2];
      const l = Math.hypot(vx, vy, vz); vx /= l; vy /= l; vz /= l;
      const mu = n[3 * v] * vx + n[3 * v + 1] * vy + n[3 * v + 2] * vz;
      if (mu < 0.2) continue;
      const r = [2 * mu * n[3 * v] - vx, 2 * mu * n[3 * v + 1] - vy, 2 * mu * n[3 * v + 2] - vz];
      candidates.push({ v, strength: r[0] * SUN[0] + r[1] * SUN[1] + r[2] * SUN[2] });
    }
    candidates.sort((a, b) => b.strength - a.strength);
    for (const { v } of candidates.slice(0, 8)) specularPainted.push({ v, color: truth.glossy(v, EYE, MATERIAL), diffuse: truth.diffuse(v, ALBEDO) });
  }, 120_000);

  /** The coupled design solved at `bands`, rendered: how close the painted places come. */
  const coupledFit = (bands: number) => {
    const { radiance, shading, renderer } = solveAndRender(true, bands);
    const brightest = Math.max(...diffusePainted.flatMap((d) => d.color));
    let toFile = 0, toPaint = 0, toHighlight = 0, shownHighlight = 0, within5 = 0, absolute = 0;
    for (const { v, color } of diffusePainted) {
      const rendered = renderer.diffuse(v, ALBEDO), file = [0, 1, 2].map((c) => radiance[3 * v + c]);
      const error = relative(rendered, file);
      toFile = Math.max(toFile, error);
      within5 += error < 0.05 ? 1 : 0;
      absolute = Math.max(absolute, ...[0, 1, 2].map((c) => Math.abs(rendered[c] - file[c]) / brightest));
      toPaint = Math.max(toPaint, relative(rendered, color));
    }
    for (const { v, color } of specularPainted) {
      const diffuse = [0, 1, 2].map((c) => radiance[3 * v + c]);
      const glossy = renderer.glossy(v, EYE, MATERIAL), rendered = renderer.diffuse(v, ALBEDO);
      const target = [0, 1, 2].map((c) => diffuse[c] + color[c]);
      toHighlight = Math.max(toHighlight, relative([0, 1, 2].map((c) => rendered[c] + glossy[c]), target));
      // The app's shading from the painting eye (shade --eye) shows the same: diffuse + paint.
      shownHighlight = Math.max(shownHighlight, relative([0, 1, 2].map((c) => shading[3 * v + c]), target));
    }
    console.log(`coupled, ${bands} bands: of ${diffusePainted.length} diffuse places ${within5} render within 5% of radiance.json (worst ${(100 * toFile).toFixed(1)}%, ` +
      `${(100 * absolute).toFixed(1)}% of the brightest paint), all within ${(100 * toPaint).toFixed(1)}% of the paint; ` +
      `${specularPainted.length} highlight places within ${(100 * toHighlight).toFixed(1)}% of diffuse + paint rendered, ${(100 * shownHighlight).toFixed(1)}% as shade shows them`);
    return { toFile, toPaint, toHighlight, shownHighlight, within5, absolute };
  };

  it('the scene paints what it should', () => {
    expect(diffusePainted.length).toBeGreaterThan(60);
    expect(specularPainted.length).toBe(8);
    expect(Math.max(...specularPainted.map((s) => s.color[0]))).toBeGreaterThan(1); // a real highlight
  });

  it('coupled, 8 bands: the painted diffuse places render as radiance.json and as painted; the highlight as diffuse + paint', () => {
    const fit = coupledFit(8);
    // The lights' diffuse light goes through the 8-band shadowed transfer: one place at the
    // sphere's foot, where the floor cuts a small light off, comes to about 5.5 %.
    expect(fit.within5).toBeGreaterThanOrEqual(Math.ceil(0.95 * diffusePainted.length));
    expect(fit.toFile).toBeLessThan(0.06);
    expect(fit.toPaint).toBeLessThan(0.1);
    expect(fit.toHighlight).toBeLessThan(0.1);
    expect(fit.shownHighlight).toBeLessThan(0.1);
  }, 300_000);

  it('coupled, 3 bands (the default): the highlight as diffuse + paint; the diffuse places as close as 3 bands of shadowed transfer draw small lights', () => {
    const fit = coupledFit(3);
    // Measured: 65 of 88 within 5 %; the rest dark places whose view of a small light the floor
    // cuts, which 3 bands blur (up to 6 % of the brightest paint).
    expect(fit.within5).toBeGreaterThanOrEqual(Math.ceil(0.7 * diffusePainted.length));
    expect(fit.absolute).toBeLessThan(0.07);
    expect(fit.toHighlight).toBeLessThan(0.1);
    expect(fit.shownHighlight).toBeLessThan(0.1);
  }, 300_000);

  it('independent solves (coupled: false) render brighter than painted: the highlight\'s lights light the diffuse places too', () => {
    const { renderer } = solveAndRender(false, 3);
    let worst = 0;
    for (const { v, color } of diffusePainted) worst = Math.max(worst, relative(renderer.diffuse(v, ALBEDO), color));
    console.log(`two maps: the diffuse places render up to ${(100 * worst).toFixed(0)}% off the paint`);
    expect(worst).toBeGreaterThan(0.1);
  }, 300_000);
});
