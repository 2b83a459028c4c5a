// glTF 2.0 and GLB: primitives concatenated in document order, node transforms applied (checked
// against three.js's Matrix4/Matrix3 as an independent oracle), the same document read from
// .gltf (data: URI), .gltf + external .bin and .glb gives the same mesh.

import { describe, expect, it } from 'vitest';
import { Matrix3, Matrix4, Quaternion, Vector3 } from 'three';
import { parseMesh } from '../src/core/mesh/parseMesh.ts';
import { MeshError } from '../src/core/mesh/MeshError.ts';

/** Accumulates typed data into one little-endian buffer with 4-byte-aligned views. */
class BufferBuilder {
  private parts: Uint8Array[] = [];
  private length = 0;
  views: object[] = [];
  accessors: object[] = [];

  add(data: Float32Array | Uint16Array | Uint8Array, accessor: Record<string, unknown>): number {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    this.views.push({ buffer: 0, byteOffset: this.length, byteLength: bytes.length });
    this.parts.push(bytes);
    this.length += bytes.length;
    const pad = (4 - (this.length % 4)) % 4;
    if (pad) { this.parts.push(new Uint8Array(pad)); this.length += pad; }
    this.accessors.push({ bufferView: this.views.length - 1, ...accessor });
    return this.accessors.length - 1;
  }

  bytes(): Uint8Array {
    const out = new Uint8Array(this.length);
    let o = 0;
    for (const p of this.parts) { out.set(p, o); o += p.length; }
    return out;
  }
}

const FLOAT = 5126, USHORT = 5123, UBYTE = 5121;

// Mesh 0: primitive A (indexed triangle + an unused 4th vertex), primitive B (non-indexed, two
// triangles, with normals), primitive C (lines: skipped). Mesh 1: one triangle, used by no node.
const A_POS = [0, 0, 0, 1, 0, 0, 0, 1, 0, 7, 7, 7];
const A_IDX = [0, 1, 2];
const B_POS = [0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1];
const B_NOR = [1, 1, 0, 1, 1, 0, 1, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1].map((x, k, a) => x / Math.hypot(a[k - (k % 3)], a[k - (k % 3) + 1], a[k - (k % 3) + 2]));
const C_POS = [5, 5, 5, 6, 6, 6];
const M1_POS = [0, 0, 0, 0, 0, 2, 2, 0, 0];

const PARENT_T = [10, 0, 0];
const CHILD_R = new Quaternion().setFromAxisAngle(new Vector3(0, 1, 0), Math.PI / 2);
const CHILD_S = [2, 1, 1];

function document(): { json: Record<string, unknown>; bin: Uint8Array } {
  const b = new BufferBuilder();
  const aPos = b.add(new Float32Array(A_POS), { componentType: FLOAT, count: 4, type: 'VEC3' });
  const aIdx = b.add(new Uint16Array(A_IDX), { componentType: USHORT, count: 3, type: 'SCALAR' });
  const bPos = b.add(new Float32Array(B_POS), { componentType: FLOAT, count: 6, type: 'VEC3' });
  const bNor = b.add(new Float32Array(B_NOR), { componentType: FLOAT, count: 6, type: 'VEC3' });
  const cPos = b.add(new Float32Array(C_POS), { componentType: FLOAT, count: 2, type: 'VEC3' });
  const m1Pos = b.add(new Float32Array(M1_POS), { componentType: FLOAT, count: 3, type: 'VEC3' });
  const bin = b.bytes();
  const json = {
    asset: { version: '2.0' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [
      { name: 'parent', translation: PARENT_T, children: [1] },
      { name: 'child', mesh: 0, rotation: CHILD_R.toArray(), scale: CHILD_S },
      { name: 'second instance (ignored)', mesh: 0, translation: [100, 0, 0] },
    ],
    meshes: [
      { primitives: [
        { attributes: { POSITION: aPos }, indices: aIdx },
        { attributes: { POSITION: bPos, NORMAL: bNor }, mode: 4 },
        { attributes: { POSITION: cPos }, mode: 1 },
      ] },
      { primitives: [{ attributes: { POSITION: m1Pos } }] },
    ],
    buffers: [{ byteLength: bin.length }],
    bufferViews: b.views,
    accessors: b.accessors,
  };
  return { json, bin };
}

function base64(bytes: Uint8Array): string {
  let s = '';
  for (const byte of bytes) s += String.fromCharCode(byte);
  return btoa(s);
}

function gltfWithDataUri(): Uint8Array {
  const { json, bin } = document();
  (json.buffers as Record<string, unknown>[])[0].uri = `data:application/octet-stream;base64,${base64(bin)}`;
  return new TextEncoder().encode(JSON.stringify(json));
}

function glb(json: Record<string, unknown>, bin: Uint8Array): Uint8Array {
  let jsonBytes = new TextEncoder().encode(JSON.stringify(json));
  const jsonPad = (4 - (jsonBytes.length % 4)) % 4;
  jsonBytes = Uint8Array.from([...jsonBytes, ...new Array(jsonPad).fill(0x20)]);
  const total = 12 + 8 + jsonBytes.length + 8 + bin.length;
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonBytes.length, true);
  view.setUint32(16, 0x4e4f534a, true);
  out.set(jsonBytes, 20);
  view.setUint32(20 + jsonBytes.length, bin.length, true);
  view.setUint32(24 + jsonBytes.length, 0x004e4942, true);
  out.set(bin, 28 + jsonBytes.length);
  return out;
}

function expectClose(actual: ArrayLike<number>, expected: ArrayLike<number>, digits = 5) {
  expect(actual.length).toBe(expected.length);
  for (let k = 0; k < expected.length; k++) expect(actual[k]).toBeCloseTo(expected[k], digits);
}

describe('glTF 2.0', () => {
  it('concatenates triangle primitives in document order with the first node\'s world transform', async () => {
    const mesh = await parseMesh(gltfWithDataUri(), 'scene.gltf');
    // Vertices: A (4), B (6), then mesh 1 (3); the line primitive C contributes nothing.
    expect(mesh.positions.length / 3).toBe(13);
    expect(Array.from(mesh.indices)).toEqual([0, 1, 2, 4, 5, 6, 7, 8, 9, 10, 11, 12]);

    const world = new Matrix4().makeTranslation(PARENT_T[0], PARENT_T[1], PARENT_T[2])
      .multiply(new Matrix4().compose(new Vector3(), CHILD_R, new Vector3(...CHILD_S)));
    const expected: number[] = [];
    const local = [...A_POS, ...B_POS];
    for (let v = 0; v < local.length; v += 3) expected.push(...new Vector3(local[v], local[v + 1], local[v + 2]).applyMatrix4(world).toArray());
    expected.push(...M1_POS); // used by no node: local coordinates
    expectClose(mesh.positions, expected);

    // B's file normals go through the inverse transpose; A's and mesh 1's are computed.
    const normalMatrix = new Matrix3().getNormalMatrix(world);
    for (let v = 0; v < 6; v++) {
      const n = new Vector3(B_NOR[3 * v], B_NOR[3 * v + 1], B_NOR[3 * v + 2]).applyMatrix3(normalMatrix).normalize();
      expectClose(mesh.normals.subarray(3 * (4 + v), 3 * (5 + v)), n.toArray());
    }
    const aNormal = new Vector3(0, 0, 1).applyMatrix3(normalMatrix).normalize();
    for (let v = 0; v < 3; v++) expectClose(mesh.normals.subarray(3 * v, 3 * v + 3), aNormal.toArray());
    expect(Array.from(mesh.normals.subarray(9, 12))).toEqual([0, 0, 0]); // A's unused vertex
    expectClose(mesh.normals.subarray(30, 33), [0, 1, 0]); // mesh 1: (0,0,2)−(0,0,0) × (2,0,0)−(0,0,0)
  });

  it('reads the same mesh from .gltf with an external buffer and from .glb', async () => {
    const reference = await parseMesh(gltfWithDataUri(), 'scene.gltf');
    const { json, bin } = document();
    (json.buffers as Record<string, unknown>[])[0].uri = 'scene%20data.bin';
    const requested: string[] = [];
    const external = await parseMesh(new TextEncoder().encode(JSON.stringify(json)), 'scene.GLTF', async (uri) => {
      requested.push(uri);
      return bin;
    });
    expect(requested).toEqual(['scene data.bin']);
    const fromGlb = await parseMesh(glb(document().json, bin), 'scene.glb');
    for (const mesh of [external, fromGlb]) {
      expect(Array.from(mesh.positions)).toEqual(Array.from(reference.positions));
      expect(Array.from(mesh.indices)).toEqual(Array.from(reference.indices));
      expect(Array.from(mesh.normals)).toEqual(Array.from(reference.normals));
    }
  });

  it('dequantises normalized integer positions and flips winding under a mirroring node', async () => {
    const b = new BufferBuilder();
    const pos = b.add(Uint8Array.from([0, 0, 0, 0, 255, 0, 0, 0, 0, 0, 51, 0]), { componentType: UBYTE, normalized: true, count: 3, type: 'VEC3', byteOffset: 0 });
    // A 4-byte stride: x, y, z and one padding byte per vertex.
    (b.views[0] as Record<string, unknown>).byteStride = 4;
    const bin = b.bytes();
    const json = {
      asset: { version: '2.0' },
      nodes: [{ mesh: 0, scale: [-1, 1, 1] }],
      meshes: [{ primitives: [{ attributes: { POSITION: pos } }] }],
      buffers: [{ byteLength: bin.length }],
      bufferViews: b.views,
      accessors: b.accessors,
    };
    const mesh = await parseMesh(glb(json, bin), 'q.glb');
    expectClose(mesh.positions, [0, 0, 0, -1, 0, 0, 0, 0, 0.2], 6);
    expect(Array.from(mesh.indices)).toEqual([0, 2, 1]);
    // The file's triangle faces −Y; mirroring x keeps that side, which only the flipped winding gives.
    expectClose(mesh.normals.subarray(0, 3), [0, -1, 0]);
  });

  it('rejects a document whose only primitives are lines, and out-of-range indices', async () => {
    const { json, bin } = document();
    const meshes = json.meshes as { primitives: Record<string, unknown>[] }[];
    const linesOnly = { ...json, meshes: [{ primitives: [meshes[0].primitives[2]] }], nodes: [] };
    await expect(parseMesh(glb(linesOnly, bin), 'lines.glb')).rejects.toThrow(/lines.glb: .*only point or line primitives/);
    const badIndex = structuredClone(json);
    ((badIndex.accessors as Record<string, unknown>[])[1]).count = 3;
    const idxView = (badIndex.bufferViews as Record<string, number>[])[1];
    const patched = bin.slice();
    new DataView(patched.buffer).setUint16(idxView.byteOffset + 2, 9, true);
    await expect(parseMesh(glb(badIndex, patched), 'idx.glb')).rejects.toThrow(MeshError);
    await expect(parseMesh(glb(badIndex, patched), 'idx.glb')).rejects.toThrow(/index 9 is out of range/);
  });

  it('rejects Draco-compressed files with a clear reason', async () => {
    const json = { asset: { version: '2.0' }, extensionsRequired: ['KHR_draco_mesh_compression'], meshes: [] };
    await expect(parseMesh(new TextEncoder().encode(JSON.stringify(json)), 'd.gltf')).rejects.toThrow(/Draco.*not supported/i);
  });
});
