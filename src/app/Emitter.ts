// An EventTarget with typed events: `Events` maps each event's name to its detail. Listeners get
// the detail itself; emitting is the owner's (protected).

export class Emitter<Events extends object> extends EventTarget {
  on<K extends keyof Events & string>(type: K, listener: (detail: Events[K]) => void): void {
    this.addEventListener(type, (event) => listener((event as CustomEvent<Events[K]>).detail));
  }

  /** `listener` for the next `type` event only. */
  once<K extends keyof Events & string>(type: K, listener: (detail: Events[K]) => void): void {
    this.addEventListener(type, (event) => listener((event as CustomEvent<Events[K]>).detail), { once: true });
  }

  protected emit<K extends keyof Events & string>(type: K, detail: Events[K]): void {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }
}
