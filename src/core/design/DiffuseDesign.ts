// The diffuse half of a design: strokes → painted targets → normal equations → non-negative SH
// lighting (paper §4.1). The app and the command line both drive this one class, so what the
// viewport shows and what `illumbrush solve` writes are the same numbers.
//
// Frames (docs/contract.md): the solve finds C, the lighting in the design's own frame; what is shown
// and exported is the session rotation applied to it, R(q) C. A stroke painted while the rotation
// was q_s saw R(q_s) C, so its rows constrain T · M(q_s) C, i.e. the row (M(q_s))ᵀ T.
//
// With a base environment (BaseEnvironment.ts) the solve is for the gain g = 1 + γ on the base:
// C = C₀ + Γ γ per channel, on targets less the base's own shading, γ ≥ −1 on the constraint
// directions (a darkening goes down to zero light). Least change: the unpainted model should look
// as it does under the base as far as the paint allows, so the correction's shading of every
// vertex is a weak prior, LEAST_CHANGE · (painted weight / all vertices' weight) · Σ_v (T_v · c)²,
// which a painted region's few constraints cannot otherwise bound (with the solve's tiny ridge
// alone, a warm dab on a torus's top changed its underside by more than the dab asked; at 0.1 the
// underside changes by a third of it and the dab is met within 3 %: test/cli-environment.test.ts).

import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import type { SolverSettings, Stroke } from '../formats/Session.ts';
import type { Quaternion, Vec3 } from '../math/geometry.ts';
import { NormalEquations } from '../solve/NormalEquations.ts';
import { LightingSolver } from '../solve/LightingSolver.ts';
import { StrokeAssignment } from '../strokes/StrokeAssignment.ts';
import { targetsOf, type PaintTargets } from '../strokes/paintTargets.ts';
import type { DesignLighting } from './DesignLighting.ts';
import { defaultLighting } from './shading.ts';
import { isIdentityQuaternion } from '../rotation/quaternion.ts';
import { rotateLighting } from './lightingRotation.ts';
import { shRotationMatrix, rotateSHVectorTransposed } from '../rotation/shRotation.ts';
import { grewAlongPath } from '../strokes/strokeChanges.ts';
import type { BaseEnvironment } from '../environment/BaseEnvironment.ts';
import { congruence, gramBlock, gramTimes } from '../environment/gainField.ts';

/** The least-change prior's weight beside the paint (see above): the paint is met to about this fraction. */
const LEAST_CHANGE = 0.1;

export class DiffuseDesign {
  private strokes: Stroke[] = [];
  private readonly assignment: StrokeAssignment;
  private readonly solver = new LightingSolver();
  /** Values per vertex in `transfer`. */
  private readonly stride: number;
  /**
   * Bands the normal equations cover: the solve's largest band count. Rows are only as long as
   * the solve needs (an add costs n², so 9 values instead of 64 is ~50× cheaper).
   */
  private bands: number;
  private equations: NormalEquations;
  /** Per stroke: M(q_s) (n×n row-major, block-diagonal), or null for the identity. */
  private frames: (Float64Array | null)[] = [];
  private rotatedRow: Float64Array;
  private albedo: Vec3;
  private base_: BaseEnvironment | null = null;
  /** Per channel (the gain's normal matrix differs by channel). */
  private readonly gainSolvers = [new LightingSolver(), new LightingSolver(), new LightingSolver()];
  private gain_: DesignLighting | null = null;
  /** Σ_v T_v T_vᵀ over every vertex at `bands` (the least-change prior), made on first need. */
  private appearance: { n: number; H: Float64Array; trace: number } | null = null;

  constructor(
    readonly mesh: TriangleMesh,
    readonly transfer: Float32Array,
    readonly transferBands: number,
    albedo: Vec3,
  ) {
    this.stride = transferBands * transferBands;
    const vertexTotal = mesh.positions.length / 3;
    if (transfer.length !== vertexTotal * this.stride) {
      throw new Error(`design: transfer has ${transfer.length} values, expected ${vertexTotal} vertices × ${this.stride}`);
    }
    this.assignment = new StrokeAssignment(mesh);
    this.bands = transferBands;
    this.equations = new NormalEquations(this.stride);
    this.rotatedRow = new Float64Array(this.stride);
    this.albedo = [...albedo];
  }

  get paintedVertexCount(): number {
    return this.equations.rows;
  }

  /** The painted vertices with their targets, in vertex order. */
  targets(): PaintTargets {
    return targetsOf(this.assignment.owner, this.strokes);
  }

  /** Replaces every stroke: rebuilds the assignment and the normal equations from scratch. */
  setStrokes(strokes: readonly Stroke[]): void {
    this.strokes = [...strokes];
    this.frames = this.strokes.map((s) => this.frameOf(s));
    this.assignment.clear();
    this.equations.clear();
    this.strokes.forEach((stroke, index) => {
      if (stroke.kind === 'diffuse') this.assignment.claim(index, stroke);
    });
    const owner = this.assignment.owner;
    for (let v = 0; v < owner.length; v++) if (owner[v] >= 0) this.row(v, owner[v], +1);
  }

  /**
   * While a stroke is being drawn: `stroke` is the newest stroke (a new id is appended). When only
   * its path grew, only the new segments are visited and the normal equations change by the
   * vertices that changed hands; anything else falls back to a rebuild.
   */
  updateLastStroke(stroke: Stroke): void {
    const last = this.strokes.length - 1;
    const previous = last >= 0 ? this.strokes[last] : undefined;
    if (!previous || previous.id !== stroke.id) {
      this.strokes.push(stroke);
      this.frames.push(this.frameOf(stroke));
      if (stroke.kind === 'diffuse') this.claimIncrementally(this.strokes.length - 1, stroke, 0);
      return;
    }
    this.strokes[last] = stroke;
    if (previous.kind !== 'diffuse' && stroke.kind !== 'diffuse') return; // no diffuse paint changed
    if (stroke.kind === 'diffuse' && grewAlongPath(previous, stroke)) {
      this.claimIncrementally(last, stroke, previous.path!.length);
    } else {
      this.setStrokes(this.strokes);
    }
  }

  setAlbedo(albedo: Vec3): void {
    if (albedo.every((a, c) => a === this.albedo[c])) return;
    this.albedo = [...albedo];
    this.setStrokes(this.strokes); // targets are radiance / albedo
  }

  /**
   * The normal equations of the painted rows at the bands `settings` allows (targets: radiance /
   * albedo), for a solve that adds rows of its own (coupledSolve.ts). Do not modify.
   */
  normalEquations(settings: SolverSettings): NormalEquations {
    const bands = Math.min(settings.bands, this.transferBands);
    if (bands !== this.bands) this.resize(bands);
    return this.equations;
  }

  /** The base light the strokes correct (null: they paint from nothing). */
  get base(): BaseEnvironment | null {
    return this.base_;
  }

  setBase(base: BaseEnvironment | null): void {
    this.base_ = base;
    this.gain_ = null;
    for (const s of this.gainSolvers) s.reset();
  }

  /** The last solve's gain correction γ over the base (design frame, coefficient-major RGB; g = 1 + γ); null without a base. */
  get gain(): DesignLighting | null {
    return this.gain_;
  }

  get surfaceAlbedo(): Vec3 {
    return [...this.albedo];
  }

  /** The lighting that best makes the painted colours, shown with the session rotation applied. */
  solve(settings: SolverSettings, rotation: Quaternion): DesignLighting {
    const bands = Math.min(settings.bands, this.transferBands);
    if (bands !== this.bands) this.resize(bands);
    let lighting: DesignLighting;
    const base = this.base_;
    if (this.equations.rows === 0) {
      lighting = base ? baseLighting(base, bands) : defaultLighting();
      this.gain_ = base ? { bands, coefficients: new Float64Array(3 * bands * bands) } : null;
    } else if (base) {
      ({ lighting, gain: this.gain_ } = this.solveGain(base, settings, bands));
    } else {
      const result = this.solver.solve(this.equations, {
        maxBands: bands,
        nonNegative: settings.nonNegative,
        adaptive: settings.adaptive,
      });
      lighting = { bands: result.bands, coefficients: result.coefficients };
    }
    return isIdentityQuaternion(rotation) ? lighting : rotateLighting(lighting, rotation);
  }

  /**
   * Over a base: the normal equations of the correction c = C − C₀ (the painted rows' targets less
   * the base's shading, and the least-change prior), at the bands `settings` allows. Null without a base.
   */
  correctionEquations(settings: SolverSettings): NormalEquations | null {
    const base = this.base_;
    if (!base) return null;
    const ne = this.normalEquations(settings).shiftedBy(base.sh), n = ne.n;
    if (this.appearance?.n !== n) {
      const H = new Float64Array(n * n);
      const V = this.mesh.positions.length / 3;
      for (let v = 0; v < V; v++) {
        const o = v * this.stride;
        for (let i = 0; i < n; i++) {
          const t = this.transfer[o + i];
          if (t === 0) continue;
          for (let j = 0; j < n; j++) H[i * n + j] += t * this.transfer[o + j];
        }
      }
      let trace = 0;
      for (let i = 0; i < n; i++) trace += H[i * n + i];
      this.appearance = { n, H, trace };
    }
    let painted = 0;
    for (let i = 0; i < n; i++) painted += ne.H[i * n + i];
    if (ne.rows > 0 && this.appearance.trace > 0) {
      const weight = (LEAST_CHANGE * painted) / this.appearance.trace;
      for (let k = 0; k < n * n; k++) ne.H[k] += weight * this.appearance.H[k];
    }
    return ne;
  }

  /** C = C₀ + Γ γ per channel, γ the least-squares gain with γ ≥ −1 on the constraint directions. */
  private solveGain(base: BaseEnvironment, settings: SolverSettings, bands: number): { lighting: DesignLighting; gain: DesignLighting } {
    const shifted = this.correctionEquations(settings)!, n = shifted.n;
    const lighting = baseLighting(base, bands), gain = { bands, coefficients: new Float64Array(3 * n) };
    for (let c = 0; c < 3; c++) {
      const gram = gramBlock(base, c, n);
      const channel = new NormalEquations(n);
      channel.H.set(congruence(gram, shifted.H, n));
      channel.rhs.set(gramTimes(gram, n, shifted.rhs, n, 1, c * n), c * n);
      channel.rows = shifted.rows;
      const result = this.gainSolvers[c].solve(channel, { maxBands: bands, nonNegative: settings.nonNegative, adaptive: settings.adaptive, floor: -1 });
      const k = result.bands * result.bands;
      const correction = gramTimes(gram, n, result.coefficients, k, 3, c);
      for (let i = 0; i < n; i++) lighting.coefficients[3 * i + c] += correction[i];
      for (let i = 0; i < k; i++) gain.coefficients[3 * i + c] = result.coefficients[3 * i + c];
    }
    return { lighting, gain };
  }

  private resize(bands: number): void {
    this.bands = bands;
    this.equations = new NormalEquations(bands * bands);
    this.rotatedRow = new Float64Array(bands * bands);
    this.setStrokes(this.strokes);
  }

  private claimIncrementally(index: number, stroke: Stroke, fromPoint: number): void {
    this.assignment.claim(index, stroke, (v, previousOwner) => {
      if (previousOwner >= 0) this.row(v, previousOwner, -1);
      this.row(v, index, +1);
    }, fromPoint);
  }

  private frameOf(stroke: Stroke): Float64Array | null {
    if (!stroke.rotation || isIdentityQuaternion(stroke.rotation)) return null;
    return shRotationMatrix(this.bands, stroke.rotation);
  }

  /** Adds (sign +1) or removes (−1) vertex v's row with stroke `index`'s target. */
  private row(v: number, index: number, sign: 1 | -1): void {
    const color = this.strokes[index].color;
    // Targets for Σ Tᵢ cᵢ: the painted radiance divided by albedo; a black channel asks nothing.
    const r = this.albedo[0] > 0 ? color[0] / this.albedo[0] : 0;
    const g = this.albedo[1] > 0 ? color[1] / this.albedo[1] : 0;
    const b = this.albedo[2] > 0 ? color[2] / this.albedo[2] : 0;
    const frame = this.frames[index];
    let row: ArrayLike<number> = this.transfer;
    let offset = v * this.stride;
    if (frame) {
      row = rotateSHVectorTransposed(frame, this.transfer, this.bands, offset, this.rotatedRow);
      offset = 0;
    }
    if (sign > 0) this.equations.add(row, offset, r, g, b);
    else this.equations.remove(row, offset, r, g, b);
  }
}

/** The base's SH light at `bands` bands (its first bands² coefficients). */
function baseLighting(base: BaseEnvironment, bands: number): DesignLighting {
  return { bands, coefficients: base.sh.slice(0, 3 * bands * bands) };
}
