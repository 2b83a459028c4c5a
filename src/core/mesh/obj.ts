// Wavefront OBJ, positions and faces only. three.js's OBJLoader de-indexes faces into a
// triangle soup, which breaks docs/conventions.md's "vertex i is the i-th v line", so this reads the
// indices itself: every `v` line is a vertex (used or not), polygons are fanned into triangles.

import { computeVertexNormals, type TriangleMesh } from './TriangleMesh.ts';
import { MeshError } from './MeshError.ts';

export function parseOBJ(text: string, fileName = 'mesh.obj'): TriangleMesh {
  const positions: number[] = [];
  const indices: number[] = [];
  const lines = text.split(/\r?\n/);
  const corners: number[] = [];
  for (let lineNo = 0; lineNo < lines.length; lineNo++) {
    const line = lines[lineNo].trim();
    if (line.length < 2) continue;
    if (line.startsWith('v ') || line.startsWith('v\t')) {
      const parts = line.split(/\s+/);
      const x = Number(parts[1]), y = Number(parts[2]), z = Number(parts[3]);
      if (!Number.isFinite(x) || !Number.isFinite(y) || !Number.isFinite(z)) {
        throw new MeshError(fileName, `line ${lineNo + 1}: a vertex needs three numbers, got "${line.slice(0, 60)}"`);
      }
      positions.push(x, y, z);
    } else if (line.startsWith('f ') || line.startsWith('f\t')) {
      const parts = line.split(/\s+/);
      corners.length = 0;
      const vertexTotal = positions.length / 3;
      for (let k = 1; k < parts.length; k++) {
        const ref = parseInt(parts[k], 10); // "7/3/2" → 7
        if (!Number.isInteger(ref) || ref === 0) throw new MeshError(fileName, `line ${lineNo + 1}: bad face index "${parts[k]}"`);
        // Negative indices count back from the last vertex read so far.
        const index = ref > 0 ? ref - 1 : vertexTotal + ref;
        if (index < 0) throw new MeshError(fileName, `line ${lineNo + 1}: face index ${ref} is before the first vertex`);
        corners.push(index);
      }
      if (corners.length < 3) throw new MeshError(fileName, `line ${lineNo + 1}: a face needs at least three vertices`);
      for (let k = 1; k + 1 < corners.length; k++) indices.push(corners[0], corners[k], corners[k + 1]);
    }
  }
  const vertexTotal = positions.length / 3;
  if (vertexTotal === 0) throw new MeshError(fileName, 'no vertices (no "v" lines)');
  if (indices.length === 0) throw new MeshError(fileName, 'no faces (no "f" lines)');
  for (const i of indices) {
    if (i >= vertexTotal) throw new MeshError(fileName, `a face refers to vertex ${i + 1}, but the file has ${vertexTotal}`);
  }
  const pos = new Float32Array(positions);
  const idx = new Uint32Array(indices);
  return { positions: pos, indices: idx, normals: computeVertexNormals(pos, idx) };
}
