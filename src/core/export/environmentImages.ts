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

/**
 * Along each direction ω (3 per texel, world frame): the base times the gain, max(0, g) · base
 * (or the base alone, `gained` false), read at R⁻¹ω — bilinear in the map, or the map's own pixels
 * when `own` (the directions its own lat-long texels', unturned).
 */
function baseAlong(base: Base, directions: Float64Array, own: boolean, gained = true): Float32Array {
  const { image, rotation } = base, count = directions.length / 3;
  const gain = gained ? base.gain : { bands: 1, coefficients: [0, 0, 0] };
  const out = new Float32Array(3 * count), d = new Float64Array(3), value = new Float64Array(3);
  const n = shCount(gain.bands), y = new Float64Array(n);
  const turn = !isIdentityQuaternion(rotation);
  const painted = Array.from(gain.coefficients).some((v) => v !== 0);
  for (let t = 0; t < count; t++) {
    if (turn) rotateVector(rotation, directions[3 * t], directions[3 * t + 1], directions[3 * t + 2], d, true);
    else d.set(directions.subarray(3 * t, 3 * t + 3));
    if (own) value.set(image.data.subarray(3 * t, 3 * t + 3));
    else sampleLatLong(image.data, image.width, image.height, d[0], d[1], d[2], value);
    if (painted) evalSH(gain.bands, d[0], d[1], d[2], y);
    for (let c = 0; c < 3; c++) {
      let g = 1;
      if (painted) for (let i = 0; i < n; i++) g += gain.coefficients[3 * i + c] * y[i];
      out[3 * t + c] = g > 0 ? g * value[c] : 0;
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
    const own = base !== null && width === base.image.width && isIdentityQuaternion(base.rotation);
    const diffuse = !needsSH ? new Float32Array(3 * width * height)
      : base ? baseAlong(base, latLongDirections(width), own) : shToLatLong(sh.coefficients, sh.bands, width);
    const lights = specular && needsLights ? cubeToLatLong(specular.cube, width, specular.rotation) : new Float32Array(diffuse.length);
    const image = (data: Float32Array): RGBImage => ({ width, height, data });
    const images: EnvironmentImage[] = [];
    const environment = sum(diffuse, lights);
    if (wanted('environment')) images.push(named('environment', '', image(environment)));
    if (wanted('diffuse')) images.push(named('diffuse', '', image(diffuse)));
    if (wanted('specular')) images.push(named('specular', '', image(lights)));
    if (wantsCorrection) images.push(named('correction', '', image(difference(environment, baseAlong(base, latLongDirections(width), own, false)))));
    return images;
  }
  const size = specular ? specular.cube.size : sizes.faceSize ?? BARE_FACE_SIZE;
  if (!Number.isInteger(size) || size < 1) throw new RangeError(`export: cube face size must be a whole number ≥ 1, got ${size}`);
  const diffuse = !needsSH ? createCubeMap(size)
    : base ? { size, data: baseAlong(base, cubeTexelDirections(size), false) } : shToCube(sh.coefficients, sh.bands, size);
  const lights = !specular || !needsLights ? createCubeMap(size)
    : isIdentityQuaternion(specular.rotation) ? specular.cube : rotateCube(specular.cube, specular.rotation);
  const cubes: [EnvironmentPart, CubeMap][] = [];
  if (wanted('environment')) cubes.push(['environment', { size, data: sum(diffuse.data, lights.data) }]);
  if (wanted('diffuse')) cubes.push(['diffuse', diffuse]);
  if (wanted('specular')) cubes.push(['specular', lights]);
  if (wantsCorrection) {
    cubes.push(['correction', { size, data: difference(sum(diffuse.data, lights.data), baseAlong(base, cubeTexelDirections(size), false, false)) }]);
  }
  if (layout === 'cross') return cubes.map(([part, cube]) => named(part, '-cross', cubeToVerticalCross(cube)));
  if (layout === 'faces') return cubes.flatMap(([part, cube]) => cubeFaceImages(cube, 'three').map(({ name, image }) => named(part, `-${name}`, image)));
  throw new RangeError(`export: layout must be one of ${ENVIRONMENT_LAYOUTS.join(', ')}, got ${String(layout)}`);
}
