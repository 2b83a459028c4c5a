// The design being edited and what the engine shows of it. The document (DesignDocument: the
// design and its undo history) changes only by edits, each one undo step; the engine shows the
// document's state, or a live state that is not (yet) in it — a stroke recoloured in the picker or
// dragged — at most once per animation frame. Events, for the panels, the list and the autosave:
//   'changed'   (DesignState) the document's state, after it changed or was shown again;
//   'shown'     (DesignState) then, when it is on screen in place of the last: the panels follow it;
//   'previewed' (DesignState) a live state is on screen (its strokes may differ from the document's).

import type { Stroke } from '../core/formats/Session.ts';
import { DesignDocument, type DesignEdit, type DesignSteps } from './DesignDocument.ts';
import type { DesignEngine } from './DesignEngine.ts';
import type { DesignState } from './DesignState.ts';
import { Emitter } from './Emitter.ts';
import type { StatusBar } from './ui/StatusBar.ts';

export interface DocumentEditorEvents {
  shown: DesignState;
  changed: DesignState;
  previewed: DesignState;
}

export class DocumentEditor extends Emitter<DocumentEditorEvents> {
  private doc: DesignDocument | null = null;
  /** A live state on screen but not in the document, and whether its frame is asked for. */
  private livePreview: DesignState | null = null;
  private previewQueued = false;
  private readonly engine: DesignEngine;
  private readonly status: StatusBar;
  /** Immediate mode: each change is solved at once (else on Solve). */
  private readonly immediate: () => boolean;

  constructor(engine: DesignEngine, status: StatusBar, immediate: () => boolean) {
    super();
    this.engine = engine;
    this.status = status;
    this.immediate = immediate;
  }

  /** The design as the document has it (a live preview may be on screen instead). */
  get state(): DesignState | null {
    return this.doc?.state ?? null;
  }

  /** The live state on screen that is not in the document, if any. */
  get preview(): DesignState | null {
    return this.livePreview;
  }

  get canUndo(): boolean {
    return this.doc?.canUndo ?? false;
  }

  get canRedo(): boolean {
    return this.doc?.canRedo ?? false;
  }

  /** Undo's and Redo's states around the current one. */
  get steps(): DesignSteps {
    return this.doc?.steps ?? { past: [], future: [] };
  }

  /**
   * A design replaces the document, with the history `steps` kept from before (else a fresh one),
   * and is shown solved; `frame`: the camera frames the model.
   */
  open(state: DesignState, frame: boolean, steps?: DesignSteps): Promise<void> {
    this.doc = new DesignDocument(state, steps);
    return this.show(state, { solve: true, frame });
  }

  /**
   * Applies `edit` to the document (one undo step) and shows the result. An edit that changes
   * nothing records nothing, but puts the document's state back on screen over any live preview.
   */
  commit(edit: DesignEdit): Promise<void> {
    const doc = this.doc;
    if (!doc) return Promise.resolve();
    let next: DesignState | null;
    try {
      next = doc.apply(edit);
    } catch (error) {
      this.status.error((error as Error).message);
      return Promise.resolve();
    }
    if (!next && this.engine.state === doc.state && !this.livePreview) return Promise.resolve();
    return this.show(next ?? doc.state, { solve: this.immediate(), frame: true });
  }

  /** A painted stroke: one undo step; the engine already shows it, so nothing is rebuilt. */
  addPainted(stroke: Stroke): void {
    const next = this.doc!.apply({ kind: 'addStroke', stroke })!;
    this.engine.adoptState(next);
    this.emit('changed', next);
  }

  undo(): Promise<boolean> {
    return this.step(this.doc?.undo() ?? null);
  }

  redo(): Promise<boolean> {
    return this.step(this.doc?.redo() ?? null);
  }

  /** The document's state on screen again, solved (Solve after a cancelled or failed transfer). */
  reshow(): Promise<void> {
    const state = this.state;
    return state ? this.show(state, { solve: true, frame: false }) : Promise.resolve();
  }

  /** Shows a state that is not (yet) in the document, at most once per animation frame. */
  showPreview(state: DesignState): void {
    this.livePreview = state;
    this.emit('previewed', state);
    if (this.previewQueued) return;
    this.previewQueued = true;
    requestAnimationFrame(() => {
      this.previewQueued = false;
      const preview = this.livePreview;
      if (preview) void this.engine.apply(preview, { solve: this.immediate(), live: true }).catch((error: Error) => this.status.error(error.message));
    });
  }

  private async step(state: DesignState | null): Promise<boolean> {
    if (!state) return false;
    await this.show(state, { solve: this.immediate(), frame: true });
    return true;
  }

  private show(state: DesignState, options: { solve: boolean; frame: boolean }): Promise<void> {
    this.livePreview = null;
    this.emit('changed', state);
    this.emit('shown', state);
    return this.engine.apply(state, options).catch((error: Error) => this.status.error(error.message));
  }
}
