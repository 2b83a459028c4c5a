// The bundled test meshes (test/fixtures/README.md) load with the stated counts, with every
// vertex of the file kept in order, including the ones no face uses.

import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { parseMesh } from '../src/core/mesh/parseMesh.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

const meshPath = (name: string) => fixturePath(`meshes/${name}`);

/** The i-th "v" line's coordinates, read directly from the text as the oracle for vertex order. */
function vLine(text: string, i: number): number[] {
  let seen = -1;
  for (const line of text.split('\n')) {
    if (/^v\s/.test(line) && ++seen === i) return line.trim().split(/\s+/).slice(1, 4).map(Number);
  }
  throw new Error(`no v line ${i}`);
}

describe('fixture meshes (test/fixtures/README.md counts)', () => {
  it.each([
    ['stanford-bunny.obj', 35947, 69451, 1113],
    ['torus.obj', 2304, 4608, 0],
    ['spot.obj', 2930, 5856, 0],
    ['demosthenes-low-res.obj', 8394, 16719, 0],
  ])('%s: %i vertices, %i triangles, %i unreferenced', async (name, vertices, triangles, unreferenced) => {
    const text = readFileSync(meshPath(name), 'utf8');
    const mesh = await parseMesh(new TextEncoder().encode(text), name);
    expect(mesh.positions.length / 3).toBe(vertices);
    expect(mesh.indices.length / 3).toBe(triangles);
    const used = new Uint8Array(vertices);
    for (const i of mesh.indices) used[i] = 1;
    expect(vertices - used.reduce((a, b) => a + b, 0)).toBe(unreferenced);
    let zeroNormals = 0;
    for (let v = 0; v < vertices; v++) {
      const len = Math.hypot(mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]);
      if (used[v]) expect(len).toBeCloseTo(1, 5);
      else { expect(len).toBe(0); zeroNormals++; }
    }
    expect(zeroNormals).toBe(unreferenced);
    for (const v of [0, Math.floor(vertices / 2), vertices - 1]) {
      expect(Array.from(mesh.positions.subarray(3 * v, 3 * v + 3))).toEqual(vLine(text, v).map(Math.fround));
    }
  });
});
