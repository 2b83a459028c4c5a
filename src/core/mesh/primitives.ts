// Procedural meshes with known geometry, for tests, benchmarks and oracles.

import { computeVertexNormals, type TriangleMesh } from './TriangleMesh.ts';

function finish(positions: number[], indices: number[]): TriangleMesh {
  const pos = new Float32Array(positions);
  const idx = new Uint32Array(indices);
  return { positions: pos, indices: idx, normals: computeVertexNormals(pos, idx) };
}

/** Icosahedron subdivided `subdivisions` times and pushed onto the sphere; outward, CCW faces. */
export function icosphere(subdivisions: number, radius = 1): TriangleMesh {
  const t = (1 + Math.sqrt(5)) / 2;
  const verts: number[][] = [
    [-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
    [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1],
  ].map((v) => { const l = Math.hypot(v[0], v[1], v[2]); return [v[0] / l, v[1] / l, v[2] / l]; });
  let faces = [
    [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
    [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
    [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
  ];
  for (let s = 0; s < subdivisions; s++) {
    const midpoints = new Map<string, number>();
    const mid = (a: number, b: number): number => {
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      let m = midpoints.get(key);
      if (m === undefined) {
        const p = [verts[a][0] + verts[b][0], verts[a][1] + verts[b][1], verts[a][2] + verts[b][2]];
        const l = Math.hypot(p[0], p[1], p[2]);
        m = verts.push([p[0] / l, p[1] / l, p[2] / l]) - 1;
        midpoints.set(key, m);
      }
      return m;
    };
    const next: number[][] = [];
    for (const [a, b, c] of faces) {
      const ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push([a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]);
    }
    faces = next;
  }
  return finish(verts.flatMap((v) => [v[0] * radius, v[1] * radius, v[2] * radius]), faces.flat());
}

/** Torus around +Y with ring radius R and tube radius r; u around the ring, v around the tube. */
export function torus(R: number, r: number, segmentsU: number, segmentsV: number): TriangleMesh {
  const positions: number[] = [];
  const indices: number[] = [];
  for (let i = 0; i < segmentsU; i++) {
    const u = (2 * Math.PI * i) / segmentsU;
    for (let j = 0; j < segmentsV; j++) {
      const v = (2 * Math.PI * j) / segmentsV;
      const ring = R + r * Math.cos(v);
      positions.push(ring * Math.cos(u), r * Math.sin(v), ring * Math.sin(u));
    }
  }
  for (let i = 0; i < segmentsU; i++) {
    for (let j = 0; j < segmentsV; j++) {
      const a = i * segmentsV + j;
      const b = ((i + 1) % segmentsU) * segmentsV + j;
      const c = ((i + 1) % segmentsU) * segmentsV + ((j + 1) % segmentsV);
      const d = i * segmentsV + ((j + 1) % segmentsV);
      indices.push(a, d, b, b, d, c);
    }
  }
  return finish(positions, indices);
}

/** A square grid in the XZ plane (y = 0), facing +Y, side `size`, `cells` × `cells` quads. */
export function planeGrid(size: number, cells: number): TriangleMesh {
  const positions: number[] = [];
  const indices: number[] = [];
  for (let j = 0; j <= cells; j++) {
    for (let i = 0; i <= cells; i++) positions.push((i / cells - 0.5) * size, 0, (j / cells - 0.5) * size);
  }
  for (let j = 0; j < cells; j++) {
    for (let i = 0; i < cells; i++) {
      const a = j * (cells + 1) + i, b = a + 1, c = a + cells + 1, d = c + 1;
      indices.push(a, c, b, b, c, d);
    }
  }
  return finish(positions, indices);
}
