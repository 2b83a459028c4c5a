// What undo/redo and autosave hold: the session (docs/contract.md's design) plus the model it is
// painted on. States are immutable: an edit makes a new state sharing what did not change.

import type { Session, Stroke } from '../core/formats/Session.ts';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import type { TransferOptions } from '../core/prt/transferOptions.ts';
import type { StoredModel } from './autosave.ts';
import type { RGBImage } from '../core/specular/cubeLayouts.ts';
import type { BaseEnvironment } from '../core/environment/BaseEnvironment.ts';

export interface LoadedModel {
  /** "builtin:NAME", or the file name it was read from (the session's `mesh` may be a path to it). */
  ref: string;
  mesh: TriangleMesh;
  /** The files it was read from (for autosave); absent for built-in models. */
  files?: StoredModel['files'];
}

/** A photograph behind the model (session `background`), decoded. */
export interface LoadedPlate {
  /** The file name it was read from (the session's `background.image`). */
  ref: string;
  /** Linear RGB, row 0 at the top, at most the GPU's texture size (plateFiles.ts). */
  image: RGBImage;
  /** An HDR or EXR plate (linear radiance), not an 8-bit photograph. */
  hdr: boolean;
  /** The file it was read from (for autosave). */
  file?: { name: string; bytes: Uint8Array };
}

/** A captured environment that is the design's base light (session `environment`), read. */
export interface LoadedEnvironment {
  /** The file name it was read from (the session's `environment.image`). */
  ref: string;
  /** At the session's `environment.strength`. */
  base: BaseEnvironment;
  /** The file it was read from (for autosave). */
  file?: { name: string; bytes: Uint8Array };
}

export interface DesignState {
  model: LoadedModel;
  session: Session;
  /** The plate session.background names, once its file is open (absent: none, or not opened yet). */
  plate?: LoadedPlate;
  /** The base light session.environment names, once its file is open (absent: none, or not opened yet). */
  environment?: LoadedEnvironment;
}

/** The transfer a state needs: computed at the solver's largest band count. */
export function transferOptionsOf(session: Session): TransferOptions {
  return { bands: session.solver.bands, samples: session.transfer.samples, shadows: session.transfer.shadows };
}

/** Whether transfer computed with `have` serves `want` (more bands serve fewer: their prefix). */
export function transferCovers(have: TransferOptions, want: TransferOptions): boolean {
  return have.samples === want.samples && have.shadows === want.shadows && have.bands >= want.bands && (have.seed ?? 0) === (want.seed ?? 0);
}

export function withSession(state: DesignState, change: Partial<Session>): DesignState {
  return { ...state, session: { ...state.session, ...change } };
}

export function withStrokes(state: DesignState, strokes: Stroke[]): DesignState {
  return withSession(state, { strokes });
}

/** A stroke id not used by any of `strokes`. */
export function freshStrokeId(strokes: readonly Stroke[]): string {
  const used = new Set(strokes.map((s) => s.id));
  let n = strokes.length + 1;
  while (used.has(`s${n}`)) n++;
  return `s${n}`;
}
