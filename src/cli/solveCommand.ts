// `illumbrush solve SESSION --out DIR [--width W]` (docs/contract.md). specular.hdr is the specular
// cube map as a lat-long image with the session rotation applied (L′(ω) = L(R⁻¹ω), the lookup
// direction rotated); diffuse.hdr the environment's SH part; environment.hdr their sum, pixel by
// pixel — with a coupled solve the one light that makes both brushes' paint. lighting.json is the
// SH of the environment's whole diffuse light (the SH part plus the lights' projection, when
// coupled), so radiance.json is the shading under it.

import { join } from 'node:path';
import { shToLatLong } from '../core/sh/latlong.ts';
import { encodeRGBE } from '../core/formats/rgbe.ts';
import { cubeToLatLong } from '../core/specular/cubeLatLong.ts';
import { lightingFile, radianceFile } from '../core/formats/outputFiles.ts';
import { loadDesignInput } from './loadInput.ts';
import { checkSupported, runDesign } from './designPipeline.ts';
import { ensureDirectory, jsonText, writeOutputFile } from './writeOutput.ts';
import { note } from './progress.ts';

export async function solveCommand(sessionPath: string, outDir: string, width: number): Promise<void> {
  const input = await loadDesignInput(sessionPath);
  checkSupported(input);
  await ensureDirectory(outDir, '--out');
  const { lighting, radiance, shPart, specular: specularLight } = await runDesign(input);
  const height = width / 2;
  const diffuse = shToLatLong(shPart.coefficients, shPart.bands, width);
  const specular = cubeToLatLong(specularLight.cube, width, specularLight.rotation);
  const environment = new Float32Array(diffuse.length);
  for (let k = 0; k < diffuse.length; k++) environment[k] = diffuse[k] + specular[k];
  await writeOutputFile(join(outDir, 'lighting.json'), jsonText(lightingFile(lighting)));
  await writeOutputFile(join(outDir, 'radiance.json'), jsonText(radianceFile(radiance)));
  await writeOutputFile(join(outDir, 'environment.hdr'), encodeRGBE(width, height, environment));
  await writeOutputFile(join(outDir, 'diffuse.hdr'), encodeRGBE(width, height, diffuse));
  await writeOutputFile(join(outDir, 'specular.hdr'), encodeRGBE(width, height, specular));
  note(`wrote lighting.json (${lighting.bands} bands), radiance.json, environment.hdr, diffuse.hdr, specular.hdr (${width} × ${height}) to ${outDir}`);
}
