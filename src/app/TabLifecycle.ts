// A tab's design from opening to closing: which design the tab opens on (?session=URL, else the
// tab's own autosave or one no other tab has open, tabOpening.ts, else the bundled bunny), what it
// says about it, autosaving every change into the tab's own slot (TabAutosave.ts) with its health
// shown — and its undo history a moment later (historyAutosave.ts), so a reload can still undo —
// and the notice offering the autosaved designs no tab has open, one of which Restore brings into
// this tab (the design the tab had stays autosaved).

import { loadHistory, saveHistory } from './autosave.ts';
import type { DesignSteps } from './DesignDocument.ts';
import type { DesignState } from './DesignState.ts';
import { SessionTexts, historyRecord, restoredSteps } from './historyAutosave.ts';
import type { FileActions } from './FileActions.ts';
import { describeDesign } from './recentDesigns.ts';
import { defaultState, restoreAutosave, stateFromSessionUrl } from './sessionLoading.ts';
import { openTabDesign, type Opening } from './tabOpening.ts';
import { TabAutosave } from './TabAutosave.ts';
import { TabPresence } from './TabPresence.ts';
import { AutosaveIndicator } from './ui/AutosaveIndicator.ts';
import { RecoveryNotice } from './ui/RecoveryNotice.ts';
import type { StatusBar } from './ui/StatusBar.ts';
import { plural } from './words.ts';

export interface TabLifecycleHost {
  readonly status: StatusBar;
  readonly files: FileActions;
  /** The status bar's message element (the autosave indicator sits beside it). */
  readonly statusMessage: HTMLElement;
  /** The viewport's wrapper (the recovery notice sits over it). */
  readonly viewportWrap: HTMLElement;
  /** Transfer samples of a fresh design (`?samples=`). */
  readonly defaultSamples: number;
  /** The GPU's largest texture side (a restored photograph is shrunk to it). */
  readonly maxTextureSize: number;
  /** A drag or a stroke holds the design: no other design may replace it now. */
  busy(): boolean;
  /**
   * Makes `state` the document's, with the undo history `steps` kept from before, and shows it
   * solved; `restorePose`: the camera where it last was on this model.
   */
  open(state: DesignState, options: { restorePose: boolean; steps: DesignSteps | null }): Promise<void>;
}

/** The history is written this long after the last change (the design at once). */
const HISTORY_DELAY_MS = 800;

type Notice = { text: string; error: boolean };

/** What the status bar says about the design a tab opened on (tabOpening.ts), when it is news. */
function openingNotice(opening: Opening): Notice | null {
  if (opening.kind === 'copy') return { text: 'This tab is a copy of a design open in another tab: from now on each is autosaved on its own.', error: false };
  if (opening.kind === 'recovered' && opening.slot.info) return { text: `Restored your last autosaved design (${describeDesign(opening.slot.info)}).`, error: false };
  if (opening.kind === 'new' && opening.busy > 0) {
    return { text: `${opening.busy === 1 ? 'Your design is' : `${opening.busy} designs are`} open in another tab: this tab starts a new design, autosaved on its own.`, error: false };
  }
  return null;
}

export class TabLifecycle {
  /** Which tabs have which design open. */
  private readonly presence = new TabPresence();
  /** This tab's own autosave slot (set by start()). */
  private tab: TabAutosave | null = null;
  private readonly recovery: RecoveryNotice;
  private readonly autosaveIndicator: AutosaveIndicator;
  private readonly host: TabLifecycleHost;
  private readonly texts = new SessionTexts();
  /** The history write waiting for the changes to pause, and its timer. */
  private historyWrite: (() => void) | null = null;
  private historyTimer: ReturnType<typeof setTimeout> | null = null;

  constructor(host: TabLifecycleHost) {
    this.host = host;
    this.recovery = new RecoveryNotice(host.viewportWrap);
    this.autosaveIndicator = new AutosaveIndicator(host.statusMessage);
    this.recovery.on('restore', (id) => void this.restoreDesign(id));
    // Back in this tab: designs other tabs had open may have been closed meanwhile.
    document.addEventListener('visibilitychange', () => {
      if (document.visibilityState === 'visible') void this.refreshRecovery();
      else this.flushHistory(); // (the tab may be closed or discarded next)
    });
    window.addEventListener('pagehide', () => this.flushHistory());
  }

  /** Opens `?session=URL`, else this tab's autosaved design (tabOpening.ts), else the bunny under the default light. */
  async start(): Promise<void> {
    const { host } = this;
    const params = new URLSearchParams(location.search);
    let initial: DesignState | null = null;
    let notice: Notice | null = null;
    const sessionUrl = params.get('session');
    if (sessionUrl) {
      try {
        initial = await stateFromSessionUrl(new URL(sessionUrl, location.href));
        // From now on the autosave carries the design; a reload must not throw edits away.
        params.delete('session');
        history.replaceState(null, '', `${location.pathname}${params.size ? `?${params}` : ''}${location.hash}`);
      } catch (error) {
        notice = { text: `Could not open the session ${sessionUrl}: ${(error as Error).message}`, error: true };
      }
    }
    // A design opened from ?session= goes into a new slot: no autosaved design is overwritten.
    const fromUrl = initial !== null;
    const opening = await openTabDesign(this.presence, { fresh: fromUrl });
    const tab = new TabAutosave(this.presence, opening.slot);
    this.tab = tab;
    this.listenTo(tab);
    let steps: DesignSteps | null = null;
    if (!initial && opening.slot.text !== null) {
      const restored = await restoreAutosave(opening.slot.text, opening.slot.model, opening.slot.plate, host.maxTextureSize, opening.slot.environment);
      if (restored.kind === 'state') {
        initial = restored.state;
        // A copy of a design open in another tab comes with that design's history.
        steps = await this.historyOf(opening.kind === 'copy' ? opening.from : opening.slot.id, initial, opening.slot.text);
      }
      else if (restored.kind === 'pending') {
        host.files.pending = restored.pending;
        notice ??= { text: restored.message, error: false };
        await tab.moveToNewSlot(); // the design waits in its slot for its model; this tab goes on in another
      } else if (restored.kind === 'corrupt') {
        notice ??= { text: restored.message, error: true };
        tab.setAsideUnreadable(opening.slot.text);
      }
      if (initial) notice ??= openingNotice(opening);
    } else if (opening.kind === 'new' && opening.busy > 0) notice ??= openingNotice(opening);
    // What is shown needs no write when it is what the slot holds or a fresh, untouched design.
    const saved = initial === null || (!fromUrl && opening.kind !== 'copy');
    initial ??= defaultState(host.defaultSamples);
    tab.begin(initial, { saved, model: opening.slot.model, plate: opening.slot.plate, environment: opening.slot.environment });
    await host.open(initial, { restorePose: true, steps });
    // After the engine's own "ready", so that it is what the status bar says.
    if (notice?.error) host.status.error(notice.text);
    else if (notice) host.status.show(notice.text);
    void tab.prune().finally(() => this.refreshRecovery());
  }

  /**
   * `state` into this tab's own slot (failures are said once, by its 'health' events), and, once
   * the changes pause, its undo history `steps`.
   */
  save(state: DesignState, steps: DesignSteps): void {
    const tab = this.tab;
    if (!tab) return;
    tab.save(state);
    this.historyWrite = () => void saveHistory(tab.id, historyRecord(state, steps, this.texts)).catch(() => undefined); // (Undo in this tab still works)
    if (this.historyTimer !== null) clearTimeout(this.historyTimer);
    this.historyTimer = setTimeout(() => this.flushHistory(), HISTORY_DELAY_MS);
  }

  private flushHistory(): void {
    if (this.historyTimer !== null) clearTimeout(this.historyTimer);
    this.historyTimer = null;
    const write = this.historyWrite;
    this.historyWrite = null;
    write?.();
  }

  /** The undo history kept for design `id` around `state` (autosaved as `text`), or null. */
  private async historyOf(id: string, state: DesignState, text: string): Promise<DesignSteps | null> {
    const record = await loadHistory(id);
    return record && restoredSteps(record, state, text);
  }

  private listenTo(tab: TabAutosave): void {
    const { status } = this.host;
    tab.on('health', ({ channel, ok, message }) => {
      this.autosaveIndicator.set(channel, ok ? null : message);
      // Said once, after the message of the change being saved (so that it is this one that shows).
      setTimeout(() => (ok ? status.show(message) : status.error(message)), 0);
    });
    tab.on('forked', (message) => status.show(message));
  }

  /** Offers the autosaved designs no tab has open. */
  private async refreshRecovery(): Promise<void> {
    if (this.tab) this.recovery.show(await this.tab.restorable());
  }

  /** Restore (the autosaved designs notice): design `id` in this tab; the design it had stays autosaved. */
  private async restoreDesign(id: string): Promise<void> {
    const { tab, host } = this;
    if (!tab || host.busy()) return;
    if (tab.failing) {
      host.status.error('This design is not autosaved (see the status bar): save it to a file (Ctrl+S) before restoring another here.');
      return;
    }
    const slot = await tab.claimDesign(id);
    if (!slot?.text) {
      host.status.show('That design has just been opened in another tab, or is gone: it is not restored here.');
      void this.refreshRecovery();
      return;
    }
    const restored = await restoreAutosave(slot.text, slot.model, slot.plate, host.maxTextureSize, slot.environment);
    if (restored.kind !== 'state') {
      tab.unclaim(slot);
      if (restored.kind === 'pending') host.status.show(restored.message);
      else if (restored.kind === 'corrupt') host.status.error(restored.message);
      return;
    }
    const what = slot.info ? describeDesign(slot.info) : plural(restored.state.session.strokes.length, 'stroke');
    const steps = await this.historyOf(slot.id, restored.state, slot.text);
    this.flushHistory(); // (this tab's design, into its own slot, before the tab takes another)
    tab.adopt(slot, restored.state);
    host.files.pending = null;
    await host.open(restored.state, { restorePose: false, steps });
    host.status.show(`Restored ${what}. The design this tab had stays autosaved in this browser.`);
    void this.refreshRecovery();
  }
}
