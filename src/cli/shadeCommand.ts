// `illumbrush shade SESSION --eye X,Y,Z --out FILE.json` (CONTRACT.md): each vertex's total
// outgoing radiance towards the eye. Only diffuse light is designed so far, and diffuse radiance
// does not depend on the eye, so this is the diffuse radiance; the specular term joins it when
// specular light is designed.

import type { Vec3 } from '../core/formats/Session.ts';
import { shadingFile } from '../core/formats/outputFiles.ts';
import { loadDesignInput } from './loadInput.ts';
import { checkSupported, runDesign } from './designPipeline.ts';
import { jsonText, writeOutputFile } from './writeOutput.ts';
import { note } from './progress.ts';

export async function shadeCommand(sessionPath: string, eye: Vec3, outFile: string): Promise<void> {
  const input = await loadDesignInput(sessionPath);
  checkSupported(input);
  const { radiance } = await runDesign(input);
  await writeOutputFile(outFile, jsonText(shadingFile(eye, radiance)));
  note(`wrote ${outFile} (${radiance.length / 3} vertices)`);
}
