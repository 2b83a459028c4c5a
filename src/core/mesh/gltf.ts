// glTF 2.0 (.gltf JSON with data: URIs or external buffers, and .glb), geometry only.
// three's GLTFLoader needs the DOM (images, fetch) and builds a scene graph, so this reads the
// accessors itself. Vertex order (docs/conventions.md): the vertices of the triangle primitives
// concatenated in document order, meshes[] then primitives[]; indices are offset accordingly.
// Each mesh is placed by the world transform of the first node (in nodes[] order) that uses it;
// a mesh no node uses keeps its local coordinates. Normals transform by the inverse transpose.

import { MeshError } from './MeshError.ts';
import { finishMesh } from './finishMesh.ts';
import type { TriangleMesh } from './TriangleMesh.ts';

export type ResolveResource = (uri: string) => Promise<Uint8Array>;

type Json = any; // untrusted JSON, checked field by field where it is used

const GLB_MAGIC = 0x46546c67; // "glTF" little-endian
const CHUNK_JSON = 0x4e4f534a; // "JSON"
const CHUNK_BIN = 0x004e4942; // "BIN\0"

const COMPONENT_SIZE: Record<number, number> = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE_COMPONENTS: Record<string, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const UNSUPPORTED_EXTENSIONS = ['KHR_draco_mesh_compression', 'EXT_meshopt_compression', 'KHR_meshopt_compression'];

const MODE_TRIANGLES = 4, MODE_STRIP = 5, MODE_FAN = 6;

/** Decodes base64 without Buffer (works in the browser and in Node ≥ 16 through atob). */
function decodeBase64(text: string): Uint8Array {
  const binary = atob(text.replace(/\s+/g, ''));
  const out = new Uint8Array(binary.length);
  for (let k = 0; k < binary.length; k++) out[k] = binary.charCodeAt(k);
  return out;
}

/** Reads the GLB container: the JSON chunk and the optional BIN chunk. */
function readGLB(bytes: Uint8Array, fileName: string): { json: Json; bin?: Uint8Array } {
  if (bytes.byteLength < 20) throw new MeshError(fileName, `truncated: a GLB needs at least 20 bytes, the file has ${bytes.byteLength}`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (view.getUint32(0, true) !== GLB_MAGIC) throw new MeshError(fileName, 'not a GLB file (no "glTF" magic)');
  const version = view.getUint32(4, true);
  if (version !== 2) throw new MeshError(fileName, `GLB version ${version} is not supported (only glTF 2.0)`);
  const length = view.getUint32(8, true);
  if (length > bytes.byteLength) throw new MeshError(fileName, `truncated: the GLB header says ${length} bytes, the file has ${bytes.byteLength}`);
  let offset = 12;
  let json: Json | undefined;
  let bin: Uint8Array | undefined;
  while (offset + 8 <= length) {
    const chunkLength = view.getUint32(offset, true);
    const chunkType = view.getUint32(offset + 4, true);
    const start = offset + 8;
    if (start + chunkLength > length) throw new MeshError(fileName, 'truncated: a GLB chunk runs past the end of the file');
    const chunk = bytes.subarray(start, start + chunkLength);
    if (chunkType === CHUNK_JSON && json === undefined) json = parseJSON(new TextDecoder().decode(chunk), fileName);
    else if (chunkType === CHUNK_BIN && bin === undefined) bin = chunk;
    offset = start + chunkLength + ((4 - (chunkLength % 4)) % 4);
  }
  if (json === undefined) throw new MeshError(fileName, 'GLB has no JSON chunk');
  return { json, bin };
}

function parseJSON(text: string, fileName: string): Json {
  try {
    return JSON.parse(text);
  } catch (err) {
    throw new MeshError(fileName, `not valid glTF JSON (${(err as Error).message})`);
  }
}

type Mat4 = Float64Array; // column-major, as glTF stores it

function identity(): Mat4 {
  const m = new Float64Array(16);
  m[0] = m[5] = m[10] = m[15] = 1;
  return m;
}

function multiply(a: Mat4, b: Mat4): Mat4 {
  const out = new Float64Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[4 * k + r] * b[4 * c + k];
      out[4 * c + r] = s;
    }
  }
  return out;
}

/** A node's local matrix: `matrix`, or T·R·S from translation, rotation [x, y, z, w] and scale. */
function localMatrix(node: Json, fileName: string, index: number): Mat4 {
  const finite = (arr: unknown, n: number, what: string): number[] => {
    if (!Array.isArray(arr) || arr.length !== n || !arr.every((x) => typeof x === 'number' && Number.isFinite(x))) {
      throw new MeshError(fileName, `nodes[${index}].${what}: expected ${n} finite numbers`);
    }
    return arr as number[];
  };
  if (node.matrix !== undefined) return Float64Array.from(finite(node.matrix, 16, 'matrix'));
  const [tx, ty, tz] = node.translation !== undefined ? finite(node.translation, 3, 'translation') : [0, 0, 0];
  const [qx, qy, qz, qw] = node.rotation !== undefined ? finite(node.rotation, 4, 'rotation') : [0, 0, 0, 1];
  const [sx, sy, sz] = node.scale !== undefined ? finite(node.scale, 3, 'scale') : [1, 1, 1];
  // Rotation matrix of a unit quaternion, columns scaled by S, then the translation column.
  const m = new Float64Array(16);
  m[0] = (1 - 2 * (qy * qy + qz * qz)) * sx;
  m[1] = 2 * (qx * qy + qz * qw) * sx;
  m[2] = 2 * (qx * qz - qy * qw) * sx;
  m[4] = 2 * (qx * qy - qz * qw) * sy;
  m[5] = (1 - 2 * (qx * qx + qz * qz)) * sy;
  m[6] = 2 * (qy * qz + qx * qw) * sy;
  m[8] = 2 * (qx * qz + qy * qw) * sz;
  m[9] = 2 * (qy * qz - qx * qw) * sz;
  m[10] = (1 - 2 * (qx * qx + qy * qy)) * sz;
  m[12] = tx;
  m[13] = ty;
  m[14] = tz;
  m[15] = 1;
  return m;
}

/** World matrix of every node that uses each mesh first (nodes[] order); undefined if none. */
function meshWorldMatrices(json: Json, fileName: string): (Mat4 | undefined)[] {
  const nodes: Json[] = Array.isArray(json.nodes) ? json.nodes : [];
  const parent = new Int32Array(nodes.length).fill(-1);
  nodes.forEach((node, i) => {
    for (const child of Array.isArray(node?.children) ? node.children : []) {
      if (!Number.isInteger(child) || child < 0 || child >= nodes.length) throw new MeshError(fileName, `nodes[${i}].children: bad node index ${child}`);
      parent[child] = i;
    }
  });
  const world = (i: number): Mat4 => {
    let m = localMatrix(nodes[i], fileName, i);
    const seen = new Set([i]);
    for (let p = parent[i]; p >= 0; p = parent[p]) {
      if (seen.has(p)) throw new MeshError(fileName, `nodes[${i}]: the node hierarchy has a cycle`);
      seen.add(p);
      m = multiply(localMatrix(nodes[p], fileName, p), m);
    }
    return m;
  };
  const meshCount = Array.isArray(json.meshes) ? json.meshes.length : 0;
  const result: (Mat4 | undefined)[] = new Array(meshCount).fill(undefined);
  nodes.forEach((node, i) => {
    const m = node?.mesh;
    if (m === undefined) return;
    if (!Number.isInteger(m) || m < 0 || m >= meshCount) throw new MeshError(fileName, `nodes[${i}].mesh: bad mesh index ${m}`);
    if (result[m] === undefined) result[m] = world(i);
  });
  return result;
}

/** Inverse transpose of the upper 3×3 of a column-major 4×4, as a row-major 3×3. */
function normalMatrix(m: Mat4): { n: Float64Array; det: number } {
  const a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
  // Rows of M (row-major): [a b c; d e f; g h i]. inverse-transpose = cofactor matrix / det.
  const det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  const n = Float64Array.of(
    e * i - f * h, f * g - d * i, d * h - e * g,
    c * h - b * i, a * i - c * g, b * g - a * h,
    b * f - c * e, c * d - a * f, a * e - b * d,
  );
  for (let k = 0; k < 9; k++) n[k] /= det;
  return { n, det };
}

class GltfReader {
  private readonly buffers: (Uint8Array | undefined)[] = [];

  constructor(
    private readonly json: Json,
    private readonly fileName: string,
  ) {}

  fail(reason: string): never {
    throw new MeshError(this.fileName, reason);
  }

  async loadBuffers(bin: Uint8Array | undefined, resolve: ResolveResource | undefined): Promise<void> {
    const buffers: Json[] = Array.isArray(this.json.buffers) ? this.json.buffers : [];
    for (let b = 0; b < buffers.length; b++) {
      const buffer = buffers[b];
      const uri = buffer?.uri;
      let data: Uint8Array;
      if (uri === undefined) {
        if (b !== 0 || !bin) this.fail(`buffers[${b}] has no uri and there is no GLB binary chunk`);
        data = bin;
      } else if (typeof uri !== 'string') {
        this.fail(`buffers[${b}].uri: expected a string`);
      } else if (uri.startsWith('data:')) {
        const comma = uri.indexOf(',');
        if (comma < 0 || !uri.slice(0, comma).endsWith(';base64')) this.fail(`buffers[${b}]: only base64 data: URIs are supported`);
        try {
          data = decodeBase64(uri.slice(comma + 1));
        } catch {
          this.fail(`buffers[${b}]: the data: URI is not valid base64`);
        }
      } else {
        if (!resolve) this.fail(`buffers[${b}] refers to the external file "${uri}", which cannot be read here (open the .glb, or the .gltf with its files)`);
        try {
          data = await resolve(decodeURIComponent(uri));
        } catch (err) {
          this.fail(`buffers[${b}]: cannot read "${uri}" (${(err as Error).message})`);
        }
      }
      const byteLength = buffer.byteLength;
      if (typeof byteLength === 'number' && data.byteLength < byteLength) {
        this.fail(`truncated: buffers[${b}] should have ${byteLength} bytes, it has ${data.byteLength}`);
      }
      this.buffers.push(data);
    }
  }

  /** Reads an accessor as doubles, `components` per element; integer types dequantised if normalized. */
  readAccessor(index: unknown, what: string, allowed: readonly number[]): { data: Float64Array; count: number; components: number } {
    const accessors: Json[] = Array.isArray(this.json.accessors) ? this.json.accessors : [];
    if (!Number.isInteger(index) || (index as number) < 0 || (index as number) >= accessors.length) this.fail(`${what}: bad accessor index ${index}`);
    const a = accessors[index as number];
    const where = `accessors[${index}] (${what})`;
    const components = TYPE_COMPONENTS[a?.type];
    if (!components || !COMPONENT_SIZE[a?.componentType]) this.fail(`${where}: bad type ${a?.type} / componentType ${a?.componentType}`);
    if (!allowed.includes(a.componentType)) this.fail(`${where}: componentType ${a.componentType} is not allowed here`);
    const count = a.count;
    if (!Number.isInteger(count) || count < 0) this.fail(`${where}: bad count ${count}`);
    const data = new Float64Array(count * components);
    if (a.bufferView !== undefined) {
      this.readElements(a.bufferView, a.byteOffset ?? 0, count, components, a.componentType, a.normalized === true, where, (k, c, v) => {
        data[k * components + c] = v;
      });
    }
    if (a.sparse) {
      // Sparse accessors: the listed elements replace those of the base (all zeros without a bufferView).
      const s = a.sparse;
      const n = s.count;
      if (!Number.isInteger(n) || n < 0) this.fail(`${where}: bad sparse count ${n}`);
      const at = new Float64Array(n);
      this.readElements(s.indices?.bufferView, s.indices?.byteOffset ?? 0, n, 1, s.indices?.componentType, false, `${where} sparse indices`, (k, _c, v) => {
        if (v >= count) this.fail(`${where}: sparse index ${v} is out of range`);
        at[k] = v;
      });
      this.readElements(s.values?.bufferView, s.values?.byteOffset ?? 0, n, components, a.componentType, a.normalized === true, `${where} sparse values`, (k, c, v) => {
        data[at[k] * components + c] = v;
      });
    }
    return { data, count, components };
  }

  /** Reads `count` elements of `components` values from a buffer view, honouring byteStride. */
  private readElements(
    viewIndex: unknown, byteOffset: number, count: number, components: number, componentType: number,
    normalized: boolean, label: string, into: (k: number, c: number, v: number) => void,
  ): void {
    const views: Json[] = Array.isArray(this.json.bufferViews) ? this.json.bufferViews : [];
    if (!Number.isInteger(viewIndex) || (viewIndex as number) < 0 || (viewIndex as number) >= views.length) this.fail(`${label}: bad bufferView index ${viewIndex}`);
    const csize = COMPONENT_SIZE[componentType];
    if (!csize) this.fail(`${label}: bad componentType ${componentType}`);
    const bv = views[viewIndex as number];
    const buffer = this.buffers[bv.buffer];
    if (!buffer) this.fail(`bufferViews[${viewIndex}]: bad buffer index ${bv.buffer}`);
    const viewStart = bv.byteOffset ?? 0;
    const viewLength = bv.byteLength;
    if (!Number.isInteger(viewLength) || viewStart + viewLength > buffer.byteLength) {
      this.fail(`truncated: bufferViews[${viewIndex}] runs past the end of buffers[${bv.buffer}]`);
    }
    const element = components * csize;
    const stride = bv.byteStride ?? element;
    if (count > 0 && byteOffset + stride * (count - 1) + element > viewLength) this.fail(`truncated: ${label} runs past the end of bufferViews[${viewIndex}]`);
    const view = new DataView(buffer.buffer, buffer.byteOffset + viewStart, viewLength);
    for (let k = 0; k < count; k++) {
      for (let c = 0; c < components; c++) {
        const o = byteOffset + stride * k + csize * c;
        let v: number;
        // Normalized integers map to [0, 1] or [−1, 1] (glTF 2.0 spec, accessor "normalized").
        switch (componentType) {
          case 5120: v = view.getInt8(o); if (normalized) v = Math.max(v / 127, -1); break;
          case 5121: v = view.getUint8(o); if (normalized) v /= 255; break;
          case 5122: v = view.getInt16(o, true); if (normalized) v = Math.max(v / 32767, -1); break;
          case 5123: v = view.getUint16(o, true); if (normalized) v /= 65535; break;
          case 5125: v = view.getUint32(o, true); break;
          default: v = view.getFloat32(o, true);
        }
        into(k, c, v);
      }
    }
  }
}

/** Parses a glTF 2.0 JSON document (with its GLB binary chunk, if any) into one TriangleMesh. */
export async function parseGLTFDocument(
  json: Json,
  fileName: string,
  bin?: Uint8Array,
  resolve?: ResolveResource,
): Promise<TriangleMesh> {
  if (typeof json !== 'object' || json === null || Array.isArray(json)) throw new MeshError(fileName, 'not a glTF document (the JSON is not an object)');
  const version = json.asset?.version;
  if (typeof version !== 'string') throw new MeshError(fileName, 'not a glTF document (no asset.version)');
  if (!version.startsWith('2.')) throw new MeshError(fileName, `glTF version ${version} is not supported (only 2.x)`);
  for (const ext of Array.isArray(json.extensionsRequired) ? json.extensionsRequired : []) {
    if (UNSUPPORTED_EXTENSIONS.includes(ext)) throw new MeshError(fileName, `uses ${ext} (compressed geometry), which is not supported; export without compression`);
  }
  const reader = new GltfReader(json, fileName);
  await reader.loadBuffers(bin, resolve);
  const worlds = meshWorldMatrices(json, fileName);

  const positions: number[] = [];
  const normals: number[] = [];
  const indices: number[] = [];
  let anyNormals = false;
  let skipped = 0;
  const meshes: Json[] = Array.isArray(json.meshes) ? json.meshes : [];
  for (let m = 0; m < meshes.length; m++) {
    const primitives: Json[] = Array.isArray(meshes[m]?.primitives) ? meshes[m].primitives : [];
    const world = worlds[m];
    const nm = world ? normalMatrix(world) : undefined;
    const mirrored = nm !== undefined && nm.det < 0;
    for (let p = 0; p < primitives.length; p++) {
      const prim = primitives[p];
      const what = `meshes[${m}].primitives[${p}]`;
      const mode = prim.mode ?? MODE_TRIANGLES;
      if (mode !== MODE_TRIANGLES && mode !== MODE_STRIP && mode !== MODE_FAN) { skipped++; continue; }
      if (prim.attributes?.POSITION === undefined) throw new MeshError(fileName, `${what} has no POSITION attribute`);
      const pos = reader.readAccessor(prim.attributes.POSITION, `${what} POSITION`, [5120, 5121, 5122, 5123, 5126]);
      if (pos.components !== 3) throw new MeshError(fileName, `${what} POSITION must be VEC3`);
      const base = positions.length / 3;
      for (let v = 0; v < pos.count; v++) {
        let x = pos.data[3 * v], y = pos.data[3 * v + 1], z = pos.data[3 * v + 2];
        if (world) {
          const w = world;
          [x, y, z] = [w[0] * x + w[4] * y + w[8] * z + w[12], w[1] * x + w[5] * y + w[9] * z + w[13], w[2] * x + w[6] * y + w[10] * z + w[14]];
        }
        positions.push(x, y, z);
      }
      if (prim.attributes.NORMAL !== undefined) {
        const nor = reader.readAccessor(prim.attributes.NORMAL, `${what} NORMAL`, [5120, 5122, 5126]);
        if (nor.components !== 3 || nor.count !== pos.count) throw new MeshError(fileName, `${what} NORMAL must be VEC3 with one entry per vertex`);
        anyNormals = true;
        for (let v = 0; v < nor.count; v++) {
          let x = nor.data[3 * v], y = nor.data[3 * v + 1], z = nor.data[3 * v + 2];
          if (nm) {
            const n = nm.n;
            [x, y, z] = [n[0] * x + n[1] * y + n[2] * z, n[3] * x + n[4] * y + n[5] * z, n[6] * x + n[7] * y + n[8] * z];
          }
          normals.push(x, y, z);
        }
      } else {
        for (let v = 0; v < pos.count; v++) normals.push(0, 0, 0); // computed later
      }
      let local: ArrayLike<number>;
      if (prim.indices !== undefined) {
        const idx = reader.readAccessor(prim.indices, `${what} indices`, [5121, 5123, 5125]);
        if (idx.components !== 1) throw new MeshError(fileName, `${what} indices must be SCALAR`);
        local = idx.data;
      } else {
        local = Array.from({ length: pos.count }, (_, k) => k);
      }
      for (let k = 0; k < local.length; k++) {
        if (local[k] >= pos.count) throw new MeshError(fileName, `${what}: index ${local[k]} is out of range (the primitive has ${pos.count} vertices)`);
      }
      // Triangles of the primitive in its own order; strips alternate winding, fans share corner 0.
      const emit = (a: number, b: number, c: number) => {
        if (mirrored) indices.push(base + a, base + c, base + b); // a mirroring transform flips winding
        else indices.push(base + a, base + b, base + c);
      };
      if (mode === MODE_TRIANGLES) {
        if (local.length % 3 !== 0) throw new MeshError(fileName, `${what}: ${local.length} indices is not a whole number of triangles`);
        for (let k = 0; k < local.length; k += 3) emit(local[k], local[k + 1], local[k + 2]);
      } else if (mode === MODE_STRIP) {
        for (let k = 0; k + 2 < local.length; k++) {
          if (k % 2 === 0) emit(local[k], local[k + 1], local[k + 2]);
          else emit(local[k + 1], local[k], local[k + 2]);
        }
      } else {
        for (let k = 1; k + 1 < local.length; k++) emit(local[0], local[k], local[k + 1]);
      }
    }
  }
  if (indices.length === 0) {
    throw new MeshError(fileName, skipped > 0 ? 'glTF has only point or line primitives, no triangles' : 'glTF has no mesh primitives');
  }
  const positionArray = new Float32Array(positions);
  const indexArray = new Uint32Array(indices);
  return finishMesh(fileName, positionArray, indexArray, anyNormals ? new Float32Array(normals) : undefined);
}

/** A .gltf (JSON text) file; external buffers are read through `resolve`. */
export async function parseGLTF(bytes: Uint8Array, fileName = 'mesh.gltf', resolve?: ResolveResource): Promise<TriangleMesh> {
  const json = parseJSON(new TextDecoder().decode(bytes), fileName);
  return parseGLTFDocument(json, fileName, undefined, resolve);
}

/** A .glb (binary glTF) file. */
export async function parseGLB(bytes: Uint8Array, fileName = 'mesh.glb', resolve?: ResolveResource): Promise<TriangleMesh> {
  const { json, bin } = readGLB(bytes, fileName);
  return parseGLTFDocument(json, fileName, bin, resolve);
}

export function looksLikeGLB(bytes: Uint8Array): boolean {
  return bytes.byteLength >= 4 && new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(0, true) === GLB_MAGIC;
}
