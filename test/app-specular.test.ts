// The viewport's specular shading against the core's definition (src/core/specular): the GLSL
// lobe, view factor and face directions run as JavaScript and match lobeKernel, interpolateTable
// and faceDirection; the prefiltered cube the viewport samples (P at texel centres, bilinear
// between them, at the face size prefilterFaceSize picks) reproduces the exact source sum within
// 0.3 % of the highlight's peak; so seen from the painting eye the painted highlight comes out at
// the painted colour. Also the app's helpers: painting views kept on strokes through a session
// file, the camera flight's ends, material edits, merged stroke marks and the environment export.

import { describe, expect, test } from 'vitest';
import { icosphere } from '../src/core/mesh/primitives.ts';
import type { Stroke } from '../src/core/formats/Session.ts';
import type { Vec3 } from '../src/core/math/geometry.ts';
import { defaultSession } from '../src/core/formats/Session.ts';
import { parseSession, serializeSession } from '../src/core/formats/sessionFile.ts';
import { SpecularDesign } from '../src/core/specular/SpecularDesign.ts';
import { specularMaterialOf, type SpecularLobe, type SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import { interpolateTable, lobeKernel, viewScaleFunction } from '../src/core/specular/specularLobe.ts';
import { prefilterCube, prefilteredRadiance } from '../src/core/specular/specularSources.ts';
import { vertexMirror } from '../src/core/specular/specularShading.ts';
import { faceDirection } from '../src/core/specular/CubeMap.ts';
import { sampleCube } from '../src/core/specular/cubeSampling.ts';
import { cubeToLatLong } from '../src/core/specular/cubeLatLong.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { shToLatLong } from '../src/core/sh/latlong.ts';
import { defaultLighting } from '../src/core/design/shading.ts';
import {
  LOBE_KERNEL_BODY, VIEW_SCALE_BODY, cubeFaceDirectionGlsl, lobeUniforms, packSources, prefilterFaceSize,
} from '../src/render/specularShading.glsl.ts';
import { interpolateView, ease, slerpUnit } from '../src/render/CameraFlight.ts';
import { paintingViewOf, withPaintingView, type PaintingView } from '../src/core/strokes/paintingView.ts';
import { withLobeChange } from '../src/app/ui/SpecularPanel.ts';
import { SpecularEngine, mergeTargets, specularMaterialChanged } from '../src/app/SpecularEngine.ts';
import { unzipSync } from 'fflate';
import { designFileName, environmentFiles } from '../src/app/environmentExport.ts';

/** GLSL written to run as JavaScript: declarations become `let`, the built-ins are supplied. */
function glslFunction(params: string[], body: string): (...args: unknown[]) => unknown {
  const js = body.replace(/^(\s*)(float|int|vec3) (\w+ =)/gm, '$1let $3');
  const builtins = { pow: Math.pow, floor: Math.floor, int: Math.trunc, float: Number, vec3: (...v: number[]) => v };
  const fn = new Function(...Object.keys(builtins), ...params, js);
  return (...args) => fn(...Object.values(builtins), ...args);
}

const LOBES: SpecularLobe[] = [
  { model: 'phong', shininess: 10 }, { model: 'phong', shininess: 20 }, { model: 'phong', shininess: 50 },
  { model: 'ggx', roughness: 0.2 }, { model: 'ggx', roughness: 0.45 }, { model: 'ggx', roughness: 0.8 },
];
const name = (l: SpecularLobe) => (l.model === 'phong' ? `Phong ${l.shininess}` : `GGX ${l.roughness}`);

describe('specular GLSL against the core', () => {
  test('lobeKernel and viewScale as JavaScript equal lobeKernel and the view table at 2,000 cosines each', () => {
    const kernelGlsl = glslFunction(['c', 'uLobeModel', 'uLobeScale', 'uLobeExponent', 'uLobeHalf'], LOBE_KERNEL_BODY);
    const viewGlsl = glslFunction(['mu', 'uViewScale'], VIEW_SCALE_BODY);
    for (const lobe of LOBES) {
      const u = lobeUniforms(lobe);
      const kernel = lobeKernel(lobe), view = viewScaleFunction(lobe);
      let worst = 0, worstView = 0;
      for (let k = 0; k <= 2000; k++) {
        const c = -0.2 + (1.2 * k) / 2000;
        const expected = kernel(c);
        const got = kernelGlsl(c, u.model, u.scale, u.exponent, u.half) as number;
        worst = Math.max(worst, Math.abs(got - expected) / kernel(1));
        const mu = k / 2000;
        worstView = Math.max(worstView, Math.abs((viewGlsl(mu, u.viewTable) as number) - view(mu)));
      }
      // Float32 view table: relative 6e-8.
      expect(worst, name(lobe)).toBeLessThan(1e-12);
      expect(worstView, name(lobe)).toBeLessThan(1e-6);
    }
    // The GGX table really varies (it is not the Phong ones).
    const ggx = lobeUniforms({ model: 'ggx', roughness: 0.8 }).viewTable;
    expect(Math.abs(ggx[0] - ggx[31])).toBeGreaterThan(0.05);
    expect(interpolateTable(ggx, 0.5)).toBeCloseTo(viewScaleFunction({ model: 'ggx', roughness: 0.8 })(0.5), 6);
  });

  test('cubeFaceDirection as JavaScript is faceDirection on every face', () => {
    const body = cubeFaceDirectionGlsl.slice(cubeFaceDirectionGlsl.indexOf('{') + 1, cubeFaceDirectionGlsl.lastIndexOf('}'));
    const direction = glslFunction(['face', 'sc', 'tc'], body);
    const out = [0, 0, 0];
    for (let face = 0; face < 6; face++) {
      for (const [sc, tc] of [[0.3, -0.7], [-1, 1], [0.5, 0.25]]) {
        faceDirection(face, sc, tc, out);
        expect(direction(face, sc, tc)).toEqual(out.map((x) => x + 0)); // +0: −0 and 0 compare equal
      }
    }
  });

  test('packSources: direction then power, two texels a source', () => {
    const sources = { levelSize: 4, count: 2, directions: Float64Array.from([1, 0, 0, 0, 0.6, 0.8]), power: Float64Array.from([1, 2, 3, 4, 5, 6]) };
    const packed = packSources(sources);
    expect(packed.width).toBe(4);
    expect(Array.from(packed.data)).toEqual([1, 0, 0, 0, 1, 2, 3, 0, 0, 0.6000000238418579, 0.800000011920929, 0, 4, 5, 6, 0]);
  });
});

// A highlight painted on a unit sphere seen from E: the vertices within 0.25 rad of the point
// that faces E, white radiance 2 on k_s 0.5.
const sphere = icosphere(4);
const EYE: Vec3 = [0.4, 0.9, 4.5];
function highlightStroke(): Stroke {
  const l = Math.hypot(...EYE);
  const facing = EYE.map((x) => x / l);
  const vertices: number[] = [];
  for (let v = 0; v < sphere.positions.length / 3; v++) {
    const p = sphere.positions.subarray(3 * v, 3 * v + 3);
    const cos = (p[0] * facing[0] + p[1] * facing[1] + p[2] * facing[2]) / Math.hypot(p[0], p[1], p[2]);
    if (cos > Math.cos(0.25)) vertices.push(v);
  }
  return { id: 'h', kind: 'specular', color: [2, 2, 2], eye: EYE, vertices };
}

describe('the prefiltered cube the viewport samples', () => {
  const stroke = highlightStroke();
  for (const lobe of [LOBES[0], LOBES[2], LOBES[4]]) {
    test(`${name(lobe)}: bilinear lookups within 0.3 % of peak of the source sum; painted vertices at their colour`, () => {
      const material = { ...lobe, specular: [0.5, 0.5, 0.5] } as SpecularMaterial;
      const design = new SpecularDesign(sphere, material);
      design.setStrokes([stroke]);
      const lighting = design.solve([0, 0, 0, 1], { warmStart: false });
      const size = prefilterFaceSize(lobe);
      const cube = prefilterCube(lighting.sources, material, size);
      const kernel = lobeKernel(lobe), g = viewScaleFunction(lobe);
      const r = new Float64Array(3), exact = new Float64Array(3), sampled = new Float64Array(3);
      let peak = 0, worstPainted = 0;
      const errors: number[] = [];
      for (const v of stroke.vertices!) {
        const mu = vertexMirror(sphere, v, EYE, null, r);
        prefilteredRadiance(lighting.sources, kernel, r[0], r[1], r[2], exact);
        sampleCube(cube, r[0], r[1], r[2], sampled);
        peak = Math.max(peak, exact[0]);
        errors.push(Math.abs(sampled[0] - exact[0]));
        // What the shader shows there: k_s g(μ) P from the prefiltered cube, against the painted 2.
        worstPainted = Math.max(worstPainted, Math.abs(0.5 * g(mu) * sampled[0] - 2));
      }
      let worst = Math.max(...errors);
      // Everywhere else the highlight reaches (random directions around the mirror directions).
      let seed = 11;
      const random = () => ((seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0) / 2 ** 32) * 2 - 1;
      for (let k = 0; k < 400; k++) {
        const d = [r[0] + 0.5 * random(), r[1] + 0.5 * random(), r[2] + 0.5 * random()];
        prefilteredRadiance(lighting.sources, kernel, d[0], d[1], d[2], exact);
        const l = Math.hypot(d[0], d[1], d[2]);
        prefilteredRadiance(lighting.sources, kernel, d[0] / l, d[1] / l, d[2] / l, exact);
        sampleCube(cube, d[0], d[1], d[2], sampled);
        worst = Math.max(worst, Math.abs(sampled[0] - exact[0]));
      }
      console.log(`${name(lobe)}: prefilter ${size}², ${lighting.sources.count} sources, worst lookup error ${(100 * worst / peak).toFixed(3)} % of peak; ` +
        `painted vertices shaded within ${worstPainted.toExponential(2)} of 2 (fit max error ${lighting.fit.maxError.toExponential(2)})`);
      expect(worst / peak).toBeLessThan(0.003);
      expect(worstPainted).toBeLessThan(lighting.fit.maxError + 0.003 * 2);
    }, 20_000);
  }

  test('prefilterFaceSize: broader lobes need fewer texels; 10, 20 → 64, 50 → 128', () => {
    expect(prefilterFaceSize({ model: 'phong', shininess: 10 })).toBe(64);
    expect(prefilterFaceSize({ model: 'phong', shininess: 20 })).toBe(64);
    expect(prefilterFaceSize({ model: 'phong', shininess: 50 })).toBe(128);
    expect(prefilterFaceSize({ model: 'phong', shininess: 5000 })).toBe(256);
  });
});

describe('app helpers', () => {
  const view: PaintingView = { position: [1, 2, 3], target: [0, 0.5, 0], up: [0, 1, 0], fov: 35 };

  test('a painting view survives a session file; strokes without one look at the fallback target', () => {
    const stroke = withPaintingView({ id: 's1', kind: 'diffuse', color: [1, 1, 1], path: [{ face: 0, bary: [1, 0, 0] }], radius: 0.1, extra: { ui: { hex: '#ffffff' } } }, view);
    expect(stroke.kind).toBe('specular');
    expect(stroke.eye).toEqual([1, 2, 3]);
    const session = { ...defaultSession('builtin:bunny'), strokes: [stroke] };
    const back = parseSession(serializeSession(session), 'x').strokes[0];
    const fallback = { target: [9, 9, 9] as Vec3, up: [0, 0, 1] as Vec3, fov: 50 };
    expect(paintingViewOf(back, fallback)).toEqual(view);
    expect((back.extra!.ui as Record<string, unknown>).hex).toBe('#ffffff');
    expect(paintingViewOf({ id: 'c', kind: 'specular', color: [1, 1, 1], eye: [0, 0.1, 0.4], vertices: [1] }, fallback))
      .toEqual({ position: [0, 0.1, 0.4], target: [9, 9, 9], up: [0, 0, 1], fov: 50 });
    expect(paintingViewOf({ id: 'd', kind: 'diffuse', color: [1, 1, 1], vertices: [1] }, fallback)).toBeNull();
  });

  test('the camera flight starts where the camera is, ends exactly at the view, and turns steadily', () => {
    const from: PaintingView = { position: [0, 0, 10], target: [0, 0, 0], up: [0, 1, 0], fov: 35 };
    expect(interpolateView(from, view, ease(0))).toEqual(from);
    expect(interpolateView(from, view, ease(1))).toEqual(view);
    const dir = (v: PaintingView) => { const d = v.position.map((x, k) => x - v.target[k]); const l = Math.hypot(...d); return d.map((x) => x / l); };
    const total = Math.acos(dir(from).reduce((s, x, k) => s + x * dir(view)[k], 0));
    const half = interpolateView(from, view, 0.5);
    const turned = Math.acos(dir(from).reduce((s, x, k) => s + x * dir(half)[k], 0));
    expect(turned).toBeCloseTo(total / 2, 9);
    // Distance geometric: √(10 · |view offset|).
    const d = Math.hypot(...half.position.map((x, k) => x - half.target[k]));
    expect(d).toBeCloseTo(Math.sqrt(10 * Math.hypot(1, 1.5, 3)), 9);
    const anti = slerpUnit([1, 0, 0], [-1, 0, 0], 0.5);
    expect(Math.abs(anti[0])).toBeLessThan(1e-12);
    expect(Math.hypot(...anti)).toBeCloseTo(1, 12);
  });

  test('material edits: switching to GGX keeps the highlight size; shininess and roughness are kept per model', () => {
    const material = defaultSession('builtin:bunny').material; // Phong 20
    const ggx = withLobeChange(material, { model: 'ggx' });
    const asGgx = specularMaterialOf(ggx);
    expect(asGgx.model).toBe('ggx');
    expect(ggx.shininess).toBe(20);
    expect(specularMaterialChanged(material, ggx)).toBe(true);
    const rougher = withLobeChange(ggx, { roughness: 0.7 });
    expect(specularMaterialOf(rougher)).toEqual({ model: 'ggx', roughness: 0.7, specular: [0.5, 0.5, 0.5] });
    const back = withLobeChange(rougher, { model: 'phong' });
    expect(specularMaterialOf(back)).toEqual({ model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] });
    expect(withLobeChange(back, { model: 'ggx' }).extra!.roughness).toBe(0.7); // remembered
    expect(specularMaterialOf(withLobeChange(back, { shininess: 50 }))).toEqual({ model: 'phong', shininess: 50, specular: [0.5, 0.5, 0.5] });
    expect(specularMaterialChanged(material, { ...material, albedo: [0.1, 0.2, 0.3] })).toBe(false);
  });

  test('SpecularEngine: live stroke, material change re-solves with the new lobe; marks merge both designs', () => {
    const engine = new SpecularEngine();
    const session = { ...defaultSession('x'), strokes: [] as Stroke[] };
    engine.configure(sphere, session);
    const stroke = highlightStroke();
    const diffuse: Stroke = { id: 'd', kind: 'diffuse', color: [1, 0, 0], vertices: [0, 1] };
    engine.setStrokes([diffuse]);
    engine.updateLastStroke({ ...stroke, vertices: stroke.vertices!.slice(0, 5) });
    engine.updateLastStroke(stroke);
    const first = engine.solve([0, 0, 0, 1])!;
    expect(first.lighting.fit.constrained).toBe(stroke.vertices!.length);
    expect(engine.targets()!.stroke.every((s) => s === 1)).toBe(true);
    engine.configure(sphere, { ...session, material: withLobeChange(session.material, { shininess: 50 }) });
    const second = engine.solve([0, 0, 0, 1])!;
    expect(second.lighting.material).toEqual({ model: 'phong', shininess: 50, specular: [0.5, 0.5, 0.5] });
    expect(second.lighting.lightCount).toBeGreaterThan(0);
    const merged = mergeTargets({ vertices: Uint32Array.from([0, 1]), stroke: Uint32Array.from([0, 0]), radiance: new Float32Array(6) }, engine.targets())!;
    expect(merged.vertices.length).toBe(2 + stroke.vertices!.length);
    expect(Array.from(merged.stroke.slice(0, 3))).toEqual([0, 0, 1]);
  });

  test('environment.hdr is diffuse.hdr + specular.hdr as the command line makes them, with lighting.json and the host files', async () => {
    const design = new SpecularDesign(sphere, { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] });
    design.setStrokes([highlightStroke()]);
    const specular = design.solve([0, 0.3826834, 0, 0.9238795]);
    const diffuse = defaultLighting();
    const { files, clamped } = await environmentFiles({ sh: diffuse, diffuse }, specular, { width: 64, layout: 'latlong', format: 'hdr', coupled: true, packaging: 'files', design: 'sphere' });
    expect(files.map((f) => f.name)).toEqual(['environment.hdr', 'diffuse.hdr', 'specular.hdr', 'lighting.json', 'lighting-three.js', 'lighting.glsl', 'lighting-unity.cs', 'blender-world.py']);
    expect(clamped).toBe(0);
    const [environment, d, s] = files.slice(0, 3).map((f) => decodeRGBE(f.bytes));
    const expectedS = cubeToLatLong(specular.cube, 64, specular.rotation);
    const expectedD = shToLatLong(diffuse.coefficients, diffuse.bands, 64);
    let worst = 0, brightest = 0;
    for (let k = 0; k < expectedS.length; k++) {
      const total = expectedS[k] + expectedD[k];
      brightest = Math.max(brightest, expectedS[k]);
      // RGBE keeps 8 bits of mantissa: relative 1/128 of the pixel's largest channel.
      worst = Math.max(worst, Math.abs(environment.data[k] - total) / Math.max(total, 1e-3));
      expect(Math.abs(d.data[k] - expectedD[k])).toBeLessThanOrEqual(expectedD[k] / 64 + 1e-6);
      expect(Math.abs(s.data[k] - expectedS[k])).toBeLessThanOrEqual(Math.max(expectedS[k], 0) / 64 + 1e-6);
    }
    expect(worst).toBeLessThan(1 / 64);
    expect(brightest).toBeGreaterThan(1); // the specular light is in it
    // A cube layout comes besides the lat-long maps, in the chosen format; the Blender script reads that format.
    const faces = await environmentFiles({ sh: diffuse, diffuse }, specular, { width: 64, layout: 'faces', format: 'exr-half', coupled: false, packaging: 'files', design: 'sphere' });
    const names = faces.files.map((f) => f.name);
    expect(names).toEqual(['environment-half.exr', 'diffuse-half.exr', 'specular-half.exr', 'lighting.json', 'lighting-three.js', 'lighting.glsl', 'lighting-unity.cs', 'blender-world.py', 'environment-faces.zip']);
    // The faces come in one zip (a browser starts about ten downloads at once), read back by fflate.
    const zipped = unzipSync(faces.files[8].bytes);
    expect(Object.keys(zipped)).toEqual(['environment', 'diffuse', 'specular'].flatMap((p) => ['px', 'nx', 'py', 'ny', 'pz', 'nz'].map((f) => `${p}-${f}-half.exr`)));
    expect(Array.from(zipped['specular-px-half.exr'].slice(0, 4))).toEqual([0x76, 0x2f, 0x31, 0x01]);
    expect(new TextDecoder().decode(faces.files.find((f) => f.name === 'blender-world.py')!.bytes)).toContain('"specular-half.exr"');
    expect(Array.from(faces.files[0].bytes.slice(0, 4))).toEqual([0x76, 0x2f, 0x31, 0x01]); // OpenEXR magic
    // As one download: <design>-lighting.zip holds every file above, the faces among them, byte for byte.
    const one = await environmentFiles({ sh: diffuse, diffuse }, specular, { width: 64, layout: 'faces', format: 'exr-half', coupled: false, packaging: 'zip', design: 'my: sphere/2' });
    expect(one.files.map((f) => f.name)).toEqual(['my- sphere-2-lighting.zip']);
    const inside = unzipSync(one.files[0].bytes);
    expect(Object.keys(inside)).toEqual([...names.slice(0, 8), ...Object.keys(zipped)]);
    for (const file of faces.files.slice(0, 8)) expect(inside[file.name]).toEqual(file.bytes);
    for (const [name, bytes] of Object.entries(zipped)) expect(inside[name]).toEqual(bytes);
  });

  test("a design's name as a file name keeps letters and drops what a file system refuses", () => {
    expect(designFileName('bunny')).toBe('bunny');
    expect(designFileName('demosthenes-low-res')).toBe('demosthenes-low-res');
    expect(designFileName('a/b\\c:d*e?f"g<h>i|j')).toBe('a-b-c-d-e-f-g-h-i-j');
    expect(designFileName('..hidden.')).toBe('hidden');
    expect(designFileName('\u0007')).toBe('design');
    expect(designFileName('Büste (Demosthenes)')).toBe('Büste (Demosthenes)');
  });
});
