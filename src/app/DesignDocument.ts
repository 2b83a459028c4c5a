// The design being edited, with unlimited undo and redo (every change to the design is
// one step). Pure and DOM-free: the app turns gestures into DesignEdits, this module turns edits
// into new DesignStates, and the history keeps the states.
//
// Each state is an immutable snapshot that shares everything an edit did not touch: a stroke edit
// makes a new strokes array (one pointer per stroke) and the one changed stroke; a settings edit
// makes one small object. So a step costs O(strokes) pointers plus what changed (a dragged path's
// points, ~100 bytes each), and undo gives back the very objects of the earlier state, which
// serialise to the same bytes. States must never be modified in place.

import type { GroundSettings, Material, Session, SolverSettings, Stroke, TransferSettings } from '../core/formats/Session.ts';
import type { Quaternion } from '../core/math/geometry.ts';
import type { DesignState, LoadedEnvironment, LoadedPlate } from './DesignState.ts';
import { History } from './History.ts';
import { DEFAULT_SPECULAR_FACE_SIZE } from '../core/specular/SpecularMaterial.ts';

export type DesignEdit =
  /** A new stroke, at the end (painted on top) or at `index`. */
  | { kind: 'addStroke'; stroke: Stroke; index?: number }
  /** Replaces the stroke with the same id (recolour, drag, rename, hide). */
  | { kind: 'updateStroke'; stroke: Stroke }
  | { kind: 'deleteStroke'; id: string }
  /** Moves a stroke to position `to` of the list (order breaks ties in the nearest-stroke rule). */
  | { kind: 'moveStroke'; id: string; to: number }
  | { kind: 'material'; material: Material }
  | { kind: 'solver'; solver: SolverSettings }
  | { kind: 'transfer'; transfer: TransferSettings }
  | { kind: 'rotation'; rotation: Quaternion }
  /** The specular cube's smallest face size (session `"specular": {"faceSize": N}`, SpecularMaterial.ts). */
  | { kind: 'specularFaceSize'; faceSize: number }
  /** A photograph behind the model (null: none), at `exposure` EV (session `background`). */
  | { kind: 'background'; plate: LoadedPlate | null; exposure: number }
  /** A captured environment as the base light (null: none; session `environment`), read at `strength` (default: the session's, or 1). */
  | { kind: 'environment'; environment: LoadedEnvironment | null; strength?: number }
  /** The shadow catcher's ground: on or off, its height and tilt (session `ground`). */
  | { kind: 'ground'; ground: GroundSettings }
  /** Another model, or a session opened from a file: the whole state at once. */
  | { kind: 'replace'; state: DesignState };

/** Undo's states (oldest first) and Redo's (nearest first) around the current one. */
export interface DesignSteps {
  past: readonly DesignState[];
  future: readonly DesignState[];
}

export class DesignEditError extends Error {
  constructor(reason: string) {
    super(`design edit: ${reason}`);
    this.name = 'DesignEditError';
  }
}

function indexOfStroke(session: Session, id: string): number {
  const index = session.strokes.findIndex((s) => s.id === id);
  if (index < 0) throw new DesignEditError(`no stroke "${id}" in the design`);
  return index;
}

function withSessionChange(state: DesignState, change: Partial<Session>): DesignState {
  return { ...state, session: { ...state.session, ...change } };
}

/**
 * The state after `edit`. Returns `state` itself when the edit changes nothing (so no undo step
 * is recorded); throws DesignEditError for an edit that does not fit the state.
 */
export function applyEdit(state: DesignState, edit: DesignEdit): DesignState {
  const { session } = state;
  switch (edit.kind) {
    case 'addStroke': {
      if (session.strokes.some((s) => s.id === edit.stroke.id)) throw new DesignEditError(`a stroke "${edit.stroke.id}" is already in the design`);
      const strokes = session.strokes.slice();
      const at = edit.index ?? strokes.length;
      if (!Number.isInteger(at) || at < 0 || at > strokes.length) throw new DesignEditError(`cannot insert at ${at} of ${strokes.length} strokes`);
      strokes.splice(at, 0, edit.stroke);
      return withSessionChange(state, { strokes });
    }
    case 'updateStroke': {
      const index = indexOfStroke(session, edit.stroke.id);
      if (session.strokes[index] === edit.stroke) return state;
      const strokes = session.strokes.slice();
      strokes[index] = edit.stroke;
      return withSessionChange(state, { strokes });
    }
    case 'deleteStroke': {
      const index = indexOfStroke(session, edit.id);
      return withSessionChange(state, { strokes: session.strokes.filter((_, k) => k !== index) });
    }
    case 'moveStroke': {
      const from = indexOfStroke(session, edit.id);
      const to = Math.min(session.strokes.length - 1, Math.max(0, edit.to));
      if (!Number.isInteger(edit.to)) throw new DesignEditError(`cannot move a stroke to position ${edit.to}`);
      if (from === to) return state;
      const strokes = session.strokes.slice();
      const [moved] = strokes.splice(from, 1);
      strokes.splice(to, 0, moved);
      return withSessionChange(state, { strokes });
    }
    case 'material':
      return edit.material === session.material ? state : withSessionChange(state, { material: edit.material });
    case 'solver':
      return edit.solver === session.solver ? state : withSessionChange(state, { solver: edit.solver });
    case 'transfer':
      return edit.transfer === session.transfer ? state : withSessionChange(state, { transfer: edit.transfer });
    case 'rotation':
      return edit.rotation === session.rotation ? state : withSessionChange(state, { rotation: edit.rotation });
    case 'specularFaceSize': {
      const settings = session.extra?.specular;
      const kept = settings && typeof settings === 'object' && !Array.isArray(settings) ? (settings as Record<string, unknown>) : {};
      if (kept.faceSize === edit.faceSize || (kept.faceSize === undefined && edit.faceSize === DEFAULT_SPECULAR_FACE_SIZE)) return state;
      return withSessionChange(state, { extra: { ...session.extra, specular: { ...kept, faceSize: edit.faceSize } } });
    }
    case 'background': {
      const { plate, exposure } = edit;
      if (plate === (state.plate ?? null) && (plate === null || exposure === session.background?.exposure)) return state;
      const next: DesignState = { ...state, session: { ...session } };
      delete next.plate;
      if (!plate) {
        delete next.session.background;
        return next;
      }
      next.plate = plate;
      // (the fields kept from loading stay with the same photograph)
      const kept = session.background?.image === plate.ref ? session.background : {};
      next.session.background = { ...kept, image: plate.ref, exposure };
      return next;
    }
    case 'environment': {
      const { environment } = edit;
      if (environment === (state.environment ?? null)) return state;
      const next: DesignState = { ...state, session: { ...session } };
      delete next.environment;
      if (!environment) {
        delete next.session.environment;
        return next;
      }
      next.environment = environment;
      const kept = session.environment?.image === environment.ref ? session.environment : { strength: 1 };
      next.session.environment = { ...kept, image: environment.ref, ...(edit.strength === undefined ? {} : { strength: edit.strength }) };
      return next;
    }
    case 'ground': {
      const now = session.ground, next = edit.ground;
      if (now && now.shadowCatcher === next.shadowCatcher && now.height === next.height && now.pitch === next.pitch && now.roll === next.roll) return state;
      return withSessionChange(state, { ground: { ...next, ...(now?.extra ? { extra: now.extra } : {}) } });
    }
    case 'replace':
      return edit.state;
  }
}

export class DesignDocument {
  private readonly history: History<DesignState>;

  /** `steps`: a history kept from before (a reload), oldest first / nearest redo first. */
  constructor(initial: DesignState, steps?: DesignSteps) {
    this.history = new History(initial, Infinity, steps);
  }

  /** The states Undo steps back to (oldest first) and Redo forward to (nearest first). */
  get steps(): DesignSteps {
    return this.history.steps;
  }

  /** The current state (model and session). */
  get state(): DesignState {
    return this.history.current;
  }

  session(): Session {
    return this.history.current.session;
  }

  get canUndo(): boolean {
    return this.history.canUndo;
  }

  get canRedo(): boolean {
    return this.history.canRedo;
  }

  /** Applies `edit` as one undo step; returns the new state, or null when nothing changed. */
  apply(edit: DesignEdit): DesignState | null {
    const next = applyEdit(this.state, edit);
    if (next === this.state) return null;
    this.history.push(next);
    return next;
  }

  /** The state one step back, now current; undefined at the start. */
  undo(): DesignState | undefined {
    return this.history.undo();
  }

  redo(): DesignState | undefined {
    return this.history.redo();
  }
}
