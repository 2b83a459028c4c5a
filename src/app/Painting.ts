// Painting: the Diffuse and Specular brushes (paper §3.1) and what they ask of the design — the
// colour picked in the panel as a target radiance, the brush radius in model units, the lighting
// rotation a stroke is painted under — and what a finished stroke says. While a stroke is drawn
// the engine shows it live (it is not in the document); when the drag ends the host adds it to
// the document as one undo step. The live update times of the highlight being painted are kept
// for the debug hook (debugHook.ts).

import type { Stroke } from '../core/formats/Session.ts';
import type { Quaternion, Vec3 } from '../core/math/geometry.ts';
import { targetRadianceFromPick } from '../core/color/colorPick.ts';
import type { SurfaceHit } from '../render/SurfacePicker.ts';
import type { Viewport } from '../render/Viewport.ts';
import type { DesignEngine, SolveReport } from './DesignEngine.ts';
import { freshStrokeId, type DesignState } from './DesignState.ts';
import type { Prefs } from './prefs.ts';
import { withUi } from './strokeUi.ts';
import { DiffuseBrushTool, type BrushHost } from './tools/DiffuseBrushTool.ts';
import { SpecularBrushTool } from './tools/SpecularBrushTool.ts';
import type { StatusBar } from './ui/StatusBar.ts';
import { plural } from './words.ts';

export interface PaintingHost {
  readonly status: StatusBar;
  readonly engine: DesignEngine;
  readonly viewport: Viewport;
  readonly viewportWrap: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  /** The Brush radius slider (its range and step bound [ and ]). */
  readonly brushRadius: HTMLInputElement;
  prefs(): Prefs;
  setPref<K extends keyof Prefs>(key: K, value: Prefs[K]): void;
  state(): DesignState | null;
  pick(clientX: number, clientY: number): SurfaceHit | null;
  /** The brush outline stays hidden (the pointer is over the corner sphere, or the light is turning). */
  outlineHidden(): boolean;
  /** A finished stroke, with the colour it was picked with, into the document (one undo step). */
  addStroke(stroke: Stroke): void;
}

/** The live update times kept (the debug hook's figures). */
const LIVE_UPDATES_KEPT = 64;

export class Painting {
  readonly diffuse: DiffuseBrushTool;
  readonly specular: SpecularBrushTool;
  /** Specular update times (design update + solve, ms) of the highlight being painted, then of the last one. */
  readonly liveUpdates: number[] = [];
  private liveUpdatesOpen = false;
  /** The picked colour of the stroke being painted, kept on it (strokeUi.ts). */
  private picked: { hex: string; intensity: number; exposure: number } | null = null;
  private readonly host: PaintingHost;

  constructor(host: PaintingHost) {
    this.host = host;
    const brushHost: BrushHost = {
      paintBlocker: () => this.blocker(),
      pick: (x, y) => host.pick(x, y),
      radius: () => this.radiusModelUnits(),
      color: () => this.targetRadiance(),
      rotation: () => this.rotation(),
      newStrokeId: () => freshStrokeId(host.state()?.session.strokes ?? []),
      strokeChanged: (stroke) => host.engine.updateLiveStroke(stroke, host.prefs().immediate),
      strokeEnded: (stroke, reason) => this.ended(stroke, reason),
      hover: (hit) => this.showOutline(hit),
    };
    this.diffuse = new DiffuseBrushTool(host.viewportWrap, host.canvas, brushHost);
    this.specular = new SpecularBrushTool(host.viewportWrap, host.canvas, { ...brushHost, paintingView: () => host.viewport.paintingView() });
    host.engine.on('solved', (report) => this.solved(report));
  }

  /** A stroke is being drawn. */
  get drawing(): boolean {
    return this.diffuse.drawing || this.specular.drawing;
  }

  /** One of the brushes is the tool in hand. */
  get active(): boolean {
    return this.diffuse.active || this.specular.active;
  }

  /** Why painting is impossible right now, or null. */
  blocker(): string | null {
    return this.host.engine.ready ? null : 'Painting needs the light transport: press Solve to compute it.';
  }

  /** The brush outline on the surface at `hit` (null hides it). */
  showOutline(hit: SurfaceHit | null): void {
    if (this.host.outlineHidden()) hit = null;
    this.host.viewport.cursor.place(hit?.position ?? null, hit?.normal ?? null, this.radiusModelUnits());
    this.host.viewport.requestRender();
  }

  /** [ and ]: the brush radius times `factor`, on the slider's steps. */
  scaleBrush(factor: number): void {
    const { brushRadius } = this.host;
    const min = Number(brushRadius.min), max = Number(brushRadius.max), step = Number(brushRadius.step);
    const clamp = (x: number) => Math.min(max, Math.max(min, x));
    const radius = this.host.prefs().brushRadius;
    let next = clamp(Math.round((radius * factor) / step) * step);
    // Near the small end one factor is less than a step: move by a step instead.
    if (next === radius) next = clamp(next + (factor > 1 ? step : -step));
    this.host.setPref('brushRadius', next);
    this.host.status.show(`Brush radius ${next}% of the model's size.`);
  }

  /** The brush radius preference is a percentage of the model's size. */
  private radiusModelUnits(): number {
    return (this.host.prefs().brushRadius / 100) * 2 * (this.host.engine.view?.size ?? 1);
  }

  /** The brush colour as a target radiance; asked as a stroke starts, so the pick is kept with it. */
  private targetRadiance(): Vec3 {
    const { brushColor, brushIntensity, exposure } = this.host.prefs();
    this.picked = { hex: brushColor, intensity: brushIntensity, exposure };
    return targetRadianceFromPick(brushColor, exposure, brushIntensity);
  }

  /** Strokes count in the frame they were painted in (docs/contract.md): the rotation, unless the identity. */
  private rotation(): Quaternion | undefined {
    const q = this.host.state()?.session.rotation;
    return q && Math.abs(q[3]) < 1 ? [...q] : undefined;
  }

  private ended(stroke: Stroke | null, reason: 'missed' | 'refused'): void {
    this.liveUpdatesOpen = false;
    const { status, prefs } = this.host;
    if (!stroke || !this.host.state()) {
      status.show(reason === 'refused' ? this.blocker() ?? '' : 'That stroke missed the model: start it on the surface.');
      return;
    }
    const picked = this.picked;
    this.host.addStroke(picked ? withUi(stroke, { hex: picked.hex, intensity: picked.intensity, exposure: picked.exposure === 0 ? undefined : picked.exposure }) : stroke);
    const what = stroke.kind === 'specular' ? 'highlight' : 'stroke';
    status.show(`Painted ${what} ${stroke.id} (${plural(stroke.path!.length, 'point')}).${prefs().immediate ? '' : ' Press Solve to update the light.'}`);
  }

  private solved(report: SolveReport): void {
    if (!report.specular || !this.specular.drawing) return;
    if (!this.liveUpdatesOpen) this.liveUpdates.length = 0;
    this.liveUpdatesOpen = true;
    this.liveUpdates.push(report.specular.milliseconds);
    if (this.liveUpdates.length > LIVE_UPDATES_KEPT) this.liveUpdates.shift();
  }
}
