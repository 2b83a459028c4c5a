// From checked input to the designed lighting: transfer (PRT, worker threads), the diffuse
// design's solve, and each vertex's diffuse radiance — the same DiffuseDesign the app drives.

import { NodeTransferPool } from '../workers/NodeTransferPool.ts';
import { DiffuseDesign } from '../core/design/DiffuseDesign.ts';
import { diffuseRadiance } from '../core/design/shading.ts';
import type { DesignLighting } from '../core/design/DesignLighting.ts';
import { vertexCount } from '../core/mesh/TriangleMesh.ts';
import { CliError } from './CliError.ts';
import { note, stderrProgress } from './progress.ts';
import type { DesignInput } from './loadInput.ts';

export interface DesignResult {
  lighting: DesignLighting;
  /** V·3 diffuse outgoing radiance under `lighting`. */
  radiance: Float32Array;
}

/** Refuses what the session asks for but this version cannot do, before any long work. */
export function checkSupported(input: DesignInput): void {
  const { session, sessionPath } = input;
  if (session.transfer.bounces > 0) {
    throw new CliError(`${sessionPath}: transfer.bounces: interreflection (bounces > 0) is not supported yet; use 0`);
  }
}

export async function runDesign(input: DesignInput): Promise<DesignResult> {
  const { session, mesh } = input;
  const specular = session.strokes.filter((s) => s.kind === 'specular').length;
  if (specular > 0) {
    note(`warning: ${specular} specular stroke${specular > 1 ? 's are' : ' is'} not solved yet (specular light is not designed in this version); solving the diffuse strokes only`);
  }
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
  try {
    design.setStrokes(session.strokes);
  } catch (err) {
    // A stroke the mesh cannot take is bad input; say which session file it came from.
    if ((err as Error)?.name === 'StrokeError') throw new CliError(`${input.sessionPath}: ${(err as Error).message}`);
    throw err;
  }
  const lighting = design.solve(session.solver, session.rotation);
  const radiance = diffuseRadiance(transfer, bands, lighting, session.material.albedo);
  return { lighting, radiance };
}
