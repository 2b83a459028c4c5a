// Which tab has which design open, by Web Locks: a tab holds an exclusive lock named after the
// design it edits for as long as it is open. The browser lets go of it when the tab closes,
// reloads or crashes, so a lock held is a live tab, and taking one is an atomic claim — two new
// tabs can never both continue the same design. Where Web Locks are missing (an insecure http
// origin, an old browser) every claim succeeds and liveness is unknown; the autosave then finds
// another tab's writes in its slot before writing and keeps its own work apart (TabAutosave.ts).

const LOCK_PREFIX = 'illumination-brush:open-design:';

export class TabPresence {
  private readonly locks: LockManager | null = typeof navigator !== 'undefined' && navigator.locks ? navigator.locks : null;
  private readonly held = new Map<string, () => void>();

  /** Whether other tabs can be seen (Web Locks are there). */
  get supported(): boolean {
    return this.locks !== null;
  }

  /**
   * Claims design `id` for this tab. `waitMs` > 0 waits that long for a tab that is going away
   * (the page this one reloads) to let go; 0 takes it only when it is free now.
   */
  claim(id: string, waitMs = 0): Promise<boolean> {
    const locks = this.locks;
    if (!locks) return Promise.resolve(true);
    if (this.held.has(id)) return Promise.resolve(true);
    return new Promise<boolean>((resolve) => {
      let release!: () => void;
      const kept = new Promise<void>((done) => (release = done));
      const options: LockOptions = waitMs > 0 ? { mode: 'exclusive', signal: AbortSignal.timeout(waitMs) } : { mode: 'exclusive', ifAvailable: true };
      locks.request(LOCK_PREFIX + id, options, (lock) => {
        if (!lock) {
          resolve(false);
          return undefined;
        }
        this.held.set(id, release);
        resolve(true);
        return kept;
      }).catch(() => resolve(false)); // timed out: another live tab holds it
    });
  }

  /** Lets go of design `id` (this tab no longer edits it). */
  release(id: string): void {
    this.held.get(id)?.();
    this.held.delete(id);
  }

  /** The designs open in live tabs, this one included; null when that cannot be known. */
  async liveIds(): Promise<Set<string> | null> {
    if (!this.locks) return null;
    try {
      const { held = [] } = await this.locks.query();
      return new Set(held.map((l) => l.name ?? '').filter((n) => n.startsWith(LOCK_PREFIX)).map((n) => n.slice(LOCK_PREFIX.length)));
    } catch {
      return null;
    }
  }

  /** Runs `task` while no other tab runs one under the same name (when Web Locks are there). */
  async exclusive<R>(name: string, task: () => Promise<R>): Promise<R> {
    if (!this.locks) return task();
    return this.locks.request(`illumination-brush:${name}`, { mode: 'exclusive' }, task) as Promise<R>;
  }
}
