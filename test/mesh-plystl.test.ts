// OBJ, PLY and STL through parseMesh: file vertex order kept, the binary variants identical to
// the ASCII ones, STL welding in first-occurrence order. Binary files are written here by a
// small independent writer from the same numbers as the ASCII fixtures.

import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseMesh } from '../src/core/mesh/parseMesh.ts';
import type { TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';

const fixture = (name: string) => new Uint8Array(readFileSync(fileURLToPath(new URL(`./fixtures/meshes/${name}`, import.meta.url))));
const ascii = (text: string) => new TextEncoder().encode(text);

/** Concatenates a text header and binary values written with the given DataView setters. */
function binaryFile(header: string, write: (w: BinaryWriter) => void): Uint8Array {
  const w = new BinaryWriter();
  for (const ch of header) w.u8(ch.charCodeAt(0));
  write(w);
  return w.bytes();
}

class BinaryWriter {
  private readonly buf = new DataView(new ArrayBuffer(1 << 16));
  private n = 0;
  littleEndian = true;
  u8(v: number) { this.buf.setUint8(this.n, v); this.n += 1; }
  i16(v: number) { this.buf.setInt16(this.n, v, this.littleEndian); this.n += 2; }
  u16(v: number) { this.buf.setUint16(this.n, v, this.littleEndian); this.n += 2; }
  i32(v: number) { this.buf.setInt32(this.n, v, this.littleEndian); this.n += 4; }
  u32(v: number) { this.buf.setUint32(this.n, v, this.littleEndian); this.n += 4; }
  f32(v: number) { this.buf.setFloat32(this.n, v, this.littleEndian); this.n += 4; }
  f64(v: number) { this.buf.setFloat64(this.n, v, this.littleEndian); this.n += 8; }
  bytes() { return new Uint8Array(this.buf.buffer.slice(0, this.n)); }
}

function expectSameMesh(a: TriangleMesh, b: TriangleMesh) {
  expect(Array.from(a.positions)).toEqual(Array.from(b.positions));
  expect(Array.from(a.indices)).toEqual(Array.from(b.indices));
  expect(Array.from(a.normals)).toEqual(Array.from(b.normals));
}

describe('OBJ', () => {
  it('keeps an unreferenced vertex and resolves negative indices (upper-case extension)', async () => {
    const mesh = await parseMesh(fixture('quad-negative.obj'), 'QUAD.OBJ');
    expect(Array.from(mesh.positions)).toEqual([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 5, 5, 5]);
    expect(Array.from(mesh.indices)).toEqual([0, 1, 2, 0, 2, 3]);
    for (let v = 0; v < 4; v++) expect(Array.from(mesh.normals.subarray(3 * v, 3 * v + 3))).toEqual([0, 0, 1]);
    expect(Array.from(mesh.normals.subarray(12, 15))).toEqual([0, 0, 0]);
  });
});

// The pyramid of pyramid-ascii.ply: vertex (x, red, y, z, confidence), edge (2 ints),
// face (flags int, vertex_indices uchar/int list, texcoord uchar/float list).
const PYRAMID_VERTICES = [[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1], [0, 1.5, 0], [9, 9, 9]];
const PYRAMID_FACES = [[0, 1, 2, 3], [0, 4, 1], [1, 4, 2], [2, 4, 3], [3, 4, 0]];
const PYRAMID_TEXCOORDS = [[], [0.5, 0.5], [], [0, 0, 1, 1, 0, 0], []];
const PYRAMID_TRIANGLES = [0, 1, 2, 0, 2, 3, 0, 4, 1, 1, 4, 2, 2, 4, 3, 3, 4, 0];

function binaryPyramid(littleEndian: boolean): Uint8Array {
  const text = new TextDecoder().decode(fixture('pyramid-ascii.ply'));
  const header = text.slice(0, text.indexOf('end_header\n') + 'end_header\n'.length)
    .replace('format ascii 1.0', `format binary_${littleEndian ? 'little' : 'big'}_endian 1.0`);
  return binaryFile(header, (w) => {
    w.littleEndian = littleEndian;
    PYRAMID_VERTICES.forEach(([x, y, z], v) => { w.f32(x); w.u8(10 * (v + 1)); w.f32(y); w.f32(z); w.f32(0.5); });
    w.i32(0); w.i32(1); w.i32(1); w.i32(2);
    PYRAMID_FACES.forEach((face, f) => {
      w.i32(f === 0 ? 7 : f);
      w.u8(face.length); face.forEach((i) => w.i32(i));
      w.u8(PYRAMID_TEXCOORDS[f].length); PYRAMID_TEXCOORDS[f].forEach((t) => w.f32(t));
    });
  });
}

describe('PLY', () => {
  it('ASCII: vertex order, fanned quad, skipped properties and elements', async () => {
    const mesh = await parseMesh(fixture('pyramid-ascii.ply'), 'pyramid.ply');
    expect(Array.from(mesh.positions)).toEqual(PYRAMID_VERTICES.flat());
    expect(Array.from(mesh.indices)).toEqual(PYRAMID_TRIANGLES);
    expect(Array.from(mesh.normals.subarray(15, 18))).toEqual([0, 0, 0]); // unused vertex 5
    // The apex normal points up (its four side faces all lean outwards, symmetric about Y).
    expect(mesh.normals[12]).toBeCloseTo(0, 6);
    expect(mesh.normals[13]).toBeGreaterThan(0.5);
    expect(mesh.normals[14]).toBeCloseTo(0, 6);
  });

  it('binary little- and big-endian read exactly like ASCII', async () => {
    const reference = await parseMesh(fixture('pyramid-ascii.ply'), 'pyramid.ply');
    expectSameMesh(await parseMesh(binaryPyramid(true), 'le.ply'), reference);
    expectSameMesh(await parseMesh(binaryPyramid(false), 'be.PLY'), reference);
  });

  it('integer coordinates, vertex_index lists with uint counts, and file normals', async () => {
    const header = 'ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty short x\nproperty short y\nproperty short z\n' +
      'property double nx\nproperty double ny\nproperty double nz\nelement face 1\nproperty list uint ushort vertex_index\nend_header\n';
    const bytes = binaryFile(header, (w) => {
      w.littleEndian = false;
      for (const [x, y, z] of [[0, 0, 0], [2, 0, 0], [0, -3, 0]]) { w.i16(x); w.i16(y); w.i16(z); w.f64(0); w.f64(0); w.f64(-2); }
      w.u32(3); w.u16(0); w.u16(1); w.u16(2);
    });
    const mesh = await parseMesh(bytes, 'int.ply');
    expect(Array.from(mesh.positions)).toEqual([0, 0, 0, 2, 0, 0, 0, -3, 0]);
    expect(Array.from(mesh.indices)).toEqual([0, 1, 2]);
    // The file's normals (normalised) win over the computed ones, which would be (0, 0, −1) too,
    // so check with a file normal that differs from the geometric one.
    expect(Array.from(mesh.normals)).toEqual([0, 0, -1, 0, 0, -1, 0, 0, -1]);
    const tilted = bytes.slice();
    const view = new DataView(tilted.buffer);
    const at = header.length + 6; // first vertex's nx
    view.setFloat64(at, 3, false);
    view.setFloat64(at + 16, 4, false); // nz: (3, 0, 4)/5
    const mesh2 = await parseMesh(tilted, 'int.ply');
    expect(Array.from(mesh2.normals.subarray(0, 3))).toEqual([Math.fround(0.6), 0, Math.fround(0.8)]);
  });
});

describe('STL', () => {
  const TETRA_POSITIONS = [0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1];
  const TETRA_INDICES = [0, 1, 2, 0, 2, 3, 0, 3, 1, 2, 1, 3];

  function binaryTetra(headerText: string): Uint8Array {
    const corners = TETRA_INDICES.map((i) => TETRA_POSITIONS.slice(3 * i, 3 * i + 3));
    return binaryFile(headerText.padEnd(80, ' '), (w) => {
      w.u32(4);
      for (let t = 0; t < 4; t++) {
        w.f32(0); w.f32(0); w.f32(0); // facet normal, ignored
        for (let c = 0; c < 3; c++) corners[3 * t + c].forEach((x) => w.f32(x));
        w.u16(0);
      }
    });
  }

  it('ASCII: corners welded by position in order of first occurrence', async () => {
    const mesh = await parseMesh(fixture('tetra-ascii.stl'), 'tetra.stl');
    expect(Array.from(mesh.positions)).toEqual(TETRA_POSITIONS);
    expect(Array.from(mesh.indices)).toEqual(TETRA_INDICES);
    // Closed and outward: the normal at the origin corner points away from the solid.
    expect(mesh.normals[0] + mesh.normals[1] + mesh.normals[2]).toBeLessThan(-1.5);
  });

  it('binary gives the same mesh as ASCII, even with a header starting with "solid"', async () => {
    const reference = await parseMesh(fixture('tetra-ascii.stl'), 'tetra.stl');
    expectSameMesh(await parseMesh(binaryTetra('binary tetra'), 'tetra-bin.stl'), reference);
    expectSameMesh(await parseMesh(binaryTetra('solid tetra exported as binary'), 'TETRA.STL'), reference);
  });

  it('welds −0 with +0 and ASCII decimals as float32', async () => {
    const text = 'solid s\nfacet normal 0 0 1\nouter loop\nvertex 0.1 0 0\nvertex 1 0 0\nvertex 0 1 -0\nendloop\nendfacet\n' +
      'facet normal 0 0 1\nouter loop\nvertex 0.10000000149 -0 0\nvertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid s\n';
    const mesh = await parseMesh(ascii(text), 's.stl');
    expect(mesh.positions.length / 3).toBe(4);
    expect(Array.from(mesh.indices)).toEqual([0, 1, 2, 0, 2, 3]);
  });
});

describe('PLY triangle strips (tristrips, −1 between strips)', () => {
  const header = (format: string, vertices: number, listType: string, strips: number) =>
    `ply\nformat ${format} 1.0\nelement vertex ${vertices}\nproperty float x\nproperty float y\nproperty float z\n` +
    `element tristrips ${strips}\nproperty list int ${listType} vertex_indices\nend_header\n`;
  const asciiPly = (vertices: number[][], strips: number[][], listType = 'int') =>
    ascii(header('ascii', vertices.length, listType, strips.length) +
      vertices.map((v) => v.join(' ')).join('\n') + '\n' + strips.map((s) => `${s.length} ${s.join(' ')}`).join('\n') + '\n');
  const binaryPly = (vertices: number[][], strips: number[][], littleEndian: boolean, listType: 'int' | 'uint' = 'int') =>
    binaryFile(header(`binary_${littleEndian ? 'little' : 'big'}_endian`, vertices.length, listType, strips.length), (w) => {
      w.littleEndian = littleEndian;
      vertices.forEach((v) => v.forEach((x) => w.f32(x)));
      strips.forEach((s) => { w.i32(s.length); s.forEach((i) => (listType === 'int' ? w.i32(i) : w.u32(i < 0 ? 0xffffffff : i))); });
    });

  it('a 2 × 3 grid as one strip: alternating winding, every triangle counter-clockwise seen from +z', async () => {
    // v1 v3 v5      the strip 1 0 3 2 5 4 zig-zags along the grid; its first triangle (1, 0, 3)
    // v0 v2 v4      is counter-clockwise seen from +z, so all four must be.
    const grid = [[0, 0, 0], [0, 1, 0], [1, 0, 0], [1, 1, 0], [2, 0, 0], [2, 1, 0]];
    const mesh = await parseMesh(asciiPly(grid, [[1, 0, 3, 2, 5, 4]]), 'grid.ply');
    expect(Array.from(mesh.positions)).toEqual(grid.flat());
    expect(Array.from(mesh.indices)).toEqual([1, 0, 3, 3, 0, 2, 3, 2, 5, 5, 2, 4]);
    expect(Array.from(mesh.normals)).toEqual(grid.flatMap(() => [0, 0, 1]));
  });

  it('drops triangles with a repeated index but keeps counting them for the parity', async () => {
    const points = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]];
    // Triangles k = 0 … 3: (0,1,2), (2,1,2) dropped, (2,2,3) dropped, k = 3 odd: (3,2,4).
    const mesh = await parseMesh(asciiPly(points, [[0, 1, 2, 2, 3, 4]]), 'degenerate.ply');
    expect(Array.from(mesh.indices)).toEqual([0, 1, 2, 3, 2, 4]);
  });

  // A unit cube, each face one strip b c a d of its counter-clockwise (outward) quad a b c d,
  // the strips split over two tristrips instances with −1 between (and one trailing −1).
  const CUBE = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]];
  const CUBE_STRIPS = [[3, 2, 0, 1, -1, 5, 6, 4, 7, -1, 1, 5, 0, 4], [7, 6, 3, 2, -1, 4, 7, 0, 3, -1, 2, 6, 1, 5, -1]];
  const CUBE_TRIANGLES = [
    [3, 2, 0], [0, 2, 1], [5, 6, 4], [4, 6, 7], [1, 5, 0], [0, 5, 4],
    [7, 6, 3], [3, 6, 2], [4, 7, 0], [0, 7, 3], [2, 6, 1], [1, 6, 5],
  ];
  const cubeAsFaces = () => ascii(
    'ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n' +
    'element face 12\nproperty list uchar int vertex_indices\nend_header\n' +
    CUBE.map((v) => v.join(' ')).join('\n') + '\n' + CUBE_TRIANGLES.map((t) => `3 ${t.join(' ')}`).join('\n') + '\n');

  it('a cube as strips equals the cube as faces, ASCII and binary little/big-endian, outward normals', async () => {
    const faces = await parseMesh(cubeAsFaces(), 'cube-faces.ply');
    expect(Array.from(faces.indices)).toEqual(CUBE_TRIANGLES.flat());
    expectSameMesh(await parseMesh(asciiPly(CUBE, CUBE_STRIPS), 'cube-strips.ply'), faces);
    expectSameMesh(await parseMesh(binaryPly(CUBE, CUBE_STRIPS, true), 'cube-le.ply'), faces);
    expectSameMesh(await parseMesh(binaryPly(CUBE, CUBE_STRIPS, false), 'cube-be.ply'), faces);
    // −1 written into an unsigned int list reads as 2³² − 1: still a separator.
    expectSameMesh(await parseMesh(binaryPly(CUBE, CUBE_STRIPS, true, 'uint'), 'cube-uint.ply'), faces);
    // Closed and consistently wound: every corner's normal points away from the centre.
    CUBE.forEach((corner, v) => {
      const outward = corner.map((x) => x - 0.5);
      const n = faces.normals.subarray(3 * v, 3 * v + 3);
      expect(n[0] * outward[0] + n[1] * outward[1] + n[2] * outward[2]).toBeGreaterThan(0.4);
    });
  });

  it('a strip index outside the vertices names the strip element', async () => {
    await expect(parseMesh(asciiPly(CUBE, [[0, 1, 9]]), 'bad.ply')).rejects.toThrow('bad.ply: tristrips 0 refers to vertex 9, but there are only 8 vertices');
  });
});
