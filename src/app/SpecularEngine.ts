// The app's side of the specular design (paper §3.1 "Specular Brush", §4.2): one SpecularDesign
// per model, fed the same visible strokes (and the same live stroke) as the diffuse design so that
// stroke indices agree, re-solved from the painting eyes whenever strokes or the lobe change. The
// result (a cube of lights and its source list) goes to the viewport, which prefilters it on the
// GPU (render/SpecularCubeTexture.ts). DOM-free.

import type { BaseEnvironment } from '../core/environment/BaseEnvironment.ts';
import { baseCoupling, baseSpecularSources } from '../core/environment/baseHighlight.ts';
import type { Material, Session, SolverSettings, Stroke } from '../core/formats/Session.ts';
import type { Quaternion } from '../core/math/geometry.ts';
import type { DiffuseDesign } from '../core/design/DiffuseDesign.ts';
import type { CoupledLighting, CoupledSolver } from '../core/design/coupledSolve.ts';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import type { PaintTargets } from '../core/strokes/paintTargets.ts';
import { IDENTITY_QUATERNION } from '../core/rotation/quaternion.ts';
import { SpecularDesign } from '../core/specular/SpecularDesign.ts';
import type { SpecularLighting } from '../core/specular/SpecularLighting.ts';
import { specularFaceSizeOf, specularMaterialOf, type SpecularMaterial } from '../core/specular/SpecularMaterial.ts';

function sameMaterial(a: SpecularMaterial, b: SpecularMaterial): boolean {
  if (a.model !== b.model || a.specular.some((c, k) => c !== b.specular[k])) return false;
  return a.model === 'phong' ? a.shininess === (b as typeof a).shininess : a.roughness === (b as typeof a).roughness;
}

/** NNLS gradient evaluations per live update (SpecularDesign.solve `passes`). */
export const LIVE_PASSES = 1;

export interface SpecularSolveReport {
  lighting: SpecularLighting;
  /** updateLastStroke/setStrokes + solve, on the CPU. */
  milliseconds: number;
}

export class SpecularEngine {
  private design: SpecularDesign | null = null;
  private mesh: TriangleMesh | null = null;
  private faceSize = 0;
  private material: SpecularMaterial | null = null;
  /** Time spent on stroke updates since the last solve (added to the solve's report). */
  private pendingMs = 0;
  lighting: SpecularLighting | null = null;
  /** Whether the last solve was a live one (stopped early). */
  unsettled = false;
  /** A base environment the lights' own solve paints over (uncoupled; the coupled solve sees it through the diffuse design). */
  base: BaseEnvironment | null = null;

  /**
   * The design for `mesh` with the session's material and cube size; returns true when it was
   * rebuilt (a new mesh or cube size: it then needs its strokes again). Throws SessionError for a
   * material it cannot read.
   */
  configure(mesh: TriangleMesh, session: Session): boolean {
    const material = specularMaterialOf(session.material);
    const faceSize = specularFaceSizeOf(session);
    if (this.design && this.mesh === mesh && this.faceSize === faceSize) {
      if (!sameMaterial(material, this.material!)) {
        const started = performance.now();
        this.design.setMaterial(material);
        this.pendingMs += performance.now() - started;
        this.material = material;
      }
      return false;
    }
    this.mesh = mesh;
    this.faceSize = faceSize;
    this.material = material;
    this.design = new SpecularDesign(mesh, material, { faceSize });
    this.lighting = null;
    return true;
  }

  get ready(): boolean {
    return this.design !== null;
  }

  /** Painted vertices of specular strokes that are constraints (seen from their eye). */
  get paintedVertexCount(): number {
    return this.design?.paintedVertexCount ?? 0;
  }

  /** The full (visible) stroke list, in the order the diffuse design has it. */
  setStrokes(strokes: readonly Stroke[]): void {
    if (!this.design) return;
    const started = performance.now();
    this.design.setStrokes(strokes);
    this.pendingMs += performance.now() - started;
  }

  /** The stroke being drawn (any kind: the design keeps indices aligned and ignores diffuse ones). */
  updateLastStroke(stroke: Stroke): void {
    if (!this.design) return;
    const started = performance.now();
    this.design.updateLastStroke(stroke);
    this.pendingMs += performance.now() - started;
  }

  /** The specular strokes' painted vertices (indices into the stroke list given). */
  targets(): PaintTargets | null {
    return this.design ? this.design.targets() : null;
  }

  /**
   * Solves the lights; warm-started from the previous solve unless `exact`. `live` (a stroke being
   * painted): only the lights near what the update changed are re-solved (SpecularDesign.solve
   * `live`), so each update stays within a frame or two; `unsettled` is then true until a full solve.
   */
  solve(rotation: Quaternion, options: { exact?: boolean; live?: boolean } = {}): SpecularSolveReport | null {
    if (!this.design) return null;
    const started = performance.now();
    const live = options.live === true && !options.exact;
    const base = this.base;
    const couple = base && this.material ? { couple: baseCoupling(base, this.material) } : {};
    let lighting = this.design.solve(rotation, live ? { live: true, ...couple } : { warmStart: !options.exact, ...couple });
    if (base && this.material) lighting = { ...lighting, base: baseSpecularSources(base, this.material) };
    this.unsettled = live;
    this.lighting = lighting;
    const milliseconds = this.pendingMs + performance.now() - started;
    this.pendingMs = 0;
    return { lighting, milliseconds };
  }

  /**
   * The coupled solve of both designs (coupledSolve.ts): one environment for the diffuse paint of
   * `diffuse` and this design's highlights, in the design frame; its lights shown with `rotation`.
   * `live`: one round, the lights' live step (`unsettled` until a full solve); `exact`: from nothing.
   */
  solveCoupled(solver: CoupledSolver, diffuse: DiffuseDesign, settings: SolverSettings, rotation: Quaternion,
    options: { exact?: boolean; live?: boolean } = {}): CoupledSolveReport | null {
    if (!this.design || !this.material) return null;
    const started = performance.now();
    const live = options.live === true && !options.exact;
    const coupled = solver.solve(diffuse, this.design, this.material, settings, [...IDENTITY_QUATERNION] as Quaternion, { live, warmStart: !options.exact });
    coupled.specular = { ...coupled.specular, rotation: [...rotation] };
    this.unsettled = live;
    this.lighting = coupled.specular;
    const milliseconds = this.pendingMs + performance.now() - started;
    this.pendingMs = 0;
    return { coupled, milliseconds };
  }
}

/** A coupled solve's answer (coupledSolve.ts, design frame), with the CPU time it took. */
export interface CoupledSolveReport {
  coupled: CoupledLighting;
  milliseconds: number;
}

/** Whether two session materials differ in what the specular design uses. */
export function specularMaterialChanged(a: Material, b: Material): boolean {
  return !sameMaterial(specularMaterialOf(a), specularMaterialOf(b));
}

/**
 * Painted vertices of both designs in one list (for the stroke marks and for picking a stroke on
 * the model): a vertex painted by a diffuse and a specular stroke is listed twice.
 */
export function mergeTargets(a: PaintTargets | null, b: PaintTargets | null): PaintTargets | null {
  if (!a || b === null || b.vertices.length === 0) return a;
  if (a.vertices.length === 0) return b;
  const n = a.vertices.length, m = b.vertices.length;
  const vertices = new Uint32Array(n + m), stroke = new Uint32Array(n + m), radiance = new Float32Array(3 * (n + m));
  vertices.set(a.vertices); vertices.set(b.vertices, n);
  stroke.set(a.stroke); stroke.set(b.stroke, n);
  radiance.set(a.radiance); radiance.set(b.radiance, 3 * n);
  return { vertices, stroke, radiance };
}
