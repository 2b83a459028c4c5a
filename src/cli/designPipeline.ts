// From checked input to the designed lighting: the specular design (painted highlights → a
// cube map of lights, solved from the strokes' eyes), transfer (PRT, worker threads), the
// diffuse design's solve, and each vertex's diffuse radiance — the same DiffuseDesign and
// SpecularDesign the app drives.

import { NodeTransferPool } from '../workers/NodeTransferPool.ts';
import { DiffuseDesign } from '../core/design/DiffuseDesign.ts';
import { diffuseRadiance } from '../core/design/shading.ts';
import type { DesignLighting } from '../core/design/DesignLighting.ts';
import { SpecularDesign } from '../core/specular/SpecularDesign.ts';
import type { SpecularLighting } from '../core/specular/SpecularLighting.ts';
import { materialOf, specularFaceSizeOf } from '../core/specular/SpecularMaterial.ts';
import { vertexCount } from '../core/mesh/TriangleMesh.ts';
import { visibleStrokes } from '../core/strokes/strokeVisibility.ts';
import { CliError } from './CliError.ts';
import { note, stderrProgress } from './progress.ts';
import type { DesignInput } from './loadInput.ts';

export interface DesignResult {
  lighting: DesignLighting;
  /** V·3 diffuse outgoing radiance under `lighting`. */
  radiance: Float32Array;
  /** The specular light (a cube map in the design frame, shown with the session rotation). */
  specular: SpecularLighting;
}

/** Refuses what the session asks for but this version cannot do, before any long work. */
export function checkSupported(input: DesignInput): void {
  const { session, sessionPath } = input;
  if (session.transfer.bounces > 0) {
    throw new CliError(`${sessionPath}: transfer.bounces: interreflection (bounces > 0) is not supported yet; use 0`);
  }
  materialOf(session, sessionPath); // material.model / material.roughness (SessionError)
  specularFaceSizeOf(session, sessionPath); // specular.faceSize
}

/** A stroke the mesh cannot take is bad input; say which session file it came from. */
function asBadInput<T>(input: DesignInput, work: () => T): T {
  try {
    return work();
  } catch (err) {
    if ((err as Error)?.name === 'StrokeError') throw new CliError(`${input.sessionPath}: ${(err as Error).message}`);
    throw err;
  }
}

/** The specular design of the session's specular strokes (fast: before the transfer). */
export function runSpecularDesign(input: DesignInput): SpecularLighting {
  const { session, mesh } = input;
  const design = new SpecularDesign(mesh, materialOf(session, input.sessionPath).specular, { faceSize: specularFaceSizeOf(session, input.sessionPath) });
  asBadInput(input, () => design.setStrokes(visibleStrokes(session.strokes)));
  const specular = design.solve(session.rotation);
  const strokes = visibleStrokes(session.strokes).filter((s) => s.kind === 'specular').length;
  if (strokes > 0) {
    const { fit } = specular;
    const unseen = fit.unseen > 0 ? `, ${fit.unseen} painted vertices face away from their eye and are left out` : '';
    note(`specular: ${strokes} stroke${strokes > 1 ? 's' : ''}, ${fit.constrained} painted vertices → ${specular.lightCount} lights in a ${specular.cube.size}² cube; ` +
      `from the painting eyes the highlights are within ${fit.maxError.toPrecision(3)} (rms ${fit.rmsError.toPrecision(3)}) of the painted colours${unseen}`);
  }
  return specular;
}

export async function runDesign(input: DesignInput): Promise<DesignResult> {
  const { session, mesh } = input;
  const specular = runSpecularDesign(input);
  const bands = session.solver.bands;
  const { samples, shadows } = session.transfer;
  const progress = stderrProgress(`illumbrush: transfer (${vertexCount(mesh)} vertices, ${bands} bands, ${samples} samples${shadows ? ', shadows' : ''})`);
  const pool = new NodeTransferPool();
  let transfer: Float32Array;
  try {
    transfer = await pool.compute(mesh, { bands, samples, shadows }, { onProgress: (f: number) => progress.update(f) });
  } finally {
    pool.dispose(); // stops the worker threads, so nothing keeps the process alive
  }
  progress.done();
  const design = new DiffuseDesign(mesh, transfer, bands, session.material.albedo);
  asBadInput(input, () => design.setStrokes(visibleStrokes(session.strokes)));
  const hidden = session.strokes.length - visibleStrokes(session.strokes).length;
  if (hidden > 0) note(`${hidden} hidden stroke${hidden > 1 ? 's' : ''} left out of the solve, as the app leaves them out`);
  const lighting = design.solve(session.solver, session.rotation);
  const radiance = diffuseRadiance(transfer, bands, lighting, session.material.albedo);
  return { lighting, radiance, specular };
}
