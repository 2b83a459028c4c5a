// The session file (`*.ibsession.json`) of docs/contract.md: parsing with validation of every field,
// defaults for missing optional fields, unknown fields kept (in `extra`) and written back.
// Keys are data: "__proto__", "constructor" or "prototype" are kept as own properties like any
// other unknown field (never assigned, which would set an object's prototype instead).
// Errors are SessionErrors naming the file and the field path, e.g.
//   "s.ibsession.json: strokes[0].color: expected 3 numbers, got 2".

import { defaultSession, DEFAULT_FOV, SESSION_FORMAT, SESSION_VERSION, type Background, type CameraSettings, type EnvironmentSettings, type GroundSettings, MAX_GROUND_TILT, type Material, type Session, type SolverSettings, type Stroke, type TransferSettings } from './Session.ts';
import type { Quaternion, SurfacePoint, Vec3 } from '../math/geometry.ts';
import { SessionError } from './SessionError.ts';
import { MAX_SH_BANDS } from '../sh/basis.ts';
import { triangleCount, vertexCount, type TriangleMesh } from '../mesh/TriangleMesh.ts';

export { SessionError } from './SessionError.ts';

type JsonObject = Record<string, unknown>;

/** A path point may carry unknown fields too; they are kept like everywhere else. */
export type SurfacePointWithExtra = SurfacePoint & { extra?: Record<string, unknown> };

const TOP_KEYS = ['format', 'version', 'mesh', 'material', 'transfer', 'solver', 'rotation', 'strokes', 'environment', 'background', 'camera', 'ground'];
const ENVIRONMENT_KEYS = ['image', 'strength'];
const GROUND_KEYS = ['shadowCatcher', 'height', 'pitch', 'roll'];
const BACKGROUND_KEYS = ['image', 'exposure'];
const CAMERA_KEYS = ['position', 'target', 'fov'];
/** Field of view, degrees: narrower than a long telephoto's, wider than a fisheye's, is an error. */
const MIN_FOV = 1, MAX_FOV = 150;
const MATERIAL_KEYS = ['albedo', 'specular', 'shininess'];
const TRANSFER_KEYS = ['shadows', 'samples', 'bounces'];
const SOLVER_KEYS = ['bands', 'nonNegative', 'adaptive', 'coupled'];
const STROKE_KEYS = ['id', 'kind', 'color', 'vertices', 'path', 'radius', 'eye', 'rotation'];
const POINT_KEYS = ['face', 'bary'];

/** Below this length a quaternion has no meaningful direction. */
const MIN_QUATERNION_LENGTH = 1e-6;

/** The most visibility samples the transfer precomputation takes (src/core/prt/transferOptions.ts). */
export const MAX_TRANSFER_SAMPLES = 1 << 24;

/**
 * Deeper than any session needs (its own fields nest 4 levels); far deeper nesting in unknown
 * fields would overflow the stack of everything that walks the session recursively afterwards
 * (the serializer, structuredClone, IndexedDB), so it is refused here, by name.
 */
export const MAX_JSON_DEPTH = 256;

/** Sets an own, enumerable data property — for "__proto__" too, where `obj[key] = v` would not. */
function defineOwn(obj: JsonObject, key: string, value: unknown): void {
  Object.defineProperty(obj, key, { value, enumerable: true, writable: true, configurable: true });
}

/** Short description of a JSON value for error messages. */
function describe(value: unknown): string {
  if (value === null) return 'null';
  if (Array.isArray(value)) return `an array of ${value.length}`;
  if (typeof value === 'string') return JSON.stringify(value.length > 30 ? value.slice(0, 30) + '…' : value);
  if (typeof value === 'object') return 'an object';
  return String(value);
}

/** Field-by-field reader of one JSON object, reporting errors against `fileName`. */
class FieldReader {
  constructor(readonly fileName: string) {}

  fail(field: string, reason: string): never {
    throw new SessionError(this.fileName, field, reason);
  }

  object(value: unknown, field: string): JsonObject {
    if (typeof value !== 'object' || value === null || Array.isArray(value)) this.fail(field, `expected an object, got ${describe(value)}`);
    return value as JsonObject;
  }

  /** Unknown keys of `obj`, or undefined if there are none. */
  extra(obj: JsonObject, known: readonly string[]): Record<string, unknown> | undefined {
    const unknown = Object.keys(obj).filter((k) => !known.includes(k));
    if (unknown.length === 0) return undefined;
    const out: Record<string, unknown> = {};
    for (const k of unknown) defineOwn(out, k, obj[k]);
    return out;
  }

  number(value: unknown, field: string): number {
    if (typeof value !== 'number' || !Number.isFinite(value)) this.fail(field, `expected a finite number, got ${describe(value)}`);
    return value + 0; // −0 → 0, so that a round trip through JSON compares equal
  }

  positive(value: unknown, field: string): number {
    const x = this.number(value, field);
    if (!(x > 0)) this.fail(field, `expected a positive number, got ${x}`);
    return x;
  }

  integer(value: unknown, field: string, min: number, max = Number.MAX_SAFE_INTEGER): number {
    if (typeof value !== 'number' || !Number.isInteger(value)) this.fail(field, `expected an integer, got ${describe(value)}`);
    if (value < min || value > max) {
      this.fail(field, max === Number.MAX_SAFE_INTEGER ? `expected an integer ≥ ${min}, got ${value}` : `expected an integer from ${min} to ${max}, got ${value}`);
    }
    return value + 0;
  }

  boolean(value: unknown, field: string): boolean {
    if (typeof value !== 'boolean') this.fail(field, `expected true or false, got ${describe(value)}`);
    return value;
  }

  string(value: unknown, field: string): string {
    if (typeof value !== 'string' || value.length === 0) this.fail(field, `expected a non-empty string, got ${describe(value)}`);
    return value;
  }

  numbers(value: unknown, field: string, n: number, nonNegative = false): number[] {
    if (!Array.isArray(value)) this.fail(field, `expected ${n} numbers, got ${describe(value)}`);
    if (value.length !== n) this.fail(field, `expected ${n} numbers, got ${value.length}`);
    return value.map((x, k) => {
      const v = this.number(x, `${field}[${k}]`);
      if (nonNegative && v < 0) this.fail(`${field}[${k}]`, `expected a non-negative number, got ${v}`);
      return v;
    });
  }

  vec3(value: unknown, field: string, nonNegative = false): Vec3 {
    return this.numbers(value, field, 3, nonNegative) as Vec3;
  }

  /** A unit quaternion [x, y, z, w]; normalised unless already unit to 1e-9 (so parsing is idempotent). */
  quaternion(value: unknown, field: string): Quaternion {
    const q = this.numbers(value, field, 4);
    const len = Math.hypot(q[0], q[1], q[2], q[3]);
    if (len < MIN_QUATERNION_LENGTH) this.fail(field, `a rotation quaternion cannot have (near) zero length (${len})`);
    if (Math.abs(len - 1) > 1e-9) for (let k = 0; k < 4; k++) q[k] = q[k] / len + 0;
    return q as Quaternion;
  }
}

function parseMaterial(r: FieldReader, value: unknown, defaults: Material): Material {
  if (value === undefined) return defaults;
  const obj = r.object(value, 'material');
  const material: Material = {
    albedo: obj.albedo === undefined ? defaults.albedo : r.vec3(obj.albedo, 'material.albedo', true),
    specular: obj.specular === undefined ? defaults.specular : r.vec3(obj.specular, 'material.specular', true),
    shininess: obj.shininess === undefined ? defaults.shininess : r.positive(obj.shininess, 'material.shininess'),
  };
  const extra = r.extra(obj, MATERIAL_KEYS);
  if (extra) material.extra = extra;
  return material;
}

function parseTransfer(r: FieldReader, value: unknown, defaults: TransferSettings): TransferSettings {
  if (value === undefined) return defaults;
  const obj = r.object(value, 'transfer');
  const transfer: TransferSettings = {
    shadows: obj.shadows === undefined ? defaults.shadows : r.boolean(obj.shadows, 'transfer.shadows'),
    samples: obj.samples === undefined ? defaults.samples : r.integer(obj.samples, 'transfer.samples', 1),
    bounces: obj.bounces === undefined ? defaults.bounces : r.integer(obj.bounces, 'transfer.bounces', 0),
  };
  if (transfer.samples > MAX_TRANSFER_SAMPLES) r.fail('transfer.samples', `at most ${MAX_TRANSFER_SAMPLES} samples, got ${transfer.samples}`);
  const extra = r.extra(obj, TRANSFER_KEYS);
  if (extra) transfer.extra = extra;
  return transfer;
}

function parseSolver(r: FieldReader, value: unknown, defaults: SolverSettings): SolverSettings {
  if (value === undefined) return defaults;
  const obj = r.object(value, 'solver');
  const solver: SolverSettings = {
    bands: obj.bands === undefined ? defaults.bands : r.integer(obj.bands, 'solver.bands', 1, MAX_SH_BANDS),
    nonNegative: obj.nonNegative === undefined ? defaults.nonNegative : r.boolean(obj.nonNegative, 'solver.nonNegative'),
    adaptive: obj.adaptive === undefined ? defaults.adaptive : r.boolean(obj.adaptive, 'solver.adaptive'),
    coupled: obj.coupled === undefined ? (defaults.coupled ?? true) : r.boolean(obj.coupled, 'solver.coupled'),
  };
  const extra = r.extra(obj, SOLVER_KEYS);
  if (extra) solver.extra = extra;
  return solver;
}

function parseEnvironment(r: FieldReader, value: unknown): EnvironmentSettings | undefined {
  if (value === undefined) return undefined;
  const obj = r.object(value, 'environment');
  if (obj.image === undefined) r.fail('environment.image', 'missing (the lat-long HDR or EXR map\'s path, relative to the session)');
  const environment: EnvironmentSettings = {
    image: r.string(obj.image, 'environment.image'),
    strength: obj.strength === undefined ? 1 : r.number(obj.strength, 'environment.strength'),
  };
  if (environment.strength < 0) r.fail('environment.strength', `expected a number ≥ 0, got ${environment.strength}`);
  const extra = r.extra(obj, ENVIRONMENT_KEYS);
  if (extra) environment.extra = extra;
  return environment;
}

function parseBackground(r: FieldReader, value: unknown): Background | undefined {
  if (value === undefined) return undefined;
  const obj = r.object(value, 'background');
  if (obj.image === undefined) r.fail('background.image', 'missing (the photograph\'s path, relative to the session)');
  const background: Background = {
    image: r.string(obj.image, 'background.image'),
    exposure: obj.exposure === undefined ? 0 : r.number(obj.exposure, 'background.exposure'),
  };
  const extra = r.extra(obj, BACKGROUND_KEYS);
  if (extra) background.extra = extra;
  return background;
}

function parseCamera(r: FieldReader, value: unknown): CameraSettings | undefined {
  if (value === undefined) return undefined;
  const obj = r.object(value, 'camera');
  for (const key of ['position', 'target'] as const) if (obj[key] === undefined) r.fail(`camera.${key}`, 'missing (three numbers)');
  const camera: CameraSettings = {
    position: r.vec3(obj.position, 'camera.position'),
    target: r.vec3(obj.target, 'camera.target'),
    fov: obj.fov === undefined ? DEFAULT_FOV : r.number(obj.fov, 'camera.fov'),
  };
  if (camera.fov < MIN_FOV || camera.fov > MAX_FOV) r.fail('camera.fov', `expected degrees from ${MIN_FOV} to ${MAX_FOV}, got ${camera.fov}`);
  const [p, t] = [camera.position, camera.target];
  if (p[0] === t[0] && p[1] === t[1] && p[2] === t[2]) r.fail('camera.target', 'is the camera\'s position (the camera must look somewhere)');
  const extra = r.extra(obj, CAMERA_KEYS);
  if (extra) camera.extra = extra;
  return camera;
}

function parseGround(r: FieldReader, value: unknown): GroundSettings | undefined {
  if (value === undefined) return undefined;
  const obj = r.object(value, 'ground');
  const ground: GroundSettings = {
    shadowCatcher: obj.shadowCatcher === undefined ? false : r.boolean(obj.shadowCatcher, 'ground.shadowCatcher'),
    height: obj.height === undefined ? 0 : r.number(obj.height, 'ground.height'),
    pitch: obj.pitch === undefined ? 0 : r.number(obj.pitch, 'ground.pitch'),
    roll: obj.roll === undefined ? 0 : r.number(obj.roll, 'ground.roll'),
  };
  for (const key of ['pitch', 'roll'] as const) {
    if (Math.abs(ground[key]) > MAX_GROUND_TILT) r.fail(`ground.${key}`, `expected degrees from −${MAX_GROUND_TILT} to ${MAX_GROUND_TILT}, got ${ground[key]}`);
  }
  const extra = r.extra(obj, GROUND_KEYS);
  if (extra) ground.extra = extra;
  return ground;
}

function parseStroke(r: FieldReader, value: unknown, field: string): Stroke {
  const obj = r.object(value, field);
  if (obj.id === undefined) r.fail(`${field}.id`, 'missing (every stroke needs an id)');
  const id = r.string(obj.id, `${field}.id`);
  if (obj.kind !== 'diffuse' && obj.kind !== 'specular') r.fail(`${field}.kind`, `expected "diffuse" or "specular", got ${describe(obj.kind)}`);
  if (obj.color === undefined) r.fail(`${field}.color`, 'missing (the target radiance of the stroke)');
  const stroke: Stroke = { id, kind: obj.kind, color: r.vec3(obj.color, `${field}.color`) };
  const hasVertices = obj.vertices !== undefined, hasPath = obj.path !== undefined;
  if (hasVertices === hasPath) {
    r.fail(field, hasVertices ? 'has both "vertices" and "path" (a stroke has exactly one)' : 'needs "vertices" or a "path" with a "radius"');
  }
  if (hasVertices) {
    if (!Array.isArray(obj.vertices)) r.fail(`${field}.vertices`, `expected an array of vertex indices, got ${describe(obj.vertices)}`);
    stroke.vertices = obj.vertices.map((v, k) => r.integer(v, `${field}.vertices[${k}]`, 0));
  } else {
    if (!Array.isArray(obj.path)) r.fail(`${field}.path`, `expected an array of surface points, got ${describe(obj.path)}`);
    stroke.path = obj.path.map((p, k) => parsePoint(r, p, `${field}.path[${k}]`));
    if (obj.radius === undefined) r.fail(`${field}.radius`, 'missing (a path needs a brush radius)');
  }
  if (obj.radius !== undefined) stroke.radius = r.positive(obj.radius, `${field}.radius`);
  if (obj.eye !== undefined) stroke.eye = r.vec3(obj.eye, `${field}.eye`);
  else if (stroke.kind === 'specular') r.fail(`${field}.eye`, 'missing (a specular stroke needs the eye position it was painted from)');
  if (obj.rotation !== undefined) stroke.rotation = r.quaternion(obj.rotation, `${field}.rotation`);
  const extra = r.extra(obj, STROKE_KEYS);
  if (extra) stroke.extra = extra;
  return stroke;
}

function parsePoint(r: FieldReader, value: unknown, field: string): SurfacePointWithExtra {
  const obj = r.object(value, field);
  const point: SurfacePointWithExtra = {
    face: r.integer(obj.face, `${field}.face`, 0),
    bary: r.vec3(obj.bary, `${field}.bary`),
  };
  const extra = r.extra(obj, POINT_KEYS);
  if (extra) point.extra = extra;
  return point;
}

/** Refuses JSON nested deeper than MAX_JSON_DEPTH, naming the path to where it gets too deep. */
function checkDepth(r: FieldReader, json: unknown): void {
  interface Entry { value: unknown; depth: number; parent?: Entry; key?: string | number }
  // The path is built only for the entry that fails: building it for every entry costs depth².
  const pathOf = (e: Entry): string => {
    const keys: (string | number)[] = [];
    for (let at: Entry | undefined = e; at?.parent; at = at.parent) keys.push(at.key!);
    return keys.reverse().reduce<string>((path, k) => (typeof k === 'number' ? `${path}[${k}]` : path ? `${path}.${k}` : k), '');
  };
  const stack: Entry[] = [{ value: json, depth: 1 }];
  while (stack.length > 0) {
    const entry = stack.pop()!;
    if (entry.depth > MAX_JSON_DEPTH) r.fail(pathOf(entry), `nested more than ${MAX_JSON_DEPTH} levels deep`);
    const v = entry.value;
    if (Array.isArray(v)) {
      v.forEach((x, k) => { if (typeof x === 'object' && x !== null) stack.push({ value: x, depth: entry.depth + 1, parent: entry, key: k }); });
    } else if (typeof v === 'object' && v !== null) {
      for (const [k, x] of Object.entries(v)) if (typeof x === 'object' && x !== null) stack.push({ value: x, depth: entry.depth + 1, parent: entry, key: k });
    }
  }
}

/** Parses and validates a session file; throws SessionError naming the file and field. */
export function parseSession(text: string, fileName: string): Session {
  const r: FieldReader = new FieldReader(fileName); // typed, so that r.fail() narrows
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (err) {
    throw new SessionError(fileName, '', `not valid JSON (${(err as Error).message})`);
  }
  checkDepth(r, json);
  const top = r.object(json, '(top level)');
  if (top.format !== SESSION_FORMAT) {
    r.fail('format', top.format === undefined
      ? `missing (expected "${SESSION_FORMAT}")`
      : `expected "${SESSION_FORMAT}", got ${describe(top.format)}`);
  }
  if (top.version === undefined) r.fail('version', `missing (expected ${SESSION_VERSION})`);
  const version = r.integer(top.version, 'version', 1);
  if (version > SESSION_VERSION) r.fail('version', `version ${version} is newer than this program reads (${SESSION_VERSION})`);
  if (top.mesh === undefined) r.fail('mesh', 'missing (a mesh file path or "builtin:NAME")');
  const defaults = defaultSession(r.string(top.mesh, 'mesh'));
  const session: Session = {
    mesh: defaults.mesh,
    material: parseMaterial(r, top.material, defaults.material),
    transfer: parseTransfer(r, top.transfer, defaults.transfer),
    solver: parseSolver(r, top.solver, defaults.solver),
    rotation: top.rotation === undefined ? defaults.rotation : r.quaternion(top.rotation, 'rotation'),
    strokes: [],
  };
  if (top.strokes !== undefined) {
    if (!Array.isArray(top.strokes)) r.fail('strokes', `expected an array, got ${describe(top.strokes)}`);
    const seen = new Map<string, number>();
    top.strokes.forEach((s, k) => {
      const stroke = parseStroke(r, s, `strokes[${k}]`);
      const first = seen.get(stroke.id);
      if (first !== undefined) r.fail(`strokes[${k}].id`, `"${stroke.id}" is already the id of strokes[${first}] (ids must be unique)`);
      seen.set(stroke.id, k);
      session.strokes.push(stroke);
    });
  }
  const environment = parseEnvironment(r, top.environment);
  if (environment) session.environment = environment;
  const background = parseBackground(r, top.background);
  if (background) session.background = background;
  const camera = parseCamera(r, top.camera);
  if (camera) session.camera = camera;
  const ground = parseGround(r, top.ground);
  if (ground) session.ground = ground;
  const extra = r.extra(top, TOP_KEYS);
  if (extra) session.extra = extra;
  return session;
}

/** Known fields first (in docs/contract.md's order), then the unknown ones kept from loading. */
function withExtra(known: JsonObject, extra: Record<string, unknown> | undefined): JsonObject {
  if (extra) for (const [k, v] of Object.entries(extra)) if (!Object.hasOwn(known, k)) defineOwn(known, k, v);
  return known;
}

function strokeJson(s: Stroke): JsonObject {
  const out: JsonObject = { id: s.id, kind: s.kind, color: s.color };
  if (s.vertices !== undefined) out.vertices = s.vertices;
  if (s.path !== undefined) {
    out.path = s.path.map((p) => withExtra({ face: p.face, bary: p.bary }, (p as SurfacePointWithExtra).extra));
  }
  if (s.radius !== undefined) out.radius = s.radius;
  if (s.eye !== undefined) out.eye = s.eye;
  if (s.rotation !== undefined) out.rotation = s.rotation;
  return withExtra(out, s.extra);
}

/** The session as pretty JSON; `format` and `version` first, short arrays on one line. */
export function serializeSession(session: Session): string {
  const { material: m, transfer: t, solver: v } = session;
  const json = withExtra({
    format: SESSION_FORMAT,
    version: SESSION_VERSION,
    mesh: session.mesh,
    material: withExtra({ albedo: m.albedo, specular: m.specular, shininess: m.shininess }, m.extra),
    transfer: withExtra({ shadows: t.shadows, samples: t.samples, bounces: t.bounces }, t.extra),
    // `coupled` only when off: absent means on (docs/contract.md), and files stay as they were.
    solver: withExtra({ bands: v.bands, nonNegative: v.nonNegative, adaptive: v.adaptive, ...(v.coupled === false ? { coupled: false } : {}) }, v.extra),
    rotation: session.rotation,
    strokes: session.strokes.map(strokeJson),
    ...(session.environment ? { environment: withExtra({ image: session.environment.image, strength: session.environment.strength }, session.environment.extra) } : {}),
    ...(session.background ? { background: withExtra({ image: session.background.image, exposure: session.background.exposure }, session.background.extra) } : {}),
    ...(session.camera ? { camera: withExtra({ position: session.camera.position, target: session.camera.target, fov: session.camera.fov }, session.camera.extra) } : {}),
    ...(session.ground ? { ground: withExtra({ shadowCatcher: session.ground.shadowCatcher, height: session.ground.height, pitch: session.ground.pitch, roll: session.ground.roll }, session.ground.extra) } : {}),
  }, session.extra);
  return prettyJson(json, '') + '\n';
}

/**
 * JSON.stringify with two-space indents, except that arrays of numbers/strings (vertex lists,
 * colours) and small objects (path points) stay on one line, which keeps session files readable.
 */
export function prettyJson(value: unknown, indent: string): string {
  if (value === null || typeof value !== 'object') return JSON.stringify(value) ?? 'null';
  const inner = indent + '  ';
  if (Array.isArray(value)) {
    if (value.length === 0) return '[]';
    if (value.every((x) => x === null || typeof x !== 'object')) return `[${value.map((x) => JSON.stringify(x) ?? 'null').join(', ')}]`;
    // Each item once: formatting it again for the multi-line form would cost 2^depth.
    const items = value.map((x) => prettyJson(x, inner));
    const oneLine = `[${items.join(', ')}]`;
    if (oneLine.length <= 80 && !oneLine.includes('\n')) return oneLine;
    return `[\n${items.map((item) => inner + item).join(',\n')}\n${indent}]`;
  }
  const entries = Object.entries(value as JsonObject).filter(([, v]) => v !== undefined);
  if (entries.length === 0) return '{}';
  const parts = entries.map(([k, v]) => `${JSON.stringify(k)}: ${prettyJson(v, inner)}`);
  const oneLine = `{ ${parts.join(', ')} }`;
  if (oneLine.length <= 80 && !oneLine.includes('\n') && indent.length > 0) return oneLine;
  return `{\n${parts.map((p) => inner + p).join(',\n')}\n${indent}}`;
}

/**
 * Checks that every stroke's vertex and face indices exist in `mesh` (which the session file
 * alone cannot know). Throws a SessionError naming the stroke.
 */
export function checkSessionAgainstMesh(session: Session, mesh: TriangleMesh, fileName: string): void {
  const vertices = vertexCount(mesh), faces = triangleCount(mesh);
  session.strokes.forEach((stroke, s) => {
    stroke.vertices?.forEach((v, k) => {
      if (v >= vertices) {
        throw new SessionError(fileName, `strokes[${s}].vertices[${k}]`, `stroke "${stroke.id}" paints vertex ${v}, but the mesh "${session.mesh}" has ${vertices} vertices`);
      }
    });
    stroke.path?.forEach((p, k) => {
      if (p.face >= faces) {
        throw new SessionError(fileName, `strokes[${s}].path[${k}].face`, `stroke "${stroke.id}" touches face ${p.face}, but the mesh "${session.mesh}" has ${faces} triangles`);
      }
    });
  });
}
