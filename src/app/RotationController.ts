// Turning the whole light (paper §3.2, §4.4): a drag on the surface with Rotate lighting (the
// grabbed colour stays under the cursor, core/rotation/RotationDrag.ts), a drag of the corner
// sphere (a trackball), or angles typed in the fields. States:
//
//   idle ──begin (surface | trackball)──▶ turning ──end(keep)──▶ idle  (one undo step, if it turned)
//                                          │   └──end(cancel)──▶ idle  (back where it started)
//                                          └── live rotations shown, not yet in the document
//
// A typed rotation is one undo step at once (none while a drag is turning). The controller owns
// its two gestures: Rotate lighting's drag on the surface and the corner sphere's trackball.

import type { Quaternion } from '../core/math/geometry.ts';
import { IDENTITY_QUATERNION, canonicalRotation, multiplyQuaternions } from '../core/rotation/quaternion.ts';
import { RotationDrag } from '../core/rotation/RotationDrag.ts';
import { CornerSphere } from '../render/CornerSphere.ts';
import type { SurfaceHit } from '../render/SurfacePicker.ts';
import type { Viewport } from '../render/Viewport.ts';
import type { DesignEdit } from './DesignDocument.ts';
import type { DesignEngine } from './DesignEngine.ts';
import type { DesignState } from './DesignState.ts';
import { anglesInDegrees, formatDegrees, sameRotation } from './rotationFields.ts';
import { CornerTrackball } from './tools/CornerTrackball.ts';
import { RotateLightingTool } from './tools/RotateLightingTool.ts';
import type { Panel } from './ui/Panel.ts';
import type { StatusBar } from './ui/StatusBar.ts';

export interface RotationHost {
  readonly status: StatusBar;
  readonly engine: DesignEngine;
  readonly panel: Panel;
  readonly viewport: Viewport;
  /** The viewport's wrapper: its `turning` and `over-corner` classes set the cursor. */
  readonly viewportWrap: HTMLElement;
  state(): DesignState | null;
  pick(clientX: number, clientY: number): SurfaceHit | null;
  commit(edit: DesignEdit): Promise<void>;
  /** Another drag (painting, moving a stroke) holds the pointer. */
  busy(): boolean;
  /** Hides the brush outline. */
  hideBrush(): void;
}

export function describeRotation(q: Quaternion): string {
  const [yaw, pitch, roll] = anglesInDegrees(q).map(formatDegrees);
  return `yaw ${yaw}°, pitch ${pitch}°, roll ${roll}°`;
}

export class RotationController {
  private turn: { kind: 'surface' | 'trackball'; start: Quaternion; live: Quaternion; drag: RotationDrag | null } | null = null;

  /** Rotate lighting: the drag on the surface. */
  readonly tool: RotateLightingTool;
  /** The corner sphere's trackball. */
  readonly trackball: CornerTrackball;
  private readonly host: RotationHost;

  constructor(host: RotationHost) {
    this.host = host;
    const { viewport, viewportWrap } = host;
    this.tool = new RotateLightingTool(viewportWrap, viewport.canvas, {
      blocker: () => this.blocker(),
      pick: (x, y) => host.pick(x, y),
      begin: (hit) => this.beginSurface(hit),
      moveTo: (hit) => this.moveSurface(hit),
      end: (keep) => this.end(keep),
      refused: (reason) => host.status.show(reason === 'blocked' ? this.blocker() ?? '' : 'Press on the model to grab its light (a highlight or a shadow), then drag it.'),
    });
    // On the workspace around the viewport: it sees a press on the corner before any tool does.
    this.trackball = new CornerTrackball(viewportWrap.parentElement ?? viewportWrap, viewport.canvas, {
      cornerAt: (x, y, anywhere) => {
        const point = viewport.cornerPoint(x, y, anywhere);
        return point && CornerSphere.trackballCoordinates(point);
      },
      viewRotation: () => {
        const q = viewport.camera.quaternion;
        return [q.x, q.y, q.z, q.w];
      },
      begin: () => this.beginTrackball(),
      rotateBy: (delta) => this.turnBy(delta),
      end: (keep) => this.end(keep),
      hover: (over) => this.cornerHover(over),
    });
  }

  get turning(): boolean {
    return this.turn !== null;
  }

  /** Why Rotate lighting cannot start now, or null. */
  blocker(): string | null {
    return this.host.engine.ready ? null : 'Rotate lighting needs the light transport: press Solve to compute it.';
  }

  /** Esc: a turn of either gesture goes back where it started; false when none was going on. */
  cancel(): boolean {
    return this.tool.cancel() || this.trackball.cancel();
  }

  /** A press on the surface: grabs the colour there; false when it cannot. */
  private beginSurface(hit: SurfaceHit): boolean {
    const { host } = this;
    const state = host.state();
    const source = host.engine.rotationSource();
    if (!state || !source) return false;
    let drag: RotationDrag;
    try {
      drag = new RotationDrag(source, hit.point, state.session.rotation);
    } catch (error) {
      host.status.error(`Cannot grab the light here: ${(error as Error).message}`);
      return false;
    }
    return this.begin('surface', drag);
  }

  /** A press on the corner sphere. */
  private beginTrackball(): boolean {
    return this.begin('trackball', null);
  }

  private moveSurface(hit: SurfaceHit): void {
    const drag = this.turn?.drag;
    if (!drag) return;
    try {
      this.showLive(drag.moveTo(hit.point));
    } catch (error) {
      this.host.status.error(`Rotate lighting: ${(error as Error).message}`);
    }
  }

  /** The trackball turned by `delta` (applied after the rotation so far). */
  private turnBy(delta: Quaternion): void {
    if (this.turn) this.showLive(canonicalRotation(multiplyQuaternions(delta, this.turn.live)));
  }

  /** Released: one undo step (when it turned at all); cancelled: back to where it started. */
  private end(keep: boolean): void {
    const { host } = this;
    const turn = this.turn;
    if (!turn) return;
    this.turn = null;
    host.viewportWrap.classList.remove('turning');
    const { start, live } = turn;
    if (keep && !sameRotation(live, start)) {
      void host.commit({ kind: 'rotation', rotation: live }).then(() => host.status.show(`Turned the lighting to ${describeRotation(live)}. Undo turns it back.`));
      return;
    }
    host.engine.showRotation(start);
    host.panel.showRotation(start);
    host.status.show(keep ? 'The lighting did not turn: drag further.' : 'Rotation cancelled: the lighting is back where it was.');
  }

  /** A rotation typed in the fields or reset: one undo step when it changes anything. */
  edit(rotation: Quaternion): void {
    const { host } = this;
    const state = host.state();
    if (!state || this.turn) return;
    if (sameRotation(rotation, state.session.rotation)) {
      host.panel.showRotation(state.session.rotation); // the fields show what the rotation is
      return;
    }
    void host.commit({ kind: 'rotation', rotation }).then(() => host.status.show(sameRotation(rotation, IDENTITY_QUATERNION)
      ? 'The lighting is back in its designed orientation. Undo turns it again.'
      : `Turned the lighting to ${describeRotation(rotation)}. Undo turns it back.`));
  }

  /** The pointer went over the corner sphere (or left it). */
  private cornerHover(over: boolean): void {
    const wrap = this.host.viewportWrap;
    wrap.classList.toggle('over-corner', over);
    if (over) {
      wrap.classList.remove('over-stroke');
      this.host.hideBrush();
    }
  }

  /** Starts a live rotation from the document's; false when another drag is going on. */
  private begin(kind: 'surface' | 'trackball', drag: RotationDrag | null): boolean {
    const { host } = this;
    const state = host.state();
    if (!state || this.turn || host.busy()) return false;
    this.turn = { kind, start: state.session.rotation, live: state.session.rotation, drag };
    host.viewportWrap.classList.add('turning');
    host.hideBrush();
    host.status.show(kind === 'surface'
      ? 'Turning the light: the colour you grabbed stays under the cursor. Esc puts it back.'
      : 'Turning the light with the corner sphere. Esc puts it back.');
    return true;
  }

  /** Shows a rotation that is not (yet) in the document: the model, corner sphere, panorama, fields. */
  private showLive(rotation: Quaternion): void {
    if (!this.turn) return;
    this.turn.live = rotation;
    this.host.engine.showRotation(rotation);
    this.host.panel.showRotation(rotation);
  }
}
