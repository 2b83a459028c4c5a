// `illumbrush shade SESSION --eye X,Y,Z --out FILE.json` (docs/contract.md): each vertex's total
// outgoing radiance towards the eye — the diffuse radiance (view-independent) plus the specular
// radiance reflected towards the eye from the designed environment, as the viewport shades it
// (src/core/specular/specularShading.ts): the lights' cube, and with a coupled solve the lobe's
// view of the environment's SH part too, and a base environment's own map prefiltered for the lobe.

import type { Vec3 } from '../core/math/geometry.ts';
import { shadingFile } from '../core/formats/outputFiles.ts';
import { specularRadianceFromSources } from '../core/specular/specularShading.ts';
import { joinSources } from '../core/specular/specularSources.ts';
import { loadDesignInput } from './loadInput.ts';
import { checkSupported, runDesign } from './designPipeline.ts';
import { jsonText, writeOutputFile } from './writeOutput.ts';
import { note } from './progress.ts';

export async function shadeCommand(sessionPath: string, eye: Vec3, outFile: string): Promise<void> {
  const input = await loadDesignInput(sessionPath);
  checkSupported(input);
  const { radiance: diffuse, specular } = await runDesign(input);
  // (a base environment's sources are summed with the lights', as the viewport's prefilter sums them)
  const sources = specular.base ? joinSources(specular.sources, specular.base) : specular.sources;
  const radiance = specularRadianceFromSources(input.mesh, sources, specular.material, eye, specular.rotation, specular.glossy);
  for (let k = 0; k < radiance.length; k++) radiance[k] += diffuse[k];
  await writeOutputFile(outFile, jsonText(shadingFile(eye, radiance)));
  note(`wrote ${outFile} (${radiance.length / 3} vertices)`);
}
