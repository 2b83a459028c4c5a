// Base-environment benchmark (src/core/environment/): a captured HDRI opened as the design's base
// light, and a design solved and exported over it. The map: Studio Small 03 (CC0, Poly Haven;
// test/fixtures/hdri) upsampled to 4096 × 2048 (bilinear) and written as a float ZIP OpenEXR, as a
// 4k capture arrives. Targets: opening it (decode, SH projection, Gram matrices, the highlight
// cube — the app's worker's work, one thread) under 3 s on two cores; the command line's solve
// over it under 5 s beyond the transfer (a coupled solve of a diffuse stroke on the bunny and the
// lat-long maps at the base's 4096 width, HDR-encoded); memory kept under 4 floats per base pixel
// plus the cube. Baseline in the same run: the 1k map itself.
//
// Run alone: npx tsx bench/environment.ts
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { deflateSync } from 'node:zlib';
import type { SolverSettings, Stroke } from '../src/core/formats/Session.ts';
import type { Vec3 } from '../src/core/math/geometry.ts';
import { DiffuseDesign } from '../src/core/design/DiffuseDesign.ts';
import { SpecularDesign } from '../src/core/specular/SpecularDesign.ts';
import { CoupledSolver } from '../src/core/design/coupledSolve.ts';
import type { SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import { baseEnvironment, type BaseEnvironment } from '../src/core/environment/BaseEnvironment.ts';
import { decodeHDRImageFile } from '../src/core/formats/hdrImageFile.ts';
import { decodeRGBE } from '../src/core/formats/rgbe.ts';
import { encodeEXR } from '../src/core/formats/exr.ts';
import { encodeImage } from '../src/core/export/imageFiles.ts';
import { environmentImages } from '../src/core/export/environmentImages.ts';
import { sampleLatLong } from '../src/core/specular/cubeLatLong.ts';
import { latLongDirection } from '../src/core/sh/latlong.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';
import { frontPath } from './frontPath.ts';
import { unshadowedBunny } from './bunnyScene.ts';

const IDENTITY: [number, number, number, number] = [0, 0, 0, 1];
const BANDS = 6;
const s = (ms: number) => `${(ms / 1000).toFixed(2)} s`;

/** The 1k studio map upsampled to `width` × width/2 (bilinear), as float ZIP EXR bytes. */
function upsampledEXR(width: number): Uint8Array {
  const studio = decodeRGBE(new Uint8Array(readFileSync(fixturePath('hdri/studio_small_03_1k.hdr'))), 'studio');
  const height = width / 2, rgb = new Float32Array(3 * width * height), d = new Float64Array(3), value = new Float64Array(3);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      latLongDirection(i, j, width, height, d);
      sampleLatLong(studio.data, studio.width, studio.height, d[0], d[1], d[2], value);
      rgb.set(value, 3 * (j * width + i));
    }
  }
  return encodeEXR(width, height, rgb, { pixelType: 'float', compression: 'zip', deflate: (data) => deflateSync(data) });
}

function timeOpen(bytes: Uint8Array, name: string): { base: BaseEnvironment; ms: number } {
  const started = performance.now();
  const base = baseEnvironment(decodeHDRImageFile(bytes, name), 1, name);
  return { base, ms: performance.now() - started };
}

export async function environmentBench(log: (line: string) => void): Promise<void> {
  const { mesh, transfer } = unshadowedBunny(BANDS);
  const eye: Vec3 = [-0.017, 0.16, 0.4];
  const material: SpecularMaterial = { model: 'phong', shininess: 20, specular: [0.5, 0.5, 0.5] };
  const settings: SolverSettings = { bands: BANDS, nonNegative: true, adaptive: true, coupled: true };
  const stroke: Stroke = { id: 'warm', kind: 'diffuse', color: [1.2, 0.9, 0.6], path: frontPath(mesh, eye, [-0.07, 0.09], [0.03, 0.08], 120), radius: 0.01 };

  const solveAndExport = (base: BaseEnvironment): number => {
    const started = performance.now();
    const diffuse = new DiffuseDesign(mesh, transfer, BANDS, [0.8, 0.8, 0.8]);
    diffuse.setBase(base);
    diffuse.setStrokes([stroke]);
    const lights = new SpecularDesign(mesh, material);
    lights.setStrokes([stroke]);
    const solved = new CoupledSolver().solve(diffuse, lights, material, settings, IDENTITY, { warmStart: false });
    const parts = { sh: solved.sh, specular: { cube: solved.specular.cube, rotation: IDENTITY }, base: { image: base.image, gain: solved.gain!, rotation: IDENTITY } };
    for (const { image } of environmentImages(parts, 'latlong', { width: base.image.width })) encodeImage(image, 'hdr', (data) => deflateSync(data));
    return performance.now() - started;
  };

  const oneK = new Uint8Array(readFileSync(fixturePath('hdri/studio_small_03_1k.hdr')));
  const small = timeOpen(oneK, 'studio_small_03_1k.hdr');
  const smallSolve = solveAndExport(small.base);
  log(`baseline, the 1k map (1024 × 512 HDR): opened in ${s(small.ms)}; solved over and exported in ${s(smallSolve)}`);

  const exr = upsampledEXR(4096);
  const before = process.memoryUsage().arrayBuffers;
  const large = timeOpen(exr, 'studio-4k.exr');
  const kept = process.memoryUsage().arrayBuffers - before;
  const pixels = large.base.image.width * large.base.image.height;
  const cubeFloats = large.base.cube.data.length;
  const keptFloats = (large.base.image.data.buffer.byteLength + large.base.sh.byteLength + large.base.gram.byteLength) / 4;
  log(`4096 × 2048 float ZIP EXR (${(exr.length / 2 ** 20).toFixed(0)} MiB): opened in ${s(large.ms)} (target < 3 s: ${(large.ms / 3000).toFixed(2)}×; ${(large.ms / small.ms).toFixed(1)}× the 1k map)`);
  log(`  kept: ${(keptFloats / pixels).toFixed(2)} floats per base pixel plus the cube (${cubeFloats.toLocaleString('en')} floats; target < 4); array buffers grew by ${(kept / 2 ** 20).toFixed(0)} MiB`);
  const largeSolve = solveAndExport(large.base);
  log(`  a coupled solve over it (bunny, ${BANDS} bands, one diffuse stroke) and its lat-long maps at 4096 × 2048, HDR: ${s(largeSolve)} (target < 5 s beyond the transfer: ${(largeSolve / 5000).toFixed(2)}×; ${(largeSolve / smallSolve).toFixed(1)}× the 1k map)`);
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) await environmentBench(console.log);
