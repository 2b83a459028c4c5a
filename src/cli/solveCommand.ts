// `illumbrush solve SESSION --out DIR [--width W] [--format …] [--layout …]` (docs/contract.md,
// docs/exports.md). specular.hdr is the specular
// cube map as a lat-long image with the session rotation applied (L′(ω) = L(R⁻¹ω), the lookup
// direction rotated); diffuse.hdr the environment's SH part; environment.hdr their sum, pixel by
// pixel — with a coupled solve the one light that makes both brushes' paint. lighting.json is the
// SH of the environment's whole diffuse light (the SH part plus the lights' projection, when
// coupled), so radiance.json is the shading under it. --format and --layout add the same images as
// OpenEXR and as cube layouts; the host files (SH snippets, Blender world) come with every solve.
// Over a base environment the images are at the base's width (unless --width says otherwise), the
// base's own map in them (environmentImages.ts), and correction.exr holds the correction alone.

import { join } from 'node:path';
import { deflateSync } from 'node:zlib';
import { lightingFile, radianceFile } from '../core/formats/outputFiles.ts';
import { environmentImages, type EnvironmentLayout } from '../core/export/environmentImages.ts';
import { encodeImage, halfOverflowCount, imageFileName, type ImageFormat } from '../core/export/imageFiles.ts';
import { hostFiles } from '../core/export/hostFiles.ts';
import { loadDesignInput } from './loadInput.ts';
import { checkSupported, runDesign } from './designPipeline.ts';
import { ensureDirectory, jsonText, writeOutputFile } from './writeOutput.ts';
import { note } from './progress.ts';
import { DEFAULT_WIDTH } from './args.ts';

export interface SolveOptions {
  /** Lat-long width; default the base environment's, or DEFAULT_WIDTH. */
  width?: number;
  /** Image formats, "hdr" first (the contract's files). */
  formats: readonly ImageFormat[];
  /** Layouts, "latlong" first. */
  layouts: readonly EnvironmentLayout[];
}

export async function solveCommand(sessionPath: string, outDir: string, options: SolveOptions): Promise<void> {
  const input = await loadDesignInput(sessionPath);
  checkSupported(input);
  await ensureDirectory(outDir, '--out');
  const { lighting, radiance, shPart, specular, coupled, gain } = await runDesign(input);
  await writeOutputFile(join(outDir, 'lighting.json'), jsonText(lightingFile(lighting)));
  await writeOutputFile(join(outDir, 'radiance.json'), jsonText(radianceFile(radiance)));
  const { base } = input, rotation = specular.rotation;
  const parts = {
    sh: shPart,
    specular: { cube: specular.cube, rotation },
    base: base && gain ? { image: base.image, gain, rotation } : null,
  };
  const width = options.width ?? base?.image.width ?? DEFAULT_WIDTH;
  const written: string[] = [];
  let clamped = 0;
  for (const layout of options.layouts) {
    for (const { name, part, image } of environmentImages(parts, layout, { width })) {
      // (the correction darkens where it is negative, which only a float file keeps)
      for (const format of part === 'correction' ? ['exr' as const] : options.formats) {
        if (format === 'exr-half') clamped += halfOverflowCount(image);
        const file = imageFileName(name, format);
        await writeOutputFile(join(outDir, file), encodeImage(image, format, (d) => deflateSync(d)));
        written.push(file);
      }
    }
  }
  for (const { name, text } of hostFiles(lighting, { coupled, format: 'hdr' })) {
    await writeOutputFile(join(outDir, name), text);
    written.push(name);
  }
  note(`wrote lighting.json (${lighting.bands} bands), radiance.json and ${written.length} files (${written.slice(0, 3).join(', ')}, …; lat-long ${width} × ${width / 2}) to ${outDir}`);
  if (clamped > 0) note(`note: ${clamped} channel values above 65504 are clamped in the half-float EXR files (the float EXR and HDR files keep them)`);
}
