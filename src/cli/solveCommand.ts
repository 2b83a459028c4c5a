// `illumbrush solve SESSION --out DIR [--width W]` (CONTRACT.md).

import { join } from 'node:path';
import { shToLatLong } from '../core/sh/latlong.ts';
import { encodeRGBE } from '../core/formats/rgbe.ts';
import { lightingFile, radianceFile } from '../core/formats/outputFiles.ts';
import { loadDesignInput } from './loadInput.ts';
import { checkSupported, runDesign } from './designPipeline.ts';
import { ensureDirectory, jsonText, writeOutputFile } from './writeOutput.ts';
import { note } from './progress.ts';

export async function solveCommand(sessionPath: string, outDir: string, width: number): Promise<void> {
  const input = await loadDesignInput(sessionPath);
  checkSupported(input);
  await ensureDirectory(outDir, '--out');
  const { lighting, radiance } = await runDesign(input);
  const height = width / 2;
  const diffuse = shToLatLong(lighting.coefficients, lighting.bands, width);
  // Specular light is not designed yet: its part of the environment is black, so the whole
  // environment is the diffuse part.
  const specular = new Float32Array(diffuse.length);
  const environment = new Float32Array(diffuse.length);
  for (let k = 0; k < diffuse.length; k++) environment[k] = diffuse[k] + specular[k];
  await writeOutputFile(join(outDir, 'lighting.json'), jsonText(lightingFile(lighting)));
  await writeOutputFile(join(outDir, 'radiance.json'), jsonText(radianceFile(radiance)));
  await writeOutputFile(join(outDir, 'environment.hdr'), encodeRGBE(width, height, environment));
  await writeOutputFile(join(outDir, 'diffuse.hdr'), encodeRGBE(width, height, diffuse));
  await writeOutputFile(join(outDir, 'specular.hdr'), encodeRGBE(width, height, specular));
  note(`wrote lighting.json (${lighting.bands} bands), radiance.json, environment.hdr, diffuse.hdr, specular.hdr (${width} × ${height}) to ${outDir}`);
}
