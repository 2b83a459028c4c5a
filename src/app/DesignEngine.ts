// Brings what is shown in line with a design state: the model on screen, its transfer (fetched or
// computed by TransferLoader, with progress), the DiffuseDesign that turns strokes into lighting,
// and the lighting in the viewport (DesignDisplay) and, through events, the panels. Painting never
// waits for the transfer (paper §3: "the user can immediately start painting"): while a model's
// transfer is being computed, the design runs on a preview transfer — the model's previous
// transfer when it has one, else the exact unshadowed transfer (cosineLobe.ts) — and is rebuilt,
// strokes and all, on the computed one when it arrives. Hidden strokes (strokeUi.ts) are left out
// of the design; the selected stroke is outlined on the surface.
//
// The lighting is kept twice: `frameLighting`, the solve's C in the design's own frame, and
// `lighting`, C turned by the session rotation, which is what every view shows and Export writes.
// A rotation alone (a Rotate-lighting drag, the trackball, the fields) only turns C again: no
// solve, and in deferred mode it does not make the light out of date.
//
// The specular half (SpecularEngine.ts, paper §4.2) gets the same visible strokes in the same
// order, so stroke indices agree between the two designs; its cube of lights is solved with the
// diffuse light and prefiltered by the viewport. With `solver.coupled` (the default) the two are
// one solve (coupledSolve.ts): one environment, its SH part and lights, whose whole diffuse light
// the model shows and whose highlight includes the lobe's view of the SH part, as a path tracer
// renders the exported map; a live stroke runs one round of it and its end the converged solve.
// Uncoupled (the paper's two maps), only a live stroke's own half re-solves. A live specular
// stroke is prefiltered coarsely until it ends. A rotation turns both halves.
//
// The engine says what happened as events (DesignEngineEvents, `on`); ui/engineMessages.ts puts
// them into the status bar's words.

import { Emitter } from './Emitter.ts';
import type { Session, Stroke } from '../core/formats/Session.ts';
import type { Quaternion, SurfacePoint } from '../core/math/geometry.ts';
import type { DesignLighting } from '../core/design/DesignLighting.ts';
import { DiffuseDesign } from '../core/design/DiffuseDesign.ts';
import { defaultLighting } from '../core/design/shading.ts';
import { rotateLighting } from '../core/design/lightingRotation.ts';
import { IDENTITY_QUATERNION, isIdentityQuaternion } from '../core/rotation/quaternion.ts';
import { unshadowedTransfer } from '../core/sh/cosineLobe.ts';
import type { ModelView, Viewport } from '../render/Viewport.ts';
import { transferOptionsOf, type DesignState } from './DesignState.ts';
import type { TransferService } from './TransferService.ts';
import { DesignDisplay } from './DesignDisplay.ts';
import { TransferLoader, serves, type TransferEvent, type TransferFor } from './TransferLoader.ts';
import { strokeIndexAt } from './strokePicking.ts';
import { visibleStrokes } from './strokeUi.ts';
import type { RotationSource } from '../core/rotation/RotationDrag.ts';
import { SpecularEngine, mergeTargets, type CoupledSolveReport, type SpecularSolveReport } from './SpecularEngine.ts';
import { CoupledSolver } from '../core/design/coupledSolve.ts';
import { isCoupled } from '../core/formats/Session.ts';
import type { SpecularLighting } from '../core/specular/SpecularLighting.ts';
import type { EnvironmentParts } from '../core/export/environmentImages.ts';

/** A step that failed: the transfer has its own event; these are the rest. */
export type EngineFailure = { step: 'solve' | 'specular solve' | 'material' | 'preview transfer'; message: string };

export interface DesignEngineEvents {
  /** After every solve, and when the lighting goes out of date (deferred mode). */
  solved: SolveReport;
  /** After the shown lighting was turned without a solve (a rotation on its own). */
  rotated: DesignLighting;
  /** Painting became possible (true) or impossible. */
  ready: boolean;
  transfer: TransferEvent;
  failed: EngineFailure;
}

export interface SolveReport {
  lighting: DesignLighting;
  paintedVertices: number;
  milliseconds: number;
  /** Whether the diffuse half was solved (false: a live specular stroke re-solved only its half). */
  diffuse: boolean;
  /** The specular half, when this report solved it. */
  specular?: SpecularSolveReport;
}

/** Which halves a solve re-solves (a live stroke changes only its own). */
export interface SolveParts {
  diffuse: boolean;
  specular: boolean;
}

const BOTH: SolveParts = { diffuse: true, specular: true };

/**
 * Bands of the unshadowed preview transfer: the clamped cosine is almost wholly in l ≤ 2
 * (Ramamoorthi & Hanrahan 2001: nine coefficients give irradiance to about 1 %), and more bands
 * would cost V·B² floats beside the transfer being computed (543 MiB at 8 bands, 2.2 M vertices).
 */
const PREVIEW_BANDS = 3;

export class DesignEngine extends Emitter<DesignEngineEvents> {
  /** The state on screen (its transfer may still be on its way). */
  state: DesignState | null = null;
  /** What is shown: frameLighting turned by the rotation. */
  lighting: DesignLighting = defaultLighting();
  /** The lighting in the design's frame (before the session rotation), from the last solve. */
  frameLighting: DesignLighting = this.lighting;
  /**
   * The environment's SH part in the design's frame: with a coupled solve (coupledSolve.ts)
   * frameLighting is all of the environment's diffuse light (this plus the lights' projection),
   * which the model and the corner sphere show; the exported map holds this and the lights.
   */
  frameSH: DesignLighting = this.lighting;
  /** Over a base environment, the solved gain correction γ in the design's frame (BaseEnvironment.ts); else null. */
  frameGain: DesignLighting | null = null;
  private readonly coupled = new CoupledSolver();
  /** Id of the stroke being painted (any kind), or null. */
  private liveStroke: string | null = null;
  /** True when strokes changed since the lighting was solved (deferred mode). */
  stale = false;
  /** The specular design, and what it last solved (with the rotation shown). */
  readonly specular = new SpecularEngine();
  specularLighting: SpecularLighting | null = null;
  /** Id of the specular stroke being painted: prefiltered coarsely until it ends. */
  private liveSpecular: string | null = null;
  /** The state shown is a live preview (a stroke dragged or recoloured): prefiltered coarsely too. */
  private livePreview = false;
  private design: DiffuseDesign | null = null;
  /** The strokes the design holds, in its order: the state's visible strokes, then a live one. */
  private visible: Stroke[] = [];
  /** Id of the stroke outlined as selected, or null. */
  private selected: string | null = null;
  /** The transfer the design was built on (null: the unshadowed preview). */
  private designTransfer: TransferFor | null = null;
  private readonly transfers: TransferLoader;
  private readonly display: DesignDisplay;

  constructor(viewport: Viewport, service: TransferService) {
    super();
    this.display = new DesignDisplay(viewport);
    this.transfers = new TransferLoader(service, (transfer, computed) => this.transferArrived(transfer, computed), () => this.design !== null);
    this.transfers.on('transfer', (event) => {
      this.emit('transfer', event);
      if (event.phase === 'ready') this.solve();
    });
  }

  /** The model on screen (picker, overlay, size), or null before the first. */
  get view(): ModelView | null {
    return this.display.view;
  }

  get ready(): boolean {
    return this.design !== null;
  }

  /** Whether the design runs on a preview transfer (the one the settings ask for is not here yet). */
  get previewing(): boolean {
    const { design, designTransfer: built, state } = this;
    if (!design || !state) return false;
    return !serves(built, state.model, transferOptionsOf(state.session));
  }

  get computing(): boolean {
    return this.transfers.computing;
  }

  /**
   * Shows `next`. `solve`: re-solve the lighting now (else, in deferred mode, it is marked stale).
   * Resolves when the state is fully applied (its transfer included), or when superseded.
   */
  async apply(next: DesignState, options: { solve: boolean; frame?: boolean; live?: boolean }): Promise<void> {
    const previous = this.state;
    this.state = next;
    this.livePreview = options.live ?? false;
    if (!previous || previous.model !== next.model) {
      this.display.showModel(next.model.mesh, options.frame ?? false);
      this.setDesign(null);
      this.transfers.forget();
      this.specularLighting = null;
    }
    this.display.setAlbedo(next.session.material.albedo);
    let specularRebuilt = false;
    try {
      specularRebuilt = this.specular.configure(next.model.mesh, next.session);
    } catch (error) {
      this.emit('failed', { step: 'material', message: (error as Error).message }); // one the session reader let through
    }
    if (specularRebuilt || !previous || previous.session.strokes !== next.session.strokes) this.specular.setStrokes(visibleStrokes(next.session.strokes));
    const want = transferOptionsOf(next.session);
    // Unless the transfer here or on its way serves this state too, fetch the one it needs, and
    // paint on a preview meanwhile: the previous transfer of this model, else the unshadowed one.
    let fresh = false;
    if (!this.transfers.covered(next.model, want)) {
      if (!this.design) fresh = this.startPreview(next, Math.min(want.bands, PREVIEW_BANDS));
      void this.transfers.request(next.model, want);
    }
    if (this.design) {
      this.design.setAlbedo(next.session.material.albedo);
      // A new base light is a new starting point: solved now, whatever the update mode.
      const rebased = this.setBase(next);
      if (fresh || !previous || previous.session.strokes !== next.session.strokes) this.setDesignStrokes(next.session.strokes);
      if (options.solve || fresh || rebased) this.solve();
      else {
        // Deferred mode: a rotation is shown at once (it needs no solve); other changes wait.
        if (!previous || previous.session.rotation !== next.session.rotation) this.showRotation(next.session.rotation);
        if (!previous || !onlyRotationDiffers(previous.session, next.session)) this.markStale();
      }
    }
    return this.transfers.done;
  }

  /** The computed transfer: the design is built on it, the strokes so far carried over. */
  private transferArrived(transfer: Float32Array, computed: TransferFor): void {
    const { model, options } = computed;
    const state = this.state!; // the latest state: edits made while waiting are included
    this.display.setTransfer(transfer, options.bands, model.mesh.positions.length / 3);
    const design = new DiffuseDesign(model.mesh, transfer, options.bands, state.session.material.albedo);
    // The preview design's strokes, a stroke being painted included, carry over.
    design.setStrokes(this.visible);
    this.setDesign(design, computed);
  }

  /** Cancels a running transfer computation; returns whether one was running. */
  cancel(): boolean {
    return this.transfers.cancel();
  }

  /**
   * The stroke being drawn grew (updateLastStroke of both designs); re-solves its half when `solve`.
   * DiffuseDesign.updateLastStroke claims a grown path whatever its kind, so a specular stroke
   * reaches it once only, when new (filed to keep the indices, not claimed).
   */
  updateLiveStroke(stroke: Stroke, solve: boolean): void {
    if (!this.design) return;
    const last = this.visible.length - 1;
    const continuing = last >= 0 && this.visible[last].id === stroke.id;
    if (stroke.kind === 'diffuse' || !continuing) this.design.updateLastStroke(stroke);
    this.specular.updateLastStroke(stroke);
    if (continuing) this.visible[last] = stroke;
    else this.visible.push(stroke);
    if (stroke.kind === 'specular') this.liveSpecular = stroke.id;
    this.liveStroke = stroke.id;
    if (solve) this.solve({ diffuse: stroke.kind === 'diffuse', specular: stroke.kind === 'specular' });
    else this.markStale();
  }

  /** The live stroke became part of `next` (same strokes the design already has). */
  adoptState(next: DesignState): void {
    this.state = next;
    this.visible = visibleStrokes(next.session.strokes);
    const wasLive = this.liveStroke !== null;
    this.liveStroke = null;
    if (wasLive && this.isCoupled()) {
      // A live coupled update ran one round: the finished stroke gets the converged light.
      this.liveSpecular = null;
      if (this.specular.unsettled && !this.stale) this.solve();
      else if (this.specularLighting) this.display.showSpecular(this.specularLighting);
    } else if (this.liveSpecular !== null) {
      this.liveSpecular = null;
      // Live updates stop the NNLS early; the finished stroke gets the converged light (and the full prefilter).
      if (this.specular.unsettled && !this.stale) this.solve({ diffuse: false, specular: true });
      else if (this.specularLighting) this.display.showSpecular(this.specularLighting); // full prefilter
    }
  }

  /** Outlines stroke `id` on the surface (null: none). */
  setSelected(id: string | null): void {
    if (id === this.selected) return;
    this.selected = id;
    this.refreshMarks();
  }

  /** Id of the (visible) stroke painting the surface at `point`, or null. */
  strokeAt(point: SurfacePoint): string | null {
    if (!this.design || !this.state) return null;
    const index = strokeIndexAt(this.state.model.mesh, this.paintTargets()!, point);
    return index >= 0 ? this.visible[index].id : null;
  }

  /** How many vertices the selected stroke paints now (0 when hidden, overruled or none). */
  get selectedVertexCount(): number {
    return this.display.selectedVertexCount;
  }

  /** Whether the session solves one environment for both brushes (coupledSolve.ts). */
  private isCoupled(): boolean {
    return this.state !== null && isCoupled(this.state.session.solver) && this.specular.ready;
  }

  /**
   * Solves the lighting from the painted strokes (both halves, or `parts`) and shows it. Coupled,
   * both halves always: each one's paint asks something of the other's light.
   */
  solve(parts: SolveParts = BOTH): void {
    const state = this.state;
    if (!this.design || !state) return;
    if (this.isCoupled()) {
      this.solveCoupled(state);
      return;
    }
    const started = performance.now();
    if (parts.diffuse) {
      try {
        this.frameLighting = this.design.solve(state.session.solver, IDENTITY_QUATERNION as Quaternion);
        this.frameSH = this.frameLighting;
        this.frameGain = this.design.gain;
        this.lighting = rotated(this.frameLighting, state.session.rotation);
      } catch (error) {
        this.emit('failed', { step: 'solve', message: (error as Error).message });
        return;
      }
    }
    const milliseconds = performance.now() - started;
    let specular: SpecularSolveReport | undefined;
    if (parts.specular) {
      try {
        specular = this.specular.solve(state.session.rotation, { live: this.liveSpecular !== null }) ?? undefined;
      } catch (error) {
        this.emit('failed', { step: 'specular solve', message: (error as Error).message });
      }
      if (specular) {
        this.specularLighting = specular.lighting;
        this.display.showSpecular(specular.lighting, this.liveSpecular !== null || this.livePreview);
      }
    }
    this.stale = false;
    this.showLighting();
    this.emit('solved', { lighting: this.lighting, paintedVertices: this.design.paintedVertexCount, milliseconds, diffuse: parts.diffuse, specular });
  }

  private solveCoupled(state: DesignState): void {
    const live = this.liveStroke !== null;
    let report: CoupledSolveReport | null;
    try {
      report = this.specular.solveCoupled(this.coupled, this.design!, state.session.solver, state.session.rotation, { live });
    } catch (error) {
      this.emit('failed', { step: 'solve', message: (error as Error).message });
      return;
    }
    if (!report) return;
    const { coupled, milliseconds } = report;
    this.frameLighting = coupled.diffuse;
    this.frameSH = coupled.sh;
    this.frameGain = coupled.gain ?? null;
    this.lighting = rotated(this.frameLighting, state.session.rotation);
    this.specularLighting = coupled.specular;
    this.display.showSpecular(coupled.specular, this.liveSpecular !== null || this.livePreview || live);
    this.stale = false;
    this.showLighting();
    this.emit('solved', {
      lighting: this.lighting, paintedVertices: this.design!.paintedVertexCount, milliseconds, diffuse: true,
      specular: { lighting: coupled.specular, milliseconds },
    });
  }

  /**
   * The environment shown, in Export's two parts: the SH part (frameSH turned by the rotation)
   * and the lights. (Export itself solves afresh, exportLighting; the two agree once a stroke ends.)
   */
  get shownEnvironment(): EnvironmentParts {
    const { state, specularLighting: lights } = this;
    return {
      sh: state ? rotated(this.frameSH, state.session.rotation) : this.lighting,
      specular: lights ? { cube: lights.cube, rotation: lights.rotation } : null,
      base: baseParts(state, this.frameGain),
    };
  }

  /**
   * The light for export — the environment's SH part, its whole diffuse light (lighting.json) and
   * the lights — solved from scratch (as the command line solves it, light for light) unless the
   * shown light is out of date (deferred mode), when the shown one is exported. Rotation applied.
   */
  exportLighting(): { sh: DesignLighting; diffuse: DesignLighting; specular: SpecularLighting | null; base: EnvironmentParts['base'] } {
    const state = this.state;
    const shown = { sh: state ? rotated(this.frameSH, state.session.rotation) : this.lighting, diffuse: this.lighting, specular: this.specularLighting, base: baseParts(state, this.frameGain) };
    if (this.stale || !state || !this.design) return shown;
    if (this.isCoupled()) {
      const report = this.specular.solveCoupled(this.coupled, this.design, state.session.solver, state.session.rotation, { exact: true });
      if (!report) return shown;
      const { coupled } = report;
      return { sh: rotated(coupled.sh, state.session.rotation), diffuse: rotated(coupled.diffuse, state.session.rotation), specular: coupled.specular, base: baseParts(state, coupled.gain ?? null) };
    }
    return { ...shown, specular: this.specular.solve(state.session.rotation, { exact: true })?.lighting ?? this.specularLighting };
  }

  /** Both designs' painted vertices (marks and picking), or null before the transfer. */
  private paintTargets() {
    return this.design ? mergeTargets(this.design.targets(), this.specular.targets()) : null;
  }

  /**
   * Shows the last solved lighting turned by `rotation` (a live rotation, or one the document now
   * has), without solving; returns what is shown.
   */
  showRotation(rotation: Quaternion): DesignLighting {
    this.lighting = rotated(this.frameLighting, rotation);
    if (this.specularLighting) this.specularLighting = { ...this.specularLighting, rotation: [...rotation] };
    this.display.turnSpecular(rotation);
    this.showLighting();
    this.emit('rotated', this.lighting);
    return this.lighting;
  }

  /** What a Rotate-lighting drag reads, or null while there is no light transport. */
  rotationSource(): RotationSource | null {
    const { design, state } = this;
    if (!design || !state) return null;
    return {
      mesh: state.model.mesh, transfer: design.transfer, transferBands: design.transferBands, albedo: state.session.material.albedo, lighting: this.frameLighting,
      // The grabbed colour includes the highlight seen from here, so a grabbed highlight follows the cursor too.
      specular: this.specularLighting, eye: this.display.eye,
    };
  }

  /** Pushes the current lighting and painted marks to the viewport. */
  showLighting(): void {
    this.display.showLighting(this.lighting, this.paintTargets(), this.selectedIndex());
  }

  private markStale(): void {
    this.stale = true;
    this.refreshMarks();
    this.emit('solved', { lighting: this.lighting, paintedVertices: this.design?.paintedVertexCount ?? 0, milliseconds: 0, diffuse: false });
  }

  private refreshMarks(): void {
    this.display.showMarks(this.paintTargets(), this.selectedIndex());
  }

  /** The outlined stroke's index in the design, or −1. */
  private selectedIndex(): number {
    return this.selected === null ? -1 : this.visible.findIndex((s) => s.id === this.selected);
  }

  private setDesignStrokes(strokes: readonly Stroke[]): void {
    this.visible = visibleStrokes(strokes);
    this.design?.setStrokes(this.visible);
    this.specular.setStrokes(this.visible);
  }

  /** Gives the design the base light `state` has (BaseEnvironment.ts); returns whether it changed. */
  private setBase(state: DesignState): boolean {
    const base = state.environment?.base ?? null;
    if (!this.design || this.design.base === base) return false;
    this.design.setBase(base);
    this.specular.base = base;
    this.coupled.reset();
    return true;
  }

  private setDesign(design: DiffuseDesign | null, transfer: TransferFor | null = null): void {
    const was = this.design !== null;
    this.design = design;
    if (design && this.state) this.setBase(this.state);
    this.designTransfer = design ? transfer : null;
    if (was !== (design !== null)) this.emit('ready', design !== null);
  }

  /**
   * A design on the exact unshadowed transfer of `next`'s model, shown and painted on until the
   * computed transfer comes; returns false when the GPU cannot hold it (the computed one will say so too).
   */
  private startPreview(next: DesignState, bands: number): boolean {
    const { mesh } = next.model;
    const n = bands * bands;
    const count = mesh.positions.length / 3;
    const transfer = new Float32Array(count * n);
    const { normals } = mesh;
    for (let v = 0; v < count; v++) unshadowedTransfer(bands, normals[3 * v], normals[3 * v + 1], normals[3 * v + 2], transfer, v * n);
    try {
      this.display.setTransfer(transfer, bands, count);
    } catch (error) {
      this.emit('failed', { step: 'preview transfer', message: (error as Error).message });
      return false;
    }
    this.setDesign(new DiffuseDesign(mesh, transfer, bands, next.session.material.albedo));
    return true;
  }
}

/** Export's base part: the base map with the gain solved over it, turned by the session rotation (null without a base). */
function baseParts(state: DesignState | null, gain: DesignLighting | null): EnvironmentParts['base'] {
  const base = state?.environment?.base;
  if (!base || !state) return null;
  return { image: base.image, gain: gain ?? { bands: 1, coefficients: new Float64Array(3) }, rotation: state.session.rotation };
}

function rotated(lighting: DesignLighting, rotation: Quaternion): DesignLighting {
  return isIdentityQuaternion(rotation) ? lighting : rotateLighting(lighting, rotation);
}

/** Whether two sessions differ in nothing the solve reads but the rotation. */
function onlyRotationDiffers(a: Session, b: Session): boolean {
  return a.strokes === b.strokes && a.material === b.material && a.solver === b.solver && a.transfer === b.transfer && a.extra === b.extra && a.environment === b.environment;
}
