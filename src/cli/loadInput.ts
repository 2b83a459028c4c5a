// Reads what both commands start from: the session file and the mesh it names, checked against
// each other. Every failure here is bad input (exit status 2), named by file and field.

import { readFile } from 'node:fs/promises';
import { dirname, isAbsolute, join, resolve } from 'node:path';
import { CliError } from './CliError.ts';
import { parseSession, checkSessionAgainstMesh, SessionError } from '../core/formats/sessionFile.ts';
import type { Session } from '../core/formats/Session.ts';
import { parseMesh } from '../core/mesh/parseMesh.ts';
import { MeshError } from '../core/mesh/MeshError.ts';
import { builtinMesh } from '../core/mesh/builtinMeshes.ts';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import { baseEnvironment, type BaseEnvironment } from '../core/environment/BaseEnvironment.ts';
import { decodeHDRImageFile } from '../core/formats/hdrImageFile.ts';
import { ImageError } from '../core/formats/ImageError.ts';

export interface DesignInput {
  sessionPath: string;
  session: Session;
  mesh: TriangleMesh;
  /** The session's `environment`, read (null: none). */
  base: BaseEnvironment | null;
}

const BUILTIN_PREFIX = 'builtin:';

/** A file system error as a short phrase ("no such file", "permission denied", …). */
export function describeFsError(err: unknown): string {
  const code = (err as NodeJS.ErrnoException)?.code;
  switch (code) {
    case 'ENOENT': return 'no such file';
    case 'EACCES': case 'EPERM': return 'permission denied';
    case 'EISDIR': return 'it is a directory, not a file';
    case 'ENOTDIR': return 'a part of the path is not a directory';
    default: return (err as Error)?.message ?? String(err);
  }
}

async function readInputFile(path: string, what: string): Promise<Uint8Array> {
  try {
    return new Uint8Array(await readFile(path));
  } catch (err) {
    throw new CliError(`${what}: cannot read (${describeFsError(err)})`);
  }
}

export async function loadDesignInput(sessionPath: string): Promise<DesignInput> {
  const bytes = await readInputFile(sessionPath, sessionPath);
  let text: string;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    throw new SessionError(sessionPath, '', 'not a text file (it is not valid UTF-8)');
  }
  const session = parseSession(text, sessionPath);
  let mesh: TriangleMesh;
  if (session.mesh.startsWith(BUILTIN_PREFIX)) {
    try {
      mesh = builtinMesh(session.mesh.slice(BUILTIN_PREFIX.length));
    } catch (err) {
      if (err instanceof MeshError) throw new CliError(`${sessionPath}: mesh: ${err.message}`);
      throw err;
    }
  } else {
    // Relative to the session file (docs/contract.md); shown as the user would type it from here.
    const meshPath = isAbsolute(session.mesh) ? session.mesh : join(dirname(sessionPath), session.mesh);
    const meshBytes = await readInputFile(meshPath, `${sessionPath}: mesh "${meshPath}"`);
    const meshDir = dirname(resolve(meshPath));
    mesh = await parseMesh(meshBytes, meshPath, async (uri) => new Uint8Array(await readFile(resolve(meshDir, uri))));
  }
  checkSessionAgainstMesh(session, mesh, sessionPath);
  return { sessionPath, session, mesh, base: await loadBase(session, sessionPath) };
}

/** The session's base environment (relative to the session file, as the mesh is), checked. */
async function loadBase(session: Session, sessionPath: string): Promise<BaseEnvironment | null> {
  const settings = session.environment;
  if (!settings) return null;
  const path = isAbsolute(settings.image) ? settings.image : join(dirname(sessionPath), settings.image);
  const what = `${sessionPath}: environment.image "${path}"`;
  const bytes = await readInputFile(path, what);
  try {
    return baseEnvironment(decodeHDRImageFile(bytes, path), settings.strength, path);
  } catch (err) {
    if (err instanceof ImageError) throw new CliError(`${sessionPath}: environment.image: ${err.message}`);
    throw err;
  }
}
