// Models bundled with the project, named in session files as "builtin:NAME" (docs/contract.md).
// `bunny` is the Stanford bunny of the `bunny` npm package (1,839 vertices, closed), made
// smoother by one step of Loop subdivision: 7,350 vertices, 14,696 triangles, +Y up, about
// 9.7 units tall. The package is CommonJS; its default import is module.exports under both
// Node (tsx) and Vite.

import bunny from 'bunny';
import { MeshError } from './MeshError.ts';
import { computeVertexNormals, type TriangleMesh } from './TriangleMesh.ts';
import { loopSubdivide } from './loopSubdivide.ts';

export const BUILTIN_MESHES: readonly string[] = ['bunny'];

const cache = new Map<string, TriangleMesh>();

function buildBunny(): TriangleMesh {
  const positions = new Float32Array(bunny.positions.flat());
  const indices = new Uint32Array(bunny.cells.flat());
  const coarse = { positions, indices, normals: computeVertexNormals(positions, indices) };
  return loopSubdivide(coarse);
}

/** The bundled mesh called `name` (built once per process; callers must not modify it). */
export function builtinMesh(name: string): TriangleMesh {
  let mesh = cache.get(name);
  if (!mesh) {
    if (name === 'bunny') mesh = buildBunny();
    else throw new MeshError(`builtin:${name}`, `no such built-in model (available: ${BUILTIN_MESHES.join(', ')})`);
    cache.set(name, mesh);
  }
  return mesh;
}
