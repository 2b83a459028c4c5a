// The specular design as it was before mirror-direction cells (src/core/specular/SpecularDesign.ts
// now): one light per painted point, a k × k matrix updated as vertices are painted, NNLS
// warm-started from the previous intensities. Kept verbatim (imports aside) only as the specular
// benchmark's baseline for a live drag; denseSpecularSolve.ts is the same solve, cold, as the tests'
// oracle.
//
// The specular half of a design (paper §3.1 "Specular Brush", §4.2): painted highlights →
// lights in a cube map whose shading from the painting eye is the painted colour.
//
// Every painted vertex j (nearest specular stroke wins, as for diffuse strokes), seen from its
// stroke's eye e_j, has μ_j = n·v and mirror direction r_j = 2μ_j n − v; in the design's frame
// ρ_j = R_s⁻¹ r_j, R_s the stroke's `rotation` (CONTRACT.md: a stroke counts in the frame it was
// painted in, exactly as DiffuseDesign treats its rows). It places one light there: the
// footprint b̂_j of lightFootprint.ts (radius from the lobe) with intensity w_j (RGB). The light
// cube is L = Σ_j w_j b̂_j, and the shading of specularShading.ts gives at painted vertex i
//   S_i = k_s ⊙ g(μ_i) Σ_j A_ij w_j,   A_ij = Σ_u p_ju K(ρ_i · d_u),
// p_ju the share of light j's power in source-level texel u (sourceFootprint) — the very sum
// the shading evaluates, so a solution with S_i = painted colour_i is exact in the viewport too.
// Neighbouring lights overlap (A is far from diagonal), so dividing each colour by its own
// BRDF (the paper's rule) would overshoot; instead, per channel c, the intensities solve
//   min Σ_i (g_i (A w_c)_i − colour_ic / k_s,c)²  subject to  w_c ≥ 0
// (rows weighted by g so the residual is in radiance / k_s), by NNLS on G = diag(g) A
// (nnlsColumns: only the entries of GᵀG the passive set needs are formed).
// Where a non-negative exact solution exists (strokes the lobe can resolve), the fit is exact;
// otherwise it is the least-squares best (a highlight narrower than the lobe cannot be painted
// sharper than the lobe), and solve().fit reports how close it came.
//
// Incremental: painted vertices live in slots; a vertex that changes hands recomputes its slot's
// row and column of G, O(k · footprint) for k painted vertices, so extending a stroke by a few
// vertices costs that plus a warm-started NNLS, not a rebuild. Memory: G is C × C doubles for a
// slot capacity C (the painted count rounded up to a power of two): 8 MB at 1,000 painted
// vertices, 134 MB at 4,000.

import type { Quaternion, Stroke } from '../src/core/formats/Session.ts';
import type { TriangleMesh } from '../src/core/mesh/TriangleMesh.ts';
import { StrokeAssignment } from '../src/core/strokes/StrokeAssignment.ts';
import { StrokeError } from '../src/core/strokes/StrokeError.ts';
import { targetsOf, type PaintTargets } from '../src/core/strokes/paintTargets.ts';
import { createCubeMap, cubeTexelDirections } from '../src/core/specular/CubeMap.ts';
import { DEFAULT_SPECULAR_FACE_SIZE, type SpecularLobe, type SpecularMaterial } from '../src/core/specular/SpecularMaterial.ts';
import type { SpecularFit, SpecularLighting } from '../src/core/specular/SpecularLighting.ts';
import { lobeKernel, viewScaleFunction, type LobeKernel } from '../src/core/specular/specularLobe.ts';
import { footprintRadius, lightFootprint, sourceFootprint, type LightFootprint, type SourceFootprint } from '../src/core/specular/lightFootprint.ts';
import { recommendedFaceSize, sourceLevelSize, specularSources } from '../src/core/specular/specularSources.ts';
import { vertexMirror } from '../src/core/specular/specularShading.ts';
import { isIdentityQuaternion } from '../src/core/specular/rotateDirection.ts';
import { nnlsColumns } from '../src/core/specular/nnls.ts';

export interface SpecularDesignOptions {
  /** Smallest cube face size (default 128); sharp lobes get a larger one (recommendedFaceSize). */
  faceSize?: number;
}

export { DEFAULT_SPECULAR_FACE_SIZE };

function sameLobe(a: SpecularLobe, b: SpecularLobe): boolean {
  if (a.model !== b.model) return false;
  return a.model === 'phong' ? a.shininess === (b as typeof a).shininess : a.roughness === (b as typeof a).roughness;
}

export class DenseSpecularDesign {
  private strokes: Stroke[] = [];
  private readonly assignment: StrokeAssignment;
  private material: SpecularMaterial;
  private readonly minimumFaceSize: number;
  private size = 0;
  private level = 0;
  private radius = 0;
  private kernel: LobeKernel = () => 0;
  private viewScale: (mu: number) => number = () => 1;
  private levelDirections: Float64Array = new Float64Array(0);

  // Slots (one per constrained painted vertex), capacity C.
  private capacity = 0;
  private slotOfVertex: Int32Array;
  private vertexOfSlot = new Int32Array(0);
  private strokeOfSlot = new Int32Array(0);
  private active = new Uint8Array(0);
  private rho = new Float64Array(0);
  private g = new Float64Array(0);
  private weights = new Float64Array(0);
  private footprints: (LightFootprint | null)[] = [];
  private sourceFootprints: (SourceFootprint | null)[] = [];
  /** G_ij (row i: painted vertex, column j: its light), column-major C×C: G[j·C + i]. */
  private G = new Float64Array(0);
  private free: number[] = [];
  private activeCount = 0;
  /** The active slots, in no particular order, and each slot's position in that list. */
  private activeList = new Int32Array(0);
  private positionInList = new Int32Array(0);
  /** 1 for painted vertices whose eye sees their back (no constraint). */
  private readonly unseen: Uint8Array;
  private readonly mirror = new Float64Array(3);

  constructor(readonly mesh: TriangleMesh, material: SpecularMaterial, options: SpecularDesignOptions = {}) {
    this.assignment = new StrokeAssignment(mesh);
    this.slotOfVertex = new Int32Array(mesh.positions.length / 3).fill(-1);
    this.unseen = new Uint8Array(mesh.positions.length / 3);
    this.minimumFaceSize = options.faceSize ?? DEFAULT_SPECULAR_FACE_SIZE;
    this.material = { ...material, specular: [...material.specular] } as SpecularMaterial;
    this.configureLobe();
    this.grow(16);
  }

  /** Face size of the cube for the current lobe (at least the requested size). */
  get faceSize(): number {
    return this.size;
  }

  /** Face size of the source level shading sums over (specularSources.ts). */
  get levelSize(): number {
    return this.level;
  }

  /** Painted vertices used as constraints (seen from their eye). */
  get paintedVertexCount(): number {
    return this.activeCount;
  }

  /** The specular strokes' painted vertices with their colours, in vertex order. */
  targets(): PaintTargets {
    return targetsOf(this.assignment.owner, this.strokes);
  }

  /**
   * Replaces every stroke (only specular ones are used): rebuilds assignment and matrices —
   * unless only colours changed (a recoloured stroke), which needs no more than a new solve.
   */
  setStrokes(strokes: readonly Stroke[]): void {
    if (strokes.length === this.strokes.length && strokes.every((s, k) => sameGeometry(s, this.strokes[k]))) {
      this.strokes = [...strokes];
      return;
    }
    this.strokes = [...strokes];
    this.assignment.clear();
    this.resetSlots();
    this.strokes.forEach((stroke, index) => {
      if (stroke.kind === 'specular') {
        this.checkEye(stroke);
        this.assignment.claim(index, stroke);
      }
    });
    const owner = this.assignment.owner;
    for (let v = 0; v < owner.length; v++) if (owner[v] >= 0) this.place(v);
  }

  /**
   * While a stroke is being drawn (as DiffuseDesign.updateLastStroke): a new id is appended;
   * a path that only grew visits its new segments, a vertex list that only grew claims its new
   * vertices; anything else rebuilds.
   */
  updateLastStroke(stroke: Stroke): void {
    const last = this.strokes.length - 1;
    const previous = last >= 0 ? this.strokes[last] : undefined;
    if (!previous || previous.id !== stroke.id) {
      this.strokes.push(stroke);
      if (stroke.kind === 'specular') this.claimIncrementally(this.strokes.length - 1, stroke, 0);
      return;
    }
    this.strokes[last] = stroke;
    if (stroke.kind !== 'specular' && previous.kind !== 'specular') return;
    if (sameGeometry(previous, stroke)) return; // recoloured: the solve reads the new colour
    if (grewAlongPath(previous, stroke)) this.claimIncrementally(last, stroke, previous.path!.length);
    else if (grewVertexList(previous, stroke)) this.claimIncrementally(last, stroke, 0);
    else this.setStrokes(this.strokes);
  }

  /** A new material: a new lobe rebuilds the lights; a new k_s only rescales the targets. */
  setMaterial(material: SpecularMaterial): void {
    const lobeChanged = !sameLobe(material, this.material);
    this.material = { ...material, specular: [...material.specular] } as SpecularMaterial;
    if (!lobeChanged) return;
    this.configureLobe();
    this.resetSlots();
    const owner = this.assignment.owner;
    for (let v = 0; v < owner.length; v++) if (owner[v] >= 0) this.place(v);
  }

  /**
   * Solves the intensities and builds the cube; `rotation` is the session rotation. By default
   * the NNLS starts from the previous intensities (cheap while painting); `warmStart: false`
   * solves from scratch, exactly as a fresh design of the same strokes does (for exports that
   * must match the command line light for light — the fit is the same either way).
   */
  solve(rotation: Quaternion, options: { warmStart?: boolean } = {}): SpecularLighting {
    const warm = options.warmStart ?? true;
    const C = this.capacity;
    // Slots in vertex order, so the solve sees the same problem however the strokes were edited.
    const slots = Array.from(this.activeList.subarray(0, this.activeCount)).sort((a, b) => this.vertexOfSlot[a] - this.vertexOfSlot[b]);
    const k = slots.length;
    const ks = this.material.specular;
    // The k × k system in vertex order, column-major.
    const A = new Float64Array(k * k);
    for (let b = 0; b < k; b++) {
      const column = slots[b] * C;
      for (let a = 0; a < k; a++) A[b * k + a] = this.G[column + slots[a]];
    }
    // Targets per channel in units of k_s: colour / k_s (rows already carry g).
    const targets = new Float64Array(3 * k);
    for (let a = 0; a < k; a++) {
      const color = this.strokes[this.strokeOfSlot[slots[a]]].color;
      for (let c = 0; c < 3; c++) targets[3 * a + c] = ks[c] > 0 ? color[c] / ks[c] : 0;
    }
    const solution = new Float64Array(3 * k);
    const b = new Float64Array(k);
    const initial = new Float64Array(k);
    let reference = -1;
    for (let c = 0; c < 3; c++) {
      if (!(ks[c] > 0)) continue;
      const scale = reference >= 0 ? proportion(targets, reference, c, k) : -1;
      if (scale >= 0) {
        // Proportional targets (a grey or single-colour design) have proportional solutions.
        for (let a = 0; a < k; a++) solution[3 * a + c] = scale * solution[3 * a + reference];
        continue;
      }
      for (let a = 0; a < k; a++) {
        b[a] = targets[3 * a + c];
        initial[a] = warm ? this.weights[3 * slots[a] + c] : 0;
      }
      const { x } = nnlsColumns(A, k, k, b, { initial });
      for (let a = 0; a < k; a++) solution[3 * a + c] = x[a];
      if (reference < 0) reference = c;
    }
    this.weights.fill(0);
    for (let a = 0; a < k; a++) for (let c = 0; c < 3; c++) this.weights[3 * slots[a] + c] = solution[3 * a + c];

    // The cube: every light's footprint times its intensity.
    const cube = createCubeMap(this.faceSize);
    let lightCount = 0;
    for (let a = 0; a < k; a++) {
      const wr = solution[3 * a], wg = solution[3 * a + 1], wb = solution[3 * a + 2];
      if (wr === 0 && wg === 0 && wb === 0) continue;
      lightCount++;
      const fp = this.footprints[slots[a]]!;
      for (let q = 0; q < fp.texels.length; q++) {
        const p = 3 * fp.texels[q], b = fp.radiance[q];
        cube.data[p] += wr * b;
        cube.data[p + 1] += wg * b;
        cube.data[p + 2] += wb * b;
      }
    }
    const material = { ...this.material, specular: [...ks] } as SpecularMaterial;
    return {
      cube,
      sources: specularSources(cube, material),
      material,
      rotation: [rotation[0], rotation[1], rotation[2], rotation[3]],
      lightCount,
      fit: this.fitOf(slots, A, solution),
    };
  }

  // ---- internals ---------------------------------------------------------------------------

  private configureLobe(): void {
    const lobe = this.material;
    this.size = recommendedFaceSize(lobe, this.minimumFaceSize);
    this.level = sourceLevelSize(this.size, lobe);
    this.radius = footprintRadius(this.faceSize, lobe);
    this.kernel = lobeKernel(lobe);
    this.viewScale = viewScaleFunction(lobe);
    this.levelDirections = cubeTexelDirections(this.levelSize);
  }

  private checkEye(stroke: Stroke): void {
    if (!stroke.eye || stroke.eye.length !== 3 || !stroke.eye.every(Number.isFinite)) {
      throw new StrokeError(stroke.id, 'eye: a specular stroke needs the eye position it was painted from');
    }
  }

  private claimIncrementally(index: number, stroke: Stroke, fromPoint: number): void {
    this.checkEye(stroke);
    const changed: number[] = [];
    this.assignment.claim(index, stroke, (v) => { changed.push(v); }, fromPoint);
    for (const v of changed) this.place(v);
  }

  private resetSlots(): void {
    this.slotOfVertex.fill(-1);
    this.active.fill(0);
    this.G.fill(0);
    this.weights.fill(0);
    this.footprints.fill(null);
    this.sourceFootprints.fill(null);
    this.free = [];
    for (let s = this.capacity - 1; s >= 0; s--) this.free.push(s);
    this.activeCount = 0;
    this.unseen.fill(0);
  }

  private grow(capacity: number): void {
    const old = this.capacity;
    const resize = <T extends Float64Array | Int32Array | Uint8Array>(a: T, per: number): T => {
      const b = new (a.constructor as { new (n: number): T })(capacity * per);
      b.set(a);
      return b;
    };
    this.vertexOfSlot = resize(this.vertexOfSlot, 1);
    this.strokeOfSlot = resize(this.strokeOfSlot, 1);
    this.active = resize(this.active, 1);
    this.rho = resize(this.rho, 3);
    this.g = resize(this.g, 1);
    this.weights = resize(this.weights, 3);
    this.activeList = resize(this.activeList, 1);
    this.positionInList = resize(this.positionInList, 1);
    const G = new Float64Array(capacity * capacity);
    for (let j = 0; j < old; j++) G.set(this.G.subarray(j * old, (j + 1) * old), j * capacity);
    this.G = G;
    for (let s = capacity - 1; s >= old; s--) this.free.push(s);
    this.footprints.length = capacity;
    this.sourceFootprints.length = capacity;
    this.footprints.fill(null, old);
    this.sourceFootprints.fill(null, old);
    this.capacity = capacity;
  }

  /** Vertex v's owner is (now) assignment.owner[v]: create, update or retire its slot. */
  private place(v: number): void {
    const owner = this.assignment.owner[v];
    const had = this.slotOfVertex[v];
    this.unseen[v] = 0;
    if (owner < 0) {
      if (had >= 0) this.retire(had);
      return;
    }
    const stroke = this.strokes[owner];
    const rotation = stroke.rotation && !isIdentityQuaternion(stroke.rotation) ? stroke.rotation : null;
    const mu = vertexMirror(this.mesh, v, stroke.eye!, rotation, this.mirror);
    if (mu === 0) {
      if (had >= 0) this.retire(had);
      this.unseen[v] = 1;
      return;
    }
    let s = had;
    if (s < 0) {
      if (this.free.length === 0) this.grow(2 * this.capacity);
      s = this.free.pop()!;
      this.slotOfVertex[v] = s;
      this.vertexOfSlot[s] = v;
    }
    this.strokeOfSlot[s] = owner;
    this.rho.set(this.mirror, 3 * s);
    this.g[s] = this.viewScale(mu);
    const fp = lightFootprint(this.faceSize, this.mirror[0], this.mirror[1], this.mirror[2], this.radius);
    this.footprints[s] = fp;
    this.sourceFootprints[s] = sourceFootprint(fp, this.faceSize, this.levelSize);
    this.refreshSlot(s);
  }

  /** G_ij = g_i Σ_u p_ju K(ρ_i · d_u). */
  private entry(i: number, j: number): number {
    const fp = this.sourceFootprints[j]!;
    const d = this.levelDirections;
    const x = this.rho[3 * i], y = this.rho[3 * i + 1], z = this.rho[3 * i + 2];
    let sum = 0;
    for (let q = 0; q < fp.texels.length; q++) {
      const t = 3 * fp.texels[q];
      sum += fp.fractions[q] * this.kernel(x * d[t] + y * d[t + 1] + z * d[t + 2]);
    }
    return this.g[i] * sum;
  }

  /** Slot s's row and column of G changed (or s is new): recompute them. O(k·footprint). */
  private refreshSlot(s: number): void {
    const C = this.capacity;
    const G = this.G;
    if (!this.active[s]) this.activate(s);
    const list = this.activeList, k = this.activeCount;
    for (let a = 0; a < k; a++) {
      const i = list[a];
      G[s * C + i] = this.entry(i, s); // light s seen at painted vertex i
      G[i * C + s] = this.entry(s, i); // light i seen at painted vertex s
    }
  }

  private activate(s: number): void {
    this.active[s] = 1;
    this.positionInList[s] = this.activeCount;
    this.activeList[this.activeCount++] = s;
  }

  private retire(s: number): void {
    const C = this.capacity;
    const list = this.activeList, k = this.activeCount;
    for (let a = 0; a < k; a++) {
      const t = list[a];
      this.G[t * C + s] = 0;
      this.G[s * C + t] = 0;
    }
    const p = this.positionInList[s];
    const lastSlot = list[k - 1];
    list[p] = lastSlot;
    this.positionInList[lastSlot] = p;
    this.activeCount = k - 1;
    this.active[s] = 0;
    this.slotOfVertex[this.vertexOfSlot[s]] = -1;
    this.weights.fill(0, 3 * s, 3 * s + 3);
    this.footprints[s] = null;
    this.sourceFootprints[s] = null;
    this.free.push(s);
  }

  private fitOf(slots: number[], A: Float64Array, solution: Float64Array): SpecularFit {
    const ks = this.material.specular;
    const k = slots.length;
    const shaded = new Float64Array(3 * k);
    for (let b = 0; b < k; b++) {
      for (let c = 0; c < 3; c++) {
        const w = solution[3 * b + c];
        if (w === 0) continue;
        for (let a = 0; a < k; a++) shaded[3 * a + c] += A[b * k + a] * w;
      }
    }
    let sq = 0, maxError = 0, maxExcess = 0;
    for (let a = 0; a < k; a++) {
      const color = this.strokes[this.strokeOfSlot[slots[a]]].color;
      for (let c = 0; c < 3; c++) {
        const err = ks[c] * shaded[3 * a + c] - (ks[c] > 0 ? color[c] : 0);
        sq += err * err;
        maxError = Math.max(maxError, Math.abs(err));
        maxExcess = Math.max(maxExcess, err);
      }
    }
    let unseen = 0;
    for (let v = 0; v < this.unseen.length; v++) unseen += this.unseen[v];
    return { constrained: k, unseen, rmsError: k > 0 ? Math.sqrt(sq / (3 * k)) : 0, maxError, maxExcess };
  }
}

/** λ ≥ 0 with targets[·, c] = λ · targets[·, ref] to 1e-12, or −1 if the channels differ. */
function proportion(targets: Float64Array, ref: number, c: number, k: number): number {
  let lambda = NaN;
  for (let a = 0; a < k; a++) {
    const r = targets[3 * a + ref], t = targets[3 * a + c];
    if (Number.isNaN(lambda) && r !== 0) lambda = t / r;
  }
  if (!(lambda >= 0)) return -1;
  for (let a = 0; a < k; a++) {
    const r = targets[3 * a + ref], t = targets[3 * a + c];
    if (Math.abs(t - lambda * r) > 1e-12 * Math.max(Math.abs(t), Math.abs(r))) return -1;
  }
  return lambda;
}

function grewAlongPath(previous: Stroke, next: Stroke): boolean {
  const before = previous.path;
  const after = next.path;
  if (!before || !after || previous.vertices || next.vertices) return false;
  if (previous.kind !== next.kind || previous.radius !== next.radius) return false;
  if (previous.color.some((c, k) => c !== next.color[k])) return false;
  if (!sameVector(previous.eye, next.eye) || !sameVector(previous.rotation, next.rotation)) return false;
  if (after.length < before.length) return false;
  const k = before.length - 1;
  return k < 0 || (after[k].face === before[k].face && after[k].bary.every((w, i) => w === before[k].bary[i]));
}

/** Everything but the colour is the same: the same vertices, seen from the same eye and frame. */
function sameGeometry(a: Stroke, b: Stroke): boolean {
  if (a === b) return true;
  if (a.id !== b.id || a.kind !== b.kind || a.radius !== b.radius) return false;
  if (!sameVector(a.eye, b.eye) || !sameVector(a.rotation, b.rotation) || !sameVector(a.vertices, b.vertices)) return false;
  if (!a.path || !b.path) return a.path === b.path;
  return a.path.length === b.path.length && a.path.every((p, k) => p.face === b.path![k].face && sameVector(p.bary, b.path![k].bary));
}

/** Same vertex stroke with vertices appended: claiming it again only moves the new ones. */
function grewVertexList(previous: Stroke, next: Stroke): boolean {
  const before = previous.vertices, after = next.vertices;
  if (!before || !after || previous.path || next.path || previous.kind !== next.kind) return false;
  if (previous.color.some((c, k) => c !== next.color[k])) return false;
  if (!sameVector(previous.eye, next.eye) || !sameVector(previous.rotation, next.rotation)) return false;
  return after.length >= before.length && before.every((v, k) => after[k] === v);
}

function sameVector(a?: readonly number[], b?: readonly number[]): boolean {
  if (!a || !b) return a === b;
  return a.length === b.length && a.every((x, i) => x === b[i]);
}
