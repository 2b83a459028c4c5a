// The selected stroke (Select stroke, the stroke list): selecting flies the camera back to a
// specular stroke's painting view; while a stroke is selected Brush color and Brush intensity show
// and recolour it — live while the picker moves, one undo step when it settles — and the list's
// rename, hide and delete edit it. Deselected, the two inputs are the brush's own preferences.
// It owns the Select stroke tool: a click selects, a drag moves the stroke (StrokeMoving).

import type { Stroke } from '../core/formats/Session.ts';
import type { Vec3 } from '../core/math/geometry.ts';
import { paintingViewOf } from '../core/strokes/paintingView.ts';
import type { SurfaceHit } from '../render/SurfacePicker.ts';
import type { Viewport } from '../render/Viewport.ts';
import { applyEdit, type DesignEdit } from './DesignDocument.ts';
import type { DesignEngine } from './DesignEngine.ts';
import type { DesignState } from './DesignState.ts';
import type { Prefs } from './prefs.ts';
import { isHidden, recoloured, strokeUi } from './strokeUi.ts';
import { StrokeMoving } from './StrokeMoving.ts';
import { SelectStrokeTool } from './tools/SelectStrokeTool.ts';
import type { EditPhase } from './ui/Panel.ts';
import type { StatusBar } from './ui/StatusBar.ts';
import type { StrokeList } from './ui/StrokeList.ts';

export interface StrokeSelectionHost {
  readonly status: StatusBar;
  readonly engine: DesignEngine;
  readonly viewport: Viewport;
  /** The viewport's wrapper: its `over-stroke` and `dragging-stroke` classes set the cursor. */
  readonly viewportWrap: HTMLElement;
  readonly strokeList: StrokeList;
  readonly controls: { brushColor: HTMLInputElement; brushIntensity: HTMLInputElement; brushTarget: HTMLElement };
  prefs(): Prefs;
  setPref<K extends keyof Prefs>(key: K, value: Prefs[K]): void;
  state(): DesignState | null;
  pick(clientX: number, clientY: number): SurfaceHit | null;
  /** The pointer is over the corner sphere (no stroke is under it, then). */
  overCorner(): boolean;
  /** The live state on screen that is not in the document (a recolour being dragged), if any. */
  preview(): DesignState | null;
  showPreview(state: DesignState): void;
  commit(edit: DesignEdit): Promise<void>;
  /** Picks up the Select stroke tool (selecting on the model comes with it; from the list it does not). */
  selectTool(): void;
}

const sameStroke = (a: Stroke, b: Stroke) => JSON.stringify(a) === JSON.stringify(b);

export class StrokeSelection {
  /** Id of the selected stroke, or null. */
  selected: string | null = null;

  /** Select stroke: click to select, drag to move. */
  readonly tool: SelectStrokeTool;
  private readonly host: StrokeSelectionHost;

  constructor(host: StrokeSelectionHost) {
    this.host = host;
    const moving = new StrokeMoving(host);
    this.tool = new SelectStrokeTool(host.viewportWrap, host.viewport.canvas, {
      pick: (x, y) => host.pick(x, y),
      strokeAt: (hit) => host.engine.strokeAt(hit.point),
      select: (id) => this.select(id),
      dragStart: (id, press) => moving.start(id, press),
      dragMove: (x, y) => moving.moveTo(x, y),
      dragEnd: (keep) => moving.end(keep),
      hover: (over) => host.viewportWrap.classList.toggle('over-stroke', over && !host.overCorner()),
    });
  }

  /** A stroke is being dragged over the surface. */
  get dragging(): boolean {
    return this.tool.dragging;
  }

  /** After a state is shown: a selected stroke that is gone is deselected; else the inputs show it. */
  follow(state: DesignState): void {
    if (this.selected && !state.session.strokes.some((s) => s.id === this.selected)) this.select(null);
    else this.showBrushInputs();
  }

  /**
   * Selects stroke `id`, or deselects (null). On the model the Select stroke tool comes with it;
   * from the stroke list (`keepTool`) the tool in hand stays.
   */
  select(id: string | null, options: { keepTool?: boolean } = {}): void {
    if (id === this.selected) return;
    this.endLiveRecolour();
    const was = this.selectedStroke();
    this.selected = id;
    if (id && !options.keepTool) this.host.selectTool();
    if (!id && was) this.host.status.show(`Deselected ${strokeUi(was).name}.`);
    this.host.engine.setSelected(id);
    this.host.strokeList.showSelection(id);
    this.showBrushInputs();
    const stroke = this.selectedStroke();
    if (stroke) {
      const { name } = strokeUi(stroke);
      const view = isHidden(stroke) ? null : this.paintingViewOf(stroke);
      // Paper §3.1: a specular stroke is edited from where it was painted, so go back there.
      if (view) {
        void this.host.viewport.flyTo(view).then((arrived) => {
          const state = this.host.state();
          if (arrived && state) this.host.setPref('camera', { model: state.session.mesh, pose: this.host.viewport.getPose() });
        });
      }
      this.host.status.show(isHidden(stroke)
        ? `Selected ${name} (hidden: show it in the stroke list to see it on the model).`
        : `Selected ${name}${view ? ', seen from where it was painted' : ''}: Brush color and intensity recolour it, drag it on the model to move it, Delete removes it.`);
    }
  }

  /** The view a specular stroke was painted from (strokes from files: looking at the model's centre). */
  private paintingViewOf(stroke: Stroke) {
    const centre = this.host.engine.view?.geometry.boundingSphere?.center;
    const camera = this.host.viewport.camera;
    return paintingViewOf(stroke, {
      target: centre ? [centre.x, centre.y, centre.z] : (this.host.viewport.controls.target.toArray() as Vec3),
      up: camera.up.toArray() as Vec3,
      fov: camera.fov,
    });
  }

  private selectedStroke(): Stroke | null {
    return (this.selected && this.host.state()?.session.strokes.find((s) => s.id === this.selected)) || null;
  }

  /** Brush color and intensity show the selected stroke's, else the brush's own. */
  showBrushInputs(): void {
    const stroke = this.selectedStroke();
    const ui = this.host.controls;
    if (stroke) {
      const picked = strokeUi(stroke);
      ui.brushColor.value = picked.hex;
      ui.brushIntensity.value = String(picked.intensity);
      ui.brushTarget.textContent = `Editing ${picked.name} (Esc: deselect)`;
    } else {
      ui.brushColor.value = this.host.prefs().brushColor;
      ui.brushIntensity.value = String(this.host.prefs().brushIntensity);
      ui.brushTarget.textContent = 'For new strokes.';
    }
    ui.brushIntensity.setAttribute('aria-invalid', 'false');
    ui.brushTarget.classList.toggle('editing', stroke !== null);
  }

  /** Brush color / intensity moved: the brush's preference, or a live recolour of the selection. */
  brushInput(change: { hex?: string; intensity?: number }, phase: EditPhase): void {
    const stroke = this.selectedStroke();
    if (!stroke) {
      if (change.hex !== undefined) this.host.setPref('brushColor', change.hex);
      if (change.intensity !== undefined) this.host.setPref('brushIntensity', change.intensity);
      return;
    }
    const next = recoloured(stroke, change.hex !== undefined ? { hex: change.hex, intensity: this.previewIntensity(stroke) } : { hex: this.host.controls.brushColor.value, intensity: change.intensity });
    if (phase === 'input') this.host.showPreview(applyEdit(this.host.state()!, { kind: 'updateStroke', stroke: next }));
    else if (sameStroke(next, stroke)) void this.host.commit({ kind: 'updateStroke', stroke });
    else void this.host.commit({ kind: 'updateStroke', stroke: next }).then(() => this.host.status.show(`Recoloured ${strokeUi(next).name}.`));
  }

  /** The intensity field's value while it is valid, else the stroke's own. */
  private previewIntensity(stroke: Stroke): number {
    const value = Number(this.host.controls.brushIntensity.value);
    return this.host.controls.brushIntensity.value.trim() !== '' && Number.isFinite(value) && value >= 0 ? value : strokeUi(stroke).intensity;
  }

  /** A recolour still being dragged in the picker when the selection changes: keep what it shows. */
  private endLiveRecolour(): void {
    const stroke = this.selectedStroke();
    const shown = this.host.preview()?.session.strokes.find((s) => s.id === this.selected);
    if (stroke && shown && !this.dragging && !sameStroke(stroke, shown)) void this.host.commit({ kind: 'updateStroke', stroke: shown });
  }

  editStroke(id: string, change: (stroke: Stroke) => Stroke, message: (stroke: Stroke) => string): void {
    const stroke = this.host.state()?.session.strokes.find((s) => s.id === id);
    if (!stroke) return;
    const next = change(stroke);
    if (sameStroke(next, stroke)) {
      this.host.strokeList.show([...this.host.state()!.session.strokes]); // puts a name edited back to the same text
      return;
    }
    void this.host.commit({ kind: 'updateStroke', stroke: next }).then(() => this.host.status.show(message(next)));
  }

  deleteStroke(id: string): void {
    const stroke = this.host.state()?.session.strokes.find((s) => s.id === id);
    if (!stroke || this.dragging) return;
    void this.host.commit({ kind: 'deleteStroke', id }).then(() => this.host.status.show(`Deleted ${strokeUi(stroke).name}. Undo brings it back.`));
  }
}
