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
import { CoupledSolver } from '../core/design/coupledSolve.ts';
import { isCoupled } from '../core/formats/Session.ts';
import { CliError } from './CliError.ts';
import { baseCoupling, baseSpecularSources } from '../core/environment/baseHighlight.ts';
import { note, stderrProgress } from './progress.ts';
import type { DesignInput } from './loadInput.ts';

export interface DesignResult {
  /**
   * lighting.json: the SH of the environment's whole diffuse light — with `solver.coupled`, the
   * SH part plus the lights' projection (coupledSolve.ts); otherwise the diffuse solve.
   */
  lighting: DesignLighting;
  /** V·3 diffuse outgoing radiance under `lighting`. */
  radiance: Float32Array;
  /** The SH part of the environment (diffuse.hdr); `lighting` itself when not coupled. */
  shPart: DesignLighting;
  /** The specular light (a cube map in the design frame, shown with the session rotation). */
  specular: SpecularLighting;
  /** Whether the highlight includes the lobe's view of `shPart` (a coupled solve). */
  coupled: boolean;
  /** Over a base environment, the solved gain correction γ (design frame; BaseEnvironment.ts); else null. */
  gain: DesignLighting | null;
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

/** The specular design of the session's specular strokes (its strokes checked before the transfer). */
function specularDesign(input: DesignInput): SpecularDesign {
  const { session, mesh } = input;
  const design = new SpecularDesign(mesh, materialOf(session, input.sessionPath).specular, { faceSize: specularFaceSizeOf(session, input.sessionPath) });
  asBadInput(input, () => design.setStrokes(visibleStrokes(session.strokes)));
  return design;
}

function reportSpecular(input: DesignInput, specular: SpecularLighting): void {
  const strokes = visibleStrokes(input.session.strokes).filter((s) => s.kind === 'specular').length;
  if (strokes === 0) return;
  const { fit } = specular;
  const unseen = fit.unseen > 0 ? `, ${fit.unseen} painted vertices face away from their eye and are left out` : '';
  note(`specular: ${strokes} stroke${strokes > 1 ? 's' : ''}, ${fit.constrained} painted vertices → ${specular.lightCount} lights in a ${specular.cube.size}² cube; ` +
    `from the painting eyes the highlights are within ${fit.maxError.toPrecision(3)} (rms ${fit.rmsError.toPrecision(3)}) of the painted colours${unseen}`);
}

/** The lights' own solve (uncoupled): over a base environment, for what its highlight leaves to paint. */
function solveLightsOverBase(lights: SpecularDesign, input: DesignInput): SpecularLighting {
  const { session, base } = input;
  if (!base) return lights.solve(session.rotation);
  const material = materialOf(session, input.sessionPath).specular;
  return { ...lights.solve(session.rotation, { couple: baseCoupling(base, material) }), base: baseSpecularSources(base, material) };
}

export async function runDesign(input: DesignInput): Promise<DesignResult> {
  const { session, mesh } = input;
  const lights = specularDesign(input);
  const coupled = isCoupled(session.solver);
  // Uncoupled, the lights do not depend on the diffuse solve: solved (and reported) before the transfer.
  const uncoupledSpecular = coupled ? null : solveLightsOverBase(lights, input);
  if (uncoupledSpecular) reportSpecular(input, uncoupledSpecular);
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
  design.setBase(input.base);
  asBadInput(input, () => design.setStrokes(visibleStrokes(session.strokes)));
  const hidden = session.strokes.length - visibleStrokes(session.strokes).length;
  if (hidden > 0) note(`${hidden} hidden stroke${hidden > 1 ? 's' : ''} left out of the solve, as the app leaves them out`);
  if (uncoupledSpecular) {
    const lighting = design.solve(session.solver, session.rotation);
    const radiance = diffuseRadiance(transfer, bands, lighting, session.material.albedo);
    return { lighting, radiance, shPart: lighting, specular: uncoupledSpecular, coupled: false, gain: design.gain };
  }
  const material = materialOf(session, input.sessionPath).specular;
  const solved = new CoupledSolver().solve(design, lights, material, session.solver, session.rotation, { warmStart: false });
  reportSpecular(input, solved.specular);
  note(`coupled solve: one environment for diffuse and specular paint, ${solved.rounds} round${solved.rounds > 1 ? 's' : ''}${solved.converged ? '' : ' (stopped before converging)'}`);
  const radiance = diffuseRadiance(transfer, bands, solved.diffuse, session.material.albedo);
  return { lighting: solved.diffuse, radiance, shPart: solved.sh, specular: solved.specular, coupled: true, gain: solved.gain ?? null };
}
