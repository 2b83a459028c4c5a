// Where a session's model comes from: a built-in, the model already open, a model served next to
// a session URL, or the copy autosave keeps in IndexedDB. When none of these has it, the session
// waits (`pending`) until the user opens that model file.

import { defaultSession, type Session } from '../core/formats/Session.ts';
import { checkSessionAgainstMesh, parseSession } from '../core/formats/sessionFile.ts';
import { builtinMesh } from '../core/mesh/builtinMeshes.ts';
import type { DesignState, LoadedModel } from './DesignState.ts';
import { loadModel } from './autosave.ts';
import { baseName, modelFromStored, modelFromUrl } from './files.ts';
import { sameOriginUrl } from './sameOriginUrl.ts';
import { decodePlateFile } from './plateFiles.ts';
import { decodeEnvironmentFile } from './environmentFiles.ts';

export const BUILTIN_PREFIX = 'builtin:';
export const DEFAULT_MODEL_REF = 'builtin:bunny';

export interface PendingSession {
  session: Session;
  fileName: string;
}

/** A model's name for people and file names: "bunny" for the built-in bunny, "bust" for models/bust.obj. */
export function modelName(ref: string): string {
  const name = ref.startsWith(BUILTIN_PREFIX) ? ref.slice(BUILTIN_PREFIX.length) : baseName(ref);
  return name.replace(/\.[a-z0-9]+$/i, '') || name;
}

export function builtinModel(ref: string): LoadedModel {
  return { ref, mesh: builtinMesh(ref.slice(BUILTIN_PREFIX.length)) };
}

/** Whether a session's `mesh` names this model (by file name: sessions hold relative paths). */
export function namesModel(session: Session, model: LoadedModel): boolean {
  if (session.mesh.startsWith(BUILTIN_PREFIX) || model.ref.startsWith(BUILTIN_PREFIX)) return session.mesh === model.ref;
  return baseName(session.mesh).toLowerCase() === baseName(model.ref).toLowerCase();
}

/** The state of `session` painted on `model`; throws SessionError when its strokes do not fit. */
export function sessionOn(session: Session, model: LoadedModel, fileName: string): DesignState {
  checkSessionAgainstMesh(session, model.mesh, fileName);
  return { model, session };
}

/** A fresh design on the default model. */
export function defaultState(samples: number): DesignState {
  const session = defaultSession(DEFAULT_MODEL_REF);
  session.transfer.samples = samples;
  return { model: builtinModel(DEFAULT_MODEL_REF), session };
}

/**
 * `?session=URL`: the session and its model, fetched from the page's own origin; a URL on another
 * origin, or a session whose model is on one, is refused before anything is fetched.
 */
export async function stateFromSessionUrl(url: URL, origin: string = location.origin): Promise<DesignState> {
  sameOriginUrl(url.href, url, origin, 'it');
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.pathname}: HTTP ${response.status} ${response.statusText}`);
  const fileName = baseName(url.pathname);
  const session = parseSession(await response.text(), fileName);
  if (session.mesh.startsWith(BUILTIN_PREFIX)) return sessionOn(session, builtinModel(session.mesh), fileName);
  const meshUrl = sameOriginUrl(session.mesh, url, origin, `${fileName}: its model ${session.mesh}`);
  return sessionOn(session, await modelFromUrl(meshUrl, session.mesh), fileName);
}

export type Restored =
  | { kind: 'none' }
  | { kind: 'state'; state: DesignState }
  | { kind: 'pending'; pending: PendingSession; message: string }
  | { kind: 'corrupt'; message: string };

/**
 * The background photograph kept under `plateKey`, when it is the one `state` names; otherwise
 * `state` as it is (the design says which photograph to open again).
 */
async function withStoredPlate(state: DesignState, plateKey: string | undefined, maxTextureSize: number): Promise<DesignState> {
  const named = state.session.background?.image;
  if (!named || plateKey === undefined) return state;
  const stored = await loadModel(plateKey);
  const file = stored?.files[0];
  if (!file || baseName(file.name).toLowerCase() !== baseName(named).toLowerCase()) return state;
  try {
    const { plate } = await decodePlateFile(new File([file.bytes.slice()], file.name), maxTextureSize);
    return { ...state, plate: { ...plate, ref: named } };
  } catch {
    return state;
  }
}

/**
 * The base environment kept under `key`, when it is the one `state` names (at its strength);
 * otherwise `state` as it is (the design says which map to open again).
 */
async function withStoredEnvironment(state: DesignState, key: string | undefined): Promise<DesignState> {
  const named = state.session.environment;
  if (!named || key === undefined) return state;
  const stored = await loadModel(key);
  const file = stored?.files[0];
  if (!file || baseName(file.name).toLowerCase() !== baseName(named.image).toLowerCase()) return state;
  try {
    const environment = await decodeEnvironmentFile(new File([file.bytes.slice()], file.name), named.strength);
    return { ...state, environment: { ...environment, ref: named.image } };
  } catch {
    return state;
  }
}

/**
 * An autosaved design's text, with its model from IndexedDB (under `modelKey`) when it is not a
 * built-in, its background photograph (under `plateKey`, shrunk to `maxTextureSize`) and its base
 * environment (under `environmentKey`).
 */
export async function restoreAutosave(text: string, modelKey: string | undefined, plateKey?: string, maxTextureSize = Infinity, environmentKey?: string): Promise<Restored> {
  const fileName = 'autosave';
  let session: Session;
  try {
    session = parseSession(text, fileName);
  } catch (error) {
    return { kind: 'corrupt', message: `The autosaved design could not be read (${(error as Error).message}); starting a new one.` };
  }
  try {
    const attached = async (state: DesignState) => withStoredEnvironment(await withStoredPlate(state, plateKey, maxTextureSize), environmentKey);
    if (session.mesh.startsWith(BUILTIN_PREFIX)) return { kind: 'state', state: await attached(sessionOn(session, builtinModel(session.mesh), fileName)) };
    const stored = modelKey === undefined ? null : await loadModel(modelKey);
    if (stored && baseName(stored.name).toLowerCase() === baseName(session.mesh).toLowerCase()) {
      const model = await modelFromStored(stored);
      return { kind: 'state', state: await attached(sessionOn(session, model, fileName)) };
    }
    return { kind: 'pending', pending: { session, fileName }, message: `Your last design was painted on "${baseName(session.mesh)}", which this browser no longer has: open that model to continue it.` };
  } catch (error) {
    return { kind: 'corrupt', message: `The autosaved design could not be restored (${(error as Error).message}); starting a new one.` };
  }
}
