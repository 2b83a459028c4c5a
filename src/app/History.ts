// Snapshot undo/redo: each edit stores the whole state it produced, and states share what an
// edit did not change (DesignDocument.ts), so a step costs little. States are treated as
// immutable; the history never copies them. Unlimited by default (a limit drops the oldest).

export class History<T> {
  private readonly past: T[] = [];
  private readonly future: T[] = [];

  constructor(
    private present: T,
    private readonly limit = Infinity,
    /** Steps kept from before (oldest first), and undone steps to redo (nearest first). */
    steps: { past: readonly T[]; future: readonly T[] } = { past: [], future: [] },
  ) {
    this.past.push(...steps.past.slice(Math.max(0, steps.past.length - limit)));
    this.future.push(...[...steps.future].reverse());
  }

  /** The states Undo steps back to (oldest first) and Redo forward to (nearest first). */
  get steps(): { past: readonly T[]; future: readonly T[] } {
    return { past: [...this.past], future: [...this.future].reverse() };
  }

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
