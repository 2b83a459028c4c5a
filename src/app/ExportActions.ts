// The light and the render out of the app: Export environment (the Export section's layout and
// format; environmentExport.ts makes the files), and Export image (the path-traced preview,
// renderExport.ts). Also the exported environment itself, which the path-traced preview traces.

import { isCoupled } from '../core/formats/Session.ts';
import { ENVIRONMENT_LAYOUTS, environmentImages, type EnvironmentLayout } from '../core/export/environmentImages.ts';
import { IMAGE_FORMATS, type ImageFormat } from '../core/export/imageFiles.ts';
import type { RGBImage } from '../core/specular/cubeLayouts.ts';
import type { DesignEngine } from './DesignEngine.ts';
import type { DesignState } from './DesignState.ts';
import { environmentFiles, type OutputFile } from './environmentExport.ts';
import { EXPORT_WIDTH, download } from './files.ts';
import { modelName } from './sessionLoading.ts';
import type { PathTracedMode } from './PathTracedMode.ts';
import { compositeFiles, renderFiles } from './renderExport.ts';
import type { Viewport } from '../render/Viewport.ts';
import type { StatusBar } from './ui/StatusBar.ts';
import { plural } from './words.ts';

export interface ExportActionsHost {
  readonly status: StatusBar;
  readonly engine: DesignEngine;
  readonly pathTraced: PathTracedMode;
  readonly viewport: Viewport;
  readonly controls: { exportLayout: HTMLSelectElement; exportFormat: HTMLSelectElement; exportPackaging: HTMLSelectElement };
  state(): DesignState | null;
  exposure(): number;
}

const FORMAT_NAME: Record<ImageFormat, string> = { hdr: 'HDR', exr: 'EXR float', 'exr-half': 'EXR half' };

function downloadAll(files: OutputFile[]): void {
  for (const file of files) download(file.name, file.bytes, file.type);
}

export class ExportActions {
  constructor(private readonly host: ExportActionsHost) {}

  /** The environment and its parts in the Export section's layout and format, lighting.json and the host files. */
  async exportEnvironment(): Promise<void> {
    const { status, engine, controls } = this.host;
    const layout = (ENVIRONMENT_LAYOUTS as readonly string[]).includes(controls.exportLayout.value) ? controls.exportLayout.value as EnvironmentLayout : 'latlong';
    const format = (IMAGE_FORMATS as readonly string[]).includes(controls.exportFormat.value) ? controls.exportFormat.value as ImageFormat : 'hdr';
    status.show(`Exporting the environment (${FORMAT_NAME[format]}${layout === 'latlong' ? '' : `, with the ${layout === 'cross' ? 'vertical cross' : 'six faces'}`})…`);
    try {
      const { sh, diffuse, specular, base } = engine.exportLighting();
      const state = this.host.state();
      const coupled = state ? isCoupled(state.session.solver) : true;
      const packaging = controls.exportPackaging.value === 'files' ? 'files' : 'zip';
      const design = state ? modelName(state.model.ref) : 'design';
      const { files, clamped } = await environmentFiles({ sh, diffuse, base }, specular, { width: EXPORT_WIDTH, layout, format, coupled, packaging, design });
      downloadAll(files);
      const lights = specular?.lightCount ?? 0;
      const images = files.filter((f) => f.type.startsWith('image/')).length;
      const zip = files.find((f) => f.name.endsWith('.zip'));
      const what = `the environment (diffuse + ${plural(lights, 'specular light')}), its diffuse and specular parts, lighting.json (${engine.lighting.bands} bands), SH snippets and blender-world.py`;
      status.show((packaging === 'zip' ? `Exported ${files[0].name}: ${what}${layout === 'latlong' ? '' : `, and the ${layout === 'cross' ? 'vertical cross' : 'six faces'}`}` :
        `Exported ${files[0].name} (diffuse + ${plural(lights, 'specular light')}) and ${files.length - 1} more: ${images} images, lighting.json (${engine.lighting.bands} bands), SH snippets, blender-world.py${zip ? ` and ${zip.name}` : ''}`) +
        `${clamped > 0 ? `; ${clamped} channel values above 65504 are clamped in the half-float files (EXR float keeps them)` : ''}` +
        `${engine.stale ? ': the light shown is out of date, press Solve and export again for the latest strokes' : ''}.`);
    } catch (error) {
      status.error(`Export failed: ${(error as Error).message}`);
    }
  }

  /** The environment as Export writes it (environment.hdr's pixels), for the path-traced preview. */
  exportedEnvironment(): RGBImage {
    const { sh, specular, base } = this.host.engine.exportLighting();
    const parts = { sh, specular: specular ? { cube: specular.cube, rotation: specular.rotation } : null, base };
    return environmentImages(parts, 'latlong', { width: EXPORT_WIDTH }, 'environment')[0].image;
  }

  /**
   * With a background, the real-time composite at the photograph's resolution (composite.png,
   * model.png, and composite.exr for an HDR plate); with path-traced samples, the preview as
   * render.png (as shown) and render.exr (linear). Both when there are both.
   */
  async exportImage(): Promise<void> {
    const { status, pathTraced, viewport } = this.host;
    const samples = pathTraced.samples;
    const render = samples > 0 ? pathTraced.radiance() : null;
    const plate = this.host.state()?.plate;
    if (!render && !plate) {
      status.show('Export image saves the path-traced preview or the model in a photograph: turn on Path-traced preview and let the view rest until it has samples, or Open background.');
      return;
    }
    try {
      const files: OutputFile[] = [], said: string[] = [];
      const composite = plate ? viewport.composite(true) : null, model = plate ? viewport.composite(false) : null;
      if (composite && model) {
        const linear = plate?.hdr ? viewport.linearComposite() : null;
        files.push(...await compositeFiles(composite, model, linear));
        said.push(`composite.png (the model in the photograph) and model.png (the model alone, transparent elsewhere)${linear ? ', and composite.exr (its linear radiance)' : ''}, ${composite.width}×${composite.height}`);
      }
      if (render) {
        files.push(...await renderFiles(render, this.host.exposure()));
        said.push(`render.png and render.exr (${render.image.width}×${render.image.height}, ${plural(samples, 'sample')} per pixel)`);
      }
      downloadAll(files);
      status.show(`Exported ${said.join('; ')}.`);
    } catch (error) {
      status.error(`Export image failed: ${(error as Error).message}`);
    }
  }
}
