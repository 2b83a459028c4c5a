// Bilinear lookup of a cube map by direction, seamless across face edges as WebGL 2 / OpenGL ES
// 3.0 sample cube maps (§3.8.10: "if a texture sample location would lie in the texture border
// in either u or v, instead select the corresponding texel from the appropriate neighboring
// face"; in a corner, where no neighbouring face has the fourth texel, the recommended value is
// the average of the three available ones — used here).

import { directionToFace, directionToTexel, faceDirection, texelIndex, type CubeMap } from './CubeMap.ts';

const faceST = new Float64Array(3);
const across = new Float64Array(3);

/**
 * Texel index of (face, i, j), where i or j may lie one texel outside the face: the texel of the
 * neighbouring face that the extrapolated texel centre points into (this lands on the
 * neighbour's edge texel, in the row matching j or i). −1 when both lie outside (a corner).
 */
export function seamlessTexelIndex(size: number, face: number, i: number, j: number): number {
  const insideI = i >= 0 && i < size, insideJ = j >= 0 && j < size;
  if (insideI && insideJ) return texelIndex(size, face, i, j);
  if (!insideI && !insideJ) return -1;
  faceDirection(face, (2 * (i + 0.5)) / size - 1, (2 * (j + 0.5)) / size - 1, across);
  return directionToTexel(size, across[0], across[1], across[2]);
}

/** Bilinear, seamless radiance of `cube` along (x, y, z) (any length > 0), into out[offset…+2]. */
export function sampleCube(cube: CubeMap, x: number, y: number, z: number, out: Float32Array | Float64Array | number[], offset = 0): void {
  const { size, data } = cube;
  directionToFace(x, y, z, faceST);
  const face = faceST[0];
  // Texel centres sit at integer coordinates u = s·N − ½.
  const u = faceST[1] * size - 0.5, v = faceST[2] * size - 0.5;
  const i0 = Math.floor(u), j0 = Math.floor(v);
  const fu = u - i0, fv = v - j0;
  const t00 = seamlessTexelIndex(size, face, i0, j0);
  const t10 = seamlessTexelIndex(size, face, i0 + 1, j0);
  const t01 = seamlessTexelIndex(size, face, i0, j0 + 1);
  const t11 = seamlessTexelIndex(size, face, i0 + 1, j0 + 1);
  const w00 = (1 - fu) * (1 - fv), w10 = fu * (1 - fv), w01 = (1 - fu) * fv, w11 = fu * fv;
  for (let c = 0; c < 3; c++) {
    // At most one of the four is a missing corner; it takes the mean of the other three.
    const a = t00 >= 0 ? data[3 * t00 + c] : NaN;
    const b = t10 >= 0 ? data[3 * t10 + c] : NaN;
    const d = t01 >= 0 ? data[3 * t01 + c] : NaN;
    const e = t11 >= 0 ? data[3 * t11 + c] : NaN;
    const v00 = t00 >= 0 ? a : (b + d + e) / 3;
    const v10 = t10 >= 0 ? b : (a + d + e) / 3;
    const v01 = t01 >= 0 ? d : (a + b + e) / 3;
    const v11 = t11 >= 0 ? e : (a + b + d) / 3;
    out[offset + c] = w00 * v00 + w10 * v10 + w01 * v01 + w11 * v11;
  }
}
