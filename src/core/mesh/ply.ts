// Stanford PLY (ASCII, binary little- and big-endian), read by our own code rather than three's
// PLYLoader so that src/core stays free of three.js and errors name the file and the element.
// Vertex i is the i-th instance of the `vertex` element; faces (`vertex_indices` or
// `vertex_index` lists of any length) are fanned into triangles and triangle strips (`tristrips`
// elements, strips separated by −1) unrolled, all in file order; every other element and property
// is read past and ignored. Nothing is allocated for more elements than the bytes after the
// header can hold, so a header claiming 2³¹ vertices is a "truncated" error, not an out-of-memory.

import { MeshError } from './MeshError.ts';
import { finishMesh } from './finishMesh.ts';
import { unrollTriangleStrips } from './triangleStrips.ts';
import type { TriangleMesh } from './TriangleMesh.ts';

type ScalarType = 'int8' | 'uint8' | 'int16' | 'uint16' | 'int32' | 'uint32' | 'float32' | 'float64';

const TYPE_ALIASES: Record<string, ScalarType> = {
  char: 'int8', int8: 'int8', uchar: 'uint8', uint8: 'uint8',
  short: 'int16', int16: 'int16', ushort: 'uint16', uint16: 'uint16',
  int: 'int32', int32: 'int32', uint: 'uint32', uint32: 'uint32',
  float: 'float32', float32: 'float32', double: 'float64', float64: 'float64',
};

/** The scalar type a header word names; own keys only, so "constructor" is no type. */
function scalarType(word: string | undefined): ScalarType | undefined {
  return word !== undefined && Object.hasOwn(TYPE_ALIASES, word) ? TYPE_ALIASES[word] : undefined;
}

const TYPE_SIZE: Record<ScalarType, number> = {
  int8: 1, uint8: 1, int16: 2, uint16: 2, int32: 4, uint32: 4, float32: 4, float64: 8,
};

interface PlyProperty {
  name: string;
  type: ScalarType;
  /** For list properties: the type of the item count. */
  countType?: ScalarType;
}

interface PlyElement {
  name: string;
  count: number;
  properties: PlyProperty[];
}

interface PlyHeader {
  format: 'ascii' | 'binary_little_endian' | 'binary_big_endian';
  elements: PlyElement[];
  /** Byte offset of the first byte after `end_header` and its line break. */
  bodyOffset: number;
}

/** Reads the ASCII header; the body starts right after the `end_header` line. */
function readHeader(bytes: Uint8Array, fileName: string): PlyHeader {
  // The header is ASCII and short; find "end_header" followed by a line break.
  const limit = Math.min(bytes.length, 1 << 16);
  let headerText = '';
  for (let k = 0; k < limit; k++) headerText += String.fromCharCode(bytes[k]);
  const match = /end_header[ \t]*(\r\n|\n|\r)/.exec(headerText);
  if (!headerText.startsWith('ply')) throw new MeshError(fileName, 'not a PLY file (it does not start with "ply")');
  if (!match) throw new MeshError(fileName, 'PLY header has no "end_header" line');
  const bodyOffset = match.index + match[0].length;
  const lines = headerText.slice(0, match.index).split(/\r\n|\n|\r/);
  let format: PlyHeader['format'] | undefined;
  const elements: PlyElement[] = [];
  for (let lineNo = 1; lineNo < lines.length; lineNo++) {
    const words = lines[lineNo].trim().split(/\s+/);
    const where = `PLY header line ${lineNo + 1}`;
    switch (words[0]) {
      case '':
      case 'comment':
      case 'obj_info':
        break;
      case 'format':
        if (words[1] !== 'ascii' && words[1] !== 'binary_little_endian' && words[1] !== 'binary_big_endian') {
          throw new MeshError(fileName, `${where}: unknown format "${words[1]}"`);
        }
        format = words[1];
        break;
      case 'element': {
        const count = Number(words[2]);
        if (!words[1] || !Number.isInteger(count) || count < 0) throw new MeshError(fileName, `${where}: bad element line "${lines[lineNo].trim()}"`);
        elements.push({ name: words[1], count, properties: [] });
        break;
      }
      case 'property': {
        const element = elements[elements.length - 1];
        if (!element) throw new MeshError(fileName, `${where}: a property before any element`);
        if (words[1] === 'list') {
          const countType = scalarType(words[2]), type = scalarType(words[3]);
          if (!countType || !type || !words[4]) throw new MeshError(fileName, `${where}: bad list property "${lines[lineNo].trim()}"`);
          if (countType === 'float32' || countType === 'float64') throw new MeshError(fileName, `${where}: a list count must be an integer type`);
          element.properties.push({ name: words[4], type, countType });
        } else {
          const type = scalarType(words[1]);
          if (!type || !words[2]) throw new MeshError(fileName, `${where}: bad property "${lines[lineNo].trim()}"`);
          element.properties.push({ name: words[2], type });
        }
        break;
      }
      default:
        throw new MeshError(fileName, `${where}: unknown keyword "${words[0]}"`);
    }
  }
  if (!format) throw new MeshError(fileName, 'PLY header has no "format" line');
  return { format, elements, bodyOffset };
}

/** A cursor over the body that yields one scalar at a time, whatever the encoding. */
interface ScalarReader {
  read(type: ScalarType, what: string): number;
  /** What is left to read: bytes (binary) or number tokens (ASCII). */
  remaining(): number;
}

/**
 * The least an instance of `element` can take in the body: in binary its scalars and list counts
 * (lists may be empty), in ASCII one token for each property. Used to refuse counts the file
 * cannot hold before allocating for them.
 */
function minimumSize(element: PlyElement, binary: boolean): number {
  if (!binary) return element.properties.length;
  let size = 0;
  for (const p of element.properties) size += TYPE_SIZE[p.countType ?? p.type];
  return size;
}

function binaryReader(bytes: Uint8Array, offset: number, littleEndian: boolean, fileName: string): ScalarReader {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let pos = offset;
  return {
    read(type, what) {
      const size = TYPE_SIZE[type];
      if (pos + size > bytes.byteLength) throw new MeshError(fileName, `truncated: the file ends inside ${what}`);
      let value: number;
      switch (type) {
        case 'int8': value = view.getInt8(pos); break;
        case 'uint8': value = view.getUint8(pos); break;
        case 'int16': value = view.getInt16(pos, littleEndian); break;
        case 'uint16': value = view.getUint16(pos, littleEndian); break;
        case 'int32': value = view.getInt32(pos, littleEndian); break;
        case 'uint32': value = view.getUint32(pos, littleEndian); break;
        case 'float32': value = view.getFloat32(pos, littleEndian); break;
        case 'float64': value = view.getFloat64(pos, littleEndian); break;
      }
      pos += size;
      return value;
    },
    remaining: () => bytes.byteLength - pos,
  };
}

function asciiReader(bytes: Uint8Array, offset: number, fileName: string): ScalarReader {
  const text = new TextDecoder('latin1').decode(bytes.subarray(offset));
  const tokens = text.split(/\s+/).filter((t) => t.length > 0);
  let next = 0;
  return {
    read(type, what) {
      if (next >= tokens.length) throw new MeshError(fileName, `truncated: the file ends inside ${what}`);
      const token = tokens[next++];
      const value = Number(token);
      if (Number.isNaN(value) && !/^[-+]?nan$/i.test(token)) throw new MeshError(fileName, `${what}: "${token}" is not a number`);
      if (type !== 'float32' && type !== 'float64' && !Number.isInteger(value)) {
        throw new MeshError(fileName, `${what}: "${token}" is not an integer`);
      }
      return value;
    },
    remaining: () => tokens.length - next,
  };
}

/** Reads one list property's items (the count first), or skips them when `into` is omitted. */
function readList(reader: ScalarReader, prop: PlyProperty, what: string, into?: number[]): number {
  const n = reader.read(prop.countType!, what);
  for (let k = 0; k < n; k++) {
    const value = reader.read(prop.type, what);
    into?.push(value);
  }
  return n;
}

export function parsePLY(bytes: Uint8Array, fileName = 'mesh.ply'): TriangleMesh {
  const header = readHeader(bytes, fileName);
  const reader = header.format === 'ascii'
    ? asciiReader(bytes, header.bodyOffset, fileName)
    : binaryReader(bytes, header.bodyOffset, header.format === 'binary_little_endian', fileName);

  const binary = header.format !== 'ascii';
  let positions: Float32Array | undefined;
  let normals: Float32Array | undefined;
  const triangles: number[] = [];
  let sawFaces = false;
  const vertexTotal = header.elements.find((e) => e.name === 'vertex')?.count ?? 0;
  const checkIndex = (i: number, what: string): number => {
    if (!Number.isInteger(i) || i < 0 || i >= vertexTotal) throw new MeshError(fileName, `${what} refers to vertex ${i}, but there are only ${vertexTotal} vertices`);
    return i;
  };
  const indexList = (element: PlyElement): number => {
    const slot = element.properties.findIndex((p) => p.countType && (p.name === 'vertex_indices' || p.name === 'vertex_index'));
    if (slot < 0) throw new MeshError(fileName, `PLY "${element.name}" element has no vertex_indices list`);
    return slot;
  };

  for (const element of header.elements) {
    const props = element.properties;
    // An instance with no properties takes no bytes: nothing to read however many there are.
    if (props.length === 0 && element.name !== 'vertex') continue;
    // Fewer bytes than the count needs: read (without storing) up to the end, which names the
    // element where the file runs out, instead of allocating for a count that is not there.
    const fits = element.count * minimumSize(element, binary) <= reader.remaining();
    if (element.name === 'vertex') {
      if (positions) throw new MeshError(fileName, 'PLY has two "vertex" elements');
      const slot = (name: string) => props.findIndex((p) => p.name === name && !p.countType);
      const px = slot('x'), py = slot('y'), pz = slot('z');
      if (px < 0 || py < 0 || pz < 0) throw new MeshError(fileName, 'PLY "vertex" element lacks x, y and z properties');
      const nx = slot('nx'), ny = slot('ny'), nz = slot('nz');
      const hasNormals = nx >= 0 && ny >= 0 && nz >= 0;
      const store = fits ? element.count : 0;
      positions = new Float32Array(3 * store);
      if (hasNormals) normals = new Float32Array(3 * store);
      const values = new Float64Array(props.length);
      for (let v = 0; v < element.count; v++) {
        for (let p = 0; p < props.length; p++) {
          const prop = props[p];
          const what = `vertex ${v}`;
          if (prop.countType) readList(reader, prop, what);
          else values[p] = reader.read(prop.type, what);
        }
        if (v >= store) continue;
        positions[3 * v] = values[px];
        positions[3 * v + 1] = values[py];
        positions[3 * v + 2] = values[pz];
        if (normals) {
          normals[3 * v] = values[nx];
          normals[3 * v + 1] = values[ny];
          normals[3 * v + 2] = values[nz];
        }
      }
    } else if (element.name === 'face') {
      const listSlot = indexList(element);
      sawFaces = true;
      for (let f = 0; f < element.count; f++) {
        const what = `face ${f}`;
        for (let p = 0; p < props.length; p++) {
          const prop = props[p];
          if (!prop.countType) { reader.read(prop.type, what); continue; }
          if (p !== listSlot) { readList(reader, prop, what); continue; }
          const n = reader.read(prop.countType, what);
          if (n < 3) throw new MeshError(fileName, `face ${f} has ${n} vertices (a face needs at least 3)`);
          const first = checkIndex(reader.read(prop.type, what), what);
          let previous = checkIndex(reader.read(prop.type, what), what);
          for (let k = 2; k < n; k++) {
            const current = checkIndex(reader.read(prop.type, what), what);
            triangles.push(first, previous, current);
            previous = current;
          }
        }
      }
    } else if (element.name === 'tristrips') {
      const listSlot = indexList(element);
      sawFaces = true;
      const strip: number[] = [];
      for (let t = 0; t < element.count; t++) {
        const what = `tristrips ${t}`;
        for (let p = 0; p < props.length; p++) {
          const prop = props[p];
          if (!prop.countType) { reader.read(prop.type, what); continue; }
          if (p !== listSlot) { readList(reader, prop, what); continue; }
          strip.length = 0;
          readList(reader, prop, what, strip);
          // −1 separates strips; written as an unsigned int it reads as 2³² − 1.
          const separator = (i: number) => i === -1 || (prop.type === 'uint32' && i === 0xffffffff);
          for (const i of strip) if (!separator(i)) checkIndex(i, what);
          unrollTriangleStrips(strip, separator, triangles);
        }
      }
    } else {
      // Skip an element we do not use (edges, materials, …) property by property.
      for (let e = 0; e < element.count; e++) {
        const what = `element "${element.name}" ${e}`;
        for (const prop of props) {
          if (prop.countType) readList(reader, prop, what);
          else reader.read(prop.type, what);
        }
      }
    }
    if (!fits) throw new MeshError(fileName, `truncated: the file ends before the ${element.count} "${element.name}" elements its header declares`);
  }
  if (!positions) throw new MeshError(fileName, 'PLY has no "vertex" element');
  if (!sawFaces) throw new MeshError(fileName, 'PLY has no faces (point clouds are not meshes)');
  if (triangles.length === 0) throw new MeshError(fileName, 'PLY has no faces (its faces or triangle strips make no triangle)');
  return finishMesh(fileName, positions, new Uint32Array(triangles), normals);
}
