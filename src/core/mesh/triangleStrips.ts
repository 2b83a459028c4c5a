// Triangle strips unrolled into separate triangles, as PLY `tristrips` elements store them (several
// Stanford 3D Scanning Repository files: one list of vertex indices, strips separated by −1).
//
// Triangle k of a strip, by the OpenGL rule (OpenGL core specification, "Triangle Strips"; the
// glTF 2.0 specification's primitive topologies list the same triangles, cyclically rotated):
// (v[k], v[k+1], v[k+2]) for even k, (v[k+1], v[k], v[k+2]) for odd k. Swapping the first two
// corners of every other triangle gives every triangle of a strip the orientation of its first
// one, so a strip that starts counter-clockwise seen from outside stays counter-clockwise — the
// winding computeVertexNormals turns into outward normals (right-handed, docs/conventions.md).
// Triangles with a repeated index are dropped (strip writers repeat vertices to turn corners and
// to join strips); they still count for the parity, so the triangles after them keep the
// orientation they were written with.

/** Appends the triangles of `strip[start … end)` (one strip, no separators) to `out`. */
function unrollOne(strip: ArrayLike<number>, start: number, end: number, out: number[]): void {
  for (let k = start; k + 2 < end; k++) {
    const parity = (k - start) & 1;
    const a = parity === 0 ? strip[k] : strip[k + 1];
    const b = parity === 0 ? strip[k + 1] : strip[k];
    const c = strip[k + 2];
    if (a === b || b === c || a === c) continue;
    out.push(a, b, c);
  }
}

/**
 * Appends the triangles of `indices`, one or more strips separated by entries for which
 * `isSeparator` is true, to `out` (three indices per triangle, in strip order).
 */
export function unrollTriangleStrips(
  indices: ArrayLike<number>,
  isSeparator: (index: number) => boolean,
  out: number[],
): void {
  let start = 0;
  for (let k = 0; k <= indices.length; k++) {
    if (k === indices.length || isSeparator(indices[k])) {
      unrollOne(indices, start, k, out);
      start = k + 1;
    }
  }
}
