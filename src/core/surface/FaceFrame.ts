// The tangent frame of one triangle, the only tangent plane a point inside it has on a polyhedral
// surface: corner positions, unit normal (from the face's vertex order, (p1 − p0) × (p2 − p0)),
// and the gradients of the barycentric weights. With ∇bₖ = n × (p_{k+2} − p_{k+1}) / (2·area), a
// tangent direction d moves the weights at the rate dbₖ = ∇bₖ · d per unit of length, which is
// how a walk finds where it leaves the face. Reloaded in place (one scratch object per walker) so
// that walking allocates nothing per face.

import type { TriangleMesh } from '../mesh/TriangleMesh.ts';

export class FaceFrame {
  face = -1;
  private mesh: TriangleMesh | null = null;
  /** Corner positions p0, p1, p2 (xyz each). */
  readonly p = new Float64Array(9);
  /** Unit normal. */
  readonly n = new Float64Array(3);
  /** ∇b0, ∇b1, ∇b2 (xyz each), in the face plane. */
  readonly grad = new Float64Array(9);
  twiceArea = 0;

  load(mesh: TriangleMesh, face: number): this {
    if (face === this.face && mesh === this.mesh) return this;
    const { positions, indices } = mesh;
    const p = this.p;
    for (let k = 0; k < 3; k++) {
      const v = 3 * indices[3 * face + k];
      p[3 * k] = positions[v];
      p[3 * k + 1] = positions[v + 1];
      p[3 * k + 2] = positions[v + 2];
    }
    const ux = p[3] - p[0], uy = p[4] - p[1], uz = p[5] - p[2];
    const vx = p[6] - p[0], vy = p[7] - p[1], vz = p[8] - p[2];
    let nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const len = Math.hypot(nx, ny, nz);
    this.twiceArea = len;
    nx /= len; ny /= len; nz /= len;
    this.n[0] = nx; this.n[1] = ny; this.n[2] = nz;
    for (let k = 0; k < 3; k++) {
      const i = 3 * ((k + 1) % 3), j = 3 * ((k + 2) % 3);
      const ex = p[j] - p[i], ey = p[j + 1] - p[i + 1], ez = p[j + 2] - p[i + 2];
      this.grad[3 * k] = (ny * ez - nz * ey) / len;
      this.grad[3 * k + 1] = (nz * ex - nx * ez) / len;
      this.grad[3 * k + 2] = (nx * ey - ny * ex) / len;
    }
    this.face = face;
    this.mesh = mesh;
    return this;
  }

  /** Rate of change of weight k along direction d (per unit length). */
  rate(k: number, d: ArrayLike<number>): number {
    const g = this.grad;
    return g[3 * k] * d[0] + g[3 * k + 1] * d[1] + g[3 * k + 2] * d[2];
  }

  /** Model-space position of barycentric weights b. */
  position(b: ArrayLike<number>, out: Float64Array | number[]): void {
    const p = this.p;
    for (let c = 0; c < 3; c++) out[c] = b[0] * p[c] + b[1] * p[3 + c] + b[2] * p[6 + c];
  }

  /** Removes d's normal component in place; returns the remaining length. */
  projectToPlane(d: Float64Array | number[]): number {
    const n = this.n;
    const dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
    d[0] -= dn * n[0]; d[1] -= dn * n[1]; d[2] -= dn * n[2];
    return Math.hypot(d[0], d[1], d[2]);
  }

  /** Interior angle at corner c. */
  cornerAngle(c: number): number {
    const p = this.p;
    const o = 3 * c, a = 3 * ((c + 1) % 3), b = 3 * ((c + 2) % 3);
    const ux = p[a] - p[o], uy = p[a + 1] - p[o + 1], uz = p[a + 2] - p[o + 2];
    const vx = p[b] - p[o], vy = p[b + 1] - p[o + 1], vz = p[b + 2] - p[o + 2];
    const cross = Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
    return Math.atan2(cross, ux * vx + uy * vy + uz * vz);
  }

  /**
   * The corner basis at c: e1 = unit(p_{c+1} − p_c), e2 = n × e1 (so angles from e1 grow towards
   * p_{c+2}, counter-clockwise about n). Written as [e1x, e1y, e1z, e2x, e2y, e2z].
   */
  cornerBasis(c: number, out: Float64Array): void {
    const p = this.p, n = this.n;
    const o = 3 * c, a = 3 * ((c + 1) % 3);
    let x = p[a] - p[o], y = p[a + 1] - p[o + 1], z = p[a + 2] - p[o + 2];
    const l = Math.hypot(x, y, z);
    x /= l; y /= l; z /= l;
    out[0] = x; out[1] = y; out[2] = z;
    out[3] = n[1] * z - n[2] * y;
    out[4] = n[2] * x - n[0] * z;
    out[5] = n[0] * y - n[1] * x;
  }
}

const scratch = new FaceFrame();

/** Model-space position of a surface point. */
export function pointPosition(mesh: TriangleMesh, face: number, bary: ArrayLike<number>): [number, number, number] {
  const out: [number, number, number] = [0, 0, 0];
  scratch.load(mesh, face).position(bary, out);
  return out;
}

/** Unit normal of a face (from its vertex order). */
export function faceNormal(mesh: TriangleMesh, face: number): [number, number, number] {
  const n = scratch.load(mesh, face).n;
  return [n[0], n[1], n[2]];
}
