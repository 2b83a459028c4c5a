// Snapshot undo/redo: the design is small (strokes, material, settings), so each edit stores the
// whole state it produced. States are treated as immutable; the history never copies them.

export class History<T> {
  private readonly past: T[] = [];
  private readonly future: T[] = [];

  constructor(
    private present: T,
    private readonly limit = 200,
  ) {}

  get current(): T {
    return this.present;
  }

  get canUndo(): boolean {
    return this.past.length > 0;
  }

  get canRedo(): boolean {
    return this.future.length > 0;
  }

  /** Records a new state after an edit; the redo branch is dropped. */
  push(state: T): void {
    this.past.push(this.present);
    if (this.past.length > this.limit) this.past.shift();
    this.present = state;
    this.future.length = 0;
  }

  /** Replaces the current state without an undo step (e.g. a live stroke's intermediate states). */
  replace(state: T): void {
    this.present = state;
  }

  /** Forgets everything, starting again from `state` (a session opened from a file). */
  reset(state: T): void {
    this.past.length = 0;
    this.future.length = 0;
    this.present = state;
  }

  undo(): T | undefined {
    const state = this.past.pop();
    if (state === undefined) return undefined;
    this.future.push(this.present);
    this.present = state;
    return state;
  }

  redo(): T | undefined {
    const state = this.future.pop();
    if (state === undefined) return undefined;
    this.past.push(this.present);
    this.present = state;
    return state;
  }
}
