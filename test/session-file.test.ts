// Session files (docs/contract.md): parse/serialize round trips, defaults, unknown fields kept at every
// level, and one SessionError per kind of bad field naming the file and the field path.

import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { checkSessionAgainstMesh, parseSession, serializeSession, SessionError } from '../src/core/formats/sessionFile.ts';
import { defaultSession, type Session, type Stroke } from '../src/core/formats/Session.ts';
import { planeGrid } from '../src/core/mesh/primitives.ts';

const CONTRACT_EXAMPLE = `{
  "format": "illumination-brush-session",
  "version": 1,
  "mesh": "bunny.obj",
  "material": { "albedo": [0.8, 0.8, 0.8], "specular": [0.5, 0.5, 0.5], "shininess": 20 },
  "transfer": { "shadows": true, "samples": 1024, "bounces": 0 },
  "solver": { "bands": 3, "nonNegative": true, "adaptive": true },
  "rotation": [0, 0, 0, 1],
  "strokes": [
    { "id": "a", "kind": "diffuse", "color": [1.0, 0.6, 0.2], "vertices": [12, 13, 40] },
    { "id": "b", "kind": "diffuse", "color": [0.1, 0.2, 0.9],
      "path": [ { "face": 120, "bary": [0.2, 0.3, 0.5] }, { "face": 121, "bary": [0.6, 0.2, 0.2] } ],
      "radius": 0.01 },
    { "id": "c", "kind": "specular", "color": [2.0, 2.0, 2.0], "eye": [0, 0.1, 0.4],
      "vertices": [300, 301] }
  ]
}`;

const HEAD = { format: 'illumination-brush-session', version: 1, mesh: 'm.obj' };
const FILE = 's.ibsession.json';

function sessionError(json: unknown): SessionError {
  const text = typeof json === 'string' ? json : JSON.stringify(json);
  try {
    parseSession(text, FILE);
  } catch (err) {
    expect(err).toBeInstanceOf(SessionError);
    return err as SessionError;
  }
  throw new Error(`expected ${text.slice(0, 80)} to be rejected`);
}

describe('parseSession', () => {
  it('reads the docs/contract.md example field by field', () => {
    const s = parseSession(CONTRACT_EXAMPLE, FILE);
    expect(s.mesh).toBe('bunny.obj');
    expect(s.material).toEqual({ albedo: [0.8, 0.8, 0.8], specular: [0.5, 0.5, 0.5], shininess: 20 });
    expect(s.transfer).toEqual({ shadows: true, samples: 1024, bounces: 0 });
    expect(s.solver).toEqual({ bands: 3, nonNegative: true, adaptive: true, coupled: true });
    expect(s.rotation).toEqual([0, 0, 0, 1]);
    expect(s.strokes.map((k) => k.id)).toEqual(['a', 'b', 'c']);
    expect(s.strokes[0]).toStrictEqual({ id: 'a', kind: 'diffuse', color: [1, 0.6, 0.2], vertices: [12, 13, 40] });
    expect(s.strokes[1].path).toStrictEqual([{ face: 120, bary: [0.2, 0.3, 0.5] }, { face: 121, bary: [0.6, 0.2, 0.2] }]);
    expect(s.strokes[1].radius).toBe(0.01);
    expect(s.strokes[2].eye).toEqual([0, 0.1, 0.4]);
    expect(s.extra).toBeUndefined();
  });

  it('fills every missing optional field with the docs/contract.md defaults', () => {
    expect(parseSession(JSON.stringify(HEAD), FILE)).toStrictEqual(defaultSession('m.obj'));
    const partial = parseSession(JSON.stringify({ ...HEAD, material: { shininess: 50 }, transfer: { samples: 16 }, solver: { bands: 5 } }), FILE);
    const d = defaultSession('m.obj');
    expect(partial.material).toStrictEqual({ ...d.material, shininess: 50 });
    expect(partial.transfer).toStrictEqual({ ...d.transfer, samples: 16 });
    expect(partial.solver).toStrictEqual({ ...d.solver, bands: 5 });
  });

  it('normalises rotations', () => {
    expect(parseSession(JSON.stringify({ ...HEAD, rotation: [0, 0, 0, 2] }), FILE).rotation).toEqual([0, 0, 0, 1]);
    expect(parseSession(JSON.stringify({ ...HEAD, rotation: [1, 1, 1, 1] }), FILE).rotation).toEqual([0.5, 0.5, 0.5, 0.5]);
    const stroke = { id: 'r', kind: 'diffuse', color: [1, 1, 1], vertices: [0], rotation: [0, 3, 0, 4] };
    expect(parseSession(JSON.stringify({ ...HEAD, strokes: [stroke] }), FILE).strokes[0].rotation).toEqual([0, 0.6, 0, 0.8]);
  });
});

describe('unknown fields', () => {
  const withUnknowns = {
    format: 'illumination-brush-session', version: 1, mesh: 'builtin:bunny',
    app: { camera: { position: [1, 2, 3] }, exposure: -1 },
    material: { albedo: [0.5, 0.5, 0.5], roughness: 0.3 },
    transfer: { samples: 8, cache: 'on' },
    solver: { bands: 2, regularization: 1e-3 },
    strokes: [
      { id: 'p', kind: 'diffuse', color: [1, 0, 0], path: [{ face: 3, bary: [1, 0, 0], pressure: 0.7 }], radius: 0.1, createdAt: '2006-01-01', tags: ['x'] },
    ],
    zz_last: null,
  };

  it('are kept in extra on load and written back on save', () => {
    const s = parseSession(JSON.stringify(withUnknowns), FILE);
    expect(s.extra).toEqual({ app: withUnknowns.app, zz_last: null });
    expect(s.material.extra).toEqual({ roughness: 0.3 });
    expect(s.transfer.extra).toEqual({ cache: 'on' });
    expect(s.solver.extra).toEqual({ regularization: 1e-3 });
    expect(s.strokes[0].extra).toEqual({ createdAt: '2006-01-01', tags: ['x'] });
    const written = JSON.parse(serializeSession(s));
    expect(written.app).toEqual(withUnknowns.app);
    expect(written.zz_last).toBeNull();
    expect(written.material.roughness).toBe(0.3);
    expect(written.transfer.cache).toBe('on');
    expect(written.solver.regularization).toBe(1e-3);
    expect(written.strokes[0].createdAt).toBe('2006-01-01');
    expect(written.strokes[0].tags).toEqual(['x']);
    expect(written.strokes[0].path[0].pressure).toBe(0.7);
    expect(parseSession(serializeSession(s), FILE)).toStrictEqual(s);
  });
});

describe('background and camera', () => {
  it('are read with their defaults (exposure 0 EV, field of view 35°), written back, and absent when absent', () => {
    const s = parseSession(JSON.stringify({ ...HEAD, background: { image: 'plates/coffee.png' }, camera: { position: [0, 0.5, 3], target: [0, 0.1, 0] } }), FILE);
    expect(s.background).toStrictEqual({ image: 'plates/coffee.png', exposure: 0 });
    expect(s.camera).toStrictEqual({ position: [0, 0.5, 3], target: [0, 0.1, 0], fov: 35 });
    const written = JSON.parse(serializeSession(s));
    expect(written.background).toStrictEqual({ image: 'plates/coffee.png', exposure: 0 });
    expect(written.camera).toStrictEqual({ position: [0, 0.5, 3], target: [0, 0.1, 0], fov: 35 });
    expect(parseSession(serializeSession(s), FILE)).toStrictEqual(s);
    const bare = parseSession(JSON.stringify(HEAD), FILE);
    expect(bare.background).toBeUndefined();
    expect(bare.camera).toBeUndefined();
    expect(Object.keys(JSON.parse(serializeSession(bare)))).not.toContain('background');
  });

  it('the base environment is read with its default strength (1), written back with its unknown fields', () => {
    const s = parseSession(JSON.stringify({ ...HEAD, environment: { image: 'hdri/studio.hdr', credit: 'Poly Haven' } }), FILE);
    expect(s.environment).toStrictEqual({ image: 'hdri/studio.hdr', strength: 1, extra: { credit: 'Poly Haven' } });
    expect(JSON.parse(serializeSession(s)).environment).toStrictEqual({ image: 'hdri/studio.hdr', strength: 1, credit: 'Poly Haven' });
    expect(parseSession(serializeSession(s), FILE)).toStrictEqual(s);
    expect(parseSession(JSON.stringify({ ...HEAD, environment: { image: 'a.exr', strength: 0.25 } }), FILE).environment?.strength).toBe(0.25);
  });

  it('the shadow catcher\'s ground is read with its defaults (off, level, at the lowest point), written back with its unknown fields', () => {
    const s = parseSession(JSON.stringify({ ...HEAD, ground: { shadowCatcher: true, pitch: 12.5, note: 'table' } }), FILE);
    expect(s.ground).toStrictEqual({ shadowCatcher: true, height: 0, pitch: 12.5, roll: 0, extra: { note: 'table' } });
    const written = JSON.parse(serializeSession(s));
    expect(written.ground).toStrictEqual({ shadowCatcher: true, height: 0, pitch: 12.5, roll: 0, note: 'table' });
    expect(parseSession(serializeSession(s), FILE)).toStrictEqual(s);
    expect(parseSession(JSON.stringify({ ...HEAD, ground: {} }), FILE).ground).toStrictEqual({ shadowCatcher: false, height: 0, pitch: 0, roll: 0 });
    expect(Object.keys(JSON.parse(serializeSession(parseSession(JSON.stringify(HEAD), FILE))))).not.toContain('ground');
  });

  it('keep their unknown fields (fast-check, seed 12)', () => {
    const num = fc.double({ min: -100, max: 100, noNaN: true, noDefaultInfinity: true });
    const arbitrary = fc.record({
      image: fc.string({ minLength: 1, maxLength: 30 }),
      exposure: fc.double({ min: -20, max: 20, noNaN: true }),
      position: fc.tuple(num, num, num),
      fov: fc.double({ min: 1, max: 150, noNaN: true }),
      note: fc.option(fc.jsonValue(), { nil: undefined }),
    });
    fc.assert(fc.property(arbitrary, (a) => {
      const camera = { position: a.position, target: [a.position[0] + 1, a.position[1], a.position[2]], fov: a.fov, ...(a.note === undefined ? {} : { lens: a.note }) };
      const s = parseSession(JSON.stringify({ ...HEAD, background: { image: a.image, exposure: a.exposure, ...(a.note === undefined ? {} : { credit: a.note }) }, camera }), FILE);
      expect(parseSession(serializeSession(s), FILE)).toStrictEqual(s);
      expect(s.background!.image).toBe(a.image);
      if (a.note !== undefined) expect(JSON.parse(serializeSession(s)).background.credit).toStrictEqual(JSON.parse(JSON.stringify(a.note)));
    }), { seed: 12, numRuns: 100 });
  });
});

describe('serializeSession', () => {
  it('solver.coupled: on when absent (and then not written), false kept and written back', () => {
    expect(parseSession(JSON.stringify(HEAD), FILE).solver.coupled).toBe(true);
    const off = parseSession(JSON.stringify({ ...HEAD, solver: { coupled: false } }), FILE);
    expect(off.solver.coupled).toBe(false);
    expect(JSON.parse(serializeSession(off)).solver.coupled).toBe(false);
    expect(parseSession(serializeSession(off), FILE)).toStrictEqual(off);
    expect('coupled' in JSON.parse(serializeSession(parseSession(JSON.stringify(HEAD), FILE))).solver).toBe(false);
  });

  it('writes format and version first, every field, and parses back to the same session', () => {
    const s = parseSession(CONTRACT_EXAMPLE, FILE);
    const text = serializeSession(s);
    expect(Object.keys(JSON.parse(text)).slice(0, 2)).toEqual(['format', 'version']);
    expect(text.startsWith('{\n  "format": "illumination-brush-session",\n  "version": 1,\n')).toBe(true);
    expect(JSON.parse(text)).toEqual(JSON.parse(CONTRACT_EXAMPLE));
    expect(parseSession(text, FILE)).toStrictEqual(s);
  });

  it('round-trips random sessions (fast-check, seed 42)', () => {
    const num = fc.double({ min: -1e6, max: 1e6, noNaN: true, noDefaultInfinity: true });
    const nonNeg = fc.double({ min: 0, max: 10, noNaN: true, noDefaultInfinity: true });
    const vec3 = fc.tuple(num, num, num);
    const quat = fc.tuple(num, num, num, num).filter((q) => Math.hypot(...q) > 1e-3);
    const stroke = fc.record({
      kind: fc.constantFrom('diffuse', 'specular'),
      color: vec3,
      form: fc.oneof(
        fc.record({ vertices: fc.array(fc.nat(100000), { maxLength: 20 }) }),
        fc.record({ path: fc.array(fc.record({ face: fc.nat(100000), bary: vec3 }), { maxLength: 5 }), radius: fc.double({ min: 1e-6, max: 10, noNaN: true }) }),
      ),
      eye: vec3,
      rotation: fc.option(quat, { nil: undefined }),
      extra: fc.option(fc.dictionary(fc.constantFrom('note', 'layer', 'by'), fc.jsonValue()), { nil: undefined }),
    });
    const arbitrary = fc.record({
      mesh: fc.string({ minLength: 1, maxLength: 20 }),
      albedo: fc.tuple(nonNeg, nonNeg, nonNeg),
      shininess: fc.double({ min: 1e-3, max: 1e4, noNaN: true }),
      samples: fc.integer({ min: 1, max: 1 << 20 }),
      shadows: fc.boolean(),
      bands: fc.integer({ min: 1, max: 8 }),
      nonNegative: fc.boolean(),
      rotation: quat,
      strokes: fc.array(stroke, { maxLength: 4 }),
    });
    fc.assert(fc.property(arbitrary, (a) => {
      const text = JSON.stringify({
        ...HEAD, mesh: a.mesh, material: { albedo: a.albedo, shininess: a.shininess },
        transfer: { samples: a.samples, shadows: a.shadows }, solver: { bands: a.bands, nonNegative: a.nonNegative },
        rotation: a.rotation,
        strokes: a.strokes.map((s, k) => ({ id: `s${k}`, kind: s.kind, color: s.color, ...s.form, eye: s.eye, rotation: s.rotation, ...s.extra })),
      });
      const s: Session = parseSession(text, FILE);
      expect(parseSession(serializeSession(s), FILE)).toStrictEqual(s);
      expect(Math.hypot(...s.rotation)).toBeCloseTo(1, 9);
    }), { seed: 42, numRuns: 200 });
  });
});

describe('bad fields → SessionError naming the file and field', () => {
  const stroke = (over: Partial<Record<keyof Stroke, unknown>>) => ({ id: 'a', kind: 'diffuse', color: [1, 1, 1], vertices: [0], ...over });
  const noForm = { id: 'a', kind: 'diffuse', color: [1, 1, 1] };

  it('a colour with two numbers gives the message docs/contract.md tests rely on', () => {
    expect(sessionError({ ...HEAD, strokes: [stroke({ color: [1, 1] })] }).message).toBe('s.ibsession.json: strokes[0].color: expected 3 numbers, got 2');
  });

  it.each([
    ['not JSON', '{ "format": ', '', /not valid JSON/],
    ['not an object', '[1, 2]', '(top level)', /expected an object/],
    ['missing format', { version: 1, mesh: 'm.obj' }, 'format', /missing/],
    ['another format', { ...HEAD, format: 'illumination-brush-lighting' }, 'format', /expected "illumination-brush-session"/],
    ['missing version', { format: HEAD.format, mesh: 'm.obj' }, 'version', /missing/],
    ['newer version', { ...HEAD, version: 2 }, 'version', /newer/],
    ['version as a string', { ...HEAD, version: '1' }, 'version', /expected an integer/],
    ['missing mesh', { format: HEAD.format, version: 1 }, 'mesh', /missing/],
    ['mesh not a string', { ...HEAD, mesh: 3 }, 'mesh', /non-empty string/],
    ['material not an object', { ...HEAD, material: [1] }, 'material', /expected an object/],
    ['negative albedo', { ...HEAD, material: { albedo: [0.5, -0.1, 0.5] } }, 'material.albedo[1]', /non-negative/],
    ['albedo of 2 numbers', { ...HEAD, material: { albedo: [0.5, 0.5] } }, 'material.albedo', /expected 3 numbers, got 2/],
    ['specular not numbers', { ...HEAD, material: { specular: 'white' } }, 'material.specular', /expected 3 numbers/],
    ['zero shininess', { ...HEAD, material: { shininess: 0 } }, 'material.shininess', /positive/],
    ['zero samples', { ...HEAD, transfer: { samples: 0 } }, 'transfer.samples', /≥ 1/],
    ['fractional samples', { ...HEAD, transfer: { samples: 1.5 } }, 'transfer.samples', /integer/],
    ['shadows not boolean', { ...HEAD, transfer: { shadows: 'yes' } }, 'transfer.shadows', /true or false/],
    ['negative bounces', { ...HEAD, transfer: { bounces: -1 } }, 'transfer.bounces', /≥ 0/],
    ['9 bands', { ...HEAD, solver: { bands: 9 } }, 'solver.bands', /from 1 to 8/],
    ['0 bands', { ...HEAD, solver: { bands: 0 } }, 'solver.bands', /from 1 to 8/],
    ['nonNegative not boolean', { ...HEAD, solver: { nonNegative: 1 } }, 'solver.nonNegative', /true or false/],
    ['adaptive null', { ...HEAD, solver: { adaptive: null } }, 'solver.adaptive', /true or false/],
    ['coupled a string', { ...HEAD, solver: { coupled: 'yes' } }, 'solver.coupled', /true or false/],
    ['rotation of 3', { ...HEAD, rotation: [0, 0, 1] }, 'rotation', /expected 4 numbers, got 3/],
    ['zero rotation', { ...HEAD, rotation: [0, 0, 0, 1e-9] }, 'rotation', /zero length/],
    ['rotation with a string', { ...HEAD, rotation: [0, 0, 'x', 1] }, 'rotation[2]', /finite number/],
    ['strokes not an array', { ...HEAD, strokes: {} }, 'strokes', /expected an array/],
    ['stroke not an object', { ...HEAD, strokes: [7] }, 'strokes[0]', /expected an object/],
    ['stroke without id', { ...HEAD, strokes: [{ ...stroke({}), id: undefined }] }, 'strokes[0].id', /missing/],
    ['duplicate ids', { ...HEAD, strokes: [stroke({}), stroke({})] }, 'strokes[1].id', /already the id of strokes\[0\]/],
    ['unknown kind', { ...HEAD, strokes: [stroke({ kind: 'glossy' })] }, 'strokes[0].kind', /"diffuse" or "specular"/],
    ['missing color', { ...HEAD, strokes: [{ ...stroke({}), color: undefined }] }, 'strokes[0].color', /missing/],
    ['color not numbers', { ...HEAD, strokes: [stroke({ color: ['r', 0, 0] })] }, 'strokes[0].color[0]', /finite number/],
    ['negative vertex', { ...HEAD, strokes: [stroke({ vertices: [1, -1] })] }, 'strokes[0].vertices[1]', /≥ 0/],
    ['fractional vertex', { ...HEAD, strokes: [stroke({ vertices: [1.5] })] }, 'strokes[0].vertices[0]', /integer/],
    ['vertices and path', { ...HEAD, strokes: [stroke({ path: [], radius: 1 })] }, 'strokes[0]', /both "vertices" and "path"/],
    ['neither vertices nor path', { ...HEAD, strokes: [noForm] }, 'strokes[0]', /needs "vertices" or a "path"/],
    ['path face −1', { ...HEAD, strokes: [{ ...noForm, path: [{ face: -1, bary: [1, 0, 0] }], radius: 1 }] }, 'strokes[0].path[0].face', /≥ 0/],
    ['bary of 2', { ...HEAD, strokes: [{ ...noForm, path: [{ face: 0, bary: [1, 0] }], radius: 1 }] }, 'strokes[0].path[0].bary', /expected 3 numbers, got 2/],
    ['path without radius', { ...HEAD, strokes: [{ ...noForm, path: [{ face: 0, bary: [1, 0, 0] }] }] }, 'strokes[0].radius', /missing/],
    ['zero radius', { ...HEAD, strokes: [{ ...noForm, path: [{ face: 0, bary: [1, 0, 0] }], radius: 0 }] }, 'strokes[0].radius', /positive/],
    ['specular without eye', { ...HEAD, strokes: [stroke({ kind: 'specular' })] }, 'strokes[0].eye', /missing/],
    ['eye of 2', { ...HEAD, strokes: [stroke({ kind: 'specular', eye: [0, 1] })] }, 'strokes[0].eye', /expected 3 numbers, got 2/],
    ['stroke rotation zero', { ...HEAD, strokes: [stroke({ rotation: [0, 0, 0, 0] })] }, 'strokes[0].rotation', /zero length/],
    ['background a string', { ...HEAD, background: 'plate.jpg' }, 'background', /expected an object/],
    ['background without image', { ...HEAD, background: { exposure: 1 } }, 'background.image', /missing/],
    ['background exposure a string', { ...HEAD, background: { image: 'p.jpg', exposure: '+1' } }, 'background.exposure', /finite number/],
    ['camera without target', { ...HEAD, camera: { position: [0, 0, 3] } }, 'camera.target', /missing/],
    ['camera position of 2', { ...HEAD, camera: { position: [0, 3], target: [0, 0, 0] } }, 'camera.position', /expected 3 numbers, got 2/],
    ['camera fov 0', { ...HEAD, camera: { position: [0, 0, 3], target: [0, 0, 0], fov: 0 } }, 'camera.fov', /from 1 to 150/],
    ['camera fov 180', { ...HEAD, camera: { position: [0, 0, 3], target: [0, 0, 0], fov: 180 } }, 'camera.fov', /from 1 to 150/],
    ['environment without image', { ...HEAD, environment: { strength: 1 } }, 'environment.image', /missing/],
    ['environment strength negative', { ...HEAD, environment: { image: 'a.hdr', strength: -1 } }, 'environment.strength', /≥ 0/],
    ['environment strength a string', { ...HEAD, environment: { image: 'a.hdr', strength: 'full' } }, 'environment.strength', /finite number/],
    ['ground a list', { ...HEAD, ground: [0, 1, 0] }, 'ground', /expected an object/],
    ['ground catcher a string', { ...HEAD, ground: { shadowCatcher: 'yes' } }, 'ground.shadowCatcher', /true or false/],
    ['ground height a string', { ...HEAD, ground: { height: '0.1' } }, 'ground.height', /finite number/],
    ['ground pitch past 80°', { ...HEAD, ground: { pitch: 95 } }, 'ground.pitch', /from −80 to 80/],
    ['ground roll past −80°', { ...HEAD, ground: { roll: -81 } }, 'ground.roll', /from −80 to 80/],
    ['camera looking at itself', { ...HEAD, camera: { position: [1, 2, 3], target: [1, 2, 3] } }, 'camera.target', /is the camera's position/],
  ])('%s', (_name, json, field, reason) => {
    const error = sessionError(json);
    expect(error.fileName).toBe(FILE);
    expect(error.field).toBe(field);
    expect(error.reason).toMatch(reason);
    expect(error.message).toBe(field ? `${FILE}: ${field}: ${error.reason}` : `${FILE}: ${error.reason}`);
  });
});

describe('checkSessionAgainstMesh', () => {
  const mesh = planeGrid(1, 2); // 9 vertices, 8 triangles
  const session = (strokes: unknown[]) => parseSession(JSON.stringify({ ...HEAD, strokes }), FILE);

  it('accepts indices inside the mesh', () => {
    expect(() => checkSessionAgainstMesh(session([
      { id: 'v', kind: 'diffuse', color: [1, 1, 1], vertices: [0, 8] },
      { id: 'p', kind: 'diffuse', color: [1, 1, 1], path: [{ face: 7, bary: [1, 0, 0] }], radius: 0.1 },
    ]), mesh, FILE)).not.toThrow();
  });

  it('names the stroke whose vertex or face is out of range', () => {
    const v = () => checkSessionAgainstMesh(session([{ id: 'warm', kind: 'diffuse', color: [1, 1, 1], vertices: [3, 9] }]), mesh, FILE);
    expect(v).toThrow(SessionError);
    expect(v).toThrow('s.ibsession.json: strokes[0].vertices[1]: stroke "warm" paints vertex 9, but the mesh "m.obj" has 9 vertices');
    const f = () => checkSessionAgainstMesh(session([
      { id: 'ok', kind: 'diffuse', color: [1, 1, 1], vertices: [0] },
      { id: 'cool', kind: 'diffuse', color: [1, 1, 1], path: [{ face: 0, bary: [1, 0, 0] }, { face: 8, bary: [1, 0, 0] }], radius: 0.1 },
    ]), mesh, FILE);
    expect(f).toThrow(/strokes\[1\]\.path\[1\]\.face: stroke "cool" touches face 8, but the mesh "m.obj" has 8 triangles/);
  });
});

describe('"__proto__", "constructor" and "prototype" keys are plain data', () => {
  // Every field present (defaults written out), so what is written back can equal what was read.
  const SPECIAL = `{
  "format": "illumination-brush-session",
  "version": 1,
  "mesh": "m.obj",
  "material": { "albedo": [0.8, 0.8, 0.8], "specular": [0.5, 0.5, 0.5], "shininess": 20, "__proto__": { "polluted": "material" } },
  "transfer": { "shadows": true, "samples": 1024, "bounces": 0, "constructor": { "prototype": { "polluted": "transfer" } } },
  "solver": { "bands": 3, "nonNegative": true, "adaptive": true, "prototype": 7 },
  "rotation": [0, 0, 0, 1],
  "strokes": [
    { "id": "a", "kind": "diffuse", "color": [1, 0.5, 0.25], "vertices": [1, 2],
      "__proto__": { "polluted": "stroke", "kind": "specular" }, "constructor": "stroke", "prototype": null,
      "ui": { "name": "warm", "__proto__": { "polluted": "ui" }, "constructor": { "name": "x" } } },
    { "id": "b", "kind": "diffuse", "color": [0, 0, 1], "radius": 0.5,
      "path": [{ "face": 0, "bary": [1, 0, 0], "__proto__": { "polluted": "point" } }] }
  ],
  "__proto__": { "polluted": "top", "mesh": "builtin:bunny" },
  "constructor": { "prototype": { "polluted": "top constructor" } },
  "prototype": [{ "__proto__": { "polluted": "in an array" } }],
  "app": { "__proto__": { "polluted": "nested" }, "deeper": { "constructor": { "prototype": { "polluted": "deeper" } } } }
}`;

  /** JSON with sorted keys (own properties only, "__proto__" included), to compare values. */
  function canonical(value: unknown): string {
    if (value === null || typeof value !== 'object') return JSON.stringify(value);
    if (Array.isArray(value)) return `[${value.map(canonical).join(',')}]`;
    return `{${Object.keys(value).sort().map((k) => `${JSON.stringify(k)}:${canonical((value as Record<string, unknown>)[k])}`).join(',')}}`;
  }

  const prototypeKeys = () => Object.getOwnPropertyNames(Object.prototype).sort();

  it('are kept as own properties at every level, and Object.prototype stays as it was', () => {
    const before = prototypeKeys();
    const s = parseSession(SPECIAL, FILE);
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
    expect(prototypeKeys()).toEqual(before);
    // The known fields were read from the file, not from a "__proto__" object's look-alikes.
    expect(s.mesh).toBe('m.obj');
    expect(s.strokes[0].kind).toBe('diffuse');
    const own = (o: object | undefined, k: string) => {
      expect(o).toBeDefined();
      expect(Object.getPrototypeOf(o)).toBe(Object.prototype);
      expect(Object.hasOwn(o!, k)).toBe(true);
      return (o as Record<string, unknown>)[k];
    };
    expect(own(s.extra, '__proto__')).toEqual({ polluted: 'top', mesh: 'builtin:bunny' });
    expect(own(s.extra, 'constructor')).toEqual({ prototype: { polluted: 'top constructor' } });
    expect(Object.keys(s.extra!)).toEqual(['__proto__', 'constructor', 'prototype', 'app']);
    expect(own(s.material.extra, '__proto__')).toEqual({ polluted: 'material' });
    expect(own(s.transfer.extra, 'constructor')).toEqual({ prototype: { polluted: 'transfer' } });
    expect(own(s.solver.extra, 'prototype')).toBe(7);
    expect(own(s.strokes[0].extra, '__proto__')).toEqual({ polluted: 'stroke', kind: 'specular' });
    expect(own(s.strokes[0].extra, 'constructor')).toBe('stroke');
    expect(own(s.strokes[0].extra, 'prototype')).toBeNull();
    const ui = own(s.strokes[0].extra, 'ui') as object;
    expect(own(ui, '__proto__')).toEqual({ polluted: 'ui' });
    expect(own((s.strokes[1].path![0] as { extra?: object }).extra, '__proto__')).toEqual({ polluted: 'point' });
  });

  it('are written back: the same values, and byte for byte from then on', () => {
    const before = prototypeKeys();
    const s = parseSession(SPECIAL, FILE);
    const written = serializeSession(s);
    expect(canonical(JSON.parse(written))).toBe(canonical(JSON.parse(SPECIAL)));
    expect(written).toContain('"__proto__": { "polluted": "top", "mesh": "builtin:bunny" }');
    const again = parseSession(written, FILE);
    // (toStrictEqual compares `.constructor`, which here is data: compare the values instead.)
    expect(canonical(again)).toBe(canonical(s));
    expect(serializeSession(again)).toBe(written);
    expect(prototypeKeys()).toEqual(before);
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
  });

  it('a stroke extra key named like Object.prototype methods survives (fast-check, seed 77)', () => {
    const key = fc.constantFrom('__proto__', 'constructor', 'prototype', 'toString', 'hasOwnProperty', 'valueOf', '__defineGetter__', 'isPrototypeOf');
    fc.assert(fc.property(fc.dictionary(key, fc.jsonValue({ maxDepth: 3 }), { minKeys: 1 }), (extra) => {
      const text = `{"format":"illumination-brush-session","version":1,"mesh":"m.obj","strokes":[{"id":"s","kind":"diffuse","color":[1,1,1],"vertices":[0],` +
        `${Object.entries(extra).map(([k, v]) => `${JSON.stringify(k)}:${JSON.stringify(v)}`).join(',')}}],` +
        `${Object.entries(extra).map(([k, v]) => `${JSON.stringify(k)}:${JSON.stringify(v)}`).join(',')}}`;
      const s = parseSession(text, FILE);
      const back = JSON.parse(serializeSession(s));
      const original = JSON.parse(text);
      expect(canonical(back.strokes[0])).toBe(canonical(original.strokes[0]));
      for (const k of Object.keys(extra)) expect(canonical(back[k])).toBe(canonical(original[k]));
      expect(({} as Record<string, unknown>).polluted).toBeUndefined();
    }), { seed: 77, numRuns: 200 });
  });
});
