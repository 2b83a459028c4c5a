// This tab's autosave: after every change the design goes into the tab's own slot (autosave.ts),
// and the model it is painted on, when it came from a file, into IndexedDB under a key made once
// for that opened model. Before writing, the slot's record is checked: if another page wrote it
// since this tab last did (a duplicated tab where Web Locks are missing), this tab moves its work
// to a new slot instead of overwriting, so no tab ever overwrites another's autosave.
//
// It tells the app what happens through events, each once per change of state:
//   'health'  (AutosaveHealth): saving the design or the model failed, or works again;
//   'forked'  (string, the message): this tab's work moved to a new slot.

import { serializeSession } from '../core/formats/sessionFile.ts';
import { Emitter } from './Emitter.ts';
import type { DesignState, LoadedEnvironment, LoadedModel, LoadedPlate } from './DesignState.ts';
import type { TabPresence } from './TabPresence.ts';
import {
  deleteModel, keepUnreadable, listDesigns, modelKeys, randomId, readDesignInfo, readDesignText, readLegacySession,
  removeDesign, saveModel, writeDesign, writeTabDesignId, LEGACY_MODEL_KEY, type StoredModel,
} from './autosave.ts';
import { designsToPrune, restorable, unreferencedModels, type DesignInfo } from './recentDesigns.ts';

/** A design slot this tab has claimed: its id, its text and record (null when not written yet). */
export interface DesignSlot {
  id: string;
  text: string | null;
  info: DesignInfo | null;
  /** The IndexedDB key of the model `text` is painted on (for a copy: the original's). */
  model?: string;
  /** The IndexedDB key of its background photograph. */
  plate?: string;
  /** The IndexedDB key of its base environment's file. */
  environment?: string;
}

export type AutosaveChannel = 'design' | 'model';

export interface AutosaveHealth {
  channel: AutosaveChannel;
  ok: boolean;
  message: string;
}

/** Without Web Locks a tab cannot be seen: designs saved this recently are taken to be open. */
const MAYBE_OPEN_MS = 60 * 60 * 1000;

/** "storage is full (QuotaExceededError)" */
function reasonOf(error: unknown): string {
  const name = error instanceof DOMException || error instanceof Error ? error.name : '';
  const what = name === 'QuotaExceededError' ? 'storage is full' : name === 'SecurityError' ? 'storage is turned off' : 'storage refused it';
  const detail = error instanceof Error || error instanceof DOMException ? error.message : String(error);
  return `${what}: ${name || 'error'}${detail ? ` ${detail}` : ''}`;
}

export interface TabAutosaveEvents {
  health: AutosaveHealth;
  /** The message. */
  forked: string;
}

export class TabAutosave extends Emitter<TabAutosaveEvents> {
  /** This page load (a reload is another writer). */
  readonly writer = randomId();
  private slotId: string;
  /** The slot's record as this tab last saw or wrote it; null when the slot is not written. */
  private expected: Pick<DesignInfo, 'writer' | 'savedAt'> | null;
  /** The text and model the slot holds (or that need no slot yet). */
  private lastText: string | null = null;
  private lastModel: LoadedModel | null = null;
  private lastPlate: LoadedPlate | null = null;
  private lastEnvironment: LoadedEnvironment | null = null;
  private readonly keys = new WeakMap<LoadedModel | LoadedPlate | LoadedEnvironment, string>();
  private readonly broken: Record<AutosaveChannel, boolean> = { design: false, model: false };

  constructor(
    private readonly presence: TabPresence,
    slot: DesignSlot,
  ) {
    super();
    this.slotId = slot.id;
    this.expected = slot.info;
  }

  /** Whether the design's last autosave failed (what is on screen may not be in the slot). */
  get failing(): boolean {
    return this.broken.design;
  }

  /** The id of the design this tab edits. */
  get id(): string {
    return this.slotId;
  }

  /**
   * The state the tab opens on. `saved`: it is what the slot holds, or a fresh design not worth a
   * slot until it is changed; otherwise the first save writes it. `model`: its model's key.
   */
  begin(state: DesignState, options: { saved: boolean; model?: string; plate?: string; environment?: string }): void {
    if (options.model && state.model.files) this.keys.set(state.model, options.model);
    if (options.plate && state.plate?.file) this.keys.set(state.plate, options.plate);
    if (options.environment && state.environment?.file) this.keys.set(state.environment, options.environment);
    this.lastText = options.saved ? serializeSession(state.session) : null;
    this.lastModel = options.saved ? state.model : null;
    this.lastPlate = options.saved ? (state.plate ?? null) : null;
    this.lastEnvironment = options.saved ? (state.environment ?? null) : null;
  }

  /** Autosaves `state` when it differs from what is saved (and retries what failed). */
  save(state: DesignState): void {
    const text = serializeSession(state.session);
    const modelChanged = state.model !== this.lastModel;
    const plateChanged = (state.plate ?? null) !== this.lastPlate;
    const environmentChanged = (state.environment ?? null) !== this.lastEnvironment;
    const model = this.modelKey(state.model);
    const plate = state.plate ? this.modelKey(state.plate) : undefined;
    const environment = state.environment ? this.modelKey(state.environment) : undefined;
    if (text !== this.lastText || modelChanged || plateChanged || environmentChanged || this.broken.design) this.writeSlot(state, text, model, plate, environment);
    if (model && (modelChanged || this.broken.model)) this.storeModel(state.model, model);
    if (plate && state.plate && (plateChanged || this.broken.model)) this.storeFiles(state.plate.ref, [state.plate.file!], plate);
    if (environment && state.environment && (environmentChanged || this.broken.model)) this.storeFiles(state.environment.ref, [state.environment.file!], environment);
    this.lastModel = state.model;
    this.lastPlate = state.plate ?? null;
    this.lastEnvironment = state.environment ?? null;
  }

  /** The designs this tab can offer to restore: not its own, not open in another tab. */
  async restorable(): Promise<DesignInfo[]> {
    const designs = listDesigns().filter((d) => readDesignText(d.id) !== null);
    return restorable(designs, this.slotId, (await this.presence.liveIds()) ?? new Set());
  }

  /** Claims design `id` to restore it here; null when another tab has it or it is gone. */
  async claimDesign(id: string): Promise<DesignSlot | null> {
    if (id === this.slotId || !(await this.presence.claim(id))) return null;
    const text = readDesignText(id);
    if (text === null) {
      this.presence.release(id);
      return null;
    }
    const info = readDesignInfo(id);
    return { id, text, info, model: info?.model, plate: info?.plate, environment: info?.environment };
  }

  /** Gives a claimed slot back (its design could not be restored). */
  unclaim(slot: DesignSlot): void {
    if (slot.id !== this.slotId) this.presence.release(slot.id);
  }

  /** This tab now edits the claimed `slot`, restored as `state`; the design it had stays in its slot. */
  adopt(slot: DesignSlot, state: DesignState): void {
    const previous = this.slotId;
    this.slotId = slot.id;
    this.expected = slot.info;
    writeTabDesignId(slot.id);
    this.begin(state, { saved: true, model: slot.model, plate: slot.plate, environment: slot.environment });
    this.presence.release(previous);
  }

  /** Leaves the design in the slot alone (it cannot be shown now) and goes on in a new slot. */
  async moveToNewSlot(): Promise<void> {
    const previous = this.slotId;
    this.slotId = randomId();
    this.expected = null;
    await this.presence.claim(this.slotId);
    writeTabDesignId(this.slotId);
    this.presence.release(previous);
  }

  /** The slot's text cannot be read: kept aside (autosave.ts), and the slot starts over. */
  setAsideUnreadable(text: string): void {
    keepUnreadable(text);
    removeDesign(this.slotId);
    this.expected = null;
  }

  /**
   * Deletes designs beyond the most recent KEEP_DESIGNS (never one open in a live tab, nor this
   * tab's), then the models no design refers to any more.
   */
  async prune(now = Date.now()): Promise<void> {
    const designs = listDesigns();
    const live = await this.presence.liveIds();
    const open = live ?? new Set(designs.filter((d) => d.savedAt > now - MAYBE_OPEN_MS).map((d) => d.id));
    open.add(this.slotId);
    for (const id of designsToPrune(designs, open)) removeDesign(id);
    // Under the lock every model write takes, so a model saved meanwhile is seen referenced.
    await this.presence.exclusive('models', async () => {
      const kept = listDesigns();
      const keys = await modelKeys();
      const legacy = readLegacySession() !== null;
      for (const key of unreferencedModels(keys, kept)) if (!(legacy && key === LEGACY_MODEL_KEY)) await deleteModel(key);
    }).catch(() => undefined); // no IndexedDB: nothing to prune
  }

  /** The IndexedDB key of a model's (a photograph's, an environment's) files, made once for each opened one; none for a built-in. */
  private modelKey(model: LoadedModel | LoadedPlate | LoadedEnvironment): string | undefined {
    if ('mesh' in model ? !model.files : !model.file) return undefined;
    let key = this.keys.get(model);
    if (!key) {
      key = `${'mesh' in model ? 'model' : 'base' in model ? 'environment' : 'plate'}:${randomId()}`;
      this.keys.set(model, key);
    }
    return key;
  }

  private writeSlot(state: DesignState, text: string, model: string | undefined, plate: string | undefined, environment: string | undefined): void {
    const found = readDesignInfo(this.slotId);
    const ours = found && this.expected && found.writer === this.expected.writer && found.savedAt === this.expected.savedAt;
    if (found && !ours) this.fork();
    const info: DesignInfo = {
      id: this.slotId,
      savedAt: Math.max(Date.now(), (this.expected?.savedAt ?? 0) + 1),
      writer: this.writer,
      strokes: state.session.strokes.length,
      mesh: state.session.mesh,
      ...(model ? { model } : {}),
      ...(plate ? { plate } : {}),
      ...(environment ? { environment } : {}),
    };
    try {
      writeDesign(info, text);
    } catch (error) {
      this.health('design', false, `Autosave failed (${reasonOf(error)}): painting goes on, but a reload would lose what is not saved; save the session to a file (Ctrl+S) to keep it.`);
      return;
    }
    this.expected = info;
    this.lastText = text;
    this.health('design', true, 'Autosave works again: the design is kept in this browser.');
  }

  /** Another page wrote this tab's slot: this tab's work goes on in a new one. */
  private fork(): void {
    const previous = this.slotId;
    this.slotId = randomId();
    this.expected = null;
    void this.presence.claim(this.slotId);
    writeTabDesignId(this.slotId);
    this.presence.release(previous);
    this.emit('forked', 'Another tab saved changes to this design too: both are kept, this tab\'s as a separate design in this browser.');
  }

  private storeModel(model: LoadedModel, key: string): void {
    if (model.files) this.storeFiles(model.ref, model.files, key);
  }

  /** A model's (or a photograph's) files into IndexedDB under `key`; failing, said once. */
  private storeFiles(name: string, files: StoredModel['files'], key: string): void {
    void this.presence.exclusive('models', () => saveModel(key, { name, files })).then(
      () => this.health('model', true, `${name} is kept in this browser again: a reload will reopen it.`),
      (error: unknown) => this.health('model', false, `Could not keep a copy of ${name} in this browser (${reasonOf(error)}): painting goes on, but after a reload you will be asked to open it again.`),
    );
  }

  private health(channel: AutosaveChannel, ok: boolean, message: string): void {
    if (this.broken[channel] === !ok) return; // no change: said already
    this.broken[channel] = !ok;
    this.emit('health', { channel, ok, message });
  }
}
