// The Stanford bunny (35,947 vertices; Stanford Computer Graphics Laboratory) with its exact
// unshadowed transfer (cosineLobe.ts), for the benchmarks whose cost does not depend on how the
// transfer was made.
import { readFileSync } from 'node:fs';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import type { TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { unshadowedTransfer } from '../src/core/sh/cosineLobe.ts';
import { fixturePath } from '../test/fixtures/fixturePath.ts';

export function unshadowedBunny(bands: number): { mesh: TriangleMesh; transfer: Float32Array } {
  const mesh = parseOBJ(readFileSync(fixturePath('meshes/stanford-bunny.obj'), 'utf8'), 'stanford-bunny.obj');
  const V = mesh.positions.length / 3, n = bands * bands;
  const transfer = new Float32Array(V * n);
  for (let v = 0; v < V; v++) unshadowedTransfer(bands, mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2], transfer, v * n);
  return { mesh, transfer };
}
