// The environment as files, from the app (docs/exports.md; made as the command line makes them,
// src/cli/solveCommand.ts): environment, diffuse (the SH part) and specular (the lights) as
// lat-long maps in the chosen format; lighting.json, the SH of the whole diffuse light; the host
// files (SH snippets, Blender world script); and, when a cube layout is chosen, its images. As
// one download by default: `<design>-lighting.zip` holding them all (named after the design, so
// two designs' exports do not overwrite each other in a downloads folder); or, on request, as
// separate files with the cube layout's images in one zip (environment-cross.zip,
// environment-faces.zip) — a browser lets a page start about ten downloads at once, and six faces
// of three parts are eighteen. Over a base environment the maps are at the base's width, the
// base's own map times the gain in them, and correction.exr (float, whatever the format: it is
// negative where the design darkens) beside them.

import { lightingFile } from '../core/formats/outputFiles.ts';
import type { DesignLighting } from '../core/design/DesignLighting.ts';
import type { SpecularLighting } from '../core/specular/SpecularLighting.ts';
import { environmentImages, type EnvironmentLayout, type EnvironmentParts } from '../core/export/environmentImages.ts';
import { encodeImageAsync, halfOverflowCount, imageFileName, type ImageFormat } from '../core/export/imageFiles.ts';
import { hostFiles } from '../core/export/hostFiles.ts';
import { zipSync } from 'fflate';

export interface OutputFile {
  name: string;
  bytes: Uint8Array<ArrayBuffer>;
  type: string;
}

export type ExportPackaging = 'zip' | 'files';

export interface ExportChoice {
  /** Lat-long width (the height is half). */
  width: number;
  /** A cube layout to add to the lat-long maps, or 'latlong' for those alone. */
  layout: EnvironmentLayout;
  format: ImageFormat;
  /** Whether the solve is coupled (one environment) — the Blender script's wiring. */
  coupled: boolean;
  /** One zip named after `design` (the app's default), or the files one by one. */
  packaging: ExportPackaging;
  /** The design's name, for the zip's: "bunny" → bunny-lighting.zip. */
  design: string;
}

/** A design's name as a file name: path separators, control and reserved characters become "-". */
export function designFileName(name: string): string {
  // eslint-disable-next-line no-control-regex
  const safe = name.replace(/[\u0000-\u001f<>:"/\\|?*]+/g, '-').replace(/^[.\s-]+|[.\s-]+$/g, '');
  return safe || 'design';
}

// (the images are compressed already, or RLE: stored, not deflated again; text is deflated)
const zipEntry = (file: OutputFile): [Uint8Array, { level: 0 | 6 }] => [file.bytes, { level: file.type.startsWith('image/') ? 0 : 6 }];
const zipOf = (name: string, files: OutputFile[]): OutputFile =>
  ({ name, bytes: zipSync(Object.fromEntries(files.map((f) => [f.name, zipEntry(f)]))) as Uint8Array<ArrayBuffer>, type: 'application/zip' });

const IMAGE_TYPE: Record<ImageFormat, string> = { hdr: 'image/vnd.radiance', exr: 'image/x-exr', 'exr-half': 'image/x-exr' };
const textFile = (name: string, text: string, type: string): OutputFile =>
  ({ name, bytes: new TextEncoder().encode(text) as Uint8Array<ArrayBuffer>, type });

/**
 * The files of the shown design: `sh` the environment's SH part (diffuse.*), `diffuse` its whole
 * diffuse light (lighting.json and the snippets; the same lighting unless the solve is coupled,
 * when it adds the lights' SH projection). `clamped`: channel values a half-float file clamped.
 */
export async function environmentFiles(parts: { sh: DesignLighting; diffuse: DesignLighting; base?: EnvironmentParts['base'] }, specular: SpecularLighting | null, choice: ExportChoice): Promise<{ files: OutputFile[]; clamped: number }> {
  const environment = { sh: parts.sh, specular: specular ? { cube: specular.cube, rotation: specular.rotation } : null, base: parts.base ?? null };
  const width = parts.base ? parts.base.image.width : choice.width;
  let clamped = 0;
  const images = async (layout: EnvironmentLayout): Promise<OutputFile[]> => {
    const out: OutputFile[] = [];
    for (const { name, part, image } of environmentImages(environment, layout, { width })) {
      const format = part === 'correction' ? 'exr' : choice.format;
      if (format === 'exr-half') clamped += halfOverflowCount(image);
      const bytes = await encodeImageAsync(image, format);
      out.push({ name: imageFileName(name, format), bytes: bytes as Uint8Array<ArrayBuffer>, type: IMAGE_TYPE[format] });
    }
    return out;
  };
  const files = await images('latlong');
  files.push(textFile('lighting.json', JSON.stringify(lightingFile(parts.diffuse), null, 2) + '\n', 'application/json'));
  for (const { name, text, type } of hostFiles(parts.diffuse, { coupled: choice.coupled, format: choice.format })) files.push(textFile(name, text, type));
  const layoutFiles = choice.layout === 'latlong' ? [] : await images(choice.layout);
  if (choice.packaging === 'zip') return { files: [zipOf(`${designFileName(choice.design)}-lighting.zip`, [...files, ...layoutFiles])], clamped };
  if (layoutFiles.length > 0) files.push(zipOf(`environment-${choice.layout}.zip`, layoutFiles));
  return { files, clamped };
}
