// The designed environment as images other renderers load (docs/contract.md, "Exports"): the whole
// light L = L_SH + L_cube ("environment") and its two parts ("diffuse", the SH part; "specular",
// the cube lights), in the session's frame with its rotation applied (what the viewport shows),
// laid out as
//   - latlong: W × W/2 in docs/conventions.md's layout — which is also the layout Blender's
//     Environment Texture and three.js's equirectangular mapping read (docs/exports.md);
//   - cross:   the vertical cross of cubeLayouts.ts, 3N × 4N;
//   - faces:   six N × N faces px … nz in three.js's layout (CubeTextureLoader, HDRCubeTextureLoader).
// The SH part is point-sampled at the lat-long pixel or cube texel centres; the cube part is the
// solved cube (lat-long: cubeLatLong.ts's bilinear lookup; cube layouts: the cube itself, resampled
// only when the session rotates it).
//
// Over a captured base environment (BaseEnvironment.ts) the base's own map, times the solved gain
// g = 1 + γ, stands in for the SH part: "diffuse" is max(0, g) · base (g ≥ 0 on the solve's
// directions, clamped where it dips between them; g ≡ 1 exactly where nothing was painted, so an
// unpainted design exports the base pixel for pixel at its own resolution), "environment" that
// plus the lights, and "correction" the environment less the base (negative where it darkens: a
// float format's part).

import type { Quaternion } from '../math/geometry.ts';
import { evalSH, shCount } from '../sh/basis.ts';
import { latLongDirection, shToLatLong } from '../sh/latlong.ts';
import { createCubeMap, cubeTexelDirections, type CubeMap } from '../specular/CubeMap.ts';
import { cubeToLatLong, sampleLatLong } from '../specular/cubeLatLong.ts';
import { cubeFaceImages, cubeToVerticalCross, rotateCube, type RGBImage } from '../specular/cubeLayouts.ts';
import { isIdentityQuaternion, rotateVector } from '../rotation/quaternion.ts';

export type EnvironmentLayout = 'latlong' | 'cross' | 'faces';
export const ENVIRONMENT_LAYOUTS: readonly EnvironmentLayout[] = ['latlong', 'cross', 'faces'];

export type EnvironmentPart = 'environment' | 'diffuse' | 'specular' | 'correction';

/** The designed light in two parts, as the solve leaves it. */
export interface EnvironmentParts {
  /** The SH part, coefficient-major RGB, in the world frame (the session rotation applied). */
  sh: { bands: number; coefficients: ArrayLike<number> };
  /** The cube lights in the design frame and the session rotation that turns them into the world; null: none. */
  specular: { cube: CubeMap; rotation: Quaternion } | null;
  /**
   * A captured base light: its lat-long map and the solved gain correction γ (SH, coefficient-major
   * RGB), both in the design frame, and the session rotation. Absent: none.
   */
  base?: { image: RGBImage; gain: { bands: number; coefficients: ArrayLike<number> }; rotation: Quaternion } | null;
}

/** An image of one part in one layout; `name` has no extension (environment, diffuse-cross, specular-px, …). */
export interface EnvironmentImage {
  name: string;
  part: EnvironmentPart;
  image: RGBImage;
}

export interface EnvironmentImageSizes {
  /** Lat-long width (even); the height is half of it. */
  width: number;
  /** Cube face size when there are no cube lights (with them, their cube's own size); default 128. */
  faceSize?: number;
}

const BARE_FACE_SIZE = 128;

/** SH radiance at every texel centre of a size-N cube. */
export function shToCube(coefficients: ArrayLike<number>, bands: number, size: number): CubeMap {
  const n = shCount(bands);
  const cube = createCubeMap(size);
  const dirs = cubeTexelDirections(size);
  const basis = new Float64Array(n);
  for (let t = 0; t < 6 * size * size; t++) {
    evalSH(bands, dirs[3 * t], dirs[3 * t + 1], dirs[3 * t + 2], basis);
    let r = 0, g = 0, b = 0;
    for (let i = 0; i < n; i++) {
      r += coefficients[3 * i] * basis[i];
      g += coefficients[3 * i + 1] * basis[i];
      b += coefficients[3 * i + 2] * basis[i];
    }
    cube.data[3 * t] = r;
    cube.data[3 * t + 1] = g;
    cube.data[3 * t + 2] = b;
  }
  return cube;
}

function sum(a: Float32Array, b: Float32Array): Float32Array {
  const out = new Float32Array(a.length);
  for (let k = 0; k < a.length; k++) out[k] = a[k] + b[k];
  return out;
}

type Base = NonNullable<EnvironmentParts['base']>;

/** The gain g = 1 + γ along each direction ω (3 per texel, world frame), read at R⁻¹ω; RGB, not clamped. */
function gainAlong(gain: Base['gain'], rotation: Quaternion, directions: Float64Array): Float32Array {
  const count = directions.length / 3, out = new Float32Array(3 * count).fill(1);
  if (!Array.from(gain.coefficients).some((v) => v !== 0)) return out;
  const n = shCount(gain.bands), y = new Float64Array(n), d = new Float64Array(3);
  const turn = !isIdentityQuaternion(rotation);
  for (let t = 0; t < count; t++) {
    if (turn) rotateVector(rotation, directions[3 * t], directions[3 * t + 1], directions[3 * t + 2], d, true);
    else d.set(directions.subarray(3 * t, 3 * t + 3));
    evalSH(gain.bands, d[0], d[1], d[2], y);
    for (let c = 0; c < 3; c++) {
      let g = 1;
      for (let i = 0; i < n; i++) g += gain.coefficients[3 * i + c] * y[i];
      out[3 * t + c] = g;
    }
  }
  return out;
}

/**
 * Along each direction ω (3 per texel, world frame, a cube's texels): the base times the gain,
 * max(0, g) · base (or the base alone, `gained` false), read at R⁻¹ω, bilinear in the map.
 */
function baseAlong(base: Base, directions: Float64Array, gained = true): Float32Array {
  const { image, rotation } = base, count = directions.length / 3;
  const out = new Float32Array(3 * count), d = new Float64Array(3), value = new Float64Array(3);
  const g = gained ? gainAlong(base.gain, rotation, directions) : null;
  const turn = !isIdentityQuaternion(rotation);
  for (let t = 0; t < count; t++) {
    if (turn) rotateVector(rotation, directions[3 * t], directions[3 * t + 1], directions[3 * t + 2], d, true);
    else d.set(directions.subarray(3 * t, 3 * t + 3));
    sampleLatLong(image.data, image.width, image.height, d[0], d[1], d[2], value);
    for (let c = 0; c < 3; c++) out[3 * t + c] = !g ? value[c] : g[3 * t + c] > 0 ? g[3 * t + c] * value[c] : 0;
  }
  return out;
}

/** The gain is read from a lat-long grid this wide at most (bilinear between): it has ≤ 8 bands. */
const GAIN_GRID_WIDTH = 512;

/**
 * The base times the gain as a W × W/2 lat-long (world frame): the map itself at its own width and
 * no rotation, else read at R⁻¹ω; the gain evaluated on a grid of at most GAIN_GRID_WIDTH (at R⁻¹
 * of its directions) and read bilinearly — between 0.7° grid points an 8-band function departs
 * from its chord by h²·l²/8 ≈ 1e-3 of its amplitude — so a 4k export costs a bilinear lookup a
 * texel, not an SH sum.
 * `gained` false: the base alone.
 */
function baseLatLong(base: Base, width: number, gained = true): Float32Array {
  const { image, rotation, gain } = base, height = width / 2;
  const own = width === image.width && isIdentityQuaternion(rotation);
  const painted = gained && Array.from(gain.coefficients).some((v) => v !== 0);
  const gw = Math.min(width, GAIN_GRID_WIDTH), gh = gw / 2;
  const grid = painted ? gainAlong(gain, rotation, latLongDirections(gw)) : null;
  const out = new Float32Array(3 * width * height), d = new Float64Array(3), r = new Float64Array(3), value = new Float64Array(3);
  const turn = !isIdentityQuaternion(rotation);
  for (let j = 0; j < height; j++) {
    const v = ((j + 0.5) * gh) / height - 0.5, j0 = Math.max(0, Math.min(gh - 1, Math.floor(v))), j1 = Math.min(gh - 1, j0 + 1), fv = Math.max(0, Math.min(1, v - j0));
    for (let i = 0; i < width; i++) {
      const p = 3 * (j * width + i);
      if (own) value.set(image.data.subarray(p, p + 3));
      else {
        latLongDirection(i, j, width, height, d);
        if (turn) rotateVector(rotation, d[0], d[1], d[2], r, true);
        else r.set(d);
        sampleLatLong(image.data, image.width, image.height, r[0], r[1], r[2], value);
      }
      if (!grid) {
        out[p] = value[0]; out[p + 1] = value[1]; out[p + 2] = value[2];
        continue;
      }
      const u = ((i + 0.5) * gw) / width - 0.5, i0 = Math.floor(u), fu = u - i0;
      const ia = ((i0 % gw) + gw) % gw, ib = (ia + 1) % gw;
      for (let c = 0; c < 3; c++) {
        const g = (1 - fv) * ((1 - fu) * grid[3 * (j0 * gw + ia) + c] + fu * grid[3 * (j0 * gw + ib) + c]) + fv * ((1 - fu) * grid[3 * (j1 * gw + ia) + c] + fu * grid[3 * (j1 * gw + ib) + c]);
        out[p + c] = g > 0 ? g * value[c] : 0;
      }
    }
  }
  return out;
}

function latLongDirections(width: number): Float64Array {
  const height = width / 2, out = new Float64Array(3 * width * height), d = new Float64Array(3);
  for (let j = 0; j < height; j++) for (let i = 0; i < width; i++) { latLongDirection(i, j, width, height, d); out.set(d, 3 * (j * width + i)); }
  return out;
}

/** a − b. */
function difference(a: Float32Array, b: ArrayLike<number>): Float32Array {
  const out = new Float32Array(a.length);
  for (let k = 0; k < a.length; k++) out[k] = a[k] - b[k];
  return out;
}

/**
 * The environment, diffuse and specular images of `layout` (faces: six each, px … nz); with
 * `only`, that part's images alone (and only what they need is computed).
 */
export function environmentImages(parts: EnvironmentParts, layout: EnvironmentLayout, sizes: EnvironmentImageSizes, only?: EnvironmentPart): EnvironmentImage[] {
  const { sh, specular } = parts;
  const base = parts.base ?? null;
  const named = (part: EnvironmentPart, suffix: string, image: RGBImage): EnvironmentImage =>
    ({ name: `${part}${suffix}`, part, image });
  const wanted = (part: EnvironmentPart) => only === undefined || only === part;
  const needsSH = only !== 'specular', needsLights = only !== 'diffuse';
  const wantsCorrection = base !== null && wanted('correction');
  if (layout === 'latlong') {
    const { width } = sizes;
    const height = width / 2;
    const diffuse = !needsSH ? new Float32Array(3 * width * height)
      : base ? baseLatLong(base, width) : shToLatLong(sh.coefficients, sh.bands, width);
    const lit = specular !== null && needsLights && specular.cube.data.some((v) => v !== 0);
    const lights = lit ? cubeToLatLong(specular.cube, width, specular.rotation) : new Float32Array(diffuse.length);
    const image = (data: Float32Array): RGBImage => ({ width, height, data });
    const images: EnvironmentImage[] = [];
    const environment = sum(diffuse, lights);
    if (wanted('environment')) images.push(named('environment', '', image(environment)));
    if (wanted('diffuse')) images.push(named('diffuse', '', image(diffuse)));
    if (wanted('specular')) images.push(named('specular', '', image(lights)));
    if (wantsCorrection) images.push(named('correction', '', image(difference(environment, baseLatLong(base, width, false)))));
    return images;
  }
  const size = specular ? specular.cube.size : sizes.faceSize ?? BARE_FACE_SIZE;
  if (!Number.isInteger(size) || size < 1) throw new RangeError(`export: cube face size must be a whole number ≥ 1, got ${size}`);
  const diffuse = !needsSH ? createCubeMap(size)
    : base ? { size, data: baseAlong(base, cubeTexelDirections(size)) } : shToCube(sh.coefficients, sh.bands, size);
  const lights = !specular || !needsLights ? createCubeMap(size)
    : isIdentityQuaternion(specular.rotation) ? specular.cube : rotateCube(specular.cube, specular.rotation);
  const cubes: [EnvironmentPart, CubeMap][] = [];
  if (wanted('environment')) cubes.push(['environment', { size, data: sum(diffuse.data, lights.data) }]);
  if (wanted('diffuse')) cubes.push(['diffuse', diffuse]);
  if (wanted('specular')) cubes.push(['specular', lights]);
  if (wantsCorrection) {
    cubes.push(['correction', { size, data: difference(sum(diffuse.data, lights.data), baseAlong(base, cubeTexelDirections(size), false)) }]);
  }
  if (layout === 'cross') return cubes.map(([part, cube]) => named(part, '-cross', cubeToVerticalCross(cube)));
  if (layout === 'faces') return cubes.flatMap(([part, cube]) => cubeFaceImages(cube, 'three').map(({ name, image }) => named(part, `-${name}`, image)));
  throw new RangeError(`export: layout must be one of ${ENVIRONMENT_LAYOUTS.join(', ')}, got ${String(layout)}`);
}
