// Issue 3, the Specular brush (paper §3.1, §4.2, Figs. 4–5): paint a highlight with the mouse and,
// seen from where it was painted, the pixels show the diffuse shading plus the painted radiance;
// orbit and the highlight slides over the surface (view-dependent); click the stroke and the
// camera flies back to its painting pose; shininess 10 and 50 give different highlight sizes; GGX
// paints exactly too; the cube map shows as a vertical cross and in the corner sphere; the export
// writes environment.hdr = diffuse + specular, and the cross and faces as HDR and EXR. All in the
// paper's two maps ("One environment" off: the highlight's lights leave the diffuse shading as it
// was); e2e/coupled.e2e.ts paints in the default, one environment for both brushes.
import { readFileSync } from 'node:fs';
import { describe, expect, test } from 'vitest';
import type { Page } from 'playwright-core';
import { parseSession } from '../src/core/formats/sessionFile.ts';
import type { Stroke } from '../src/core/formats/Session.ts';
import { builtinMesh } from '../src/core/mesh/builtinMeshes.ts';
import { surfacePointPosition } from '../src/core/strokes/surfacePoint.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { verticalCrossDirection } from '../src/core/specular/cubeLayouts.ts';
import { latLongDirection } from '../src/core/sh/latlong.ts';
import { SpecularDesign } from '../src/core/specular/SpecularDesign.ts';
import { vertexMirror } from '../src/core/specular/specularShading.ts';
import { linearToSrgb, srgbToLinear } from '../src/core/color/colorPick.ts';
import {
  cornerSquare, drag, exportEnvironment, frames, line, modelBox, pickColor, pixelsAt, screenshot, solveCount, viewportGrid,
  waitForSolves, type RGB, withApp,
} from './harness.ts';

let page: Page;
let errors: string[];
withApp((app) => ({ page, errors } = app));

interface CameraState { position: number[]; target: number[]; up: number[]; fov: number; flying: boolean }
const camera = () => page.evaluate(() => (window as unknown as { __illumbrush: { camera(): CameraState } }).__illumbrush.camera());
const project = (points: number[][]) => page.evaluate((points) => (window as unknown as { __illumbrush: { project(p: number[][]): [number, number][] } }).__illumbrush.project(points), points);

const mesh = builtinMesh('bunny');
const EXPOSURE = -2; // display gain 1/4: diffuse + highlight stays below white, so pixels can be compared
const GAIN = 2 ** EXPOSURE;
const PAINTED = 2; // white at Brush intensity 0.5 under −2 EV: target radiance 0.5 / 0.25 = 2

const sub = (a: number[], b: number[]) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const unit = (a: number[]) => { const l = Math.hypot(a[0], a[1], a[2]); return [a[0] / l, a[1] / l, a[2] / l]; };
const dot = (a: number[], b: number[]) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: number[], b: number[]) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const degrees = (a: number[], b: number[]) => (Math.acos(Math.max(-1, Math.min(1, dot(unit(a), unit(b))))) * 180) / Math.PI;
const maxChannel = (p: RGB) => Math.max(p[0], p[1], p[2]);

/** The displayed value (0…255) of a pixel that showed `before` plus `radiance` more light. */
function expectedAfter(before: RGB, radiance: number): RGB {
  return before.map((b) => 255 * linearToSrgb(srgbToLinear(b / 255) + GAIN * radiance)) as RGB;
}

async function setExposure(value: number): Promise<void> {
  await page.getByLabel('Exposure', { exact: true }).evaluate((el, value) => {
    (el as HTMLInputElement).value = String(value);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, value);
}

async function setField(label: string, value: string): Promise<void> {
  const before = await solveCount(page);
  const field = page.getByLabel(label, { exact: true });
  await field.fill(value);
  await field.press('Enter');
  await field.evaluate((el) => el.dispatchEvent(new Event('change', { bubbles: true })));
  await waitForSolves(page, before + 1);
}

async function savedSession(): Promise<ReturnType<typeof parseSession>> {
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save session' }).click()]);
  return parseSession(readFileSync((await download.path())!, 'utf8'), 'saved');
}

/** Mirror directions of the stroke's painted vertices seen from its eye (as the design finds them). */
function mirrorDirections(stroke: Stroke): number[][] {
  const design = new SpecularDesign(mesh, { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] });
  design.setStrokes([stroke]);
  const out: number[][] = [];
  for (const v of design.targets().vertices) {
    const r = new Float64Array(3);
    if (vertexMirror(mesh, v, stroke.eye!, null, r) > 0) out.push(Array.from(r));
  }
  return out;
}

/** How far pixels at `inner` are from the unlit pixels plus the painted radiance (8-bit units). */
function deviation(after: RGB[]): { worst: number; mean: number } {
  const d = after.map((p, k) => Math.max(...p.map((c, i) => Math.abs(c - expectedAfter(unlitInner[k], PAINTED)[i]))));
  return { worst: Math.max(...d), mean: d.reduce((a, b) => a + b, 0) / d.length };
}

/** How many grid pixels are brighter in `a` than in `b` by more than `threshold`. */
function brighter(a: RGB[], b: RGB[], threshold: number): number {
  return a.filter((p, k) => maxChannel(p) - maxChannel(b[k]) > threshold).length;
}

let path: [number, number][] = [];
let inner: [number, number][] = [];
let unlit: { points: [number, number][]; pixels: RGB[] };
/** The pixels at `inner` before anything specular was painted (painting view, −2 EV). */
let unlitInner: RGB[] = [];
let stroke: Stroke;
let paintingCamera: CameraState;

describe('specular brush', () => {
  test('paint a highlight: seen from where it was painted the pixels are diffuse + painted radiance', async () => {
    const corner = await cornerSquare(page);
    const box = modelBox(await viewportGrid(page), corner);
    const at = (fx: number, fy: number): [number, number] => [box.x + fx * box.w, box.y + fy * box.h];
    // A small highlight on the back (2 % brush): its light is compact, so moving the eye moves it.
    path = line(at(0.4, 0.42), at(0.54, 0.41), 9);
    inner = path.slice(2, -2);
    await page.getByLabel('Brush radius').evaluate((el) => {
      (el as HTMLInputElement).value = '2';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await setExposure(EXPOSURE);
    await page.getByRole('checkbox', { name: 'Show strokes' }).uncheck();
    const twoMaps = await solveCount(page);
    await page.getByRole('checkbox', { name: 'One environment' }).uncheck();
    await waitForSolves(page, twoMaps + 1);
    await frames(page);
    const before = await pixelsAt(page, inner);
    unlitInner = before;
    unlit = await viewportGrid(page, 4);

    await page.keyboard.press('s');
    expect(await page.getByRole('button', { name: 'Specular brush' }).getAttribute('aria-pressed')).toBe('true');
    await pickColor(page, 'Brush color', '#ffffff');
    await page.getByLabel('Brush intensity', { exact: true }).fill('0.5');
    await page.getByLabel('Brush intensity', { exact: true }).dispatchEvent('change');
    paintingCamera = await camera();
    const solves = await solveCount(page);
    await drag(page, path);
    await waitForSolves(page, solves + 1);
    await frames(page);
    await screenshot(page, '31-specular-painted');

    const after = await pixelsAt(page, inner);
    const { worst, mean } = deviation(after);
    const figures = await page.evaluate(() => (window as unknown as { __illumbrush: { specular(): { fitMaxError: number; lights: number; paintedVertices: number; updates: number[] } } }).__illumbrush.specular());
    console.log(`specular highlight from the painting eye: ${JSON.stringify(before)} → ${JSON.stringify(after)}; ` +
      `within ${worst.toFixed(1)}/255 of diffuse + ${PAINTED} (mean ${mean.toFixed(1)}/255); the solve's own fit: ${figures.paintedVertices} painted vertices ` +
      `within ${figures.fitMaxError.toFixed(3)} of ${PAINTED}, ${figures.lights} lights`);
    // The highlight really is there (0.5 more display-linear light is ~+60 in 8 bits here) …
    after.forEach((p, k) => expect(maxChannel(p) - maxChannel(before[k])).toBeGreaterThan(40));
    // … and it is what was painted: least squares over the painted vertices with the lobe the
    // viewport renders (its fit: a few % of the painted radiance at worst), bilinear prefiltered
    // lookups (0.3 % of the peak), 8-bit pixels.
    expect(worst).toBeLessThanOrEqual(6);
    expect(mean).toBeLessThanOrEqual(4);

    const session = await savedSession();
    stroke = session.strokes[0];
    expect(stroke.kind).toBe('specular');
    expect(stroke.color.map((c) => +c.toFixed(6))).toEqual([PAINTED, PAINTED, PAINTED]);
    expect(degrees(stroke.eye!, paintingCamera.position)).toBeLessThan(1e-6);
    expect(Math.hypot(...sub(stroke.eye!, paintingCamera.position))).toBeLessThan(1e-9);
    expect((stroke.extra?.ui as { view?: { target: number[] } }).view?.target).toEqual(paintingCamera.target);
    expect(errors).toEqual([]);
  });

  let orbited: { points: [number, number][]; pixels: RGB[] };
  test('the highlight is view-dependent: orbit the camera and it slides off the painted place', async () => {
    const centre = inner[Math.floor(inner.length / 2)];
    await page.mouse.move(...centre);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(centre[0] + 120, centre[1], { steps: 6 }); // about 50° round
    await page.mouse.up({ button: 'right' });
    await frames(page);
    await screenshot(page, '32-specular-orbited');
    orbited = await viewportGrid(page, 4);
    const paintedNow = await project(stroke.path!.map((p) => Array.from(surfacePointPosition(mesh, p))));
    const withHighlight = await pixelsAt(page, paintedNow);
    // The same view without the specular stroke (Undo), then back (Redo).
    let solves = await solveCount(page);
    await page.getByRole('button', { name: 'Undo' }).click();
    await waitForSolves(page, solves + 1);
    const without = await viewportGrid(page, 4);
    const withoutAtPainted = await pixelsAt(page, paintedNow);
    solves = await solveCount(page);
    await page.getByRole('button', { name: 'Redo' }).click();
    await waitForSolves(page, solves + 1);

    // At the painted surface points the highlight is mostly gone (it added 0.5 display-linear there
    // when seen from the painting eye) …
    const added = withHighlight.map((p, k) => srgbToLinear(maxChannel(p) / 255) - srgbToLinear(maxChannel(withoutAtPainted[k]) / 255));
    const meanAdded = added.reduce((a, b) => a + b, 0) / added.length;
    // … and it lights other places instead.
    const risen = brighter(orbited.pixels, without.pixels, 25);
    console.log(`after orbiting: the highlight adds ${meanAdded.toFixed(3)} (display-linear, was ${GAIN * PAINTED}) at the painted points; ${risen} grid pixels rose by > 25/255`);
    expect(meanAdded).toBeLessThan(0.5 * GAIN * PAINTED);
    expect(risen).toBeGreaterThan(20);
    expect(errors).toEqual([]);
  });

  test('clicking the stroke flies the camera back to its painting pose (on the model, and in the list)', async () => {
    await page.keyboard.press('v');
    const paintedNow = await project(stroke.path!.map((p) => Array.from(surfacePointPosition(mesh, p))));
    const middle = paintedNow[Math.floor(paintedNow.length / 2)];
    await page.mouse.click(middle[0], middle[1]);
    const during = await camera();
    await page.waitForFunction(() => !(window as unknown as { __illumbrush: { camera(): CameraState } }).__illumbrush.camera().flying, undefined, { timeout: 5000 });
    const restored = await camera();
    const offset = (c: CameraState) => sub(c.position, c.target);
    const angle = degrees(offset(restored), offset(paintingCamera));
    console.log(`view restored: ${angle.toExponential(2)}° from the painting direction (mid-flight ${degrees(offset(during), offset(paintingCamera)).toFixed(1)}°)`);
    expect(angle).toBeLessThan(1);
    expect(Math.hypot(...sub(restored.target, paintingCamera.target))).toBeLessThan(1e-6 * Math.hypot(...offset(paintingCamera)));
    expect(Math.abs(Math.hypot(...offset(restored)) / Math.hypot(...offset(paintingCamera)) - 1)).toBeLessThan(1e-6);
    await frames(page);
    await screenshot(page, '33-specular-view-restored');

    // From the stroke list, after orbiting away again.
    const at = inner[0];
    await page.mouse.move(...at);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(at[0] - 90, at[1] - 20, { steps: 4 });
    await page.mouse.up({ button: 'right' });
    await page.keyboard.press('Escape'); // deselect
    expect(degrees(offset(await camera()), offset(paintingCamera))).toBeGreaterThan(10);
    await page.getByRole('list', { name: 'Strokes' }).locator('li').first().locator('.swatch').click();
    await page.waitForFunction(() => !(window as unknown as { __illumbrush: { camera(): CameraState } }).__illumbrush.camera().flying, undefined, { timeout: 5000 });
    expect(degrees(offset(await camera()), offset(paintingCamera))).toBeLessThan(1);
    await page.keyboard.press('Escape'); // deselect: no selection marks in the pixels below
    await frames(page);
    expect(errors).toEqual([]);
  });

  test('shininess 10 and 50 give visibly different highlights; each edit is one undo step; GGX paints exactly too', async () => {
    const count = async () => brighter((await viewportGrid(page, 4)).pixels, unlit.pixels, 12);
    await setField('Shininess', '10');
    await frames(page);
    await screenshot(page, '34-specular-shininess-10');
    const broad = await count();
    await setField('Shininess', '50');
    await frames(page);
    await screenshot(page, '35-specular-shininess-50');
    const sharp = await count();
    console.log(`highlight pixels (grid every 4 px, > 12/255 brighter than unlit): shininess 10 → ${broad}, 50 → ${sharp}`);
    expect(broad).toBeGreaterThan(1.25 * sharp);
    // The painted place itself shows the painted colour under both lobes (the inversion follows).
    const solves = await solveCount(page);
    await page.getByRole('button', { name: 'Undo' }).click();
    await waitForSolves(page, solves + 1);
    expect(await page.getByLabel('Shininess', { exact: true }).inputValue()).toBe('10');

    const shininess10 = deviation(await pixelsAt(page, inner));
    const beforeSolves = await solveCount(page);
    await page.getByLabel('Specular model').selectOption('ggx');
    await waitForSolves(page, beforeSolves + 1);
    await frames(page);
    await screenshot(page, '36-specular-ggx');
    const ggx = deviation(await pixelsAt(page, inner));
    console.log(`painted place from the painting eye: shininess 10 within ${shininess10.worst.toFixed(1)}/255 (mean ${shininess10.mean.toFixed(1)}), ` +
      `GGX within ${ggx.worst.toFixed(1)}/255 (mean ${ggx.mean.toFixed(1)})`);
    expect(shininess10.worst).toBeLessThanOrEqual(8);
    expect(ggx.worst).toBeLessThanOrEqual(8);
    expect(shininess10.mean).toBeLessThanOrEqual(4);
    expect(ggx.mean).toBeLessThanOrEqual(4);
    const session = await savedSession();
    expect(session.material.extra?.model).toBe('ggx');
    expect(typeof session.material.extra?.roughness).toBe('number');
    expect(errors).toEqual([]);
  });

  test('the light: a vertical cross of the cube map, the corner sphere, and the exported files', async () => {
    // Each light sits at the mirror direction of a painted vertex, as a disc a few degrees wide
    // (lightFootprint.ts: a quarter of the lobe's half-maximum angle, here under 6°).
    const mirrors = mirrorDirections(stroke);
    const offMirrors = (d: number[]) => Math.min(...mirrors.map((r) => degrees(r, d)));

    // The vertical cross of the lights alone: bright where the mirror directions point, black elsewhere on the cross.
    await page.getByLabel('Light shown').selectOption('specular');
    await page.getByRole('checkbox', { name: 'Show cube map' }).check();
    const crossCanvas = page.getByLabel('Specular cube map');
    await expect.poll(() => crossCanvas.evaluate((c) => (c as HTMLCanvasElement).width)).toBeGreaterThan(100);
    await frames(page);
    await screenshot(page, '37-specular-cross');
    const { width, height, data } = await crossCanvas.evaluate((c) => {
      const canvas = c as HTMLCanvasElement;
      const image = canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height);
      return { width: canvas.width, height: canvas.height, data: Array.from(image.data) };
    });
    const size = width / 3;
    expect(height).toBe(4 * size);
    const d = [0, 0, 0];
    let lit = 0, onCross = 0, farthest = 0;
    for (let py = 0; py < height; py += 2) {
      for (let px = 0; px < width; px += 2) {
        if (!verticalCrossDirection(size, px, py, d)) continue;
        onCross++;
        const p = 4 * (py * width + px);
        if (Math.max(data[p], data[p + 1], data[p + 2]) <= 128) continue;
        lit++;
        farthest = Math.max(farthest, offMirrors(d));
      }
    }
    console.log(`cross ${width}×${height}: ${lit} of ${onCross} pixels (every other) lit, all within ${farthest.toFixed(1)}° of the mirror direction of a painted vertex (${mirrors.length} of them)`);
    expect(lit).toBeGreaterThan(10);
    expect(lit).toBeLessThan(0.05 * onCross);
    expect(farthest).toBeLessThan(8);

    // The corner sphere shows the light too: where it got brighter, its normal points at the lights.
    // Seen from higher up (the lights are above and behind the back), so that they face the camera.
    const corner = await cornerSquare(page);
    const from = inner[0];
    await page.mouse.move(...from);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(from[0], from[1] + 90, { steps: 4 });
    await page.mouse.up({ button: 'right' });
    await frames(page);
    await screenshot(page, '38-specular-corner-sphere');
    const cam = await camera();
    const forward = unit(sub(cam.target, cam.position));
    const right = unit(cross(forward, cam.up));
    const up = cross(right, forward);
    const grid: [number, number][] = [];
    for (let y = corner.y + 1; y < corner.y + corner.h; y += 2) for (let x = corner.x + 1; x < corner.x + corner.w; x += 2) grid.push([x, y]);
    const sphereNow = await pixelsAt(page, grid);
    // The unlit corner at the same camera: hide the stroke (◐ in the list), read, show it again.
    const hide = page.getByRole('list', { name: 'Strokes' }).locator('li').first().locator('.hide');
    let solves = await solveCount(page);
    await hide.click();
    await waitForSolves(page, solves + 1);
    const sphereUnlit = await pixelsAt(page, grid);
    solves = await solveCount(page);
    await hide.click();
    await waitForSolves(page, solves + 1);
    // The sphere direction seen at a pixel: the corner camera (fov 20°, CornerSphere.ts) looks
    // along `forward` from 1/sin 9° radii away; its ray through the pixel meets the unit sphere.
    const distance = 1 / Math.sin((9 * Math.PI) / 180), t = Math.tan((10 * Math.PI) / 180);
    const sphereDirection = ([x, y]: [number, number]): number[] => {
      const nx = (x - corner.x - corner.w / 2) / (corner.w / 2), ny = (corner.y + corner.h / 2 - y) / (corner.h / 2);
      const ray = unit([0, 1, 2].map((c) => forward[c] + nx * t * right[c] + ny * t * up[c]));
      const origin = forward.map((f) => -distance * f);
      const b = dot(origin, ray), disc = b * b - (dot(origin, origin) - 1);
      // A pixel on the antialiased silhouette whose centre just misses: the nearest sphere point.
      const s = -b - Math.sqrt(Math.max(0, disc));
      return unit([0, 1, 2].map((c) => origin[c] + s * ray[c]));
    };
    const rose = grid.filter((_, k) => maxChannel(sphereNow[k]) - maxChannel(sphereUnlit[k]) > 40);
    const offLight = rose.map(sphereDirection).map(offMirrors);
    console.log(`corner sphere: ${rose.length} pixels lit by the specular light, all within ${Math.max(...offLight).toFixed(1)}° of the mirror direction of a painted vertex`);
    expect(rose.length).toBeGreaterThan(10);
    expect(Math.max(...offLight)).toBeLessThan(12); // 8° plus the sphere's pixels (3° at its rim)

    // Export environment: environment.hdr = diffuse.hdr + specular.hdr, with the light at the mirror direction.
    let exported = await exportEnvironment(page);
    expect(Object.keys(exported.files).sort().join(',')).toBe('blender-world.py,diffuse.hdr,environment.hdr,lighting-three.js,lighting-unity.cs,lighting.glsl,lighting.json,specular.hdr');
    const [environment, diffuse, specular] = ['environment.hdr', 'diffuse.hdr', 'specular.hdr'].map((name) => decodeRGBE(exported.files[name]));
    let worst = 0, peak = 0, peakAt = 0;
    for (let k = 0; k < environment.data.length; k++) {
      const total = diffuse.data[k] + specular.data[k];
      worst = Math.max(worst, Math.abs(environment.data[k] - total) / Math.max(total, 1e-3));
      if (specular.data[k] > peak) { peak = specular.data[k]; peakAt = Math.floor(k / 3); }
    }
    const peakDirection = [0, 0, 0];
    latLongDirection(peakAt % specular.width, Math.floor(peakAt / specular.width), specular.width, specular.height, peakDirection);
    console.log(`environment.hdr ${environment.width}×${environment.height}: diffuse + specular within ${(100 * worst).toFixed(2)} %; specular peak ${peak.toFixed(1)} ${offMirrors(peakDirection).toFixed(1)}° from a painted vertex's mirror direction`);
    expect(worst).toBeLessThan(2 / 128); // two RGBE roundings
    expect(peak).toBeGreaterThan(1);
    expect(offMirrors(peakDirection)).toBeLessThan(8);

    // The panorama shows that environment: its SH part is diffuse.hdr through the display transform,
    // and the whole environment has the highlight's bright spot where specular.hdr has its peak.
    await page.getByRole('checkbox', { name: 'Show panorama' }).check();
    const panorama = async () => {
      await frames(page);
      return page.getByLabel('Environment panorama').evaluate((c) => {
        const canvas = c as HTMLCanvasElement;
        return { width: canvas.width, height: canvas.height, data: Array.from(canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data) };
      });
    };
    await page.getByLabel('Light shown').selectOption('diffuse');
    const shPanorama = await panorama();
    const scale = diffuse.width / shPanorama.width;
    let shWorst = 0;
    for (let j = 0; j < shPanorama.height; j += 3) {
      for (let i = 0; i < shPanorama.width; i += 3) {
        // (the panorama's pixel centre is between four of the map's: their mean)
        for (let c = 0; c < 3; c++) {
          let sum = 0;
          for (const [dj, di] of [[1, 1], [1, 2], [2, 1], [2, 2]]) sum += diffuse.data[3 * ((j * scale + dj) * diffuse.width + i * scale + di) + c];
          shWorst = Math.max(shWorst, Math.abs(shPanorama.data[4 * (j * shPanorama.width + i) + c] - 255 * linearToSrgb(GAIN * sum / 4)));
        }
      }
    }
    await page.getByLabel('Light shown').selectOption('environment');
    const envPanorama = await panorama();
    // Where specular.hdr peaks (its pixel in the panorama and the eight round it), the environment
    // is brighter than its SH part; away from the lights (specular.hdr black) the two are the same.
    const [pi, pj] = [Math.floor((peakAt % specular.width) / scale), Math.floor(Math.floor(peakAt / specular.width) / scale)];
    const excessAt = (i: number, j: number) => [0, 1, 2].reduce((n, c) => n + envPanorama.data[4 * (j * envPanorama.width + i) + c] - shPanorama.data[4 * (j * shPanorama.width + i) + c], 0);
    let spotExcess = 0, darkWorst = 0;
    for (let dj = -1; dj <= 1; dj++) for (let di = -1; di <= 1; di++) spotExcess = Math.max(spotExcess, excessAt((pi + di + envPanorama.width) % envPanorama.width, pj + dj));
    for (let j = 0; j < envPanorama.height; j += 2) {
      for (let i = 0; i < envPanorama.width; i += 2) {
        let lights = 0;
        for (let dj = 0; dj < scale; dj++) for (let di = 0; di < scale; di++) lights += specular.data[3 * ((j * scale + dj) * specular.width + i * scale + di)];
        if (lights === 0) darkWorst = Math.max(darkWorst, Math.abs(excessAt(i, j)));
      }
    }
    console.log(`panorama: SH part within ${shWorst.toFixed(1)}/255 of diffuse.hdr; the environment ${spotExcess}/255 brighter than it at specular.hdr's peak, within ${darkWorst}/255 of it where there are no lights`);
    expect(shWorst).toBeLessThanOrEqual(3);
    expect(spotExcess).toBeGreaterThan(60);
    expect(darkWorst).toBeLessThanOrEqual(3);
    await screenshot(page, '38b-panorama-environment');
    await page.getByRole('checkbox', { name: 'Show panorama' }).uncheck();
    await page.getByLabel('Light shown').selectOption('specular');

    // A finer cube on demand (one undo step), then the environment's parts as a cross (HDR) and six faces (EXR).
    let solves2 = await solveCount(page);
    await page.getByLabel('Cube size').selectOption('256');
    await waitForSolves(page, solves2 + 1);
    await expect.poll(() => crossCanvas.evaluate((c) => (c as HTMLCanvasElement).width)).toBe(3 * 256);
    await page.getByLabel('Export layout').scrollIntoViewIfNeeded();
    await page.getByLabel('Export layout').selectOption('cross');
    await screenshot(page, '39-specular-panel');
    exported = await exportEnvironment(page);
    expect(Object.keys(exported.files).slice(8)).toEqual(['environment-cross.hdr', 'diffuse-cross.hdr', 'specular-cross.hdr']);
    const crossFile = decodeRGBE(exported.files['specular-cross.hdr']);
    expect([crossFile.width, crossFile.height]).toEqual([3 * 256, 4 * 256]);
    let crossPeak = 0;
    for (const v of crossFile.data) crossPeak = Math.max(crossPeak, v);
    expect(crossPeak).toBeGreaterThan(1);
    expect(size).toBe(128);
    await page.getByLabel('Export layout').selectOption('faces');
    await page.getByLabel('Export format').selectOption('exr');
    exported = await exportEnvironment(page);
    expect(Object.keys(exported.files).slice(0, 3)).toEqual(['environment.exr', 'diffuse.exr', 'specular.exr']);
    expect(Object.keys(exported.files).slice(8 + 12)).toEqual(['px', 'nx', 'py', 'ny', 'pz', 'nz'].map((n) => `specular-${n}.exr`));
    const exr = exported.files['specular-px.exr'];
    expect(Array.from(exr.slice(0, 4))).toEqual([0x76, 0x2f, 0x31, 0x01]);
    solves2 = await solveCount(page);
    await page.getByRole('button', { name: 'Undo' }).click(); // back to 128²
    await waitForSolves(page, solves2 + 1);
    expect(await page.getByLabel('Cube size').inputValue()).toBe('128');
    expect(errors).toEqual([]);
  });
});
